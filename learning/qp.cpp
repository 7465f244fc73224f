#include "learning/qp.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace wire::learning {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The active set: J = L^-T Q and R (upper triangular) with J2 spanning the
// null space of the active constraints' normals (in H's metric).
struct ActiveSet {
  int n, q = 0;
  Eigen::MatrixXd J, R;
  explicit ActiveSet(int n_) : n(n_), J(n_, n_), R(Eigen::MatrixXd::Zero(n_, n_)) {}

  // d = J' normal, split as [d1 (active part), d2].
  Eigen::VectorXd d_of(const Eigen::VectorXd& normal) const { return J.transpose() * normal; }
  // Primal step direction z = J2 d2 and dual direction r = R^-1 d1.
  Eigen::VectorXd z_of(const Eigen::VectorXd& d) const { return J.rightCols(n - q) * d.tail(n - q); }
  Eigen::VectorXd r_of(const Eigen::VectorXd& d) const {
    return R.topLeftCorner(q, q).triangularView<Eigen::Upper>().solve(d.head(q));
  }

  // Appends a constraint with d = J' normal; false when it depends on the active ones.
  bool add(Eigen::VectorXd d) {
    for (int j = n - 1; j > q; --j) {
      // A rotation of (d[j-1], d[j]) onto (h, 0), applied to J's columns too.
      double c = d[j - 1], s = d[j];
      const double h = std::hypot(c, s);
      if (h == 0) continue;
      d[j] = 0;
      s /= h, c /= h;
      if (c < 0) {
        c = -c, s = -s;
        d[j - 1] = -h;
      } else {
        d[j - 1] = h;
      }
      const double xny = s / (1 + c);
      for (int k = 0; k < n; ++k) {
        const double t1 = J(k, j - 1), t2 = J(k, j);
        J(k, j - 1) = t1 * c + t2 * s;
        J(k, j) = xny * (t1 + J(k, j - 1)) - t2;
      }
    }
    ++q;
    R.col(q - 1).head(q) = d.head(q);
    return std::abs(d[q - 1]) > 1e-12 * std::max(1.0, d.head(q).norm());
  }

  // Removes the l-th active constraint and restores R's triangular form.
  void drop(int l) {
    for (int j = l; j < q - 1; ++j) R.col(j) = R.col(j + 1);
    R.col(q - 1).setZero();
    --q;
    for (int j = l; j < q; ++j) {
      double c = R(j, j), s = R(j + 1, j);
      const double h = std::hypot(c, s);
      if (h == 0) continue;
      c /= h, s /= h;
      R(j + 1, j) = 0;
      if (c < 0) {
        R(j, j) = -h;
        c = -c, s = -s;
      } else {
        R(j, j) = h;
      }
      const double xny = s / (1 + c);
      for (int k = j + 1; k < q; ++k) {
        const double t1 = R(j, k), t2 = R(j + 1, k);
        R(j, k) = t1 * c + t2 * s;
        R(j + 1, k) = xny * (t1 + R(j, k)) - t2;
      }
      for (int k = 0; k < n; ++k) {
        const double t1 = J(k, j), t2 = J(k, j + 1);
        J(k, j) = t1 * c + t2 * s;
        J(k, j + 1) = xny * (J(k, j) + t1) - t2;
      }
    }
  }
};

}  // namespace

QpResult solve_qp(const QpProblem& p) {
  const int n = int(p.f.size());
  const int me = int(p.Aeq.rows()), mi = int(p.Ain.rows());
  if (p.H.rows() != n || p.H.cols() != n || (me && p.Aeq.cols() != n) || p.beq.size() != me ||
      (mi && p.Ain.cols() != n) || p.bin.size() != mi)
    throw std::invalid_argument("solve_qp: sizes of H, f, Aeq, beq, Ain, bin do not match");
  const Eigen::LLT<Eigen::MatrixXd> llt(p.H);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("solve_qp: H is not positive definite");
  QpResult res;
  // Unconstrained minimum; J = L^-T.
  ActiveSet as(n);
  as.J = llt.matrixU().solve(Eigen::MatrixXd::Identity(n, n));
  res.x = -llt.solve(p.f);
  std::vector<int> active;  // constraint per active column: equality k as k, inequality k as me + k
  Eigen::VectorXd u(0);     // multipliers of the active constraints
  // Inequalities as GI's n'x >= b: -Ain x >= -bin.
  auto normal = [&](int c) -> Eigen::VectorXd {
    return c < me ? Eigen::VectorXd(p.Aeq.row(c).transpose()) : Eigen::VectorXd(-p.Ain.row(c - me).transpose());
  };
  auto rhs = [&](int c) { return c < me ? p.beq[c] : -p.bin[c - me]; };
  const double scale = 1.0 + p.f.lpNorm<Eigen::Infinity>() + (me ? p.beq.lpNorm<Eigen::Infinity>() : 0.0) +
                       (mi ? p.bin.lpNorm<Eigen::Infinity>() : 0.0);
  const double tol = 1e-12 * scale;

  // Equalities: full steps onto each in turn (never dropped).
  for (int c = 0; c < me; ++c) {
    const Eigen::VectorXd np = normal(c), d = as.d_of(np), z = as.z_of(d), r = as.r_of(d);
    const double zn = z.dot(np);
    const double t = std::abs(zn) > tol ? (rhs(c) - np.dot(res.x)) / zn : 0.0;
    res.x += t * z;
    u.conservativeResize(as.q + 1);
    u.head(as.q) -= t * r;
    u[as.q] = t;
    if (!as.add(d)) {
      // A dependent equality: consistent ones add nothing, others are infeasible.
      as.drop(as.q - 1);
      u.conservativeResize(as.q);
      if (std::abs(np.dot(res.x) - rhs(c)) > 1e-9 * scale) return res;
      continue;
    }
    active.push_back(c);
    ++res.iterations;
  }
  const int n_eq = as.q;

  std::vector<char> is_active(me + mi, 0);
  for (int c : active) is_active[c] = 1;
  for (;;) {
    // The most violated inequality.
    int best = -1;
    double worst = -1e-9 * scale;
    for (int k = 0; k < mi; ++k) {
      const int c = me + k;
      if (is_active[c]) continue;
      const double s = normal(c).dot(res.x) - rhs(c);
      if (s < worst) worst = s, best = c;
    }
    if (best < 0) break;
    const Eigen::VectorXd np = normal(best);
    Eigen::VectorXd up(as.q + 1);
    up.head(as.q) = u;
    up[as.q] = 0;
    for (;;) {
      if (++res.iterations > 50 * (n + me + mi) + 100) return res;  // cycling: give up as infeasible
      const Eigen::VectorXd d = as.d_of(np), z = as.z_of(d), r = as.r_of(d);
      // Partial step: the first active inequality whose multiplier reaches 0.
      double t1 = kInf;
      int l = -1;
      for (int k = n_eq; k < as.q; ++k)
        if (r[k] > tol && up[k] / r[k] < t1) t1 = up[k] / r[k], l = k;
      const double zn = z.dot(np);
      const double t2 = z.squaredNorm() > tol * tol ? -(np.dot(res.x) - rhs(best)) / zn : kInf;
      const double t = std::min(t1, t2);
      if (t == kInf) return res;  // no step restores feasibility: infeasible
      if (t2 < kInf) res.x += t * z;
      up.head(as.q) -= t * r;
      up[as.q] += t;
      if (t2 <= t1) {
        // Full step: the constraint is satisfied and joins the active set.
        if (!as.add(d)) return res;
        active.push_back(best);
        is_active[best] = 1;
        u = up;
        break;
      }
      // Partial step: constraint l leaves.
      is_active[active[l]] = 0;
      active.erase(active.begin() + l);
      as.drop(l);
      Eigen::VectorXd shorter(up.size() - 1);
      shorter << up.head(l), up.tail(up.size() - l - 1);
      up = shorter;
    }
  }
  res.feasible = true;
  res.objective = 0.5 * res.x.dot(p.H * res.x) + p.f.dot(res.x);
  return res;
}

}  // namespace wire::learning
