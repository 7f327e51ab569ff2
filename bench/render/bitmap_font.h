#pragma once

#include <cstdint>

namespace deltabench::render {

/// A built-in 5x7 pixel font for the overlay text (printable ASCII 32..126).
constexpr int kGlyphWidth = 5;   ///< px
constexpr int kGlyphHeight = 7;  ///< px

/// Whether pixel (column, row) of the glyph of `c` is set; row 0 is the top. Characters
/// outside 32..126 show as '?'. Throws std::out_of_range for a pixel outside the glyph.
bool GlyphPixel(char c, int column, int row);

}  // namespace deltabench::render
