#include "kinecal/render/image.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace kinecal::render {
namespace {

Image Gradient(int w, int h) {
  Image im(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.Pixel(x, y);
      p[0] = static_cast<std::uint8_t>(10 * y);
      p[1] = static_cast<std::uint8_t>(x);
      p[2] = 7;
    }
  }
  return im;
}

TEST(Image, FlipRowsReversesRowOrderAndIsAnInvolution) {
  for (const int h : {1, 2, 3, 6}) {  // odd heights keep the middle row
    const Image a = Gradient(4, h);
    Image b = a;
    FlipRows(&b);
    for (int y = 0; y < h; ++y) EXPECT_EQ(b.Pixel(2, y)[0], a.Pixel(2, h - 1 - y)[0]);
    FlipRows(&b);
    EXPECT_EQ(a.rgb, b.rgb);
  }
}

TEST(Image, MeanAbsDifferenceAndUniformity) {
  const Image a = Gradient(5, 4);
  Image b = a;
  EXPECT_EQ(MeanAbsDifference(a, b), 0.0);
  for (auto& v : b.rgb) v = static_cast<std::uint8_t>(v + 3);
  EXPECT_DOUBLE_EQ(MeanAbsDifference(a, b), 3.0);
  EXPECT_THROW(MeanAbsDifference(a, Gradient(4, 4)), std::invalid_argument);
  EXPECT_EQ(GreyStdDev(Image(8, 8)), 0.0);
  EXPECT_GT(GreyStdDev(a), 1.0);
}

TEST(Image, MaskIoU) {
  Image a(4, 1), b(4, 1);
  a.Pixel(0, 0)[0] = a.Pixel(1, 0)[1] = 1;  // a: pixels 0, 1
  b.Pixel(1, 0)[2] = b.Pixel(2, 0)[0] = 9;  // b: pixels 1, 2
  EXPECT_DOUBLE_EQ(MaskIoU(NonBlackMask(a), NonBlackMask(b)), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(MaskIoU(NonBlackMask(Image(4, 1)), NonBlackMask(Image(4, 1))), 1.0);
  EXPECT_THROW(MaskIoU(std::vector<bool>(3), std::vector<bool>(4)), std::invalid_argument);
}

}  // namespace
}  // namespace kinecal::render
