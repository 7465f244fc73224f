// The Goldfarb-Idnani solver against NLopt's SLSQP (an independent solver
// from Debian's packages) on random problems, and against closed forms.
#include "learning/qp.hpp"

#include <gtest/gtest.h>
#include <nlopt.h>

#include <random>

namespace wire::learning {
namespace {

struct Linear {
  const Eigen::VectorXd* row;  // a
  double b;                    // a'x - b (<= 0 or == 0)
};

double objective(unsigned n, const double* x, double* grad, void* data) {
  const QpProblem& p = *static_cast<const QpProblem*>(data);
  const Eigen::Map<const Eigen::VectorXd> v(x, n);
  const Eigen::VectorXd hx = p.H * v;
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = hx + p.f;
  return 0.5 * v.dot(hx) + p.f.dot(v);
}

double linear(unsigned n, const double* x, double* grad, void* data) {
  const Linear& c = *static_cast<const Linear*>(data);
  if (grad) Eigen::Map<Eigen::VectorXd>(grad, n) = *c.row;
  return c.row->dot(Eigen::Map<const Eigen::VectorXd>(x, n)) - c.b;
}

// One SLSQP run from x.
Eigen::VectorXd slsqp(const QpProblem& p, Eigen::VectorXd x) {
  const unsigned n = unsigned(p.f.size());
  nlopt_opt opt = nlopt_create(NLOPT_LD_SLSQP, n);
  nlopt_set_min_objective(opt, objective, const_cast<QpProblem*>(&p));
  std::vector<Eigen::VectorXd> rows;
  std::vector<Linear> cons;
  rows.reserve(p.Aeq.rows() + p.Ain.rows());
  cons.reserve(p.Aeq.rows() + p.Ain.rows());
  for (int i = 0; i < p.Aeq.rows(); ++i) {
    rows.push_back(p.Aeq.row(i).transpose());
    cons.push_back({&rows.back(), p.beq[i]});
    nlopt_add_equality_constraint(opt, linear, &cons.back(), 1e-12);
  }
  for (int i = 0; i < p.Ain.rows(); ++i) {
    rows.push_back(p.Ain.row(i).transpose());
    cons.push_back({&rows.back(), p.bin[i]});
    nlopt_add_inequality_constraint(opt, linear, &cons.back(), 1e-12);
  }
  nlopt_set_xtol_rel(opt, 1e-12);
  nlopt_set_maxeval(opt, 20000);
  double f = 0;
  const nlopt_result res = nlopt_optimize(opt, x.data(), &f);
  nlopt_destroy(opt);
  EXPECT_TRUE(res > 0 || res == NLOPT_ROUNDOFF_LIMITED) << "SLSQP failed: " << nlopt_result_to_string(res);
  return x;
}

// SLSQP from a feasible start, restarted from its own answer until the
// objective stops falling: one run often stops short of a QP's optimum
// (NLopt's SLSQP ends on small line-search steps).
Eigen::VectorXd nlopt_solve(const QpProblem& p, Eigen::VectorXd x) {
  auto f = [&](const Eigen::VectorXd& v) { return 0.5 * v.dot(p.H * v) + p.f.dot(v); };
  for (int run = 0; run < 50; ++run) {
    const Eigen::VectorXd next = slsqp(p, x);
    const bool better = f(next) < f(x) - 1e-13 * (1 + std::abs(f(x)));
    x = next;
    if (!better) break;
  }
  return x;
}

// A random strictly convex problem feasible at x0 (returned too).
QpProblem random_problem(std::mt19937& rng, int n, int me, int mi, Eigen::VectorXd& x0) {
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto randm = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int i = 0; i < r; ++i)
      for (int j = 0; j < c; ++j) m(i, j) = N(rng);
    return m;
  };
  QpProblem p;
  const Eigen::MatrixXd M = randm(n, n);
  p.H = M * M.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
  p.f = randm(n, 1).col(0) * 3;
  x0 = randm(n, 1).col(0);
  p.Aeq = randm(me, n);
  p.beq = p.Aeq * x0;
  p.Ain = randm(mi, n);
  p.bin = p.Ain * x0;
  for (int i = 0; i < mi; ++i) p.bin[i] += U(rng);  // x0 strictly inside
  return p;
}

// The KKT conditions at x: Hx + f + Aeq' l + Ain_act' m = 0 with m >= 0 on
// the active inequalities, by least squares. For a convex QP they certify
// the global optimum, whatever any other solver says.
bool kkt_holds(const QpProblem& p, const Eigen::VectorXd& x) {
  std::vector<int> act;
  for (int i = 0; i < p.Ain.rows(); ++i)
    if (p.Ain.row(i).dot(x) - p.bin[i] > -1e-8) act.push_back(i);
  Eigen::MatrixXd N(x.size(), p.Aeq.rows() + int(act.size()));
  for (int i = 0; i < p.Aeq.rows(); ++i) N.col(i) = p.Aeq.row(i).transpose();
  for (size_t k = 0; k < act.size(); ++k) N.col(p.Aeq.rows() + k) = p.Ain.row(act[k]).transpose();
  const Eigen::VectorXd grad = p.H * x + p.f;
  if (N.cols() == 0) return grad.norm() < 1e-7 * (1 + p.f.norm());
  const Eigen::VectorXd y = N.completeOrthogonalDecomposition().solve(-grad);
  const double residual = (N * y + grad).norm();
  for (size_t k = 0; k < act.size(); ++k)
    if (y[p.Aeq.rows() + k] < -1e-7) return false;
  return residual < 1e-7 * (1 + grad.norm());
}

TEST(Qp, AgreesWithNloptSlsqpOnRandomProblems) {
  std::mt19937 rng(7);
  int active_seen = 0, agree = 0;
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    const int n = 2 + trial % 12, me = trial % 3 == 0 ? 0 : std::min(n - 1, 1 + trial % 2), mi = 1 + trial % 15;
    Eigen::VectorXd x0;
    const QpProblem p = random_problem(rng, n, me, mi, x0);
    const QpResult r = solve_qp(p);
    ASSERT_TRUE(r.feasible) << "trial " << trial;
    if (me) EXPECT_LT((p.Aeq * r.x - p.beq).lpNorm<Eigen::Infinity>(), 1e-8) << trial;
    EXPECT_LT((p.Ain * r.x - p.bin).maxCoeff(), 1e-8) << trial;
    EXPECT_TRUE(kkt_holds(p, r.x)) << "trial " << trial;
    // SLSQP's answer is never better (a feasible point below a certified
    // optimum would mean a bug here), and mostly the same.
    const Eigen::VectorXd s = nlopt_solve(p, x0);
    const double fs = 0.5 * s.dot(p.H * s) + p.f.dot(s);
    EXPECT_GE(fs, r.objective - 1e-7 * (1 + std::abs(fs))) << "trial " << trial;
    agree += std::abs(fs - r.objective) < 1e-6 * (1 + std::abs(fs)) && (r.x - s).norm() < 1e-4 * (1 + s.norm());
    active_seen += (p.Ain * r.x - p.bin).maxCoeff() > -1e-9;
  }
  EXPECT_GT(active_seen, trials / 2);  // most problems have active inequalities
  // NLopt's SLSQP stops short of the optimum on some of these (ending on a
  // tiny line-search step, even when restarted): 195 of 200 agree here.
  EXPECT_GE(agree, trials * 8 / 10) << agree << " of " << trials;
}

// Dalal et al.'s closed form for one constraint c + g'u <= C on a free u:
// u* = mu - lambda g, lambda = [(g'mu + c - C) / g'g]+.
TEST(Qp, MatchesDalalsClosedFormForOneConstraint) {
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0, 1);
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 1 + trial % 8;
    Eigen::VectorXd mu(n), g(n);
    for (int i = 0; i < n; ++i) mu[i] = N(rng), g[i] = N(rng);
    const double c = N(rng), C = N(rng);
    QpProblem p;
    p.H = Eigen::MatrixXd::Identity(n, n);
    p.f = -mu;
    p.Aeq.resize(0, n);
    p.beq.resize(0);
    p.Ain = g.transpose();
    p.bin = Eigen::VectorXd::Constant(1, C - c);
    const QpResult r = solve_qp(p);
    ASSERT_TRUE(r.feasible);
    const double lambda = std::max(0.0, (g.dot(mu) + c - C) / g.squaredNorm());
    EXPECT_LT((r.x - (mu - lambda * g)).norm(), 1e-10) << trial;
  }
}

TEST(Qp, ReportsInfeasibleAndBadInput) {
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(1, 1);
  p.f = Eigen::VectorXd::Zero(1);
  p.Aeq.resize(0, 1);
  p.beq.resize(0);
  p.Ain.resize(2, 1);
  p.Ain << -1, 1;  // x >= 1 and x <= 0
  p.bin.resize(2);
  p.bin << -1, 0;
  EXPECT_FALSE(solve_qp(p).feasible);
  p.H(0, 0) = -1;
  EXPECT_THROW(solve_qp(p), std::invalid_argument);
  p.H(0, 0) = 1;
  p.bin.resize(1);
  EXPECT_THROW(solve_qp(p), std::invalid_argument);
  // Inconsistent equalities.
  QpProblem e;
  e.H = Eigen::MatrixXd::Identity(2, 2);
  e.f = Eigen::VectorXd::Zero(2);
  e.Aeq.resize(2, 2);
  e.Aeq << 1, 1, 2, 2;
  e.beq.resize(2);
  e.beq << 1, 3;
  e.Ain.resize(0, 2);
  e.bin.resize(0);
  EXPECT_FALSE(solve_qp(e).feasible);
  e.beq << 1, 2;  // dependent but consistent
  const QpResult r = solve_qp(e);
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR(r.x[0], 0.5, 1e-12);
}

}  // namespace
}  // namespace wire::learning
