#include "mgd/integrate/mixed_control.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mgd {

namespace {
/// Convergence of the stress solve: |residual| <= kStressTolAbs + kStressTolRel * |sigma|max.
/// 1e-8 MPa is above the round-off of K0 * eps_machine for any realistic K0 (1e11 Pa * 1e-16).
constexpr double kStressTolAbs = 1e-2;   // Pa
constexpr double kStressTolRel = 1e-13;
constexpr int kMaxIterations = 60;
constexpr double kFdStep = 1e-8;         // relative perturbation of F components for the Jacobian

double voigt(const Mat3& s, int j) {
  const int f = kStressComponentF[static_cast<std::size_t>(j)];
  return s(f / 3, f % 3);
}
}  // namespace

MixedControlSolver::MixedControlSolver(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation)
    : model_(model), plan_(plan), rot_(rotation), lastIncrement_(plan.freeComponents().size(), 0.0) {}

StepStatus MixedControlSolver::step(const PointState& n, double t1, const ThermalStep& th, PointState& out,
                                    IntegratorStats& stats) {
  const auto& freeF = plan_.freeComponents();
  const auto& sIdx = plan_.controlledStress();
  const std::size_t m = freeF.size();
  const double dt = t1 - n.t;
  const Mat3 R1 = rot_.R(t1);
  const Mat3 Fbase_n = rot_.R(n.t).transpose() * n.F;
  const Mat3 Fpres = plan_.Fprescribed(t1);

  Eigen::VectorXd x(static_cast<Eigen::Index>(m)), target(static_cast<Eigen::Index>(m));
  for (std::size_t j = 0; j < m; ++j) {
    x[static_cast<Eigen::Index>(j)] = Fbase_n(freeF[j] / 3, freeF[j] % 3) + lastIncrement_[j];
    target[static_cast<Eigen::Index>(j)] = plan_.stressTarget(j, t1);
  }
  StepStatus last;
  auto residual = [&](const Eigen::VectorXd& xv, PointState& s, Eigen::VectorXd& r) {
    Mat3 Fb = Fpres;
    for (std::size_t j = 0; j < m; ++j) Fb(freeF[j] / 3, freeF[j] % 3) = xv[static_cast<Eigen::Index>(j)];
    last = model_.incrementalStep(n, R1 * Fb, dt, th, s);
    ++stats.rhsEvals;
    if (!last.ok()) return false;
    // The targets are met by the step's end state, p = p(J1, U1): the step's own pressure is the start's
    // U's (NairnMPM's lag), and a solve on it feeds the step's work back into the next step's pressure
    // with a gain gamma0 p J / K, above 1 at p = 5.5e5 MPa (physics-fuzz case 014: F22 oscillating
    // 1 +- 2e-4, growing, to J 0.44 -> 0.67 at every step count).
    const Mat3 sig = R1.transpose() * (s.s - model_.eos().pressure(s.J(), s.U) * Mat3::Identity()) * R1;
    r.resize(static_cast<Eigen::Index>(m));
    for (std::size_t j = 0; j < m; ++j) r[static_cast<Eigen::Index>(j)] = voigt(sig, sIdx[j]) - target[static_cast<Eigen::Index>(j)];
    return true;
  };
  auto tolerance = [&](const PointState& s) { return kStressTolAbs + kStressTolRel * s.sigma().cwiseAbs().maxCoeff(); };

  // Newton on the free components from x (r = residual(x), `out` its state), with a finite-difference
  // Jacobian and backtracking; true once the residual is within the tolerance.  False if it stalls
  // (`last` says why if the model failed).
  bool modelFailed = false;
  auto newton = [&](Eigen::VectorXd& xv, Eigen::VectorXd& r) {
    for (int it = 0; it < kMaxIterations; ++it) {
      if (r.cwiseAbs().maxCoeff() <= tolerance(out)) return true;
      Eigen::MatrixXd Jac(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
      PointState tmp;
      Eigen::VectorXd rp;
      for (std::size_t j = 0; j < m; ++j) {
        Eigen::VectorXd xp = xv;
        const double h = kFdStep * std::max(1.0, std::abs(xv[static_cast<Eigen::Index>(j)]));
        xp[static_cast<Eigen::Index>(j)] += h;
        if (!residual(xp, tmp, rp)) {
          modelFailed = true;
          return false;
        }
        Jac.col(static_cast<Eigen::Index>(j)) = (rp - r) / h;
      }
      ++stats.jacEvals;
      const Eigen::VectorXd dx = Jac.completeOrthogonalDecomposition().solve(-r);  // minimum norm if singular (G = 0)
      if (!dx.allFinite()) return false;
      // Backtracking: accept the first step that reduces the residual norm.
      double lambda = 1.0;
      bool accepted = false;
      for (int b = 0; b < 30; ++b, lambda *= 0.5) {
        Eigen::VectorXd xn = xv + lambda * dx;
        PointState sn;
        Eigen::VectorXd rn;
        if (residual(xn, sn, rn) && rn.norm() < r.norm()) {
          xv = xn;
          r = rn;
          out = sn;
          accepted = true;
          break;
        }
      }
      if (!accepted) return false;
    }
    return false;
  };
  auto converged = [&] {
    for (std::size_t j = 0; j < m; ++j)
      lastIncrement_[j] = x[static_cast<Eigen::Index>(j)] - Fbase_n(freeF[j] / 3, freeF[j] % 3);
    return StepStatus{};
  };

  const Eigen::VectorXd x0 = x;
  Eigen::VectorXd r;
  if (!residual(x, out, r)) return last;
  const Eigen::VectorXd r0 = r;
  if (newton(x, r)) return converged();
  if (modelFailed) return last;
  // A stalled solve is restarted from the elastic predictor.  On the yield surface of a perfectly plastic
  // material the finite-difference Jacobian is one-sided: the perturbations that load see no deviatoric
  // stiffness, those that unload see 2G.  Where the targets ask for elastic unloading (physics-fuzz case
  // 013: a stress-free hold after plastic compression, the deviator's target 1/700 of the yield stress
  // smaller per step) the first Newton step put the whole volume change into the loading components,
  // flowed plastically, and stalled on that branch with the deviator's part of the residual, 1.4e3 Pa, along
  // the flow direction (singular value 2.6e4 Pa against 5.8e11).  The elastic step from x0 unloads: the
  // isotropic small-strain tangent dsigma = K tr(eps) I + 2G dev(eps), K = -J dp/dJ (SPEC §3.1) not below
  // K0, on the free components' increments (a predictor: Newton corrects it).
  const double J = Fbase_n.determinant();
  const double K = std::max(-J * model_.eos().dPressure_dJ(J), model_.eos().K0());
  const double G = model_.spec().G;
  const Mat3 FbInv = Fbase_n.inverse();
  Eigen::MatrixXd C(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  for (std::size_t j = 0; j < m; ++j) {
    Mat3 dF = Mat3::Zero();
    dF(freeF[j] / 3, freeF[j] % 3) = 1.0;
    const Mat3 L = dF * FbInv;  // the strain increment of a unit change of the component
    const Mat3 eps = 0.5 * (L + L.transpose());
    const Mat3 dsig = K * eps.trace() * Mat3::Identity() + 2.0 * G * dev(eps);
    for (std::size_t i = 0; i < m; ++i) C(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = voigt(dsig, sIdx[i]);
  }
  const Eigen::VectorXd xe = x0 + C.completeOrthogonalDecomposition().solve(-r0);
  Eigen::VectorXd re;
  PointState se;
  if (xe.allFinite() && residual(xe, se, re)) {
    x = xe;
    r = re;
    out = se;
    if (newton(x, r)) return converged();
    if (modelFailed) return last;
  }  // (a predictor the model rejects, det F <= 0 for an absurd target, leaves the first solve's residual)
  ++stats.convFails;
  std::ostringstream o;
  o.precision(6);
  o << "mixed-control stress solve did not converge (";
  for (std::size_t j = 0; j < m; ++j)
    o << (j ? ", " : "") << kStressNames[static_cast<std::size_t>(sIdx[j])] << " residual " << r[static_cast<Eigen::Index>(j)] * 1e-6 << " MPa";
  o << "); the prescribed stresses may be unreachable with the prescribed F components";
  return {StepStatus::Code::StressSolveFailed, o.str()};
}

}  // namespace mgd
