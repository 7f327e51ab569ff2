#pragma once

namespace deltabench::render {

/// Throws std::runtime_error ("render: OpenGL error 0x<code> in <where>") if the current
/// GL context reports an error (glGetError), naming `where` it was found.
void CheckGl(const char* where);

}  // namespace deltabench::render
