// Potential-based reward shaping (Ng, Harada and Russell 1999): adding
// gamma phi(s') - phi(s) to every reward leaves the optimal policies as they
// are, and gives a sparse task (the warehouse pays on an incident's end) a
// signal at every step. The metrics stay the env's own.
#pragma once

#include <span>
#include <vector>

#include "learning/multi_env.hpp"

namespace wire::learning {

// Adds weight x (gamma phi(s') - phi(s)) to every agent's reward of the step
// in vb.out.reward. `phi` holds each environment's potential before the step
// and leaves with the one after it. s' is the final observation where an
// episode ended (a truncation is bootstrapped like any step); phi(s') is 0
// past a terminal state.
void shape_rewards(const MultiEnv& env, double weight, double gamma, const engine::VecBuffers& vb,
                   const std::vector<engine::StepInfo>& infos, std::vector<float>& phi);

}  // namespace wire::learning
