#include "kinecal/render/image.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace kinecal::render {
namespace {

void CheckSameSize(int wa, int ha, int wb, int hb) {
  if (wa != wb || ha != hb) {
    throw std::invalid_argument("image sizes differ: " + std::to_string(wa) + "x" +
                                std::to_string(ha) + " vs " + std::to_string(wb) + "x" +
                                std::to_string(hb));
  }
}

}  // namespace

void FlipRows(Image* image) {
  const std::size_t row = static_cast<std::size_t>(image->width) * 3;
  for (int top = 0, bottom = image->height - 1; top < bottom; ++top, --bottom) {
    std::swap_ranges(image->rgb.begin() + top * row, image->rgb.begin() + (top + 1) * row,
                     image->rgb.begin() + bottom * row);
  }
}

double MeanAbsDifference(const Image& a, const Image& b) {
  CheckSameSize(a.width, a.height, b.width, b.height);
  if (a.rgb.empty()) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += std::abs(int{a.rgb[i]} - int{b.rgb[i]});
  return sum / static_cast<double>(a.rgb.size());
}

double GreyStdDev(const Image& image) {
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  if (n == 0) return 0.0;
  double sum = 0.0, sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double g = (image.rgb[3 * i] + image.rgb[3 * i + 1] + image.rgb[3 * i + 2]) / 3.0;
    sum += g;
    sum_sq += g * g;
  }
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum_sq / n - mean * mean));
}

std::vector<bool> NonBlackMask(const Image& image) {
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  std::vector<bool> mask(n);
  for (std::size_t i = 0; i < n; ++i) {
    mask[i] = image.rgb[3 * i] != 0 || image.rgb[3 * i + 1] != 0 || image.rgb[3 * i + 2] != 0;
  }
  return mask;
}

double MaskIoU(const std::vector<bool>& a, const std::vector<bool>& b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("mask sizes differ: " + std::to_string(a.size()) + " vs " +
                                std::to_string(b.size()));
  }
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    both += a[i] && b[i];
    either += a[i] || b[i];
  }
  return either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either);
}

}  // namespace kinecal::render
