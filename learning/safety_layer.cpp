#include "learning/safety_layer.hpp"

#include <cmath>
#include <stdexcept>

#include "learning/qp.hpp"

namespace wire::learning {

SafetyResult safe_action(const SafetyProblem& p, double rho) {
  const int N = p.agents, A = p.actions, K = p.kinds, NA = N * A;
  if (p.mu.size() != size_t(NA) || p.mask.size() != size_t(NA) || p.cost.size() != size_t(N * K) ||
      p.g.size() != size_t(N * K * NA) || p.limits.size() != size_t(K))
    throw std::invalid_argument("safe_action: buffer sizes do not match agents, actions and kinds");
  // Variables: the allowed actions' probabilities, then one slack per (i, k) when soft.
  std::vector<int> var_of(NA, -1), action_of;
  for (int a = 0; a < NA; ++a)
    if (p.mask[a]) var_of[a] = int(action_of.size()), action_of.push_back(a);
  const int nu = int(action_of.size()), ne = rho > 0 ? N * K : 0, n = nu + ne;
  QpProblem q;
  q.H = Eigen::MatrixXd::Identity(n, n);
  q.f = Eigen::VectorXd::Zero(n);
  for (int v = 0; v < nu; ++v) q.f[v] = -p.mu[action_of[v]];
  // Slacks enter linearly (rho e); a tiny curvature keeps H positive definite,
  // as Sheebaelhamd's code does (1e-6).
  for (int v = nu; v < n; ++v) q.H(v, v) = 1e-6, q.f[v] = rho;
  // Each agent's probabilities sum to 1.
  q.Aeq = Eigen::MatrixXd::Zero(N, n);
  q.beq = Eigen::VectorXd::Ones(N);
  for (int v = 0; v < nu; ++v) q.Aeq(action_of[v] / A, v) = 1;
  // Costs, then u >= 0, then e >= 0.
  q.Ain = Eigen::MatrixXd::Zero(N * K + nu + ne, n);
  q.bin = Eigen::VectorXd::Zero(N * K + nu + ne);
  for (int ik = 0; ik < N * K; ++ik) {
    for (int v = 0; v < nu; ++v) q.Ain(ik, v) = p.g[size_t(ik) * NA + action_of[v]];
    if (ne) q.Ain(ik, nu + ik) = -1;
    q.bin[ik] = p.limits[ik % K] - p.cost[ik];
  }
  for (int v = 0; v < nu + ne; ++v) q.Ain(N * K + v, v) = -1;
  for (int i = 0; i < N; ++i) {
    bool any = false;
    for (int a = 0; a < A; ++a) any = any || p.mask[i * A + a];
    if (!any) throw std::invalid_argument("safe_action: agent " + std::to_string(i) + " has no allowed action");
  }
  const QpResult r = solve_qp(q);
  SafetyResult out;
  out.u.assign(p.mu.begin(), p.mu.end());
  if (!r.feasible) {
    out.infeasible = true;
    return out;
  }
  double diff = 0;
  for (int a = 0; a < NA; ++a) {
    const float v = var_of[a] < 0 ? 0.0f : float(std::max(0.0, r.x[var_of[a]]));
    diff += (v - p.mu[a]) * (v - p.mu[a]);
    out.u[a] = v;
  }
  for (int v = nu; v < n; ++v) out.slack = std::max(out.slack, r.x[v]);
  out.intervened = std::sqrt(diff) > 1e-3;
  out.infeasible = out.slack > 1e-6;
  return out;
}

}  // namespace wire::learning
