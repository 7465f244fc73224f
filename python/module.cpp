// The `_wire` extension: wire's env layer for Python. wire/__init__.py
// builds the public API (ParallelEnv, VecEnv, spaces, errors) over it.
#include <pybind11/stl.h>

#include <cmath>

#include "engine/base/error.hpp"
#include "engine/base/rng.hpp"
#include "engine/sim/metrics.hpp"
#include "python/bindings.hpp"
#include "python/frames.hpp"
#include "python/model_handle.hpp"

namespace wire::python {

engine::ModelPtr load_model(const std::string& path) {
  py::gil_scoped_release unlocked;  // deriving a large layout takes a while
  return engine::Model::load(path);
}

std::vector<std::string> model_warnings(const engine::Model& model) {
  std::vector<std::string> out;
  for (const engine::InputWarning& w : model.scenario.warnings) out.push_back(engine::printable(engine::to_string(w)));
  return out;
}

engine::EnvConfig env_config(const engine::Model& model, const py::object& config) {
  engine::EnvConfig c = model.scenario.env;
  if (config.is_none()) return c;
  if (!py::isinstance<py::dict>(config)) throw engine::InputError({"config"}, "env", "config must be a dict or None");
  const engine::SourceLoc where{"config"};
  for (const auto& [k, v] : config.cast<py::dict>()) {
    const std::string key = py::str(k);
    // Python and NumPy numbers alike; a bool is not a number here.
    const bool is_bool = py::isinstance<py::bool_>(v) || py::str(py::type::of(v).attr("__name__")).cast<std::string>() == "bool_";
    auto number = [&]() -> double {
      if (is_bool || py::isinstance<py::str>(v) || !PyNumber_Check(v.ptr()))
        throw engine::InputError(where, "env." + key, "expected a number, got " + std::string(py::str(py::type::of(v).attr("__name__"))));
      return py::float_(py::reinterpret_borrow<py::object>(v)).cast<double>();
    };
    auto integer = [&]() -> int {
      PyObject* index = is_bool ? nullptr : PyNumber_Index(v.ptr());
      if (!index) {
        PyErr_Clear();
        throw engine::InputError(where, "env." + key, "expected an integer, got " + std::string(py::str(py::type::of(v).attr("__name__"))));
      }
      const long long x = py::reinterpret_steal<py::int_>(index).cast<long long>();
      if (x < -1000000 || x > 1000000) throw engine::InputError(where, "env." + key, "out of range");
      return static_cast<int>(x);
    };
    if (key == "grid") c.grid = integer();
    else if (key == "cell") c.cell = number();
    else if (key == "max_moves") c.max_moves = integer();
    else if (key == "max_incidents") c.max_incidents = integer();
    else if (key == "unsafe_budget") c.unsafe_budget = number();
    else
      throw engine::InputError(where, "env." + engine::printable(key),
                               "unknown key; expected grid, cell, max_moves, max_incidents or unsafe_budget");
  }
  engine::check_env_config(c, where);
  return c;
}

namespace {

std::string shape_text(const py::array& a) {
  std::string got;
  for (py::ssize_t d = 0; d < a.ndim(); ++d) got += (d ? ", " : "") + std::to_string(a.shape(d));
  return "(" + got + ")";
}

void check_shape(const py::array& a, const std::vector<py::ssize_t>& shape, const char* call) {
  bool same = a.ndim() == static_cast<py::ssize_t>(shape.size());
  for (size_t d = 0; same && d < shape.size(); ++d) same = a.shape(d) == shape[d];
  if (same) return;
  std::string want;
  for (py::ssize_t d : shape) want += (want.empty() ? "" : ", ") + std::to_string(d);
  throw engine::ShapeError(std::string(call) + ": expected shape (" + want + "), got " + shape_text(a));
}

// "[e, i]" of flat index k in an array of `shape`.
std::string index_text(size_t k, const std::vector<py::ssize_t>& shape) {
  std::string out;
  for (size_t d = shape.size(); d-- > 0;) {
    out = std::to_string(k % size_t(shape[d])) + (out.empty() ? "" : ", ") + out;
    k /= size_t(shape[d]);
  }
  return "[" + out + "]";
}

}  // namespace

std::span<const int32_t> int32_actions(const py::array& a, const std::vector<py::ssize_t>& shape, int n_actions,
                                       std::vector<int32_t>& scratch, const char* call) {
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw DTypeError(std::string(call) + ": expected an integer array, got dtype " + std::string(py::str(a.dtype())));
  check_shape(a, shape, call);
  const auto refuse = [&](size_t k, int64_t v) {
    throw engine::ShapeError(std::string(call) + index_text(k, shape) + " = " + std::to_string(v) +
                             " is not an action (0.." + std::to_string(n_actions - 1) + ")");
  };
  if (py::isinstance<py::array_t<int32_t>>(a) && (a.flags() & py::array::c_style)) {
    const std::span<const int32_t> in(static_cast<const int32_t*>(a.data()), static_cast<size_t>(a.size()));
    for (size_t k = 0; k < in.size(); ++k)
      if (in[k] < 0 || in[k] >= n_actions) refuse(k, in[k]);
    return in;
  }
  // Through int64, so a value int32 cannot hold is seen, not wrapped
  // (uint64 past int64's range wraps negative: out of range as well).
  const auto wide = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!wide) throw DTypeError(std::string(call) + ": cannot read the array as integers");
  scratch.resize(size_t(wide.size()));
  for (size_t k = 0; k < scratch.size(); ++k) {
    const int64_t v = wide.data()[k];
    if (v < 0 || v >= n_actions) refuse(k, v);
    scratch[k] = static_cast<int32_t>(v);
  }
  return scratch;
}

std::span<const float> float32_scores(const py::array& a, const std::vector<py::ssize_t>& shape,
                                      std::vector<float>& scratch, const char* call) {
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw DTypeError(std::string(call) + ": expected a float array, got dtype " + std::string(py::str(a.dtype())));
  check_shape(a, shape, call);
  std::span<const float> out;
  if (py::isinstance<py::array_t<float>>(a) && (a.flags() & py::array::c_style)) {
    out = {static_cast<const float*>(a.data()), static_cast<size_t>(a.size())};
  } else {
    const auto f = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
    if (!f) throw DTypeError(std::string(call) + ": cannot read the array as floats");
    scratch.assign(f.data(), f.data() + f.size());
    out = scratch;
  }
  for (size_t k = 0; k < out.size(); ++k)
    if (!std::isfinite(out[k]))
      throw std::invalid_argument(std::string(call) + index_text(k, shape) + " is not finite");
  return out;
}

py::dict metrics_dict(const engine::EpisodeMetrics& m) {
  py::dict d;
  for (const auto& [name, v] : engine::metric_list(m)) d[py::str(name)] = v;
  return d;
}

py::dict shapes_dict(const engine::EnvShapes& s) {
  py::dict d;
  d["agents"] = s.agents;
  d["actions"] = s.actions;
  d["grid"] = s.grid;
  d["channels"] = s.channels;
  d["vector_size"] = s.vector_size;
  d["state_size"] = s.state_size;
  d["nodes"] = s.nodes;
  d["node_features"] = s.node_features;
  d["cost_kinds"] = s.cost_kinds;
  return d;
}

py::dict info_dict(const engine::StepInfo& info) {
  py::dict d;
  d["time"] = info.time;
  d["team_reward"] = info.team_reward;
  d["incidents_open"] = info.incidents_open;
  d["terminated"] = info.terminated;
  d["truncated"] = info.truncated;
  d["blew_up"] = info.blew_up;
  return d;
}

}  // namespace wire::python

PYBIND11_MODULE(_wire, m) {
  using namespace wire::python;
  namespace engine = wire::engine;
  m.doc() = "wire's environment layer (use the `wire` package, not this module)";
  m.attr("__version__") = WIRE_VERSION;
  bind_errors(m);

  py::class_<ModelHandle>(m, "Model", "A loaded scenario, shared by the environments made from it")
      .def(py::init([](const std::string& path) { return ModelHandle{load_model(path)}; }), py::arg("path"))
      .def_property_readonly("file", [](const ModelHandle& h) { return h.model->scenario.file; })
      .def_property_readonly("name", [](const ModelHandle& h) { return h.model->scenario.name; })
      .def_property_readonly("seed", [](const ModelHandle& h) { return h.model->scenario.seed; })
      .def_property_readonly("responders", [](const ModelHandle& h) { return h.model->scenario.responders.count; })
      .def_property_readonly("duration", [](const ModelHandle& h) { return h.model->scenario.episode.duration; })
      .def_property_readonly("decision_interval",
                             [](const ModelHandle& h) { return h.model->scenario.episode.decision_interval; })
      .def_property_readonly("warnings", [](const ModelHandle& h) { return model_warnings(*h.model); });

  m.def("episode_seed", &engine::episode_seed, py::arg("seed"), py::arg("env"), py::arg("episode"),
        "The seed of episode `episode` of environment `env` (wire simulate runs env 0's)");
  m.def("check_camera", [](const ModelHandle& h, const std::string& camera) { check_camera(*h.model, camera); },
        py::arg("model"), py::arg("camera"), "Raises ArgumentError unless camera is top, iso or follow:N of the scenario");
  m.def("channel_names", [] {
    std::vector<std::string> out;
    for (int c = 0; c < engine::kGridChannels; ++c) out.push_back(engine::channel_name(c));
    return out;
  });
  m.def("cost_names", [] {
    std::vector<std::string> out;
    for (int k = 0; k < engine::kCostKinds; ++k) out.push_back(engine::cost_name(k));
    return out;
  });
  bind_env(m);
  bind_vec_env(m);
}
