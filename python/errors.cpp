// wire's C++ errors as the Python exceptions of wire/errors.py, each with
// wire's one-line message; anything else pybind11 maps (ValueError,
// RuntimeError, MemoryError), so no error crashes the interpreter.
#include "engine/base/error.hpp"
#include "engine/base/output_file.hpp"
#include "python/bindings.hpp"
#include "render/gl_context.hpp"

namespace wire::python {
namespace {

void raise(const char* name, const py::tuple& args) {
  const py::object cls = py::module_::import("wire.errors").attr(name);
  const py::object e = cls(*args);
  PyErr_SetObject(cls.ptr(), e.ptr());
}

}  // namespace

void bind_errors(py::module_&) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const engine::InputError& e) {
      const engine::SourceLoc& l = e.loc();
      raise("ScenarioError", py::make_tuple(engine::printable(e.what()), l.file, l.line, l.column, e.key(), e.message()));
    } catch (const engine::ShapeError& e) {
      raise("ShapeError", py::make_tuple(e.what()));
    } catch (const DTypeError& e) {
      raise("DTypeError", py::make_tuple(e.what()));
    } catch (const ClosedError& e) {
      raise("ClosedError", py::make_tuple(e.what()));
    } catch (const NotStartedError& e) {
      raise("Error", py::make_tuple(e.what()));
    } catch (const BusyError& e) {
      raise("BusyError", py::make_tuple(e.what()));
    } catch (const std::invalid_argument& e) {
      raise("ArgumentError", py::make_tuple(e.what()));
    } catch (const render::RenderError& e) {
      raise("RenderError", py::make_tuple(e.what()));
    } catch (const engine::OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
}

}  // namespace wire::python
