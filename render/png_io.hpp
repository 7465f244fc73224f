// PNG files through libpng; writing is atomic (temporary name, then rename).
#pragma once

#include <string>

#include "render/image.hpp"

namespace wire::render {

// Throws engine::OutputError when the file cannot be written.
void write_png(const std::string& path, const Image& img);

// Throws std::runtime_error naming the file when it is not a readable PNG.
Image read_png(const std::string& path);

}  // namespace wire::render
