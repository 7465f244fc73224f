// A dense strictly convex QP solver: Goldfarb and Idnani's dual active-set
// method (1983), the algorithm of quadprog, which Safe-MADDPG's code used.
//
//   min 1/2 x'Hx + f'x   s.t.   Aeq x = beq,   Ain x <= bin
//
// H must be symmetric positive definite. Starting from the unconstrained
// minimum it adds the most violated constraint at a time, dropping active
// ones whose multipliers would turn negative; each active set is kept as a
// QR-like factorisation updated by Givens rotations. Problems of the safety
// layer's size (tens of variables) take microseconds. Eigen types stay in
// this header's users (learning/*.cpp and tests), never in public headers.
#pragma once

#include <Eigen/Dense>

namespace wire::learning {

struct QpProblem {
  Eigen::MatrixXd H;
  Eigen::VectorXd f;
  Eigen::MatrixXd Aeq;  // rows are constraints (0 rows: none)
  Eigen::VectorXd beq;
  Eigen::MatrixXd Ain;
  Eigen::VectorXd bin;
};

struct QpResult {
  bool feasible = false;  // false: the constraints admit no point (x is the last iterate)
  Eigen::VectorXd x;
  double objective = 0;
  int iterations = 0;     // constraints added or dropped
};

// Throws std::invalid_argument for mismatched sizes or an H that is not
// positive definite.
QpResult solve_qp(const QpProblem& p);

}  // namespace wire::learning
