// A loaded scenario as Python holds it: shared by every environment made
// from it (wire's Model is immutable and shared between threads).
#pragma once

#include "engine/sim/model.hpp"

namespace wire::python {

struct ModelHandle {
  engine::ModelPtr model;
};

}  // namespace wire::python
