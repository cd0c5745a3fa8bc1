// PNG files through libpng: 8-bit RGB, no interlacing. Writes are atomic (temporary name in the
// same directory, then rename), so a reader never sees half a picture.
#pragma once

#include <string>

#include "kinecal/render/image.h"

namespace kinecal::render {

/// Writes `image` to `path`. Throws OutputError naming the path if it cannot be written, and
/// std::invalid_argument for an empty or inconsistent image.
void WritePng(const std::string& path, const Image& image);

/// Reads an 8-bit RGB or RGBA PNG (alpha dropped). Throws InputError naming the path if the file
/// is missing or not such a PNG.
Image ReadPng(const std::string& path);

}  // namespace kinecal::render
