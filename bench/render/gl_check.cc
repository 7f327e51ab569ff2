#include "bench/render/gl_check.h"

#include <epoxy/gl.h>

#include <sstream>
#include <stdexcept>

namespace deltabench::render {

void CheckGl(const char* where) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    std::ostringstream s;
    s << "render: OpenGL error 0x" << std::hex << e << " in " << where;
    throw std::runtime_error(s.str());
  }
}

}  // namespace deltabench::render
