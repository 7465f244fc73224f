#include "tools/train_target.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "engine/scenario/scenario.hpp"
#include "learning/checkpoint.hpp"
#include "learning/mpe_spread.hpp"
#include "learning/warehouse_env.hpp"
#include "tools/commands.hpp"

namespace wire::tools {

std::string scenario_digest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string bytes = text.str();
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(learning::fnv1a64(bytes.data(), bytes.size())));
  return hex;
}

Target make_target(const std::string& target, int envs, int threads) {
  Target t;
  if (target.rfind("mpe:", 0) == 0) {
    learning::SpreadConfig c;
    if (target == "mpe:spread-safe") {
      // Safe-MADDPG's setting: own landmarks, pairs kept above 0.33 m^2 squared distance.
      c.own_landmark = true;
    } else if (target != "mpe:spread") {
      throw engine::InputError({target, 0, 0}, "", "unknown MPE task (mpe:spread or mpe:spread-safe)");
    }
    t.env = std::make_unique<learning::MpeSpread>(envs, c);
    t.digest = target + " agents=" + std::to_string(c.agents) + " steps=" + std::to_string(c.steps) +
               (c.own_landmark ? " d2=" + std::to_string(c.safe_distance_sq) : "");
    return t;
  }
  const engine::Scenario s = engine::load_scenario(target);
  const engine::ModelPtr model = engine::Model::make(s);
  print_input_warnings(s, model->layout);
  t.digest = scenario_digest(target);  // a checkpoint trained on another file is refused
  t.default_seed = s.seed;
  auto w = std::make_unique<learning::WarehouseEnv>(model, envs, threads);
  t.warehouse = w.get();
  t.env = std::move(w);
  return t;
}

}  // namespace wire::tools
