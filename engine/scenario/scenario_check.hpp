// Geometric checks that need no raster: everything on the floor, nothing
// overlapping. Reachability is checked where G' is derived.
#pragma once

#include "engine/scenario/scenario.hpp"

namespace wire::engine {

// Throws InputError at the offending entry.
void check_scenario_geometry(const Scenario& s);

}  // namespace wire::engine
