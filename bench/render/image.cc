#include "bench/render/image.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace deltabench::render {

namespace {

// libpng reports errors through longjmp; these helpers keep only trivially destructible
// locals between setjmp and the libpng calls, and turn failures into a message.
struct PngMessage {
  char text[256];
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* out = static_cast<PngMessage*>(png_get_error_ptr(png));
  if (out != nullptr) {
    std::snprintf(out->text, sizeof(out->text), "%s", message);
  }
  png_longjmp(png, 1);
}

void OnPngWarning(png_structp /*png*/, png_const_charp /*message*/) {}

void AppendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + length);
}

void FlushNothing(png_structp /*png*/) {}

bool EncodeRaw(const Image& image, int compression, std::vector<std::uint8_t>* out,
               PngMessage* message) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, message, OnPngError, OnPngWarning);
  if (png == nullptr) {
    std::snprintf(message->text, sizeof(message->text), "png_create_write_struct failed");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(message->text, sizeof(message->text), "png_create_info_struct failed");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, AppendBytes, FlushNothing);
  png_set_compression_level(png, compression);
  // fast levels: no filter at all (measured on 1280x720 snapshots: the smallest and the
  // fastest at levels 1-3, since the flat-shaded areas repeat as they are); higher levels:
  // libpng's per-row filter choice (deterministic), for the smallest files
  png_set_filter(png, PNG_FILTER_TYPE_BASE, compression <= 3 ? PNG_FILTER_NONE : PNG_ALL_FILTERS);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t stride = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, image.rgb.data() + static_cast<std::size_t>(y) * stride);
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool DecodeRaw(std::FILE* file, Image* image, PngMessage* message) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, message, OnPngError, OnPngWarning);
  if (png == nullptr) {
    std::snprintf(message->text, sizeof(message->text), "png_create_read_struct failed");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(message->text, sizeof(message->text), "png_create_info_struct failed");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, file);
  png_read_info(png, info);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  const int colour_type = png_get_color_type(png, info);
  if (png_get_bit_depth(png, info) == 16) png_set_strip_16(png);
  if (colour_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour_type == PNG_COLOR_TYPE_GRAY || colour_type == PNG_COLOR_TYPE_GRAY_ALPHA) {
    png_set_gray_to_rgb(png);
  }
  if (png_get_bit_depth(png, info) < 8) png_set_packing(png);
  if ((colour_type & PNG_COLOR_MASK_ALPHA) != 0) png_set_strip_alpha(png);
  const int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<png_size_t>(width) * 3) {
    std::snprintf(message->text, sizeof(message->text), "unsupported PNG pixel format");
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  image->width = static_cast<int>(width);
  image->height = static_cast<int>(height);
  image->rgb.resize(static_cast<std::size_t>(width) * height * 3);
  for (int pass = 0; pass < passes; ++pass) {
    for (png_uint_32 y = 0; y < height; ++y) {
      png_read_row(png, image->rgb.data() + static_cast<std::size_t>(y) * width * 3, nullptr);
    }
  }
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

std::vector<std::uint8_t> EncodePng(const Image& image, int compression) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    throw std::invalid_argument("png: image size does not match its pixel data");
  }
  if (compression < 0 || compression > 9) {
    throw std::invalid_argument("png: compression level must be 0..9");
  }
  std::vector<std::uint8_t> bytes;
  bytes.reserve(image.rgb.size() / 4);
  PngMessage message{};
  if (!EncodeRaw(image, compression, &bytes, &message)) {
    throw std::runtime_error(std::string("png: encoding failed: ") + message.text);
  }
  return bytes;
}

void WritePng(const Image& image, const std::string& path, int compression) {
  const std::vector<std::uint8_t> bytes = EncodePng(image, compression);
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error("png: cannot open '" + path + "' for writing");
  file.write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  file.close();
  if (!file) throw std::runtime_error("png: writing '" + path + "' failed");
}

Image ReadPng(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) throw std::runtime_error("png: cannot open '" + path + "'");
  unsigned char signature[8] = {};
  const bool is_png = std::fread(signature, 1, sizeof(signature), file) == sizeof(signature) &&
                      png_sig_cmp(signature, 0, sizeof(signature)) == 0;
  if (!is_png) {
    std::fclose(file);
    throw std::runtime_error("png: '" + path + "' is not a PNG file");
  }
  std::rewind(file);
  Image image;
  PngMessage message{};
  const bool ok = DecodeRaw(file, &image, &message);
  std::fclose(file);
  if (!ok) throw std::runtime_error("png: reading '" + path + "' failed: " + message.text);
  return image;
}

}  // namespace deltabench::render
