#include "tools/bench_figures.hpp"

#include <map>

namespace wire::tools {
namespace {

// Where a figure comes from: a benchmark (its name without the min_time /
// real_time decorations) and a field: "time" for real time per iteration, or a
// counter's name. The baseline, when there is one, is read the same way.
struct Source {
  const char* bench;
  const char* field;
};
struct Spec {
  const char* name;
  Source value;
  const char* unit;  // nullptr: the benchmark's time unit
  Source baseline{nullptr, nullptr};
  const char* note = "";
};

const std::map<std::string, std::vector<Spec>>& specs() {
  static const std::map<std::string, std::vector<Spec>> table = {
      {"scenario",
       {
           {"scenario.parse", {"BM_ParseScenario", "time"}, nullptr, {"BM_BareYamlCppLoad", "time"}, "bare yaml-cpp Load of the same file"},
           {"scenario.rasterise", {"BM_Rasterise", "time"}, nullptr},
           {"scenario.derive_layout", {"BM_DeriveLayout", "time"}, nullptr},
           {"scenario.load_and_derive", {"BM_LoadAndDerive", "time"}, nullptr},
       }},
      {"engine",
       {
           {"engine.world_step", {"BM_EngineWorld", "time"}, nullptr, {"BM_BareBullet", "time"}, "bare btDiscreteDynamicsWorld, same bodies"},
           {"engine.simulation_steps", {"BM_SimulationGreedy", "steps/s"}, "steps/s", {"BM_BareBullet", "steps/s"}, "bare Bullet steps/s, same bodies"},
           {"engine.simulation_real_time", {"BM_SimulationGreedy", "sim_s/s"}, "x real time"},
           {"engine.episode_memory", {"BM_EpisodeMemory", "MiB/episode"}, "MiB"},
           {"traffic.throughput", {"BM_TrafficThroughput", "ops/min"}, "operations/min", {"BM_TrafficGhosts", "ops/min"}, "the same episodes, AGVs as ghosts that never meet"},
           {"traffic.contacts", {"BM_TrafficThroughput", "contacts"}, "AGV contacts"},
           {"traffic.share_10_agvs", {"BM_SimulationGreedy", "traffic_share"}, "of the wall time (layout A 3x6)"},
           {"traffic.plan_ms_per_agv_10", {"BM_TrafficPlanHall/10", "ms/agent"}, "ms per AGV planned"},
           {"traffic.plan_ms_per_agv_30", {"BM_TrafficPlanHall/30", "ms/agent"}, "ms per AGV planned"},
           {"traffic.plan_ms_per_agv_100", {"BM_TrafficPlanHall/100", "ms/agent"}, "ms per AGV planned"},
           {"engine.hall_stored_goods", {"BM_HallStoredGoods", "sim_s/s"}, "x real time", {"BM_HallNoGoods", "sim_s/s"},
            "the same 3,200-shelf hall without its 51,200 goods"},
           {"engine.hall_30_agvs_real_time", {"BM_HallBusy", "sim_s/s"}, "x real time"},
           {"engine.hall_falling_cargo", {"BM_HallFallingCargo", "steps/s"}, "steps/s", {"BM_BareHallFallingCargo", "steps/s"},
            "bare Bullet: the hall's shelves and as many boxes thrown from the struck shelf"},
       }},
      {"env",
       {
           {"env.decisions", {"BM_EnvRandomActions", "decisions/s"}, "decisions/s", {"BM_BareBulletBound", "decisions/s bound"}, "bare Bullet stepping the same decision interval"},
           {"env.allocations", {"BM_EnvRandomActions", "allocs/step"}, "allocations/decision"},
           {"env.vecenv_2_threads", {"BM_VecEnv/2", "decisions/s"}, "decisions/s", {"BM_VecEnv/1", "decisions/s"}, "the same VecEnv on one thread"},
           {"env.vecenv_memory_per_env", {"BM_VecEnvMemory", "MiB each of envs 2..8"}, "MiB", {"BM_VecEnvMemory", "MiB first env"}, "the first environment of the VecEnv"},
       }},
      {"learning",
       {
           {"learning.maddpg_update", {"BM_MaddpgUpdate", "ms/update"}, "ms", {"BM_PyTorchUpdate", "ms/update"},
            "the same update in PyTorch (bench/maddpg_reference.py, python3-torch), same threads"},
           {"learning.action_selection", {"BM_ActionSelection", "us/env"}, "us per environment"},
           {"learning.constraint_inference", {"BM_ConstraintInference", "ms/step"}, "ms per env step (all agents)"},
           {"learning.constraint_train", {"BM_ConstraintTrain", "samples/s"}, "samples/s (batch 32)"},
       }},
      {"python",
       {
           {"python.vec_env_steps", {"BM_VecEnvFromPython", "decisions/s"}, "decisions/s", {"BM_VecEnvFromCpp", "decisions/s"},
            "the same VecEnv (8 environments, 2 threads) stepped from C++"},
           {"python.parallel_env_step", {"BM_VecEnvFromPython", "parallel_env_us"}, "us", {"BM_VecEnvFromPython", "bare_env_us"},
            "the bare binding's Env.step, same actions and state"},
           {"python.parallel_env_overhead", {"BM_VecEnvFromPython", "overhead_us"}, "us per step"},
           {"python.training_throughput", {"BM_TrainLibTorch", "env_steps/s"}, "env steps/s", {"BM_TrainPyTorch", "env_steps/s"},
            "the same training in PyTorch through the Python binding (bench/maddpg_reference.py train)"},
       }},
      {"render",
       {
           {"render.640x480", {"BM_WireRender/640/480", "fps"}, "fps", {"BM_BareRender/640/480", "fps"}, "bare OSMesa loop, same triangles"},
           {"render.1280x720", {"BM_WireRender/1280/720", "fps"}, "fps", {"BM_BareRender/1280/720", "fps"}, "bare OSMesa loop, same triangles"},
           {"render_encode.640x480", {"BM_WireRenderEncode/640/480", "fps"}, "fps", {"BM_BareRenderEncode/640/480", "fps"}, "bare OSMesa loop + the same encoder"},
           {"render_encode.1280x720", {"BM_WireRenderEncode/1280/720", "fps"}, "fps", {"BM_BareRenderEncode/1280/720", "fps"}, "bare OSMesa loop + the same encoder"},
           {"render.episode_video", {"BM_WireEpisodeVideo", "fps"}, "fps"},
           {"render.episode_video_real_time", {"BM_WireEpisodeVideo", "x_real_time"}, "x real time"},
       }},
  };
  return table;
}

// "BM_WireRender/640/480/min_time:3.000/real_time" -> "BM_WireRender/640/480".
std::string plain_name(const std::string& name) {
  std::string out;
  size_t start = 0;
  while (start <= name.size()) {
    const size_t end = std::min(name.find('/', start), name.size());
    const std::string part = name.substr(start, end - start);
    if (part.find(':') == std::string::npos && part != "real_time" && part != "manual_time")
      out += (out.empty() ? "" : "/") + part;
    start = end + 1;
  }
  return out;
}

struct Reading {
  double value;
  std::string unit;
};

std::optional<Reading> read(const nlohmann::json& run, const Source& src) {
  if (!run.contains("benchmarks")) return std::nullopt;
  for (const auto& b : run["benchmarks"]) {
    if (!b.contains("name") || plain_name(b["name"].get<std::string>()) != src.bench) continue;
    if (b.value("run_type", "iteration") != "iteration") continue;
    if (std::string(src.field) == "time") {
      if (!b.contains("real_time") || !b["real_time"].is_number()) return std::nullopt;
      return Reading{b["real_time"].get<double>(), b.value("time_unit", "ns")};
    }
    if (!b.contains(src.field) || !b[src.field].is_number()) return std::nullopt;
    return Reading{b[src.field].get<double>(), ""};
  }
  return std::nullopt;
}

}  // namespace

const std::vector<std::string>& bench_suites() {
  static const std::vector<std::string> suites = {"scenario", "engine", "env", "learning", "python", "render"};
  return suites;
}

std::vector<Figure> figures_from_run(const std::string& suite, const nlohmann::json& run, const std::string& tag) {
  std::vector<Figure> out;
  const auto it = specs().find(suite);
  if (it == specs().end()) return out;
  for (const Spec& s : it->second) {
    const auto v = read(run, s.value);
    if (!v) continue;
    Figure f;
    f.name = std::string(s.name) + (tag.empty() ? "" : "." + tag);
    f.value = v->value;
    f.unit = s.unit ? s.unit : v->unit;
    if (s.baseline.bench) {
      if (const auto b = read(run, s.baseline)) {
        f.baseline = b->value;
        if (b->value != 0) f.ratio = v->value / b->value;
        f.note = s.note;
      }
    }
    out.push_back(f);
  }
  return out;
}

nlohmann::json figures_json(const std::vector<Figure>& figures) {
  nlohmann::json a = nlohmann::json::array();
  for (const Figure& f : figures) {
    nlohmann::json j;
    j["name"] = f.name;
    j["value"] = f.value;
    j["unit"] = f.unit;
    j["baseline"] = f.baseline ? nlohmann::json(*f.baseline) : nlohmann::json(nullptr);
    j["ratio"] = f.ratio ? nlohmann::json(*f.ratio) : nlohmann::json(nullptr);
    if (!f.note.empty()) j["baseline_is"] = f.note;
    a.push_back(j);
  }
  return a;
}

}  // namespace wire::tools
