// The scenarios shipped in scenarios/: all valid, named for what they hold.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "engine/layout/layout.hpp"
#include "engine/scenario/scenario.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

TEST(ScenarioFiles, NineLayoutConfigurationsAndTheDefault) {
  int count = 0;
  const std::regex name("layout-([abc])-([234])x([468])");
  for (const auto& entry : std::filesystem::directory_iterator(test::repo_path("scenarios"))) {
    if (entry.path().extension() != ".yaml") continue;
    const Scenario s = load_scenario(entry.path().string());
    EXPECT_EQ(s.name + ".yaml", entry.path().filename().string());
    std::smatch m;
    ASSERT_TRUE(std::regex_match(s.name, m, name)) << s.name;
    EXPECT_EQ(s.responders.count, std::stoi(m[2]));
    EXPECT_EQ(s.incidents.count, std::stoi(m[3]));
    EXPECT_EQ(2 * s.responders.count, s.incidents.count);
    EXPECT_TRUE(s.warnings.empty()) << to_string(s.warnings.front());
    const Layout L = derive_layout(s);
    EXPECT_TRUE(L.warnings.empty()) << to_string(L.warnings.front());
    ++count;
  }
  EXPECT_EQ(count, 9);
  EXPECT_TRUE(std::filesystem::exists(test::repo_path("scenarios/layout-a-3x6.yaml")));
}

TEST(ScenarioFiles, ExamplesAreValid) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::repo_path("scenarios/examples"))) {
    if (entry.path().extension() != ".yaml") continue;
    const Scenario s = load_scenario(entry.path().string());
    EXPECT_EQ(s.name + ".yaml", entry.path().filename().string());
    EXPECT_NO_THROW(derive_layout(s)) << s.name;
    ++count;
  }
  EXPECT_GE(count, 1);
}

}  // namespace
}  // namespace wire::engine
