// _wire.Env: one environment with its buffers as NumPy views, the
// heuristic policies acting through its actions, and frames of it. What
// wire.ParallelEnv (wire/parallel_env.py) wraps.
#include <pybind11/stl.h>

#include <array>
#include <atomic>
#include <map>

#include "engine/layout/layout.hpp"
#include "engine/policy/policy.hpp"
#include "python/bindings.hpp"
#include "python/frames.hpp"
#include "python/model_handle.hpp"
#include "python/storage_owner.hpp"

namespace wire::python {
namespace {

using engine::Env;

class PyEnv {
 public:
  PyEnv(const ModelHandle& h, const py::object& config)
      : model_(h.model),
        env_(std::make_unique<Env>(model_, env_config(*model_, config))),
        sh_(env_->shapes()),
        st_(sh_, 1),
        policies_{engine::HeuristicPolicy(engine::PolicyKind::idle), engine::HeuristicPolicy(engine::PolicyKind::greedy),
                  engine::HeuristicPolicy(engine::PolicyKind::assign)} {
    const py::ssize_t N = sh_.agents, n = sh_.grid;
    views_["grid"] = view(st_->grid.data(), {N, sh_.channels, n, n}, st_.owner);
    views_["vector"] = view(st_->vector.data(), {N, py::ssize_t(sh_.vector_size)}, st_.owner);
    views_["mask"] = view(st_->mask.data(), {N, py::ssize_t(sh_.actions)}, st_.owner);
    views_["reward"] = view(st_->reward.data(), {N}, st_.owner);
    views_["cost"] = view(st_->cost.data(), {N, py::ssize_t(sh_.cost_kinds)}, st_.owner);
  }

  Env& live(const char* call) const {
    if (!env_) throw ClosedError(std::string("Env.") + call + ": the environment is closed");
    if (!started_ && std::string(call) != "reset")
      throw NotStartedError(std::string("Env.") + call + ": no episode yet; call reset() first");
    return *env_;
  }

  void reset(uint64_t seed) {
    Env& env = live("reset");
    BusyGuard busy(busy_, "Env.reset");
    {
      py::gil_scoped_release unlocked;
      env.reset(seed, st_->obs());
    }
    started_ = true;
    for (auto& p : policies_) p.reset();
  }

  py::dict step(const py::array& actions) {
    Env& env = live("step");
    BusyGuard busy(busy_, "Env.step");
    const auto a = int32_actions(actions, {sh_.agents}, sh_.actions, scratch_i_, "Env.step: actions");
    engine::StepInfo info;
    {
      py::gil_scoped_release unlocked;
      info = env.step(a, st_->obs(), st_->out());
    }
    return info_dict(info);
  }

  py::dict step_relaxed(const py::array& scores) {
    Env& env = live("step_relaxed");
    BusyGuard busy(busy_, "Env.step_relaxed");
    const auto p = float32_scores(scores, {sh_.agents, sh_.actions}, scratch_f_, "Env.step_relaxed: scores");
    engine::StepInfo info;
    {
      py::gil_scoped_release unlocked;
      info = env.step_relaxed(p, st_->obs(), st_->out());
    }
    return info_dict(info);
  }

  py::array_t<int32_t> heuristic_actions(const std::string& policy) {
    BusyGuard busy(busy_, "Env.heuristic_actions");
    const Env& env = live("heuristic_actions");
    engine::HeuristicPolicy& p = policies_[static_cast<int>(engine::parse_policy(policy))];
    const auto acts = p.act(env.sim());
    py::array_t<int32_t> out(sh_.agents);
    for (int i = 0; i < sh_.agents; ++i) out.mutable_at(i) = env.action_index(i, acts[i]);
    return out;
  }

  py::array_t<float> state() {
    BusyGuard busy(busy_, "Env.state");
    const Env& env = live("state");
    py::array_t<float> out(py::ssize_t(sh_.state_size));
    env.state({out.mutable_data(), sh_.state_size}, ws_);
    return out;
  }

  py::array_t<float> stacked_grids() {
    BusyGuard busy(busy_, "Env.stacked_grids");
    const Env& env = live("stacked_grids");
    py::array_t<float> out({py::ssize_t(sh_.agents), py::ssize_t(sh_.channels), py::ssize_t(sh_.grid), py::ssize_t(sh_.grid)});
    env.stacked_grids({out.mutable_data(), size_t(out.size())}, ws_);
    return out;
  }

  py::array_t<uint8_t> constraint_matrix() {
    BusyGuard busy(busy_, "Env.constraint_matrix");
    const Env& env = live("constraint_matrix");
    py::array_t<uint8_t> out({py::ssize_t(sh_.agents), py::ssize_t(sh_.grid), py::ssize_t(sh_.grid)});
    env.constraint_matrix({out.mutable_data(), size_t(out.size())}, ws_);
    return out;
  }

  py::array_t<float> graph_snapshot() {
    BusyGuard busy(busy_, "Env.graph_snapshot");
    const Env& env = live("graph_snapshot");
    py::array_t<float> out({py::ssize_t(sh_.nodes), py::ssize_t(sh_.node_features)});
    env.graph_snapshot({out.mutable_data(), size_t(out.size())});
    return out;
  }

  py::array_t<int32_t> graph_edges() const {
    const engine::OperationGraph& gp = model_->layout.gp;
    py::array_t<int32_t> out({py::ssize_t(gp.edges.size()), py::ssize_t(2)});
    int32_t* d = out.mutable_data();
    for (const engine::OpEdge& e : gp.edges) *d++ = e.a.index(), *d++ = e.b.index();
    return out;
  }

  py::array_t<uint8_t> render(int width, int height, const std::string& camera) {
    BusyGuard busy(busy_, "Env.render");
    const Env& env = live("render");
    if (!frames_ || frames_->width() != width || frames_->height() != height || camera_ != camera) {
      frames_.reset();
      frames_ = std::make_unique<FrameRenderer>(model_, width, height, camera);
      camera_ = camera;
    }
    py::array_t<uint8_t> out({py::ssize_t(height), py::ssize_t(width), py::ssize_t(3)});
    frames_->draw(env.sim(), out.mutable_data());
    return out;
  }

  void close() {
    BusyGuard busy(busy_, BusyGuard::Wait{});
    frames_.reset();
    env_.reset();
  }

  const engine::EnvShapes& shapes() const { return sh_; }
  const py::object& buffer(const char* name) const { return views_.at(name); }
  bool closed() const { return !env_; }
  bool started() const { return started_; }
  double constraint_threshold() const {
    BusyGuard busy(busy_, "Env.constraint_threshold");
    return live("constraint_threshold").constraint_threshold();
  }
  double constraint_allowance() const {
    BusyGuard busy(busy_, "Env.constraint_allowance");
    return live("constraint_allowance").constraint_allowance();
  }
  py::dict metrics() const {
    BusyGuard busy(busy_, "Env.metrics");
    return metrics_dict(live("metrics").sim().metrics());
  }
  double time() const {
    BusyGuard busy(busy_, "Env.time");
    return live("time").sim().state().time;
  }
  bool done() const {
    BusyGuard busy(busy_, "Env.done");
    return live("done").done();
  }

 private:
  engine::ModelPtr model_;
  std::unique_ptr<Env> env_;
  engine::EnvShapes sh_;
  SharedStorage st_;
  std::map<std::string, py::object> views_;
  std::array<engine::HeuristicPolicy, 3> policies_;  // by PolicyKind
  engine::EnvWorkspace ws_;
  std::vector<int32_t> scratch_i_;
  std::vector<float> scratch_f_;
  std::unique_ptr<FrameRenderer> frames_;
  std::string camera_;
  bool started_ = false;  // reset() called
  mutable std::atomic<bool> busy_{false};  // every call that reads or moves the env
};

}  // namespace

void bind_env(py::module_& m) {
  py::class_<PyEnv>(m, "Env", "One environment; its buffers are NumPy views valid until the next reset or step")
      .def(py::init<const ModelHandle&, const py::object&>(), py::arg("model"), py::arg("config") = py::none())
      .def("reset", &PyEnv::reset, py::arg("seed"))
      .def("step", &PyEnv::step, py::arg("actions"))
      .def("step_relaxed", &PyEnv::step_relaxed, py::arg("scores"))
      .def("heuristic_actions", &PyEnv::heuristic_actions, py::arg("policy"))
      .def("state", &PyEnv::state)
      .def("stacked_grids", &PyEnv::stacked_grids)
      .def("constraint_matrix", &PyEnv::constraint_matrix)
      .def("constraint_threshold", &PyEnv::constraint_threshold)
      .def("constraint_allowance", &PyEnv::constraint_allowance)
      .def("graph_snapshot", &PyEnv::graph_snapshot)
      .def("graph_edges", &PyEnv::graph_edges)
      .def("render", &PyEnv::render, py::arg("width"), py::arg("height"), py::arg("camera"))
      .def("metrics", &PyEnv::metrics)
      .def("close", &PyEnv::close)
      .def_property_readonly("closed", &PyEnv::closed)
      .def_property_readonly("started", &PyEnv::started)
      .def_property_readonly("time", &PyEnv::time)
      .def_property_readonly("done", &PyEnv::done)
      .def_property_readonly("shapes", [](const PyEnv& e) { return shapes_dict(e.shapes()); })
      .def_property_readonly("grid", [](const PyEnv& e) { return e.buffer("grid"); })
      .def_property_readonly("vector", [](const PyEnv& e) { return e.buffer("vector"); })
      .def_property_readonly("mask", [](const PyEnv& e) { return e.buffer("mask"); })
      .def_property_readonly("reward", [](const PyEnv& e) { return e.buffer("reward"); })
      .def_property_readonly("cost", [](const PyEnv& e) { return e.buffer("cost"); });
}

}  // namespace wire::python
