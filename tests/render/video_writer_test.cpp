// MP4 output, checked by ffprobe: codec, size, frame count and duration; and
// nothing under the final name until the file is complete.
#include "render/video_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "engine/base/output_file.hpp"
#include "render/frame_check.hpp"
#include "render/gl_context.hpp"
#include "support/test_files.hpp"

namespace wire::render {
namespace {

std::vector<uint8_t> gradient(int w, int h, int k) {
  std::vector<uint8_t> f(static_cast<size_t>(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = &f[(static_cast<size_t>(y) * w + x) * 4];
      p[0] = static_cast<uint8_t>(x * 4 + k * 8), p[1] = static_cast<uint8_t>(y * 4), p[2] = static_cast<uint8_t>(k * 16), p[3] = 255;
    }
  return f;
}

size_t files_in(const std::filesystem::path& dir) {
  return static_cast<size_t>(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()));
}

TEST(VideoWriter, WritesAnH264Mp4WithEveryFrame) {
  test::ScratchDir dir;
  const std::string path = (dir.path() / "clip.mp4").string();
  VideoWriter v(path, {96, 64, 12, 1, 23});
  for (int k = 0; k < 24; ++k) v.add_frame(gradient(96, 64, k).data());
  EXPECT_FALSE(std::filesystem::exists(path)) << "the final name appears only when the file is complete";
  v.finish();
  EXPECT_EQ(v.frames(), 24);
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(files_in(dir.path()), 1u) << "no temporary file left";
  auto info = probe_video(path);
  EXPECT_EQ(info["codec_name"], "h264") << info["error"];
  EXPECT_EQ(info["width"], "96");
  EXPECT_EQ(info["height"], "64");
  EXPECT_EQ(info["pix_fmt"], "yuv420p");
  EXPECT_EQ(info["nb_read_frames"], "24");
  EXPECT_NEAR(std::stod(info["duration"].empty() ? "0" : info["duration"]), 2.0, 1e-3);
}

TEST(VideoWriter, AbandonedVideoLeavesNothing) {
  test::ScratchDir dir;
  {
    VideoWriter v((dir.path() / "gone.mp4").string(), {64, 64, 30, 1, 23});
    for (int k = 0; k < 5; ++k) v.add_frame(gradient(64, 64, k).data());
  }
  EXPECT_EQ(files_in(dir.path()), 0u);
}

TEST(VideoWriter, RejectsOddSizesAndUnwritablePlaces) {
  test::ScratchDir dir;
  EXPECT_THROW(VideoWriter((dir.path() / "a.mp4").string(), {65, 64, 30, 1, 23}), RenderError);
  EXPECT_THROW(VideoWriter((dir.path() / "a.mp4").string(), {64, 64, 0, 1, 23}), RenderError);
  EXPECT_THROW(VideoWriter((dir.path() / "no/such/dir/a.mp4").string(), {64, 64, 30, 1, 23}), engine::OutputError);
  EXPECT_EQ(files_in(dir.path()), 0u);
}

}  // namespace
}  // namespace wire::render
