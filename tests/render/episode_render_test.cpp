// Whole renders: an episode's first seconds to MP4 and PNG frames, a still.
#include "render/episode_render.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "render/frame_check.hpp"
#include "render/gl_context.hpp"
#include "render/png_io.hpp"
#include "support/test_files.hpp"

namespace wire::render {
namespace {

// Renders of the test scenario into a scratch folder.
class EpisodeRender : public ::testing::Test {
 protected:
  test::ScratchDir dir;
  const engine::ModelPtr model = engine::Model::make(test::parse(test::minimal_scenario()));
  const engine::Scenario& s = model->scenario;
};

TEST_F(EpisodeRender, FirstSecondsToVideoAndFrames) {
  RenderJob job;
  job.camera = parse_camera("follow:0");
  job.width = 160, job.height = 96;
  job.fps = 10;
  job.speed = 2;       // 0.2 s of simulation per frame
  job.duration = 3.0;  // frames at 0, 0.2, ..., 3.0 s
  job.video = (dir.path() / "ep.mp4").string();
  job.frames_dir = (dir.path() / "frames").string();
  int calls = 0;
  const RenderReport r = render_episode(model, job, [&](double, int) { return ++calls < 0; });
  EXPECT_EQ(r.frames, 16);
  EXPECT_NEAR(r.sim_time, 3.0, 1e-6);
  EXPECT_GT(calls, 0);
  EXPECT_FALSE(r.stopped);
  EXPECT_EQ(r.encoder.empty(), false);
  auto info = probe_video(job.video);
  EXPECT_EQ(info["codec_name"], "h264") << info["error"];
  EXPECT_EQ(info["nb_read_frames"], "16");
  EXPECT_NEAR(std::stod(info["duration"].empty() ? "0" : info["duration"]), 1.6, 1e-3);
  const Image last = read_png(job.frames_dir + "/frame-000015.png");
  EXPECT_EQ(last.width, 160);
  EXPECT_EQ(last.height, 96);
  EXPECT_FALSE(std::filesystem::exists(job.frames_dir + "/frame-000016.png"));
}

TEST_F(EpisodeRender, StoppingEarlyStillWritesTheFramesDrawn) {
  RenderJob job;
  job.width = 64, job.height = 64;
  job.fps = 5;
  job.video = (dir.path() / "ep.mp4").string();
  const RenderReport r = render_episode(model, job, [](double t, int) { return t >= 2.0; });
  EXPECT_TRUE(r.stopped);
  EXPECT_GE(r.frames, 10);
  EXPECT_LT(r.frames, 20);
  EXPECT_EQ(probe_video(job.video)["nb_read_frames"], std::to_string(r.frames));
}

TEST_F(EpisodeRender, BadJobsAreRefusedBeforeAnythingIsWritten) {
  RenderJob job;
  job.width = 64, job.height = 64;
  job.video = (dir.path() / "ep.mp4").string();
  job.camera = parse_camera("follow:9");  // three responders
  EXPECT_THROW(render_episode(model, job), RenderError);
  job.camera = {};
  job.speed = 0;
  EXPECT_THROW(render_episode(model, job), RenderError);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST_F(EpisodeRender, StillIsAPngOfTheAskedSize) {
  RenderJob job;
  job.width = 200, job.height = 120;
  const std::string png = (dir.path() / "still.png").string();
  const RenderReport r = render_still(model, job, png);
  EXPECT_EQ(r.frames, 1);
  EXPECT_TRUE(r.warnings.empty());
  const Image img = read_png(png);
  EXPECT_EQ(img.width, 200);
  EXPECT_EQ(img.height, 120);
}

}  // namespace
}  // namespace wire::render
