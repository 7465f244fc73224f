// Safe-MADDPG's safety layer (Sheebaelhamd et al. 2021, after Dalal et al.
// 2018): the joint relaxed action nearest the actors' one that keeps every
// agent's linearised costs within their limits,
//
//   min  sum_i 1/2 |u_i - mu_i|^2 + rho sum_ik e_ik
//   s.t. c_ik + g_ik' u <= C_k + e_ik,  e_ik >= 0,
//        u_i on the simplex of agent i's allowed actions,
//
// with g_ik (a cost model's output) over the joint action u, so agents'
// constraints couple as in Sheebaelhamd's code; a g_ik zero outside agent
// i's own actions is the uncoupled case. Soft (slack e, rho large) or hard
// (no slack: an infeasible step keeps mu and is counted). No LibTorch here.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace wire::learning {

struct SafetyProblem {
  int agents = 0, actions = 0, kinds = 0;
  std::span<const float> mu;       // agents x actions, each row on its simplex
  std::span<const uint8_t> mask;   // agents x actions, 1 = allowed
  std::span<const float> cost;     // agents x kinds: c_ik now
  std::span<const float> g;        // (agents x kinds) x (agents x actions)
  std::span<const double> limits;  // kinds: C_k
};

struct SafetyResult {
  std::vector<float> u;     // agents x actions
  bool intervened = false;  // |u - mu| > 1e-3
  bool infeasible = false;  // hard: no action meets the limits; soft: some slack > 1e-6
  double slack = 0;         // largest e_ik (soft)
};

// rho > 0: soft; rho == 0: hard.
SafetyResult safe_action(const SafetyProblem& p, double rho);

}  // namespace wire::learning
