// What the binding's files share: the module's parts, the exceptions they
// raise, and the conversions between wire's buffers and NumPy arrays.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/env/env.hpp"

namespace wire::python {

namespace py = pybind11;

// Raised as wire.DTypeError (a TypeError): an array of the wrong element type.
class DTypeError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};
// Raised as wire.ClosedError: a call on a closed environment.
class ClosedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// Raised as wire.Error: a call that needs an episode before reset().
class NotStartedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// Raised as wire.BusyError: a second thread entering an environment.
class BusyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
// (std::invalid_argument from the binding and wire's parsers, e.g. a
// policy or camera name, n_envs out of range, is wire.ArgumentError.)

void bind_errors(py::module_& m);
void bind_env(py::module_& m);
void bind_vec_env(py::module_& m);

// The scenario at `path`, with its located warnings as a list of strings.
engine::ModelPtr load_model(const std::string& path);
std::vector<std::string> model_warnings(const engine::Model& model);
// The scenario's `env:` section with the keys of `config` (a dict, or None)
// over it; an unknown key or a bad value throws InputError naming "env.KEY".
engine::EnvConfig env_config(const engine::Model& model, const py::object& config);

// A NumPy array over `data` (no copy) that keeps `owner` alive.
template <class T>
py::array_t<T> view(T* data, std::vector<py::ssize_t> shape, py::handle owner) {
  return py::array_t<T>(shape, data, owner);
}

// `a` as int32 actions of exactly `shape`, each in 0..n_actions-1: a
// C-contiguous int32 array is read in place, any other integer array is
// converted into `scratch` (a value out of int32's range is out of range,
// not wrapped). Throws ShapeError or DTypeError naming `call`.
std::span<const int32_t> int32_actions(const py::array& a, const std::vector<py::ssize_t>& shape, int n_actions,
                                       std::vector<int32_t>& scratch, const char* call);
// The same for float32 scores (step_relaxed), each finite (ArgumentError).
std::span<const float> float32_scores(const py::array& a, const std::vector<py::ssize_t>& shape,
                                      std::vector<float>& scratch, const char* call);

// (name, value) metrics as a dict.
py::dict metrics_dict(const engine::EpisodeMetrics& m);
py::dict info_dict(const engine::StepInfo& info);
py::dict shapes_dict(const engine::EnvShapes& s);

}  // namespace wire::python
