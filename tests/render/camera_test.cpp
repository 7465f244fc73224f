// The cameras: what the command line accepts, and what each one frames.
#include "render/camera.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace wire::render {
namespace {

TEST(Camera, ParsesTheThreeKindsAndRejectsTheRest) {
  EXPECT_EQ(parse_camera("top").kind, CameraKind::top);
  EXPECT_EQ(parse_camera("iso").kind, CameraKind::iso);
  const CameraSpec f = parse_camera("follow:12");
  EXPECT_EQ(f.kind, CameraKind::follow);
  EXPECT_EQ(f.responder, 12);
  EXPECT_EQ(to_string(f), "follow:12");
  for (const char* bad : {"", "side", "follow", "follow:", "follow:-1", "follow:x", "follow:1234", "TOP", "iso "}) {
    try {
      parse_camera(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("top, iso, follow:N"), std::string::npos) << e.what();
    }
  }
}

TEST(Camera, TopAndIsoFrameTheWholeFloor) {
  const engine::Vec2 floor{60, 40};
  for (CameraKind kind : {CameraKind::top, CameraKind::iso}) {
    const Camera cam({kind, 0}, floor, 16.0 / 9);
    for (engine::Vec3 corner : {engine::Vec3{0, 0, 0}, {60, 0, 0}, {60, 40, 0}, {0, 40, 0}, {30, 20, 6}}) {
      double x, y;
      ASSERT_TRUE(cam.project(corner, 1280, 720, x, y));
      EXPECT_GT(x, 0);
      EXPECT_LT(x, 1280);
      EXPECT_GT(y, 0);
      EXPECT_LT(y, 720);
    }
  }
  // The top view keeps square pixels and north up: x grows right, y grows up the picture.
  const Camera top({CameraKind::top, 0}, floor, 16.0 / 9);
  double x0, y0, x1, y1, x2, y2;
  top.project({10, 10, 0}, 1280, 720, x0, y0);
  top.project({20, 10, 0}, 1280, 720, x1, y1);
  top.project({10, 20, 0}, 1280, 720, x2, y2);
  EXPECT_NEAR(x1 - x0, y0 - y2, 1e-4);
  EXPECT_NEAR(y1, y0, 1e-4);
  EXPECT_GT(x1, x0);
}

TEST(Camera, FollowKeepsItsResponderInViewAndEases) {
  engine::SimState st;
  st.responders.resize(2);
  st.responders[1].pos = {12, 8};
  Camera cam({CameraKind::follow, 1}, {60, 40}, 16.0 / 9);
  cam.update(st, 0);  // the first update jumps
  double x, y;
  ASSERT_TRUE(cam.project({12, 8, 0.4}, 1280, 720, x, y));
  EXPECT_NEAR(x, 640, 1);  // in the middle, in the lower part of the frame
  EXPECT_GT(y, 400);
  EXPECT_LT(y, 650);
  const double rest_y = y;
  // After a jump of the responder the camera moves part of the way per
  // update, and arrives within a few time constants.
  st.responders[1].pos = {22, 8};
  cam.update(st, 0.1);
  ASSERT_TRUE(cam.project({22, 8, 0.4}, 1280, 720, x, y));
  EXPECT_GT(x, 700);
  for (int i = 0; i < 60; ++i) cam.update(st, 0.1);
  ASSERT_TRUE(cam.project({22, 8, 0.4}, 1280, 720, x, y));
  EXPECT_NEAR(x, 640, 20);  // it also turns toward the floor's middle
  EXPECT_NEAR(y, rest_y, 20);
}

}  // namespace
}  // namespace wire::render
