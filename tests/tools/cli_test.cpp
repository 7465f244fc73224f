// The `wire` command as a user runs it: exit statuses, messages, outputs.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "engine/sim/metrics.hpp"
#include "support/test_files.hpp"

namespace wire {
namespace {

struct CmdResult {
  int status;
  std::string out;  // stdout and stderr together
};

CmdResult run(const std::string& args) {
  const std::string cmd = std::string(WIRE_BINARY) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  CmdResult r{-1, ""};
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
  return r;
}

using test::slurp;

// Starts `wire ARGS` in the background, waits until `started` (a shell glob)
// exists, then sends `signal` every second until it exits; returns its exit
// status. A background job of a non-interactive shell ignores SIGINT until
// wire installs its handler, so a signal sent before that would be lost.
// `settle`: seconds to let it work once started before the signal.
int signal_when_started(const std::string& args, const std::string& started, const std::string& signal, int settle = 1) {
  const std::string cmd = std::string(WIRE_BINARY) + " " + args + " >/dev/null 2>&1 & pid=$!; " +
                          "for i in $(seq 1200); do ls -d " + started + " >/dev/null 2>&1 && break; sleep 0.1; done; " +
                          "sleep " + std::to_string(settle) + "; while kill -" + signal + " $pid 2>/dev/null; do sleep 1; done; wait $pid";
  return WEXITSTATUS(std::system(cmd.c_str()));
}

TEST(Cli, HelpAndVersion) {
  for (const char* a : {"--help", "validate --help", "graph --help"}) {
    const CmdResult r = run(a);
    EXPECT_EQ(r.status, 0) << a;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << a;
  }
  const CmdResult v = run("--version");
  EXPECT_EQ(v.status, 0);
  EXPECT_NE(v.out.find("wire "), std::string::npos);
  EXPECT_NE(v.out.find("BLAS: "), std::string::npos);
  const CmdResult none = run("");
  EXPECT_NE(none.status, 0);
  EXPECT_EQ(run("frobnicate").status, 2);
}

// Every subcommand and every option `--help` lists is documented in docs/
// or the README (issue 15, defect 7): a flag only in the code is a flag no
// user finds.
TEST(Cli, EveryOptionInHelpIsDocumented) {
  std::string docs = slurp(test::repo_path("README.md"));
  for (const auto& e : std::filesystem::directory_iterator(test::repo_path("docs")))
    if (e.path().extension() == ".md") docs += slurp(e.path().string());
  const std::regex option("(^|\\s)(--[a-z][a-z0-9-]*)"), command("^  ([a-z]+) {2,}");
  const auto options_of = [&](const std::string& help) {
    std::set<std::string> out;
    for (auto it = std::sregex_iterator(help.begin(), help.end(), option); it != std::sregex_iterator(); ++it)
      out.insert((*it)[2]);
    return out;
  };
  const auto subcommands_of = [&](const std::string& help) {
    std::vector<std::string> out;
    const size_t at = help.find("Subcommands:");
    if (at == std::string::npos) return out;
    std::istringstream lines(help.substr(at));
    std::smatch m;
    for (std::string line; std::getline(lines, line);)
      if (std::regex_search(line, m, command)) out.push_back(m[1]);
    return out;
  };
  std::vector<std::string> commands = subcommands_of(run("--help").out);
  ASSERT_GE(commands.size(), 6u);
  for (size_t i = 0; i < commands.size(); ++i) {
    const std::string help = run(commands[i] + " --help").out;
    EXPECT_NE(docs.find("wire " + commands[i]), std::string::npos) << "wire " << commands[i] << " is in no doc";
    for (const std::string& o : options_of(help))
      EXPECT_NE(docs.find(o), std::string::npos) << "wire " << commands[i] << " " << o << " is in no doc";
    for (const std::string& sub : subcommands_of(help)) commands.push_back(commands[i] + " " + sub);
  }
}

// Every figure `wire bench` prints is named in docs/performance.md, where its
// numbers and baseline are explained (the tables once used only BM_* names).
TEST(Cli, EveryBenchFigureIsDocumented) {
  const std::string doc = slurp(test::repo_path("docs/performance.md"));
  const std::string src = slurp(test::repo_path("tools/bench_figures.cpp"));
  const std::regex figure("\\{\"([a-z]+\\.[a-z0-9_.]+)\", \\{\"BM_");
  int n = 0;
  for (auto it = std::sregex_iterator(src.begin(), src.end(), figure); it != std::sregex_iterator(); ++it, ++n)
    EXPECT_NE(doc.find("`" + (*it)[1].str() + "`"), std::string::npos) << (*it)[1] << " is not in docs/performance.md";
  EXPECT_GE(n, 15);
}

// Every metric metrics.json and episodes.csv carry has its row in docs/simulate.md.
TEST(Cli, EveryMetricIsDocumented) {
  const std::string doc = slurp(test::repo_path("docs/simulate.md"));
  for (const auto& [name, value] : engine::metric_list(engine::EpisodeMetrics{}))
    EXPECT_NE(doc.find("`" + name + "`"), std::string::npos) << name << " is not in docs/simulate.md";
  for (const char* key : {"`scenario`", "`scenario_file`", "`policy`", "`seed`", "`episodes`", "`episode`"})
    EXPECT_NE(doc.find(key), std::string::npos) << key;
}

TEST(Cli, ValidatePrintsSizes) {
  const CmdResult r = run(test::repo_path("scenarios/layout-a-3x6.yaml"));
  EXPECT_NE(r.status, 0);  // no subcommand
  const CmdResult v = run("validate " + test::repo_path("scenarios/layout-a-3x6.yaml") + " " +
                    test::repo_path("scenarios/layout-b-2x4.yaml"));
  EXPECT_EQ(v.status, 0) << v.out;
  EXPECT_NE(v.out.find("layout-a-3x6): 176 shelves, 2112 goods, G |V|="), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("|V'|="), std::string::npos);
  EXPECT_NE(v.out.find("layout-b-2x4"), std::string::npos);
}

TEST(Cli, ValidateStopsAtTheFirstBadFileWithItsLocation) {
  test::ScratchDir dir;
  std::string text = test::minimal_scenario();
  text.replace(text.find("rows: 2"), 7, "rows: -1");
  const std::string bad = dir.write("bad.yaml", text);
  const CmdResult r = run("validate " + test::repo_path("scenarios/layout-a-2x4.yaml") + " " + bad + " " +
                    test::repo_path("scenarios/layout-c-2x4.yaml"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find(bad + ":" + std::to_string(test::line_of(text, "rows: -1")) + ":11: error: racks[0].rows: "),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("layout-a-2x4"), std::string::npos);
  EXPECT_EQ(r.out.find("layout-c-2x4"), std::string::npos);
}

TEST(Cli, ValidateWarnsAndStrictRefuses) {
  test::ScratchDir dir;
  const std::string text = test::minimal_scenario("episode: {duration: 100}\noperations: {count: 10, release: [0, 400]}\n");
  const std::string file = dir.write("late.yaml", text);
  const std::string at = file + ":" + std::to_string(test::line_of(text, "operations:")) + ":";
  const CmdResult r = run("validate " + file);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(at), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(": warning: operations.release: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ok " + file), std::string::npos) << r.out;
  const CmdResult strict = run("validate --strict " + file);
  EXPECT_EQ(strict.status, 1) << strict.out;
  EXPECT_NE(strict.out.find(": error: operations.release: "), std::string::npos) << strict.out;
  EXPECT_EQ(strict.out.find("ok " + file), std::string::npos) << strict.out;
  EXPECT_EQ(run("validate --strict " + test::repo_path("scenarios/layout-a-3x6.yaml")).status, 0);
}

TEST(Cli, LinksAndInvisibleCharactersAreReportedPlainly) {
  test::ScratchDir dir;
  const auto link = [&](const std::string& to, const std::string& name) {
    std::filesystem::create_symlink(to, dir.path() / name);
    return (dir.path() / name).string();
  };
  link(dir.path() / "b.yaml", "a.yaml");
  const CmdResult loop = run("validate " + link(dir.path() / "a.yaml", "b.yaml"));
  EXPECT_EQ(loop.status, 1);
  EXPECT_NE(loop.out.find("Too many levels of symbolic links"), std::string::npos) << loop.out;
  const CmdResult dangling = run("validate " + link("/nonexistent/x.yaml", "c.yaml"));
  EXPECT_NE(dangling.out.find("is a symbolic link to '/nonexistent/x.yaml', which does not exist"), std::string::npos)
      << dangling.out;
  // A name with a right-to-left override and a zero-width space is echoed escaped.
  std::string text = test::minimal_scenario();
  text.replace(text.find("name: test"), 10, "name: \"ev\u202Eil\u200B\"");
  const CmdResult bidi = run("validate " + dir.write("bidi.yaml", text));
  EXPECT_EQ(bidi.status, 1) << bidi.out;
  EXPECT_NE(bidi.out.find("ev\\u{202E}il\\u{200B}"), std::string::npos) << bidi.out;
  EXPECT_EQ(bidi.out.find("\u202E"), std::string::npos);
}

TEST(Cli, HostileFilesNeverCrash) {
  test::ScratchDir dir;
  std::string junk;
  for (int i = 0; i < 100000; ++i) junk.push_back(static_cast<char>((i * 2654435761u) >> 11));
  const std::vector<std::string> files = {
      dir.write("empty.yaml", ""), dir.write("junk.yaml", junk),
      dir.write("deep.yaml", std::string(100000, '[')),
      dir.write("dir.yaml/x", "") /* a folder named like a file */, dir.path().string() + "/missing.yaml"};
  // Real scenarios cut short anywhere: an error naming the file, never a crash.
  const std::string full = slurp(test::repo_path("scenarios/layout-c-3x6.yaml"));
  for (size_t cut : {full.size() / 7, full.size() / 3, full.size() / 2 + 5, full.size() - 9}) {
    const CmdResult r = run("validate " + dir.write("cut-" + std::to_string(cut) + ".yaml", full.substr(0, cut)));
    EXPECT_EQ(r.status, 1) << cut << "\n" << r.out;
    EXPECT_NE(r.out.find("cut-" + std::to_string(cut) + ".yaml:"), std::string::npos) << r.out;
  }
  for (const std::string& f : files) {
    const std::string arg = f.size() > 2 && f.substr(f.size() - 2) == "/x" ? f.substr(0, f.size() - 2) : f;
    const CmdResult r = run("validate " + arg);
    EXPECT_EQ(r.status, 1) << arg << "\n" << r.out;
    EXPECT_NE(r.out.find("error: "), std::string::npos) << r.out;
  }
}

TEST(Cli, GraphWritesJsonDotAndPng) {
  test::ScratchDir dir;
  const std::string out = (dir.path() / "g").string();
  const CmdResult r = run("graph " + test::repo_path("scenarios/layout-a-2x4.yaml") + " --out " + out + " --size 400");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* f : {"graph.json", "graph.dot", "map.png"}) EXPECT_TRUE(std::filesystem::exists(out + "/" + f)) << f;
  std::ifstream in(out + "/graph.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_GT(j["operation_graph"]["nodes"].size(), 50u);
  // Unwritable output: a clear error, exit 3.
  const std::string file = dir.write("plain", "x");
  const CmdResult bad = run("graph " + test::repo_path("scenarios/layout-a-2x4.yaml") + " --out " + file + "/sub");
  EXPECT_EQ(bad.status, 3) << bad.out;
  EXPECT_NE(bad.out.find("cannot create output folder"), std::string::npos) << bad.out;
}


}  // namespace
}  // namespace wire

namespace wire {
namespace {

TEST(Cli, SimulateWritesMetricsAndEpisodes) {
  test::ScratchDir dir;
  const std::string out = (dir.path() / "sim").string();
  const CmdResult r = run("simulate " + test::repo_path("scenarios/layout-a-2x4.yaml") +
                          " --policy greedy --episodes 3 --seed 5 --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("rate_sf"), std::string::npos);
  const auto j = nlohmann::json::parse(slurp(out + "/metrics.json"));
  EXPECT_EQ(j["scenario"], "layout-a-2x4");
  EXPECT_EQ(j["policy"], "greedy");
  EXPECT_EQ(j["seed"], 5);
  for (const char* m : {"rate_s", "rate_f", "rate_sf", "reward", "loss", "ops_late", "safe_distance_breaches"}) {
    ASSERT_TRUE(j.contains(m)) << m;
    EXPECT_EQ(j[m]["n"], 3) << m;
    EXPECT_TRUE(j[m].contains("mean") && j[m].contains("std")) << m;
  }
  const std::string csv = slurp(out + "/episodes.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);  // header + 3 episodes
}

TEST(Cli, SimulateTraceIsATimelineThatAddsUpToTheMetrics) {
  test::ScratchDir dir;
  const std::string out = (dir.path() / "sim").string(), trace = (dir.path() / "t.jsonl").string();
  const std::string base = "simulate " + test::repo_path("scenarios/layout-a-3x6.yaml") + " --policy greedy --episodes 2 --seed 3";
  const CmdResult r = run(base + " --threads 2 --out " + out + " --trace " + trace);
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream in(trace);
  std::string line;
  std::array<int, 2> steps{}, onsets{}, decided{}, failed{};
  std::array<double, 2> reward{}, last_t{}, lost{};
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);  // every line is one JSON object
    const int e = j["episode"];
    ASSERT_TRUE(e == 0 || e == 1);
    EXPECT_GE(j["t"].get<double>(), last_t[e] - 1.0) << "in time order: " << line;
    last_t[e] = std::max(last_t[e], j["t"].get<double>());
    const std::string ev = j["event"];
    if (ev == "step") {
      ++steps[e];
      reward[e] += j["reward"].get<double>();
      for (const auto& f : j["fires"]) EXPECT_GE(f["hrr"].get<double>(), 0);
    } else if (ev == "onset") {
      ++onsets[e];
      EXPECT_TRUE(j.contains("type") && j.contains("severity") && j.contains("p"));
    } else if (ev == "resolved" || ev == "failed") {
      ++decided[e];
      failed[e] += ev == "failed";
      if (ev == "failed") {
        EXPECT_TRUE(j.contains("cause"));
      }
    } else if (ev == "goods_lost") {
      lost[e] += j["value"].get<double>();
    } else if (ev == "responders") {
      EXPECT_TRUE(j.contains("spraying") || j.contains("working"));
    } else {
      EXPECT_TRUE(ev == "cleared" || ev == "op_blocked" || ev == "op_released") << line;
    }
  }
  const std::string csv = slurp(out + "/episodes.csv");
  std::istringstream rows(csv);
  std::string header, row;
  std::getline(rows, header);
  std::vector<std::string> names;
  for (std::istringstream h(header); std::getline(h, row, ',');) names.push_back(row);
  const auto column = [&](const std::string& text, const std::string& name) {
    std::istringstream cells(text);
    std::string cell;
    for (const std::string& n : names) {
      std::getline(cells, cell, ',');
      if (n == name) return std::stod(cell);
    }
    return -1.0;
  };
  for (int e = 0; e < 2; ++e) {
    ASSERT_TRUE(std::getline(rows, row));
    EXPECT_EQ(steps[e], 300) << "one line per decision of a 300 s episode";
    EXPECT_NEAR(reward[e], column(row, "reward"), 1e-3);
    EXPECT_EQ(onsets[e], column(row, "incidents"));
    EXPECT_EQ(decided[e], column(row, "incidents_resolved") + column(row, "incidents_failed"));
    EXPECT_EQ(failed[e], column(row, "incidents_failed"));
    EXPECT_NEAR(lost[e], column(row, "loss"), 1e-6);
  }
  EXPECT_LT(std::filesystem::file_size(trace), 2u * 200 * 1024) << "under 200 KiB per 300 s episode";
  // A trace that cannot be written is an error before anything runs.
  const CmdResult bad = run(base + " --trace " + (dir.path() / "no/such/t.jsonl").string());
  EXPECT_NE(bad.status, 0);
  EXPECT_NE(bad.out.find("does not exist"), std::string::npos) << bad.out;
  EXPECT_EQ(bad.out.find("rate_s"), std::string::npos) << "nothing ran";
  // The same with one thread: the trace does not depend on the thread count.
  const std::string trace1 = (dir.path() / "t1.jsonl").string();
  ASSERT_EQ(run(base + " --threads 1 --trace " + trace1).status, 0);
  EXPECT_EQ(slurp(trace), slurp(trace1));
}

TEST(Cli, SimulateIsDeterministicWhateverTheThreadCount) {
  test::ScratchDir dir;
  const std::string base = "simulate " + test::repo_path("scenarios/layout-b-2x4.yaml") + " --policy assign --episodes 4 --seed 9";
  ASSERT_EQ(run(base + " --threads 1 --out " + (dir.path() / "a").string()).status, 0);
  ASSERT_EQ(run(base + " --threads 1 --out " + (dir.path() / "b").string()).status, 0);
  ASSERT_EQ(run(base + " --threads 2 --out " + (dir.path() / "c").string()).status, 0);
  const std::string a = slurp((dir.path() / "a/metrics.json").string());
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, slurp((dir.path() / "b/metrics.json").string()));
  EXPECT_EQ(a, slurp((dir.path() / "c/metrics.json").string()));
  EXPECT_EQ(slurp((dir.path() / "a/episodes.csv").string()), slurp((dir.path() / "c/episodes.csv").string()));
}

TEST(Cli, SimulateStopsCleanlyOnInterrupt) {
  test::ScratchDir dir;
  const std::string out = (dir.path() / "int").string();
  // Long enough for an episode to finish first, even under the sanitizers.
  EXPECT_EQ(signal_when_started("simulate " + test::repo_path("scenarios/layout-a-3x6.yaml") + " --episodes 100000 --out " + out,
                                out, "INT", 5),
            130);
  const auto j = nlohmann::json::parse(slurp(out + "/metrics.json"));
  EXPECT_GT(j["rate_s"]["n"].get<int>(), 0);
  EXPECT_LT(j["rate_s"]["n"].get<int>(), 100000);
  for (const auto& e : std::filesystem::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << "left a temporary file";
}

TEST(Cli, SimulateRejectsBadArguments) {
  EXPECT_EQ(run("simulate " + test::repo_path("scenarios/layout-a-2x4.yaml") + " --policy clever").status, 2);
  EXPECT_EQ(run("simulate " + test::repo_path("scenarios/layout-a-2x4.yaml") + " --episodes 0").status, 2);
  test::ScratchDir dir;
  const std::string file = dir.write("plain", "x");
  EXPECT_EQ(run("simulate " + test::repo_path("scenarios/layout-a-2x4.yaml") + " --episodes 1 --out " + file + "/x").status, 3);
}

TEST(Cli, LogsGenerateThenCheck) {
  test::ScratchDir dir;
  const std::string out = (dir.path() / "logs").string();
  const CmdResult g = run("logs generate " + test::repo_path("scenarios/layout-a-2x4.yaml") +
                          " --episodes 2 --policy random --seed 3 --out " + out);
  ASSERT_EQ(g.status, 0) << g.out;
  const CmdResult c = run("logs check " + out);
  ASSERT_EQ(c.status, 0) << c.out;
  EXPECT_NE(c.out.find("2 episodes"), std::string::npos) << c.out;

  // A cut-off episode file is reported with its name, never trusted.
  const std::string ep = out + "/episode-000000.wlog";
  const std::string bytes = slurp(ep);
  ASSERT_GT(bytes.size(), 64u);
  std::ofstream(ep, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(bytes.size() / 2));
  const CmdResult bad = run("logs check " + out);
  EXPECT_EQ(bad.status, 1) << bad.out;
  EXPECT_NE(bad.out.find("episode-000000.wlog"), std::string::npos) << bad.out;
  EXPECT_EQ(run("logs check " + (dir.path() / "missing").string()).status, 1);
}

// wire constraints: train on logs, evaluate, resume; every bad input a
// one-line error with exit 1.
TEST(Cli, ConstraintsTrainEvalResumeAndBadInputs) {
  test::ScratchDir dir;
  const std::string logs = (dir.path() / "logs").string(), model = (dir.path() / "m.model").string();
  const std::string scen = dir.write("s.yaml", test::minimal_scenario("episode: {duration: 30}\nincidents: {onset: [2, 20]}\n"));
  ASSERT_EQ(run("logs generate " + scen + " --episodes 5 --policy assign --seed 2 --out " + logs).status, 0);
  const std::string cfg = dir.write("c.yaml", "steps: 2\nbatch: 16\ngcn_hidden: 16\nlstm_hidden: 32\ntext_hidden: 16\ncnn_hidden: 16\n");
  const CmdResult t = run("constraints train " + logs + " --out " + model + " --epochs 1 --config " + cfg);
  ASSERT_EQ(t.status, 0) << t.out;
  EXPECT_NE(t.out.find("held out: M_c BCE"), std::string::npos) << t.out;
  const CmdResult r = run("constraints train " + logs + " --out " + model + " --epochs 2 --resume");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("epochs 1..2"), std::string::npos) << r.out;
  // The CNN-only baseline, in the same table.
  const std::string cnn = (dir.path() / "cnn.model").string();
  const std::string cnn_cfg = dir.write("cnn.yaml", "steps: 2\nbatch: 16\ngcn: false\ntext: false\ncnn_hidden: 16\n");
  ASSERT_EQ(run("constraints train " + logs + " --out " + cnn + " --epochs 1 --config " + cnn_cfg).status, 0);
  const std::string json = (dir.path() / "scores.json").string();
  const CmdResult e = run("constraints eval " + model + " " + logs + " --against " + cnn + " --split held-out --json " + json);
  ASSERT_EQ(e.status, 0) << e.out;
  EXPECT_NE(e.out.find("(2 epochs)"), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("m.model (GCN + text + CNN, M_c at "), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("cnn.model (CNN only, M_c at "), std::string::npos) << e.out;
  EXPECT_NE(e.out.find("every marked cell"), std::string::npos) << e.out;
  const auto j = nlohmann::json::parse(slurp(json));
  EXPECT_GT(j["scores"]["samples"].get<int>(), 0);
  EXPECT_GT(j["mc_threshold"].get<double>(), 0);  // fitted on the training samples
  EXPECT_LT(j["mc_threshold"].get<double>(), 1);
  EXPECT_TRUE(j["marked_cells"]["token_accuracy"].is_null());  // no text there
  // What a run would waste or mix up is refused first: a model folder that
  // is not there, a resume with another config, an earlier run's log folder.
  const CmdResult nowhere = run("constraints train " + logs + " --out " + (dir.path() / "no/m.model").string() + " --epochs 1");
  EXPECT_EQ(nowhere.status, 3);
  EXPECT_EQ(nowhere.out.find("epoch 1"), std::string::npos) << nowhere.out;
  EXPECT_EQ(run("constraints train " + logs + " --out " + model + " --epochs 3 --resume --config " + cfg).status, 2);
  EXPECT_EQ(run("logs generate " + scen + " --episodes 1 --out " + logs).status, 3);
  ASSERT_EQ(j["against"].size(), 1u);
  EXPECT_EQ(j["against"][0]["paths"], "CNN only");
  EXPECT_GT(j["marked_cells"]["mc_recall"].get<double>(), 0.5);  // most of M_c's cells are marked ones
  // A bad config key, a cut log, another grid's logs, a cut model.
  const std::string bad_cfg = dir.write("bad.yaml", "stepz: 2\n");
  const CmdResult bc = run("constraints train " + logs + " --out " + (dir.path() / "x.model").string() + " --config " + bad_cfg);
  EXPECT_EQ(bc.status, 1);
  EXPECT_NE(bc.out.find("bad.yaml:1:1: error: stepz"), std::string::npos) << bc.out;
  const std::string ep = logs + "/episode-000001.wlog";
  const std::string bytes = slurp(ep);
  std::ofstream(ep, std::ios::binary | std::ios::trunc).write(bytes.data(), std::streamsize(bytes.size() / 2));
  const CmdResult cut = run("constraints eval " + model + " " + logs);
  EXPECT_EQ(cut.status, 1);
  EXPECT_NE(cut.out.find("episode-000001.wlog: error: truncated"), std::string::npos) << cut.out;
  const std::string logs7 = (dir.path() / "logs7").string();
  const std::string scen7 = dir.write("s7.yaml", test::minimal_scenario("episode: {duration: 5}\nenv: {grid: 7}\n"));
  ASSERT_EQ(run("logs generate " + scen7 + " --episodes 1 --out " + logs7).status, 0);
  const CmdResult other = run("constraints eval " + model + " " + logs7);
  EXPECT_EQ(other.status, 1);
  EXPECT_NE(other.out.find("a model for 3 agents and a 11-cell grid; these logs have 3 agents and a 7-cell grid"),
            std::string::npos) << other.out;
  const std::string m2 = (dir.path() / "cut.model").string();
  const std::string mb = slurp(model);
  std::ofstream(m2, std::ios::binary).write(mb.data(), std::streamsize(mb.size() / 3));
  const CmdResult cm = run("constraints eval " + m2 + " " + logs7);
  EXPECT_EQ(cm.status, 1);
  EXPECT_NE(cm.out.find("cut.model"), std::string::npos) << cm.out;
}

TEST(Cli, RenderStillIsTheSameWhateverTheThreadCount) {
  test::ScratchDir dir;
  const std::string base = "render " + test::repo_path("scenarios/layout-a-2x4.yaml") + " --size 320x180 --still ";
  const std::string a = (dir.path() / "a.png").string(), b = (dir.path() / "b.png").string(),
                    c = (dir.path() / "c.png").string();
  const CmdResult r = run(base + a + " --threads 1");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("still 320x180"), std::string::npos) << r.out;
  ASSERT_EQ(run(base + b + " --threads 1").status, 0);
  ASSERT_EQ(run(base + c + " --threads 2").status, 0);
  EXPECT_GT(slurp(a).size(), 1000u);
  EXPECT_EQ(slurp(a), slurp(b));
  EXPECT_EQ(slurp(a), slurp(c));
}

TEST(Cli, RenderWritesAVideoAndSaysSo) {
  test::ScratchDir dir;
  const std::string out = (dir.path() / "ep.mp4").string();
  const CmdResult r = run("render " + test::repo_path("scenarios/layout-a-2x4.yaml") +
                          " --camera top --size 320x180 --fps 10 --duration 3 --out " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("31 frames 320x180"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("rate_sf"), std::string::npos) << r.out;
  EXPECT_GT(std::filesystem::file_size(out), 1000u);
  EXPECT_EQ(r.out.find("libx264 @"), std::string::npos) << "encoder chatter leaked: " << r.out;
}

TEST(Cli, RenderRejectsBadArgumentsBeforeWriting) {
  test::ScratchDir dir;
  const std::string scen = test::repo_path("scenarios/layout-a-2x4.yaml");
  const std::string out = " --out " + (dir.path() / "x.mp4").string();
  for (const char* bad : {"--size 100x", "--size 321x180", "--size 8x8", "--camera side", "--camera follow:99",
                          "--fps 0", "--speed 0", "--policy clever"}) {
    const CmdResult r = run("render " + scen + " " + bad + out);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
  }
  const CmdResult none = run("render " + scen);
  EXPECT_EQ(none.status, 2);
  EXPECT_NE(none.out.find("--out"), std::string::npos) << none.out;
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  const std::string file = dir.write("plain", "x");
  EXPECT_EQ(run("render " + scen + " --size 64x64 --duration 1 --out " + file + "/x.mp4").status, 3);
  const CmdResult broken = run("render " + dir.write("bad.yaml", "floor: {size: [10, ten]}\n") + out);
  EXPECT_EQ(broken.status, 1);
  EXPECT_NE(broken.out.find("bad.yaml:1:"), std::string::npos) << broken.out;
}

// Outputs that would clash, overwrite or be written only partly are refused
// before any work (issue 15, defect 5).
TEST(Cli, RenderRefusesClashingOutputsBeforeWritingAny) {
  test::ScratchDir dir;
  const std::string scen = test::repo_path("scenarios/layout-a-2x4.yaml") + " --size 64x48 --duration 0.2";
  const std::string d = dir.path().string();
  for (const std::string& bad : {" --out " + d + "/x.png --still " + d + "/x.png",  // an MP4 under a PNG's name
                                 " --out " + d + "/v.mp4 --still " + d + "/v.mp4",
                                 " --out " + d + "/v.mp4 --frames " + d,  // the video among the frames
                                 " --still " + d + "/s.png --out " + d + "/missing/v.mp4"}) {
    const CmdResult r = run("render " + scen + bad);
    EXPECT_NE(r.status, 0) << bad << ": " << r.out;
    EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << bad;  // not even the still
  }
  // Frames go into a new or empty folder; an earlier run's files would mix in.
  const std::string frames = d + "/frames";
  ASSERT_EQ(run("render " + scen + " --frames " + frames).status, 0);
  const CmdResult again = run("render " + scen + " --frames " + frames);
  EXPECT_EQ(again.status, 3) << again.out;
  EXPECT_NE(again.out.find("not empty"), std::string::npos) << again.out;
  EXPECT_EQ(run("render " + scen + " --frames " + frames + " --force").status, 0);
  // A render that fails leaves no folder it made.
  EXPECT_EQ(run("render " + dir.path().string() + "/none.yaml --frames " + d + "/new/frames").status, 1);
  EXPECT_FALSE(std::filesystem::exists(d + "/new"));
}

TEST(Cli, SeedsAreWholeNumbersBelow2To64) {
  const std::string scen = test::repo_path("scenarios/layout-a-2x4.yaml");
  test::ScratchDir dir;
  for (const char* bad : {"-5", "18446744073709551616", "99999999999999999999999", "0x10", "1e3", "' 7'"}) {
    const CmdResult r = run("simulate " + scen + " --episodes 1 --out " + dir.path().string() + " --seed " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--seed"), std::string::npos) << r.out;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
  const CmdResult top = run("simulate " + scen + " --episodes 1 --out " + dir.path().string() + " --seed 18446744073709551615");
  EXPECT_EQ(top.status, 0) << top.out;
  EXPECT_EQ(nlohmann::json::parse(slurp((dir.path() / "metrics.json").string()))["seed"].get<uint64_t>(), 18446744073709551615ull);
  EXPECT_EQ(run("logs generate " + scen + " --episodes 1 --out " + dir.path().string() + "/l --seed -1").status, 2);
  EXPECT_EQ(run("render " + scen + " --still " + dir.path().string() + "/s.png --seed -1").status, 2);
}

TEST(Cli, GraphSaysWhenItChangesTheMapSize) {
  test::ScratchDir dir;
  // Layout A is 40 m long: 8000 px would be 200 px/m, past the 60 allowed.
  const CmdResult r = run("graph " + test::repo_path("scenarios/layout-a-2x4.yaml") + " --size 8000 -o " + dir.path().string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("warning: --size 8000: map.png is 2424x1464 instead"), std::string::npos) << r.out;
  EXPECT_EQ(run("graph " + test::repo_path("scenarios/layout-a-2x4.yaml") + " --size 1600 -o " + dir.path().string()).out.find("warning"),
            std::string::npos);
  // A graph that cannot be made leaves no folder behind.
  EXPECT_EQ(run("graph " + dir.write("bad.yaml", "floor: {size: [10, ten]}\n") + " -o " + dir.path().string() + "/g/h").status, 1);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "g"));
}

TEST(Cli, RenderKilledOrInterruptedNeverLeavesAHalfVideo) {
  test::ScratchDir dir;
  const std::string scen = test::repo_path("scenarios/layout-a-2x4.yaml");
  const std::string killed = (dir.path() / "killed.mp4").string(), stopped = (dir.path() / "stopped.mp4").string();
  // The signal goes once the video's temporary file exists (rendering has begun).
  auto in_background = [&](const std::string& out, const char* signal) {
    const std::string tmp = (dir.path() / ("." + std::filesystem::path(out).filename().string() + ".tmp.")).string();
    return signal_when_started("render " + scen + " --size 320x180 --duration 120 --out " + out, tmp + "*", signal);
  };
  EXPECT_EQ(in_background(killed, "KILL"), 137);
  EXPECT_FALSE(std::filesystem::exists(killed)) << "a killed render left a video under its final name";
  EXPECT_EQ(in_background(stopped, "INT"), 130);
  ASSERT_TRUE(std::filesystem::exists(stopped)) << "Ctrl-C keeps the frames drawn";
  EXPECT_GT(std::filesystem::file_size(stopped), 1000u);
}

TEST(Cli, BenchWritesEveryFigureWithItsBaseline) {
  const std::filesystem::path bench_dir = std::filesystem::path(WIRE_BINARY).parent_path() / "bench";
  if (!std::filesystem::exists(bench_dir / "scenario_bench")) GTEST_SKIP() << "benchmarks not built";
  test::ScratchDir dir;
  const std::string json = (dir.path() / "bench.json").string();
  const CmdResult r = run("bench --suite scenario --filter 'BM_BareYamlCppLoad|BM_ParseScenario' --json " + json);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("scenario.parse"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(json));
  ASSERT_EQ(j["figures"].size(), 1u) << j.dump(1);
  const auto& f = j["figures"][0];
  EXPECT_EQ(f["name"], "scenario.parse");
  EXPECT_EQ(f["unit"], "ms");
  ASSERT_TRUE(f["baseline"].is_number());
  EXPECT_GT(f["value"].get<double>(), 0);
  EXPECT_NEAR(f["ratio"].get<double>(), f["value"].get<double>() / f["baseline"].get<double>(), 1e-9);
  EXPECT_EQ(j["context"]["num_cpus"].is_number(), true);

  EXPECT_EQ(run("bench --suite nonsense").status, 2);
  const CmdResult missing = run("bench --suite scenario --bench-dir " + (dir.path() / "none").string());
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.out.find("WIRE_BUILD_BENCH"), std::string::npos) << missing.out;
}

TEST(Cli, KilledSimulateAndLogsLeaveOnlyCompleteFiles) {
  test::ScratchDir dir;
  const std::string sim = (dir.path() / "sim").string(), logs = (dir.path() / "logs").string();
  EXPECT_EQ(signal_when_started("simulate " + test::repo_path("scenarios/layout-a-2x4.yaml") + " --episodes 100000 --out " + sim,
                                sim, "KILL"),
            137);
  // Whatever stands under a final name is whole; temporary names may remain.
  for (const auto& e : std::filesystem::directory_iterator(sim)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) continue;
    const std::string text = slurp(e.path().string());
    if (name == "metrics.json") {
      EXPECT_TRUE(nlohmann::json::accept(text)) << text;
    }
    if (name == "episodes.csv") {
      EXPECT_EQ(text.empty() ? '\n' : text.back(), '\n');
    }
  }
  // A log folder killed between episodes checks clean: the manifest lists
  // only finished episode files.
  EXPECT_EQ(signal_when_started("logs generate " + test::repo_path("scenarios/layout-a-2x4.yaml") +
                                    " --episodes 1000 --policy random --out " + logs,
                                logs + "/manifest.json", "KILL"),
            137);
  const CmdResult check = run("logs check " + logs);
  EXPECT_EQ(check.status, 0) << check.out;
}

// Runs `wire ARGS` with OUT replaced by a folder on a full tmpfs, in a mount
// namespace of its own; returns the run and what the folder holds after.
struct FullDiskRun {
  CmdResult r;
  std::string left;  // `ls -A` of the output folder
  bool skipped = false;
};
FullDiskRun on_full_disk(const std::string& args) {
  test::ScratchDir dir;
  const std::string d = dir.path().string();
  std::string a = args;
  for (size_t p; (p = a.find("OUT")) != std::string::npos;) a.replace(p, 3, d + "/full/out");
  const std::string script = "mkdir -p " + d + "/full && mount -t tmpfs -o size=64k none " + d + "/full || exit 99; " +
                             "dd if=/dev/zero of=" + d + "/full/fill bs=4k >/dev/null 2>&1; mkdir -p " + d + "/full/out; " +
                             WIRE_BINARY + " " + a + " > " + d + "/log 2>&1; st=$?; ls -A " + d + "/full/out > " + d +
                             "/left; umount " + d + "/full; exit $st";
  const int st = std::system(("unshare -m sh -c '" + script + "' >/dev/null 2>&1").c_str());
  FullDiskRun f;
  f.r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  f.skipped = f.r.status == 99 || f.r.status == 127 || (f.r.status == 1 && slurp(d + "/log").empty());
  f.r.out = slurp(d + "/log");
  f.left = slurp(d + "/left");
  return f;
}

TEST(Cli, FullDiskIsAClearErrorAndLeavesNothing) {
  const std::string scen = test::repo_path("scenarios/layout-a-2x4.yaml");
  for (const std::string& args : {"graph " + scen + " --out OUT", "simulate " + scen + " --episodes 1 --out OUT",
                                 "logs generate " + scen + " --episodes 1 --out OUT",
                                 "render " + scen + " --size 160x96 --duration 2 --out OUT/ep.mp4",
                                 "render " + scen + " --size 160x96 --still OUT/still.png"}) {
    const FullDiskRun f = on_full_disk(args);
    if (f.skipped) GTEST_SKIP() << "cannot mount a tmpfs here (needs root or user namespaces)";
    EXPECT_EQ(f.r.status, 3) << args << ": " << f.r.out;
    EXPECT_NE(f.r.out.find("No space left on device"), std::string::npos) << args << ": " << f.r.out;
    for (const char* name : {"graph.json", "metrics.json", "episodes.csv", "manifest.json", "ep.mp4", "still.png"})
      EXPECT_EQ(f.left.find(name), std::string::npos) << args << " left " << f.left;
  }
}


// A small training config: runs of a few episodes update a few times.
std::string small_config(const test::ScratchDir& dir) {
  return dir.write("small.yaml", "hidden: 8\nbatch: 16\nwarmup: 64\nupdate_every: 20\nreplay_capacity: 2000\n"
                                 "checkpoint_every: 4\neval_window: 4\n");
}

TEST(Cli, TrainWritesARunThatEvalComparesWithRandomAndResumeContinues) {
  test::ScratchDir dir;
  const std::string cfg = small_config(dir), run_dir = (dir.path() / "run").string();
  CmdResult r = run("train mpe:spread --episodes 16 --envs 4 --seed 3 --config " + cfg + " --out " + run_dir);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("replay: 2000 transitions x 532 bytes"), std::string::npos) << r.out;
  for (const char* f : {"config.yaml", "run.json", "metrics.csv", "best", "last"})
    EXPECT_TRUE(std::filesystem::exists(run_dir + "/" + f)) << f;
  const std::string csv = slurp(run_dir + "/metrics.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 17);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "episode,env_steps,updates,return,landmark_distance,collisions,cost,interventions,infeasible_steps,"
            "critic_loss,actor_loss,entropy,cost_model_loss,env_steps_per_s");
  r = run("eval " + run_dir + " --episodes 8");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("random"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(run_dir + "/eval.json"));
  EXPECT_TRUE(j["policies"].contains("maddpg") && j["policies"].contains("random"));
  EXPECT_LT(j["policies"]["random"]["return"]["mean"].get<double>(), -300.0);
  // A new run refuses the folder; --resume continues it to 24 episodes.
  r = run("train mpe:spread --episodes 24 --envs 4 --seed 3 --config " + cfg + " --out " + run_dir);
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find("not empty"), std::string::npos) << r.out;
  r = run("train mpe:spread --episodes 24 --envs 4 --seed 3 --config " + cfg + " --out " + run_dir + " --resume");
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string resumed = slurp(run_dir + "/metrics.csv");
  EXPECT_EQ(std::count(resumed.begin(), resumed.end(), '\n'), 25);
  // Resuming with other settings is refused, naming what differs.
  r = run("train mpe:spread --episodes 30 --envs 2 --seed 3 --config " + cfg + " --out " + run_dir + " --resume");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("--envs must match"), std::string::npos) << r.out;
  r = run("train mpe:spread --episodes 30 --envs 4 --seed 4 --config " + cfg + " --out " + run_dir + " --resume");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("seed 3"), std::string::npos) << r.out;
}

TEST(Cli, BadCheckpointsAndConfigsAreOneLineErrors) {
  test::ScratchDir dir;
  const std::string cfg = small_config(dir), run_dir = (dir.path() / "run").string();
  ASSERT_EQ(run("train mpe:spread --episodes 4 --envs 4 --config " + cfg + " --out " + run_dir).status, 0);
  auto one_line_error = [](const CmdResult& r, const std::string& needle) {
    EXPECT_EQ(r.status, 1) << r.out;
    EXPECT_NE(r.out.find(needle), std::string::npos) << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  };
  one_line_error(run("eval " + (dir.path() / "nothing").string()), "no such checkpoint");
  std::string best = slurp(run_dir + "/best");
  std::ofstream(run_dir + "/best", std::ios::binary) << best.substr(0, best.size() / 3);
  one_line_error(run("eval " + run_dir), "truncated");
  best[best.size() / 2] ^= 1;
  std::ofstream(run_dir + "/best", std::ios::binary) << best;
  one_line_error(run("eval " + run_dir), "checksum");
  std::ofstream(run_dir + "/best", std::ios::binary) << "PK\3\4 a PyTorch file";
  one_line_error(run("eval " + run_dir), "not a wire checkpoint");
  const std::string bad = dir.write("bad.yaml", "gamma: 0.9\nbatch_size: 3\n");
  const CmdResult r = run("train mpe:spread --episodes 4 --config " + bad + " --out " + (dir.path() / "r2").string());
  one_line_error(r, "bad.yaml:2:1");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "r2"));
  one_line_error(run("train mpe:nothing --out " + (dir.path() / "r3").string()), "unknown MPE task");
}

TEST(Cli, WarehouseRunsRefuseAnotherScenariosCheckpoint) {
  test::ScratchDir dir;
  const std::string cfg = small_config(dir), run_dir = (dir.path() / "run").string();
  // The scenario and its meshes (../assets) inside the scratch folder.
  const std::string scen = dir.write("scenarios/a.yaml", slurp(test::repo_path("scenarios/layout-a-2x4.yaml")));
  std::filesystem::copy(test::repo_path("assets"), dir.path() / "assets", std::filesystem::copy_options::recursive);
  CmdResult r = run("train " + scen + " --episodes 1 --envs 1 --config " + cfg + " --out " + run_dir);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::string csv = slurp(run_dir + "/metrics.csv");
  EXPECT_NE(csv.find("reward,rate_s,rate_f,rate_sf"), std::string::npos) << csv;
  r = run("eval " + run_dir + " --episodes 1");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* p : {"idle", "greedy", "assign", "random"}) EXPECT_NE(r.out.find(p), std::string::npos) << r.out;
  // The trained policy in simulate and render, as a heuristic would be.
  r = run("simulate " + scen + " --policy " + run_dir + " --episodes 2 -j2 --out " + (dir.path() / "sim").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("rate_s"), std::string::npos) << r.out;
  const std::string video = (dir.path() / "trained.mp4").string();
  r = run("render " + scen + " --policy " + run_dir + " --duration 3 --size 160x96 --out " + video);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_GT(std::filesystem::file_size(video), 1000u);
  r = run("simulate " + scen + " --policy " + (dir.path() / "no-run").string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find("neither idle, greedy, assign nor a run directory"), std::string::npos) << r.out;
  std::ofstream(scen, std::ios::app) << "# edited after training\n";
  r = run("eval " + run_dir + " --episodes 1");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("digest"), std::string::npos) << r.out;
  r = run("render " + scen + " --policy " + run_dir + " --duration 1 --size 160x96 --out " + video + ".2.mp4");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("digest"), std::string::npos) << r.out;
}

TEST(Cli, TrainCtrlCWritesLastAndExits130) {
  test::ScratchDir dir;
  const std::string cfg = small_config(dir), run_dir = (dir.path() / "run").string();
  const int st = signal_when_started("train mpe:spread --episodes 10000000 --envs 4 --config " + cfg + " --out " + run_dir,
                                     run_dir + "/run.json", "INT");
  EXPECT_EQ(st, 130);
  EXPECT_TRUE(std::filesystem::exists(run_dir + "/last"));
  EXPECT_TRUE(std::filesystem::exists(run_dir + "/metrics.csv"));
}

}  // namespace
}  // namespace wire
