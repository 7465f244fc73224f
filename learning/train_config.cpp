#include "learning/train_config.hpp"

#include <cctype>
#include <fstream>
#include <sstream>

#include "engine/scenario/yaml_guard.hpp"
#include "engine/scenario/yaml_reader.hpp"

namespace wire::learning {

const char* algo_name(Algo a) { return a == Algo::maddpg ? "maddpg" : "safe-maddpg"; }

std::string to_yaml(const TrainConfig& c) {
  std::ostringstream o;
  o.precision(17);
  o << "lr_actor: " << c.lr_actor << "\nlr_critic: " << c.lr_critic << "\ngamma: " << c.gamma
    << "\ntau: " << c.tau << "\nbatch: " << c.batch << "\nhidden: " << c.hidden
    << "\nreplay_capacity: " << c.replay_capacity << "\nwarmup: " << c.warmup
    << "\nupdate_every: " << c.update_every << "\ngrad_clip: " << c.grad_clip << "\nlogit_reg: " << c.logit_reg
    << "\ntemperature: " << c.temperature << "\nexplore_epsilon: " << c.explore_epsilon << "\nshaping: " << c.shaping
    << "\nshare_parameters: " << (c.share_parameters ? "true" : "false")
    << "\naction_features: " << (c.action_features ? "true" : "false")
    << "\ncheckpoint_every: " << c.checkpoint_every << "\neval_window: " << c.eval_window << "\ncost_limits: [";
  for (size_t k = 0; k < c.cost_limits.size(); ++k) o << (k ? ", " : "") << c.cost_limits[k];
  o << "]\nsafety_rho: " << c.safety_rho << "\ncost_pretrain_steps: " << c.cost_pretrain_steps
    << "\ncost_pretrain_epochs: " << c.cost_pretrain_epochs << "\ncost_lr: " << c.cost_lr << "\n";
  return o.str();
}

namespace {

// A config file's root mapping; a null node for nothing but blanks and
// comments (every default). Throws InputError at the syntax error.
YAML::Node config_root(const std::string& text, const std::string& file) {
  bool blank = true;
  for (size_t i = 0; i < text.size() && blank; ++i) {
    if (text[i] == '#') i = text.find('\n', i) == std::string::npos ? text.size() : text.find('\n', i);
    else if (!std::isspace(static_cast<unsigned char>(text[i]))) blank = false;
  }
  if (blank) return YAML::Node();
  engine::guard_yaml(text, file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw engine::InputError({file, e.mark.line + 1, e.mark.column + 1}, "", "YAML syntax error: " + e.msg);
  }
  if (root && !root.IsNull() && !root.IsMap())
    engine::yaml::Field{root, "", file}.fail("a training config is a mapping of keys to values");
  return root;
}

bool flag(const engine::yaml::Field& f) {
  try {
    return f.node.as<bool>();
  } catch (const YAML::Exception&) {
    f.fail("must be true or false");
  }
  return false;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw engine::InputError({path, 0, 0}, "", "cannot open for reading");
  std::ostringstream buf;
  buf << in.rdbuf();
  return buf.str();
}

}  // namespace

TrainConfig parse_train_config(const std::string& text, const std::string& file) {
  namespace y = engine::yaml;
  TrainConfig c;
  const YAML::Node root = config_root(text, file);
  if (!root || root.IsNull()) return c;
  const y::Field top{root, "", file};
  const y::Map m(top, {"lr_actor", "lr_critic", "gamma", "tau", "batch", "hidden", "replay_capacity", "warmup",
                       "update_every", "grad_clip", "logit_reg", "temperature", "explore_epsilon", "shaping",
                       "share_parameters", "action_features",
                       "checkpoint_every", "eval_window", "cost_limits", "safety_rho", "cost_pretrain_steps",
                       "cost_pretrain_epochs", "cost_lr"});
  auto num = [&](const char* key, double& v, y::Range r) {
    if (auto f = m.get(key)) v = y::number(*f, r);
  };
  auto whole = [&](const char* key, auto& v, int64_t lo, int64_t hi) {
    if (auto f = m.get(key)) v = static_cast<std::remove_reference_t<decltype(v)>>(y::integer(*f, lo, hi));
  };
  num("lr_actor", c.lr_actor, y::above(0, 1));
  num("lr_critic", c.lr_critic, y::above(0, 1));
  num("gamma", c.gamma, y::between(0, 1));
  num("tau", c.tau, y::above(0, 1));
  whole("batch", c.batch, 1, 1 << 16);
  whole("hidden", c.hidden, 1, 4096);
  whole("replay_capacity", c.replay_capacity, 64, int64_t(1) << 32);
  whole("warmup", c.warmup, 1, int64_t(1) << 32);
  whole("update_every", c.update_every, 1, 1 << 20);
  num("grad_clip", c.grad_clip, y::above(0));
  num("logit_reg", c.logit_reg, y::at_least(0));
  num("temperature", c.temperature, y::above(0, 100));
  num("explore_epsilon", c.explore_epsilon, y::between(0, 1));
  num("shaping", c.shaping, y::between(0, 1e6));
  whole("checkpoint_every", c.checkpoint_every, 1, 1 << 30);
  whole("eval_window", c.eval_window, 1, 1 << 30);
  num("safety_rho", c.safety_rho, y::at_least(0));
  whole("cost_pretrain_steps", c.cost_pretrain_steps, 0, int64_t(1) << 32);
  whole("cost_pretrain_epochs", c.cost_pretrain_epochs, 0, 100000);
  num("cost_lr", c.cost_lr, y::above(0, 1));
  if (auto f = m.get("cost_limits"))
    for (const y::Field& item : y::sequence(*f, 16)) c.cost_limits.push_back(y::number(item, y::Range{}));
  if (auto f = m.get("share_parameters")) c.share_parameters = flag(*f);
  if (auto f = m.get("action_features")) c.action_features = flag(*f);
  return c;
}

TrainConfig load_train_config(const std::string& path) { return parse_train_config(read_text(path), path); }

ConstraintTrainConfig parse_constraint_config(const std::string& text, const std::string& file) {
  namespace y = engine::yaml;
  ConstraintTrainConfig c;
  const YAML::Node root = config_root(text, file);
  if (!root || root.IsNull()) return c;
  const y::Field top{root, "", file};
  const y::Map m(top, {"steps", "batch", "gcn_layers", "gcn_hidden", "lstm_hidden", "embed", "text_hidden", "cnn_hidden",
                       "lr", "grad_clip", "gcn", "text", "cnn"});
  auto whole = [&](const char* key, int& v, int64_t lo, int64_t hi) {
    if (auto f = m.get(key)) v = static_cast<int>(y::integer(*f, lo, hi));
  };
  ConstraintConfig& n = c.model;
  whole("steps", c.steps, 1, 64);
  whole("batch", c.batch, 1, 4096);
  whole("gcn_layers", n.gcn_layers, 1, 16);
  whole("gcn_hidden", n.gcn_hidden, 1, 4096);
  whole("lstm_hidden", n.lstm_hidden, 1, 4096);
  whole("embed", n.embed, 1, 4096);
  whole("text_hidden", n.text_hidden, 1, 4096);
  whole("cnn_hidden", n.cnn_hidden, 1, 4096);
  if (auto f = m.get("lr")) n.lr = y::number(*f, y::above(0, 1));
  if (auto f = m.get("grad_clip")) n.grad_clip = y::number(*f, y::above(0));
  if (auto f = m.get("gcn")) n.gcn = flag(*f);
  if (auto f = m.get("text")) n.text = flag(*f);
  if (auto f = m.get("cnn")) n.cnn = flag(*f);
  return c;
}

ConstraintTrainConfig load_constraint_config(const std::string& path) {
  return parse_constraint_config(read_text(path), path);
}

}  // namespace wire::learning
