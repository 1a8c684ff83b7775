// The constraint type of both integrator families (include/mgd/integrate/path_constraints.hpp): the one
// solve on problems with known solutions, the Rayleigh line's energy against the Rankine-Hugoniot energy
// jump, and the stress targets' residual in a rotating path frame.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "mgd/integrate/path_constraints.hpp"

namespace {

using Status = mgd::ConstraintSolveOutcome::Status;

/// g(x) from a callable; unit steps in the first iteration, 1e-7 after (as the rate solve).
template <class G>
struct Problem {
  G g;
  double bound = 1e-12;
  int evaluations = 0;
  bool evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& out) {
    ++evaluations;
    return g(x, out);
  }
  void accept() {}
  double tolerance() const { return bound; }
  double fdStep(int it, const Eigen::VectorXd&, std::size_t) const { return it == 0 ? 1.0 : 1e-7; }
};
template <class G>
Problem<G> problem(G g) {
  return Problem<G>{g};
}

TEST(SolveConstraints, NewtonWithLineSearchFindsTheRoot) {
  // g = (x0^2 + x1, x0 - x1^3) = (3, 0): x0 = x1^3 with x1^6 + x1 = 3, whose root (bisection below) is the
  // reference.
  auto p = problem([](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g.resize(2);
    g << x[0] * x[0] + x[1], x[0] - x[1] * x[1] * x[1];
    return true;
  });
  double lo = 0.0, hi = 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::pow(mid, 6) + mid < 3.0 ? lo : hi) = mid;
  }
  Eigen::VectorXd x(2), g(2), target(2);
  x << 2.0, 2.0;
  p.evaluate(x, g);
  target << 3.0, 0.0;
  const auto o = mgd::solveConstraints(p, x, g, target, {.maxIterations = 60, .testStart = true, .lineSearch = true});
  ASSERT_TRUE(o.converged());
  EXPECT_NEAR(x[1], lo, 1e-10);
  EXPECT_NEAR(x[0], lo * lo * lo, 1e-10);
  EXPECT_LE(o.r.lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST(SolveConstraints, RankDeficientAffineProblemGetsTheMinimumNormStep) {
  // Only x0 + x1 is determined (the rate solve with no shear stiffness): from 0 the minimum-norm solution
  // shares it equally, in one step of the exact (unit-step) Jacobian.
  auto p = problem([](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g.resize(2);
    g << x[0] + x[1], 2.0 * (x[0] + x[1]);
    return true;
  });
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2), g(2), target(2);
  p.evaluate(x, g);
  target << 2.0, 4.0;
  const auto o = mgd::solveConstraints(p, x, g, target, {.maxIterations = 4, .testStart = false, .lineSearch = false});
  EXPECT_TRUE(o.converged());
  EXPECT_NEAR(x[0], 1.0, 1e-14);
  EXPECT_NEAR(x[1], 1.0, 1e-14);
  EXPECT_EQ(o.jacobians, 1);
}

TEST(SolveConstraints, TestStartAndFailures) {
  auto linear = problem([](const Eigen::VectorXd& x, Eigen::VectorXd& g) {
    g = 3.0 * x;
    return true;
  });
  Eigen::VectorXd x = Eigen::VectorXd::Constant(1, 1.0), g = 3.0 * x, target = g;
  // Already on target: no Jacobian with testStart, one step (of zero) without.
  EXPECT_EQ(mgd::solveConstraints(linear, x, g, target, {.maxIterations = 4, .testStart = true}).jacobians, 0);
  EXPECT_EQ(mgd::solveConstraints(linear, x, g, target, {.maxIterations = 4, .testStart = false}).jacobians, 1);
  // A point that cannot be evaluated (the constitutive update fails) ends the solve.
  auto failing = problem([](const Eigen::VectorXd& xv, Eigen::VectorXd& gv) {
    gv = xv;
    return xv[0] < 1.5;
  });
  x << 1.0;
  g = x;
  target << 5.0;
  EXPECT_EQ(mgd::solveConstraints(failing, x, g, target, {.maxIterations = 4}).status, Status::EvaluationFailed);
  // A non-finite step (an infinite target: the Jacobian is finite) ends the solve.
  x << 1.0;
  g = 3.0 * x;
  target << std::numeric_limits<double>::infinity();
  EXPECT_EQ(mgd::solveConstraints(linear, x, g, target, {.maxIterations = 4}).status, Status::NonFiniteStep);
  EXPECT_EQ(x[0], 1.0);
  // No step that reduces the residual: not converged, x left at the best point.
  auto flat = problem([](const Eigen::VectorXd& xv, Eigen::VectorXd& gv) {
    gv = Eigen::VectorXd::Constant(1, std::abs(xv[0]) + 1.0);  // minimum 1 > target 0 at x = 0
    return true;
  });
  x << 0.0;
  target << 0.0;
  flat.evaluate(x, g);
  const auto o = mgd::solveConstraints(flat, x, g, target, {.maxIterations = 60, .lineSearch = true});
  EXPECT_EQ(o.status, Status::NotConverged);
  EXPECT_EQ(x[0], 0.0);
}

TEST(RayleighLine, EnergyIsTheRankineHugoniotJumpAndItsRateTheLine) {
  const double rho0 = 8930.0, J0 = 0.98, J1 = 0.8;
  const mgd::RayleighLine line{J0, J1, 1e9, 40e9};
  EXPECT_DOUBLE_EQ(line.sigma(J0), 1e9);
  EXPECT_DOUBLE_EQ(line.sigma(J1), 40e9);
  EXPECT_EQ(line.energyGain(J0, rho0), 0.0);
  // The energy condition of a jump: U1 - U0 = (sigma_L0 + sigma_L1)(J0 - J1) / (2 rho0).
  EXPECT_NEAR(line.energyGain(J1, rho0) / ((1e9 + 40e9) * (J0 - J1) / (2.0 * rho0)), 1.0, 1e-14);
  // U' = -sigma_R J'/rho0 = work + heat: the heat rate is the line's power less the work, and the
  // energy's derivative in J (central differences) is -sigma_R/rho0.
  const double J = 0.9, Jdot = -2e3, work = 1e7;
  EXPECT_NEAR((line.heatRate(J, Jdot, rho0, work) + work) / (line.sigma(J) * 2e3 / rho0), 1.0, 1e-14);
  const double h = 1e-6;
  EXPECT_NEAR((line.energyGain(J + h, rho0) - line.energyGain(J - h, rho0)) / (2.0 * h) / (-line.sigma(J) / rho0), 1.0,
              1e-8);
}

TEST(PathConstraints, ResidualInTheRotatingPathFrame) {
  mgd::Segment seg;
  seg.kind = mgd::SegmentKind::Hold;
  seg.duration = 1e-3;
  seg.stressTarget[1] = 2e8;   // syy -> 200 MPa
  seg.stressTarget[5] = -5e7;  // sxy -> -50 MPa
  const mgd::Mat3 I = mgd::Mat3::Identity();
  mgd::Mat3 sigma0 = mgd::Mat3::Zero();
  sigma0(1, 1) = 1e8;
  const mgd::SegmentPlan plan(seg, mgd::ThermalSpec{}, I, sigma0, 298.0, 0.0);
  const mgd::RigidRotation rot{1e3, 2};  // about z, 1 rad per ms
  const mgd::PathConstraints c(plan, rot);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.freeComponents()[0], 4);  // F22
  EXPECT_EQ(c.freeComponents()[1], 1);  // F12
  // Targets linear in time from the start stress; rates over the segment.
  EXPECT_DOUBLE_EQ(c.targets(0.5e-3)[0], 1.5e8);
  EXPECT_DOUBLE_EQ(c.targets(0.5e-3)[1], -2.5e7);
  EXPECT_DOUBLE_EQ(c.targetRates()[0], 1e8 / 1e-3);
  // A lab-frame stress that is diag(0, 150 MPa, 0) with sxy -25 MPa in the path frame at t meets the targets.
  const double t = 0.5e-3;
  mgd::Mat3 sPath = mgd::Mat3::Zero();
  sPath(1, 1) = 1.5e8;
  sPath(0, 1) = sPath(1, 0) = -2.5e7;
  const mgd::Mat3 R = rot.R(t);
  const mgd::Mat3 lab = R * sPath * R.transpose();
  EXPECT_LE(c.residual(c.pathFrame(lab, t), t).lpNorm<Eigen::Infinity>(), 1e-7);
  // The free components of a path-frame F, and back.
  mgd::Mat3 F = I;
  F(1, 1) = 1.01;
  F(0, 1) = 0.02;
  const Eigen::VectorXd x = c.freeOf(F);
  EXPECT_EQ(x[0], 1.01);
  EXPECT_EQ(x[1], 0.02);
  mgd::Mat3 G = I;
  c.setFree(G, x);
  EXPECT_EQ(G, F);
  EXPECT_NE(c.failureMessage(Eigen::Vector2d(1e6, -2e6)).find("syy residual 1 MPa, sxy residual -2 MPa"), std::string::npos);
}

}  // namespace
