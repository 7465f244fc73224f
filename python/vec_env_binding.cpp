// _wire.VecEnv: E environments stepped on wire's thread pool with the GIL
// released. Every buffer is a NumPy view made once, so a step copies nothing
// and allocates nothing on the Python side: the arrays step() returns are
// the same objects every time, valid until the next step.
#include <pybind11/stl.h>

#include <atomic>

#include "engine/env/vec_env.hpp"
#include "python/bindings.hpp"
#include "python/model_handle.hpp"
#include "python/storage_owner.hpp"

namespace wire::python {
namespace {

using engine::VecEnv;

class PyVecEnv {
 public:
  PyVecEnv(const ModelHandle& h, int n_envs, int threads, const py::object& config) : model_(h.model) {
    if (n_envs < 1 || n_envs > 4096) throw std::invalid_argument("VecEnv: n_envs must be in 1..4096");
    if (threads < 1 || threads > 256) throw std::invalid_argument("VecEnv: threads must be in 1..256");
    vec_ = std::make_unique<VecEnv>(model_, n_envs, threads, env_config(*model_, config));
    sh_ = vec_->shapes();
    st_ = std::make_unique<SharedStorage>(sh_, n_envs);
    const py::ssize_t E = n_envs, N = sh_.agents, n = sh_.grid, C = sh_.channels;
    const py::ssize_t V = py::ssize_t(sh_.vector_size), A = sh_.actions, K = sh_.cost_kinds;
    engine::EnvStorage& s = **st_;
    const py::handle o = st_->owner;
    obs_ = py::make_tuple(view(s.grid.data(), {E, N, C, n, n}, o), view(s.vector.data(), {E, N, V}, o),
                          view(s.mask.data(), {E, N, A}, o));
    final_obs_ = py::make_tuple(view(s.final_grid.data(), {E, N, C, n, n}, o),
                                view(s.final_vector.data(), {E, N, V}, o), view(s.final_mask.data(), {E, N, A}, o),
                                view(s.final_state.data(), {E, py::ssize_t(sh_.state_size)}, o));
    result_ = py::make_tuple(obs_[0], obs_[1], obs_[2], view(s.reward.data(), {E, N}, o),
                             view(s.cost.data(), {E, N, K}, o), view(s.terminated.data(), {E}, o),
                             view(s.truncated.data(), {E}, o));
  }

  VecEnv& live(const char* call) const {
    if (!vec_) throw ClosedError(std::string("VecEnv.") + call + ": the environment is closed");
    if (!started_ && std::string(call) != "reset")
      throw NotStartedError(std::string("VecEnv.") + call + ": no episode yet; call reset() first");
    return *vec_;
  }

  // Environment e starts its episode first[e] of `seed` (empty: episode 0).
  py::tuple reset(uint64_t seed, const std::vector<int>& first) {
    VecEnv& v = live("reset");
    BusyGuard busy(busy_, "VecEnv.reset");
    if (!first.empty() && first.size() != size_t(v.n_envs()))
      throw engine::ShapeError("VecEnv.reset: first has " + std::to_string(first.size()) + " entries, expected " +
                               std::to_string(v.n_envs()));
    for (int f : first)
      if (f < 0) throw std::invalid_argument("VecEnv.reset: a first episode is negative");
    {
      py::gil_scoped_release unlocked;
      if (first.empty()) v.reset(seed, (*st_)->obs());
      else v.reset(seed, (*st_)->obs(), first);
    }
    started_ = true;
    return obs_;
  }

  py::tuple step(const py::array& actions) {
    VecEnv& v = live("step");
    BusyGuard busy(busy_, "VecEnv.step");
    const auto a = int32_actions(actions, {v.n_envs(), sh_.agents}, sh_.actions, scratch_i_, "VecEnv.step: actions");
    {
      py::gil_scoped_release unlocked;
      v.step(a, (*st_)->vec());
    }
    return result_;
  }

  py::tuple step_relaxed(const py::array& scores) {
    VecEnv& v = live("step_relaxed");
    BusyGuard busy(busy_, "VecEnv.step_relaxed");
    const auto p = float32_scores(scores, {v.n_envs(), sh_.agents, sh_.actions}, scratch_f_, "VecEnv.step_relaxed: scores");
    {
      py::gil_scoped_release unlocked;
      v.step_relaxed(p, (*st_)->vec());
    }
    return result_;
  }

  // The batched views, computed on the pool into fresh arrays.
  template <class T, class Fill>
  py::array_t<T> batched(const char* call, std::vector<py::ssize_t> shape, Fill fill) {
    VecEnv& v = live(call);
    BusyGuard busy(busy_, ("VecEnv." + std::string(call)).c_str());
    py::array_t<T> out(shape);
    const std::span<T> span(out.mutable_data(), size_t(out.size()));
    {
      py::gil_scoped_release unlocked;
      fill(v, span);
    }
    return out;
  }

  py::list infos() const {
    BusyGuard busy(busy_, "VecEnv.infos");
    py::list out;
    for (const engine::StepInfo& i : live("infos").last_info()) out.append(info_dict(i));
    return out;
  }

  py::dict finished_metrics(int e) const {
    BusyGuard busy(busy_, "VecEnv.finished_metrics");
    const VecEnv& v = live("finished_metrics");
    if (e < 0 || e >= v.n_envs()) throw engine::ShapeError("VecEnv.finished_metrics: no environment " + std::to_string(e));
    return metrics_dict(v.finished_metrics(e));
  }

  void close() {
    BusyGuard busy(busy_, BusyGuard::Wait{});
    py::gil_scoped_release unlocked;  // joins the pool
    vec_.reset();
  }

  const engine::EnvShapes& shapes() const { return sh_; }
  int n_envs() const { return static_cast<int>((*st_)->terminated.size()); }
  bool closed() const { return !vec_; }
  const py::tuple& final_obs() const { return final_obs_; }
  std::vector<int> episodes() const {
    BusyGuard busy(busy_, "VecEnv.episodes");
    return live("episodes").episodes();
  }

 private:
  engine::ModelPtr model_;
  std::unique_ptr<VecEnv> vec_;
  engine::EnvShapes sh_;
  std::unique_ptr<SharedStorage> st_;
  py::tuple obs_, final_obs_, result_;
  std::vector<int32_t> scratch_i_;
  std::vector<float> scratch_f_;
  bool started_ = false;  // reset() called
  mutable std::atomic<bool> busy_{false};  // every call that reads or moves the environments
};

}  // namespace

void bind_vec_env(py::module_& m) {
  py::class_<PyVecEnv>(m, "VecEnv", "E environments on a thread pool; step returns views valid until the next step")
      .def(py::init<const ModelHandle&, int, int, const py::object&>(), py::arg("model"), py::arg("n_envs"),
           py::arg("threads"), py::arg("config") = py::none())
      .def("reset", &PyVecEnv::reset, py::arg("seed"), py::arg("first") = std::vector<int>{})
      .def("step", &PyVecEnv::step, py::arg("actions"))
      .def("step_relaxed", &PyVecEnv::step_relaxed, py::arg("scores"))
      .def("state",
           [](PyVecEnv& v) {
             return v.batched<float>("state", {v.n_envs(), py::ssize_t(v.shapes().state_size)},
                                     [](VecEnv& e, std::span<float> s) { e.state(s); });
           })
      .def("constraint_matrix",
           [](PyVecEnv& v) {
             const auto& s = v.shapes();
             return v.batched<uint8_t>("constraint_matrix", {v.n_envs(), s.agents, s.grid, s.grid},
                                       [](VecEnv& e, std::span<uint8_t> o) { e.constraint_matrix(o); });
           })
      .def("graph_snapshot",
           [](PyVecEnv& v) {
             const auto& s = v.shapes();
             return v.batched<float>("graph_snapshot", {v.n_envs(), py::ssize_t(s.nodes), s.node_features},
                                     [](VecEnv& e, std::span<float> o) { e.graph_snapshot(o); });
           })
      .def("infos", &PyVecEnv::infos)
      .def("finished_metrics", &PyVecEnv::finished_metrics, py::arg("env"))
      .def("close", &PyVecEnv::close)
      .def_property_readonly("episodes", &PyVecEnv::episodes)
      .def_property_readonly("final_obs", &PyVecEnv::final_obs)
      .def_property_readonly("closed", &PyVecEnv::closed)
      .def_property_readonly("n_envs", &PyVecEnv::n_envs)
      .def_property_readonly("shapes", [](const PyVecEnv& v) { return shapes_dict(v.shapes()); });
}

}  // namespace wire::python
