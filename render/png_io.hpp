// PNG files through libpng; writing is atomic (temporary name, then rename).
#pragma once

#include <string>

#include "render/image.hpp"

namespace wire::render {

// Throws engine::OutputError when the file cannot be written. `compression`
// is zlib's level: 1 for streams of frames (3x faster), 6 for pictures kept.
void write_png(const std::string& path, const Image& img, int compression = 6);

// Throws std::runtime_error naming the file when it is not a readable PNG.
Image read_png(const std::string& path);

}  // namespace wire::render
