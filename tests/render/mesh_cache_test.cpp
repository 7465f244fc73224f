// Meshes for drawing: real assets load once; missing or malformed files fall
// back to a box with one warning naming the file.
#include "render/mesh_cache.hpp"

#include <gtest/gtest.h>

#include "support/test_files.hpp"

namespace wire::render {
namespace {

engine::MeshRef ref_to(const std::string& given, const std::string& resolved) { return {given, resolved, {}, nullptr}; }

TEST(MeshCache, LoadsARealAssetOnce) {
  MeshCache cache;
  const auto ref = ref_to("shelf.obj", test::repo_path("assets/shelf.obj"));
  const LocalMesh* m = cache.get(ref, "shelf type 0");
  ASSERT_NE(m, nullptr);
  EXPECT_FALSE(m->corners.empty());
  EXPECT_GT(m->extent.z, 0);
  EXPECT_EQ(cache.get(ref, "shelf type 1"), m);
  EXPECT_TRUE(cache.warnings().empty());
  EXPECT_EQ(cache.get(std::nullopt, "fleet"), nullptr);  // no mesh: a box, no warning
  EXPECT_TRUE(cache.warnings().empty());
}

TEST(MeshCache, MissingOrMalformedMeshesBecomeBoxesWithAWarning) {
  test::ScratchDir dir;
  MeshCache cache;
  const auto missing = ref_to("gone.obj", (dir.path() / "gone.obj").string());
  static const char junk[] = "solid x\nfacet normal nan\n\0\xff\xfe";
  const auto garbage = ref_to("junk.stl", dir.write("junk.stl", std::string(junk, sizeof junk - 1)));
  const auto empty = ref_to("empty.obj", dir.write("empty.obj", "# nothing\n"));
  EXPECT_EQ(cache.get(missing, "obstacle pillar"), nullptr);
  EXPECT_EQ(cache.get(garbage, "fleet"), nullptr);
  EXPECT_EQ(cache.get(empty, "responders"), nullptr);
  EXPECT_EQ(cache.get(garbage, "fleet"), nullptr);  // said once
  ASSERT_EQ(cache.warnings().size(), 3u);
  EXPECT_NE(cache.warnings()[0].find("obstacle pillar: mesh 'gone.obj'"), std::string::npos) << cache.warnings()[0];
  EXPECT_NE(cache.warnings()[1].find("junk.stl"), std::string::npos) << cache.warnings()[1];
  EXPECT_NE(cache.warnings()[2].find("empty.obj"), std::string::npos) << cache.warnings()[2];
  for (const auto& w : cache.warnings()) EXPECT_NE(w.find("drawn as a box"), std::string::npos) << w;
}

}  // namespace
}  // namespace wire::render
