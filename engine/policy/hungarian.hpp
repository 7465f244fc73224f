// Minimum-cost assignment (Kuhn-Munkres with potentials, O(n^2 m)).
#pragma once

#include <vector>

namespace wire::engine {

// cost is rows x cols (rows <= cols); returns the column given to each row.
std::vector<int> hungarian(const std::vector<std::vector<double>>& cost);

}  // namespace wire::engine
