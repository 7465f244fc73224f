// Incident logs: round trip, and truncated or corrupt files rejected clearly.
#include "engine/env/incident_log.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "engine/env/env_buffers.hpp"
#include "support/test_files.hpp"

namespace wire::engine {
namespace {

std::string short_scenario() { return test::minimal_scenario("episode: {duration: 25}\nincidents: {onset: [2, 15]}\n"); }

TEST(IncidentLog, RoundTrip) {
  test::ScratchDir dir;
  const Scenario s = test::parse(short_scenario());
  const Layout L = derive_layout(s);
  const std::string out = (dir.path() / "logs").string();
  const LogManifest m = generate_logs(Model::make(s, L), "random", 3, 7, out);
  ASSERT_EQ(m.files.size(), 3u);
  const LogSummary sum = check_logs(out);
  EXPECT_EQ(sum.episodes, 3);
  EXPECT_EQ(sum.steps, 3 * 26);  // the first observation, then 25 decisions
  EXPECT_EQ(sum.manifest.agents, 3);
  EXPECT_EQ(sum.manifest.grid, 11);
  // The first record is the episode's first observation: replay it.
  const std::vector<LogStep> steps = read_episode_log((std::filesystem::path(out) / m.files[0]).string(), sum.manifest);
  ASSERT_EQ(steps.size(), 26u);
  Env env(Model::make(s, L));
  EnvStorage b(env.shapes());
  env.reset(episode_seed(7, 0, 0), b.obs());  // `wire simulate --seed 7`'s first episode
  std::vector<float> fx(env.n_agents() * env.grid_size());
  env.stacked_grids(fx);
  EXPECT_EQ(steps[0].fx, fx);
  EXPECT_EQ(steps[0].fx, b.grid);
  EXPECT_EQ(steps[0].index, 0u);
  EXPECT_DOUBLE_EQ(steps[25].time, 25.0);
  // The same inputs give the same bytes.
  const std::string again = (dir.path() / "again").string();
  generate_logs(Model::make(s, L), "random", 3, 7, again);
  EXPECT_EQ(test::slurp((std::filesystem::path(out) / m.files[2]).string()),
            test::slurp((std::filesystem::path(again) / m.files[2]).string()));
}

// What version 1's words cannot say is refused, not written as something else
// (issue 15, defect 7): AGV ids past 255, distances past 9.9 m.
TEST(IncidentLog, ScenariosItsVocabularyCannotDescribeAreRefused) {
  EXPECT_NO_THROW(check_log_vocabulary(test::parse(test::minimal_scenario())));
  const std::string wide = test::minimal_scenario("responders: {safe_distance: 12}\n");
  const InputError far = test::expect_input_error([&] { check_log_vocabulary(test::parse(wide)); });
  EXPECT_EQ(far.key(), "responders.safe_distance");
  EXPECT_EQ(far.loc().line, test::line_of(wide, "responders:"));
  const InputError many = test::expect_input_error(
      [&] { check_log_vocabulary(test::parse(test::minimal_scenario("fleet: {count: 300}\n"))); });
  EXPECT_EQ(many.key(), "fleet.count");
  EXPECT_NE(many.message().find("0..255"), std::string::npos) << many.what();
  // generate_logs checks before it writes anything.
  test::ScratchDir dir;
  const ModelPtr model = Model::make(test::parse(wide));
  EXPECT_THROW(generate_logs(model, "random", 1, 1, (dir.path() / "logs").string(), [](int) {}), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "logs"));
}

TEST(IncidentLog, ConstraintTextFollowsTheGrammar) {
  test::ScratchDir dir;
  const Scenario s = test::parse(short_scenario());
  const Layout L = derive_layout(s);
  const std::string out = (dir.path() / "logs").string();
  const LogManifest m = generate_logs(Model::make(s, L), "greedy", 1, 3, out);
  const auto steps = read_episode_log((std::filesystem::path(out) / m.files[0]).string(), m);
  const std::regex clause(
      R"(KEEP \d\.\d FROM (AGV|RESPONDER) \d+|AVOID (FIRE|BLOCKED) \d+ \d+|HURRY AGV \d+|NONE)");
  const std::regex line(R"(AGENT (\d+) (.*) <eos>)");
  for (const LogStep& st : steps) {
    std::istringstream text(tokens_to_text(st.tokens));
    std::string l;
    int agents = 0;
    while (std::getline(text, l)) {
      std::smatch mm;
      ASSERT_TRUE(std::regex_match(l, mm, line)) << l;
      EXPECT_EQ(std::stoi(mm[1]), agents++);
      std::string body = mm[2];
      size_t start = 0;
      for (size_t p; (p = body.find(" ; ", start)) != std::string::npos; start = p + 3)
        EXPECT_TRUE(std::regex_match(body.substr(start, p - start), clause)) << body;
      EXPECT_TRUE(std::regex_match(body.substr(start), clause)) << body;
    }
    EXPECT_EQ(agents, 3);
  }
  // Responders leaving the depot together are within d of each other: the
  // text says so and M_c marks them.
  EXPECT_NE(tokens_to_text(steps[1].tokens).find("KEEP 1.0 FROM RESPONDER"), std::string::npos);
  int marked = 0;
  for (uint8_t v : steps[1].mc) marked += v;
  EXPECT_GT(marked, 0);
}

class BrokenLog : public ::testing::Test {
 protected:
  void SetUp() override {
    const Scenario s = test::parse(short_scenario());
    const Layout L = derive_layout(s);
    out = (dir.path() / "logs").string();
    m = generate_logs(Model::make(s, L), "random", 1, 1, out);
    file = (std::filesystem::path(out) / m.files[0]).string();
    bytes = test::slurp(file);
  }
  void write(const std::string& b) { std::ofstream(file, std::ios::binary | std::ios::trunc) << b; }
  InputError error() { return test::expect_input_error([&] { check_logs(out); }); }

  test::ScratchDir dir;
  std::string out, file, bytes;
  LogManifest m;
};

TEST_F(BrokenLog, TruncatedFilesAreRejected) {
  for (size_t keep : {size_t{0}, size_t{3}, size_t{30}, bytes.size() / 2, bytes.size() - 5}) {
    write(bytes.substr(0, keep));
    const InputError e = error();
    EXPECT_EQ(e.loc().file, file);
    EXPECT_TRUE(e.message().find("truncated") != std::string::npos || e.message().find("magic") != std::string::npos)
        << keep << ": " << e.what();
  }
}

TEST_F(BrokenLog, CorruptBytesFailTheChecksum) {
  std::string b = bytes;
  b[b.size() / 3] ^= 0x5A;
  write(b);
  const InputError e = error();
  EXPECT_TRUE(e.message().find("checksum") != std::string::npos || e.message().find("corrupt") != std::string::npos ||
              e.message().find("non-finite") != std::string::npos)
      << e.what();
}

TEST_F(BrokenLog, BrokenManifestsAreRejected) {
  const std::string manifest = (std::filesystem::path(out) / "manifest.json").string();
  std::ofstream(manifest, std::ios::trunc) << "{\"format\": \"wire-incident-log\", \"version\": 1";
  EXPECT_NE(error().message().find("not valid JSON"), std::string::npos);
  std::ofstream(manifest, std::ios::trunc) << "{\"format\": \"something-else\"}";
  EXPECT_NE(error().message().find("format"), std::string::npos);
  std::filesystem::remove(manifest);
  EXPECT_NE(error().message().find("no manifest.json"), std::string::npos);
}

TEST_F(BrokenLog, TrailingGarbageAndMissingFiles) {
  write(bytes + "junk");
  EXPECT_NE(error().message().find("after the footer"), std::string::npos);
  std::filesystem::remove(file);
  EXPECT_NE(error().message().find("missing"), std::string::npos);
}

using test::slurp;

// Version 2: G''s edges in the manifest, and h_c the episode's remaining
// allowance of unsafe decisions, from the threshold down, never below 0.
TEST(IncidentLog, Version2HoldsTheGraphAndTheAllowanceAsItIsSpent) {
  test::ScratchDir dir;
  const Scenario s = test::parse(test::minimal_scenario("episode: {duration: 60}\nincidents: {onset: [2, 15]}\n"
                                                        "env: {unsafe_budget: 0.5}\n"));
  const Layout L = derive_layout(s);
  const std::string out = (dir.path() / "logs").string();
  const LogManifest m = generate_logs(Model::make(s, L), "random", 2, 3, out);
  const LogManifest read = read_manifest(out);
  EXPECT_EQ(read.version, 2u);
  ASSERT_EQ(read.edges.size(), L.gp.edges.size());
  for (size_t e = 0; e < read.edges.size(); ++e)
    EXPECT_EQ(read.edges[e], std::make_pair(int(L.gp.edges[EdgeId(e)].a.index()), int(L.gp.edges[EdgeId(e)].b.index())));
  EXPECT_EQ(read.threshold, 30);  // 0.5 x 60 decisions
  bool spent = false;
  for (const std::string& f : m.files) {
    const auto steps = read_episode_log((std::filesystem::path(out) / f).string(), read);
    EXPECT_EQ(steps.front().hc, 30.0f);
    for (size_t k = 1; k < steps.size(); ++k) {
      EXPECT_LE(steps[k].hc, steps[k - 1].hc);
      EXPECT_GE(steps[k].hc, steps[k - 1].hc - 1);  // one decision spends at most one
      EXPECT_GE(steps[k].hc, 0);
    }
    spent = spent || steps.back().hc < steps.front().hc;
  }
  EXPECT_TRUE(spent) << "random responders never came within the safe distance of anything";
}

TEST(IncidentLog, FuzzSeedsAreValidLogs) {
  // fuzz/log_fuzz.cpp reads episode files with these shapes; its seeds must
  // be real logs or the fuzzer starts from nothing. They are version 1:
  // still read.
  LogManifest m;
  m.version = 1, m.agents = 1, m.grid = 2, m.nodes = 2;
  const auto steps = parse_episode_log(slurp(test::repo_path("fuzz/corpus/log/episode-3-steps.seed")), "seed", m);
  ASSERT_EQ(steps.size(), 3u);
  EXPECT_EQ(steps[2].index, 2u);
  EXPECT_EQ(tokens_to_text(steps[0].tokens).empty(), false);
  EXPECT_TRUE(parse_episode_log(slurp(test::repo_path("fuzz/corpus/log/episode-empty.seed")), "seed", m).empty());
  // A step with no tokens (log_fuzz found a 0-byte copy to an empty vector's
  // null data(), undefined behaviour under UBSan).
  const auto quiet = parse_episode_log(slurp(test::repo_path("fuzz/corpus/log/episode-no-tokens.seed")), "seed", m);
  ASSERT_EQ(quiet.size(), 1u);
  EXPECT_TRUE(quiet[0].tokens.empty());
  const LogManifest read = parse_manifest(slurp(test::repo_path("fuzz/corpus/log/manifest.seed")), "seed");
  EXPECT_EQ(read.grid, 2);
  EXPECT_EQ(read.version, 1u);
  EXPECT_TRUE(read.edges.empty());
  EXPECT_EQ(read.files.size(), 1u);
  const LogManifest v2 = parse_manifest(slurp(test::repo_path("fuzz/corpus/log/manifest-v2.seed")), "seed");
  EXPECT_EQ(v2.version, 2u);
  ASSERT_EQ(v2.edges.size(), 1u);
  EXPECT_EQ(v2.edges[0], std::make_pair(0, 1));
  // Another version, or version 2 without its edges (or with an edge past
  // the nodes), is refused with the manifest's name.
  std::string v3 = slurp(test::repo_path("fuzz/corpus/log/manifest-v2.seed"));
  v3.replace(v3.find("\"version\": 2"), 12, "\"version\": 3");
  EXPECT_THROW(parse_manifest(v3, "m.json"), InputError);
  std::string far = slurp(test::repo_path("fuzz/corpus/log/manifest-v2.seed"));
  far.replace(far.find("[\n   0,\n   1\n  ]"), 16, "[0, 9]");
  EXPECT_THROW(parse_manifest(far, "m.json"), InputError);
}

TEST(IncidentLog, HugeDeclaredShapesInASmallFileAreRefusedBeforeAllocating) {
  LogManifest m;
  m.version = 1, m.agents = 64, m.grid = 255, m.nodes = 10'000'000;  // 4.6 GB of arrays per step
  std::string b = "WLOG";
  const uint32_t h[6] = {1, 64, 255, static_cast<uint32_t>(m.channels), 10'000'000, static_cast<uint32_t>(m.node_features)};
  b.append(reinterpret_cast<const char*>(h), sizeof h);
  b += "STEP";
  b.append(64, '\0');
  try {
    parse_episode_log(b, "tiny.wlog", m);
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("tiny.wlog"), std::string::npos) << e.what();
  }
}

TEST(IncidentLog, FuzzerFindingsAreCleanErrors) {
  // Found by log_fuzz: a manifest number too large for a double threw
  // nlohmann's out_of_range, which is no parse_error and escaped as a crash.
  const std::string b = slurp(test::repo_path("tests/engine/data/hostile/log_manifest_number_overflow.json"));
  ASSERT_FALSE(b.empty());
  try {
    (void)parse_manifest(b, "finding.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("finding.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not valid JSON"), std::string::npos) << e.what();
  }
  // And a seed of 8.9e59 (a float where an integer belongs) was cast to an
  // integer type: undefined behaviour.
  try {
    (void)parse_manifest(slurp(test::repo_path("tests/engine/data/hostile/log_manifest_float_seed.json")), "seed.json");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("seed must be a non-negative integer"), std::string::npos) << e.what();
  }
  for (const char* field : {"\"agents\": 1e300", "\"grid\": -3", "\"nodes\": 2.5", "\"cell\": \"one\""}) {
    std::string text = slurp(test::repo_path("fuzz/corpus/log/manifest.seed"));
    const std::string key = std::string(field).substr(0, std::string(field).find(':'));
    const size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    text.replace(at, text.find(',', at) - at, field);
    EXPECT_THROW((void)parse_manifest(text, "m.json"), InputError) << field;
  }
}

}  // namespace
}  // namespace wire::engine
