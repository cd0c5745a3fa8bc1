#include "kinecal/render/png_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"

namespace kinecal::render {
namespace {

namespace fs = std::filesystem;

std::string TmpPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TEST(PngIo, RoundTripKeepsEveryByte) {
  Image im(7, 3);  // odd width: rows are not 4-byte aligned
  for (std::size_t i = 0; i < im.rgb.size(); ++i) im.rgb[i] = static_cast<std::uint8_t>(i * 37);
  const std::string path = TmpPath("png_io_roundtrip.png");
  WritePng(path, im);
  const Image back = ReadPng(path);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgb, im.rgb);
  // Written atomically: nothing but the target is left in the directory.
  for (const auto& e : fs::directory_iterator(fs::path(path).parent_path())) {
    EXPECT_EQ(e.path().filename().string().find("png_io_roundtrip.png."), std::string::npos)
        << e.path();
  }
}

TEST(PngIo, ErrorsNameTheFile) {
  const std::string bad = TmpPath("not_a_png.png");
  std::ofstream(bad) << "hello, this is text";
  try {
    ReadPng(bad);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadPng(TmpPath("missing.png")), InputError);
  EXPECT_THROW(WritePng(TmpPath("no_such_dir/x.png"), Image(2, 2)), OutputError);
  EXPECT_THROW(WritePng(TmpPath("empty.png"), Image()), std::invalid_argument);
}

TEST(PngIo, TruncatedFileIsAnInputError) {
  Image im(16, 16);
  const std::string path = TmpPath("truncated.png");
  WritePng(path, im);
  const auto size = fs::file_size(path);
  fs::resize_file(path, size / 2);
  EXPECT_THROW(ReadPng(path), InputError);
}

}  // namespace
}  // namespace kinecal::render
