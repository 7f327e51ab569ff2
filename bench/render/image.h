#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace deltabench::render {

/// An 8-bit RGB image, rows top to bottom, 3 bytes per pixel (size width * height * 3).
struct Image {
  int width{0};
  int height{0};
  std::vector<std::uint8_t> rgb;
};

/// PNG bytes of `image` (8-bit RGB, no timestamp or other metadata, so the bytes depend
/// on the pixels only). `compression` is the zlib level 0..9: 1 (the default) is the
/// fast one snapshots use (~10 ms for 1280x720 on one core), 9 the smallest file (tens of
/// times slower). Throws std::invalid_argument for an inconsistent image and
/// std::runtime_error if libpng fails.
std::vector<std::uint8_t> EncodePng(const Image& image, int compression = 1);

/// Writes EncodePng(image) to `path`. Throws std::runtime_error naming the path if the
/// file cannot be written.
void WritePng(const Image& image, const std::string& path, int compression = 1);

/// Reads a PNG file into 8-bit RGB (gray, palette, 16-bit and alpha are converted; alpha
/// is dropped). Throws std::runtime_error naming the path on failure.
Image ReadPng(const std::string& path);

}  // namespace deltabench::render
