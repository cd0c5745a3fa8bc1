#include "kinecal/render/png_io.h"

#include <png.h>

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"

namespace kinecal::render {
namespace {

// zlib level 3 with the SUB row filter only: a 640x480 cell picture in ~3 ms instead of ~11 ms
// with libpng's defaults (level 6, adaptive filter choice), for a slightly larger file.
constexpr int kCompressionLevel = 3;

// libpng reports errors through a callback that must not return; we leave through
// png_longjmp after recording the message, then throw from ordinary C++ code.
struct PngErrorState {
  std::string message;
};

void OnPngError(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngErrorState*>(png_get_error_ptr(png));
  state->message = message;
  png_longjmp(png, 1);
}

void OnPngWarning(png_structp, png_const_charp) {}

void AppendBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

void FlushNothing(png_structp) {}

struct ReadSource {
  const std::string* bytes;
  std::size_t offset = 0;
};

void ReadBytes(png_structp png, png_bytep data, png_size_t length) {
  auto* src = static_cast<ReadSource*>(png_get_io_ptr(png));
  if (src->offset + length > src->bytes->size()) png_error(png, "file is truncated");
  std::memcpy(data, src->bytes->data() + src->offset, length);
  src->offset += length;
}

// Encodes without touching C++ objects that have destructors between setjmp and longjmp.
bool EncodePng(const Image& image, std::string* out, PngErrorState* errors) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, errors, OnPngError,
                                            OnPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, out, AppendBytes, FlushNothing);
  png_set_compression_level(png, kCompressionLevel);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t stride = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png, const_cast<png_bytep>(image.rgb.data() + y * stride));
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

bool DecodePng(const std::string& bytes, Image* image, PngErrorState* errors) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, errors, OnPngError,
                                           OnPngWarning);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  ReadSource src{&bytes};
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, &src, ReadBytes);
  png_read_info(png, info);
  const png_byte bit_depth = png_get_bit_depth(png, info);
  const png_byte color = png_get_color_type(png, info);
  if (bit_depth != 8 || (color != PNG_COLOR_TYPE_RGB && color != PNG_COLOR_TYPE_RGBA)) {
    png_error(png, "expected an 8-bit RGB or RGBA PNG");
  }
  if (color == PNG_COLOR_TYPE_RGBA) png_set_strip_alpha(png);
  png_read_update_info(png, info);
  image->width = static_cast<int>(png_get_image_width(png, info));
  image->height = static_cast<int>(png_get_image_height(png, info));
  image->rgb.assign(static_cast<std::size_t>(image->width) * image->height * 3, 0);
  const std::size_t stride = static_cast<std::size_t>(image->width) * 3;
  for (int y = 0; y < image->height; ++y) png_read_row(png, image->rgb.data() + y * stride, nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

void WritePng(const std::string& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    throw std::invalid_argument("WritePng(" + path + "): empty or inconsistent image " +
                                std::to_string(image.width) + "x" + std::to_string(image.height));
  }
  std::string bytes;
  PngErrorState errors;
  if (!EncodePng(image, &bytes, &errors)) {
    throw InputError(path, 0, "", "cannot encode PNG: " + errors.message);
  }
  WriteFileAtomic(path, bytes);
}

Image ReadPng(const std::string& path) {
  const std::string bytes = ReadFile(path);
  Image image;
  PngErrorState errors;
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0) {
    throw InputError(path, 0, "", "not a PNG file");
  }
  if (!DecodePng(bytes, &image, &errors)) throw InputError(path, 0, "", errors.message);
  return image;
}

}  // namespace kinecal::render
