#include "render/png_io.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "engine/base/output_file.hpp"
#include "support/test_files.hpp"

namespace wire::render {
namespace {

TEST(PngIo, RoundTrip) {
  test::ScratchDir dir;
  Image img(7, 5, {10, 20, 30});
  img.set(3, 2, {250, 0, 128});
  const std::string p = (dir.path() / "a.png").string();
  write_png(p, img);
  const Image back = read_png(p);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.rgb, img.rgb);
}

TEST(PngIo, CorruptFilesAreErrors) {
  test::ScratchDir dir;
  EXPECT_THROW(read_png(dir.write("x.png", "not a png")), std::runtime_error);
  Image img(64, 64, {1, 2, 3});
  const std::string p = (dir.path() / "t.png").string();
  write_png(p, img);
  std::ifstream in(p, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_THROW(read_png(dir.write("cut.png", bytes.substr(0, bytes.size() / 2))), std::runtime_error);
}

TEST(PngIo, UnwritablePathIsAnOutputError) {
  test::ScratchDir dir;
  const std::string file = dir.write("plain", "x");
  EXPECT_THROW(write_png(file + "/a.png", Image(2, 2, {0, 0, 0})), engine::OutputError);
}

}  // namespace
}  // namespace wire::render
