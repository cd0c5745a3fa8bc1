// An 8-bit RGB image in memory, rows top-down (row 0 is the top of the picture), and the tolerant
// comparisons the tests and the reference check use instead of exact bytes.
#pragma once

#include <cstdint>
#include <vector>

namespace kinecal::render {

/// Tightly packed RGB pixels, row-major, top row first.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  ///< width * height * 3 bytes

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0) {}
  std::uint8_t* Pixel(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const std::uint8_t* Pixel(int x, int y) const {
    return &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
  }
};

/// Reverses the row order in place (OpenGL reads rows bottom-up).
void FlipRows(Image* image);

/// Mean over all channels of |a - b|, in grey levels (0..255). Throws std::invalid_argument if
/// the sizes differ.
double MeanAbsDifference(const Image& a, const Image& b);

/// Standard deviation of the grey level (mean of R, G, B) over the image: 0 for a uniform image.
double GreyStdDev(const Image& image);

/// A binary mask as an image: true where any channel is non-zero.
std::vector<bool> NonBlackMask(const Image& image);

/// Intersection over union of two masks of the same size (1 when both are empty). Throws
/// std::invalid_argument if the sizes differ.
double MaskIoU(const std::vector<bool>& a, const std::vector<bool>& b);

}  // namespace kinecal::render
