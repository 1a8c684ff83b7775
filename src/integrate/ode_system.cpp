#include "mgd/integrate/ode_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace mgd {

namespace {

/// A state is on the yield surface when seq >= sigma_y (1 - kSurfaceTol): event location puts it
/// there to far better than this.
constexpr double kSurfaceTol = 1e-8;
/// Relaxation time of the stress-control drift correction, as a fraction of the segment duration.
constexpr double kControlRelaxation = 1e-2;
/// The continuous integrators treat Johnson-Cook melt as reached when the thermal factor
/// Theta = 1 - T*^m falls to this value: the viscoplastic flow is infinitely stiff as Theta -> 0 and
/// the deviator left (Theta sigma_y0, < 1 MPa for copper) is dropped.  `incremental` melts at T* = 1.
constexpr double kMeltTheta = 1e-3;
/// The compression-limit event fires at this fraction of eta_max.
constexpr double kEtaLimitFraction = 1.0 - 1e-6;

Mat3 fromVoigt(const double* v) {
  Mat3 m;
  m << v[0], v[5], v[4], v[5], v[1], v[3], v[4], v[3], v[2];
  return m;
}
void toVoigt(const Mat3& m, double* v) {
  v[0] = m(0, 0);
  v[1] = m(1, 1);
  v[2] = m(2, 2);
  v[3] = m(1, 2);
  v[4] = m(0, 2);
  v[5] = m(0, 1);
}
double voigtOf(const Mat3& s, int j) {
  const int f = kStressComponentF[static_cast<std::size_t>(j)];
  return s(f / 3, f % 3);
}

template <class Law>
double lawXiExponent(const Law& l) {
  if constexpr (requires { l.xiExponent(); }) return l.xiExponent();
  return 0.0;
}
template <class Law>
double lawXiSlope(const Law& l, const FlowArgs& a) {
  if constexpr (requires { l.dFlowStress_dXi(a); }) return l.dFlowStress_dXi(a);
  return 0.0;
}
template <class Law>
double lawRateForStress(const Law& l, double seq, const FlowArgs& a) {
  if constexpr (requires { l.rateForStress(seq, a); }) return l.rateForStress(seq, a);
  return 0.0;
}

}  // namespace

std::string_view plasticModeName(PlasticMode m) {
  switch (m) {
    case PlasticMode::Elastic: return "elastic";
    case PlasticMode::RateIndependent: return "rate-independent plastic";
    case PlasticMode::Viscoplastic: return "viscoplastic";
    case PlasticMode::Melted: return "melted";
  }
  return "?";
}

OdeSystem::OdeSystem(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation)
    : model_(model), plan_(plan), rot_(rotation), etaMax_(model.eos().etaMax()) {
  const HardeningLaw& law = model.hardening();
  xiN_ = std::visit([](const auto& l) { return lawXiExponent(l); }, law);
  rateDependent_ = isRateDependent(law);
  if (const auto* jc = std::get_if<JohnsonCookHardening>(&law)) {
    ep0_ = jc->ep0;
    meltT_ = jc->Tref + (jc->Tm - jc->Tref) * std::pow(1.0 - kMeltTheta, 1.0 / jc->m);
  }
}

double OdeSystem::alphaOf(const double* y) const {
  if (usesXi()) return std::pow(std::max(y[kA], 0.0), 1.0 / xiN_);
  return y[kA];
}

void OdeSystem::pack(const PointState& s, double t, double* y) const {
  toVoigt(s.s, y + kS);
  y[kU] = s.U;
  y[kT] = s.T;
  y[kA] = usesXi() ? std::pow(s.alpha, xiN_) : s.alpha;
  y[kPhi] = s.phi;
  y[kQ] = s.q;
  toVoigt(s.plasticStrain, y + kEp);
  const Mat3 Fb = rot_.R(t).transpose() * s.F;
  const auto& freeF = plan_.freeComponents();
  for (std::size_t j = 0; j < freeF.size(); ++j) y[kFree + static_cast<int>(j)] = Fb(freeF[j] / 3, freeF[j] % 3);
}

PointState OdeSystem::unpack(const double* y, double t) const {
  PointState s;
  s.t = t;
  const Kinematics k = kinematics(t, y, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(plan_.freeComponents().size())));
  s.F = k.F;
  s.s = fromVoigt(y + kS);
  s.U = y[kU];
  s.T = y[kT];
  s.p = model_.eos().pressure(k.J, s.U);
  s.alpha = alphaOf(y);
  s.phi = y[kPhi];
  s.q = y[kQ];
  s.plasticStrain = fromVoigt(y + kEp);
  return s;
}

OdeSystem::Kinematics OdeSystem::kinematics(double t, const double* y, const Eigen::VectorXd& v) const {
  Mat3 Fb = plan_.Fprescribed(t);
  Mat3 Fbd = plan_.FdotPrescribed(t);
  const auto& freeF = plan_.freeComponents();
  for (std::size_t j = 0; j < freeF.size(); ++j) {
    Fb(freeF[j] / 3, freeF[j] % 3) = y[kFree + static_cast<int>(j)];
    Fbd(freeF[j] / 3, freeF[j] % 3) = v[static_cast<Eigen::Index>(j)];
  }
  Kinematics k;
  const Mat3 R = rot_.R(t);
  k.F = R * Fb;
  const Mat3 Fd = rot_.Rdot(t) * Fb + R * Fbd;
  const Mat3 L = Fd * k.F.inverse();
  k.D = sym(L);
  k.W = skew(L);
  k.J = k.F.determinant();
  k.Jdot = k.J * k.D.trace();
  return k;
}

double OdeSystem::consistencyRate(double t, const double* y, const Kinematics& k, double& xiRate) const {
  // seq' = 3G (s:D')/seq - 3G alphaDot (elastic predictor less plastic flow) = sigma_y' =
  // H alphaDot + dsigma_y/dT (T0' + Ta' alphaDot)  ->  alphaDot = (3G s:D'/seq - sT T0')/(3G + H + sT Ta').
  const MaterialSpec& m = model_.spec();
  const double G = m.G, rho0 = model_.eos().rho0, Cv = m.Cv, gamma0 = model_.eos().gamma0;
  const Mat3 s = fromVoigt(y + kS);
  const double seq = vonMises(s);
  xiRate = 0.0;
  if (!(seq > 0.0)) return 0.0;
  const double U = y[kU], T = y[kT];
  const double alpha = alphaOf(y);
  const double p = model_.eos().pressure(k.J, U);
  const FlowArgs fa{alpha, 0.0, T, p, k.J};
  const FlowSlopes d = flowSlopes(model_.hardening(), fa);
  const double sD = ddot(s, k.D);
  // Temperature rate without and per unit of plastic flow.
  double T0dot = -gamma0 * T * k.Jdot, Tadot = 0.0;
  const double dissipationPerRate =
      m.taylorQuinney ? *m.taylorQuinney * (k.J / rho0) * seq
                      : (k.J / rho0) * flowStress(model_.hardening(), FlowArgs{0.0, 0.0, T, p, k.J});
  const ThermalMode tm = plan_.effectiveThermalMode();
  if (hasRayleigh_) {
    const double work = (k.J / rho0) * (sD - p * k.D.trace());
    const double UdotR = rayleigh_.sigma(k.J) * (-k.Jdot) / rho0;
    T0dot += (UdotR - work) / Cv;
    Tadot = dissipationPerRate / Cv;
  } else if (tm == ThermalMode::Adiabatic || tm == ThermalMode::PrescribedHeating) {
    if (tm == ThermalMode::PrescribedHeating) T0dot += plan_.heatRate() / Cv;
    Tadot = dissipationPerRate / Cv;
  } else if (tm == ThermalMode::Isothermal) {
    T0dot = 0.0;
  } else {
    T0dot = plan_.temperatureRate(t);
  }
  const double numer = 3.0 * G * sD / seq - d.dT * T0dot;
  const double lin = 3.0 * G + d.dT * Tadot;
  if (usesXi()) {
    // xi = alpha^n: H = H_xi n alpha^(n-1), so xi' = numer / (lin alpha^(1-n)/n + H_xi), finite at alpha = 0.
    const double w = std::pow(alpha, 1.0 - xiN_) / xiN_;
    const double Hxi = std::visit([&](const auto& l) { return lawXiSlope(l, fa); }, model_.hardening());
    xiRate = numer / (lin * w + Hxi);
    return xiRate * w;
  }
  return numer / (lin + d.dAlpha);
}

void OdeSystem::rates(double t, const double* y, const Kinematics& k, Rates& r) const {
  const MaterialSpec& m = model_.spec();
  const MieGruneisen& eos = model_.eos();
  const double G = m.G, rho0 = eos.rho0, Cv = m.Cv, gamma0 = eos.gamma0;
  const Mat3 s = fromVoigt(y + kS);
  const double U = y[kU], T = y[kT];
  const double alpha = alphaOf(y);
  const double p = eos.pressure(k.J, U);
  const double seq = vonMises(s);
  const Mat3 Dd = dev(k.D);

  double adot = 0.0, xiDot = 0.0;
  if (!rateless_) {
    switch (mode_) {
      case PlasticMode::Elastic: break;
      case PlasticMode::RateIndependent: {
        adot = consistencyRate(t, y, k, xiDot);
        const double cap = rateDependent_ ? ep0_ : std::numeric_limits<double>::infinity();
        if ((usesXi() ? xiDot : adot) <= 0.0) adot = xiDot = 0.0;
        else if (adot > cap) {
          xiDot *= cap / adot;
          adot = cap;
        }
        break;
      }
      case PlasticMode::Viscoplastic:
        adot = std::visit([&](const auto& l) { return lawRateForStress(l, seq, FlowArgs{alpha, 0.0, T, p, k.J}); },
                          model_.hardening());
        break;
      case PlasticMode::Melted: adot = std::sqrt(2.0 / 3.0 * ddot(Dd, Dd)); break;
    }
  }
  Mat3 Dp = Mat3::Zero();
  if (mode_ == PlasticMode::Melted) Dp = Dd;
  else if (adot > 0.0 && seq > 0.0) Dp = 1.5 * adot * s / seq;
  r.sdot = mode_ == PlasticMode::Melted ? Mat3(Mat3::Zero()) : Mat3(2.0 * G * (Dd - Dp) + k.W * s - s * k.W);
  r.epdot = Dp + k.W * fromVoigt(y + kEp) - fromVoigt(y + kEp) * k.W;
  r.adot = usesXi() ? xiDot : adot;

  double phidot = 0.0;
  if (adot > 0.0 && mode_ != PlasticMode::Melted) {
    if (m.taylorQuinney) phidot = *m.taylorQuinney * (k.J / rho0) * seq * adot;
    else phidot = (k.J / rho0) * flowStress(model_.hardening(), FlowArgs{0.0, adot, T, p, k.J}) * adot;
  }
  const double work = (k.J / rho0) * (ddot(s, k.D) - p * k.D.trace());
  double qdot = 0.0;
  double Tdot = 0.0;
  const double Tthermoelastic = -gamma0 * T * k.Jdot;
  if (hasRayleigh_) {
    qdot = rayleigh_.sigma(k.J) * (-k.Jdot) / rho0 - work;
    Tdot = Tthermoelastic + (phidot + qdot) / Cv;
  } else {
    switch (plan_.effectiveThermalMode()) {
      case ThermalMode::Adiabatic: Tdot = Tthermoelastic + phidot / Cv; break;
      case ThermalMode::PrescribedHeating:
        qdot = plan_.heatRate();
        Tdot = Tthermoelastic + (phidot + qdot) / Cv;
        break;
      case ThermalMode::Isothermal:
        qdot = -Cv * Tthermoelastic - phidot;
        Tdot = 0.0;
        break;
      case ThermalMode::PrescribedTemperature:
        Tdot = plan_.temperatureRate(t);
        qdot = Cv * (Tdot - Tthermoelastic) - phidot;
        break;
    }
  }
  if (!model_.temperatureActive()) Tdot = 0.0;
  r.phidot = phidot;
  r.qdot = qdot;
  r.Udot = work + qdot;
  r.Tdot = Tdot;
  // sigma' in the path frame, for mixed control: d/dt (R^T sigma R).
  const double pdot = eos.dPressure_dJ(k.J) * k.Jdot + eos.dPressure_dU(k.J) * r.Udot;
  const Mat3 sig = s - p * Mat3::Identity();
  const Mat3 sigdot = r.sdot - pdot * Mat3::Identity();
  const Mat3 R = rot_.R(t), Rd = rot_.Rdot(t);
  r.sigmaDotBase = Rd.transpose() * sig * R + R.transpose() * sigdot * R + R.transpose() * sig * Rd;
}

Eigen::VectorXd OdeSystem::freeRates(double t, const double* y, bool& ok) const {
  // sigma'_controlled is affine in the free F rates v: build it from m + 1 evaluations and solve.
  const std::size_t m = plan_.freeComponents().size();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m));
  ok = true;
  if (m == 0) return v;
  const auto& sIdx = plan_.controlledStress();
  const Kinematics k0 = kinematics(t, y, v);
  if (!(k0.J > 0.0)) {
    ok = false;
    return v;
  }
  Rates r;
  rates(t, y, k0, r);
  Eigen::VectorXd b(static_cast<Eigen::Index>(m)), target(static_cast<Eigen::Index>(m));
  const Mat3 R = rot_.R(t);
  const Mat3 sigBase = R.transpose() * (fromVoigt(y + kS) - model_.eos().pressure(k0.J, y[kU]) * Mat3::Identity()) * R;
  const double d = plan_.tEnd() - plan_.tStart();
  const double tau = std::max(kControlRelaxation * d, 1e-300);
  for (std::size_t j = 0; j < m; ++j) {
    b[static_cast<Eigen::Index>(j)] = voigtOf(r.sigmaDotBase, sIdx[j]);
    const double rate = d > 0.0 ? (plan_.stressTarget(j, plan_.tEnd()) - plan_.stressTarget(j, plan_.tStart())) / d : 0.0;
    target[static_cast<Eigen::Index>(j)] = rate + (plan_.stressTarget(j, t) - voigtOf(sigBase, sIdx[j])) / tau;
  }
  Eigen::MatrixXd A(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  for (std::size_t j = 0; j < m; ++j) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m));
    e[static_cast<Eigen::Index>(j)] = 1.0;
    const Kinematics kj = kinematics(t, y, e);
    Rates rj;
    rates(t, y, kj, rj);
    for (std::size_t i = 0; i < m; ++i)
      A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          voigtOf(rj.sigmaDotBase, sIdx[i]) - b[static_cast<Eigen::Index>(i)];
  }
  // Minimum-norm solution: with no shear stiffness (G = 0, melt) only the volume rate is determined
  // (A has rank 1) and the free components share it equally, smoothly in time; a pivoting LU would put
  // it all on one component, switching as round-off differences between them change sign.
  v = A.completeOrthogonalDecomposition().solve(target - b);
  ok = v.allFinite();
  return v;
}

int OdeSystem::rhs(double t, const double* y, double* ydot) const {
  const std::size_t m = plan_.freeComponents().size();
  bool ok = true;
  const Eigen::VectorXd v = freeRates(t, y, ok);
  if (!ok) return 1;
  Rates r;
  const Kinematics k = kinematics(t, y, v);
  if (!(k.J > 0.0)) return 1;
  rates(t, y, k, r);
  toVoigt(r.sdot, ydot + kS);
  ydot[kU] = r.Udot;
  ydot[kT] = r.Tdot;
  ydot[kA] = r.adot;
  ydot[kPhi] = r.phidot;
  ydot[kQ] = r.qdot;
  toVoigt(r.epdot, ydot + kEp);
  for (std::size_t j = 0; j < m; ++j) ydot[kFree + static_cast<int>(j)] = v[static_cast<Eigen::Index>(j)];
  for (int i = 0; i < size(); ++i)
    if (!std::isfinite(ydot[i])) return 1;
  return 0;
}

bool OdeSystem::selectMode(double t, double* y, int fired) {
  const PlasticMode old = mode_;
  // Threshold events whose direction decides (root layout: see rootDirections()).
  if (old == PlasticMode::RateIndependent && (fired == 2 || (fired == 3 && rateDependent_))) {
    const double alpha = alphaOf(y);
    mode_ = fired == 2 ? PlasticMode::Elastic : PlasticMode::Viscoplastic;  // unloading / faster than ep0
    y[kA] = usesXi() ? std::pow(alpha, xiN_) : alpha;
    return true;
  }
  const double alpha = alphaOf(y);
  const HardeningLaw& law = model_.hardening();
  const MaterialSpec& m = model_.spec();
  // Loading is judged on the elastic predictor: the free (stress-controlled) F rates of an elastic step.
  mode_ = PlasticMode::Elastic;
  bool ok = true;
  const Eigen::VectorXd vElastic = freeRates(t, y, ok);
  mode_ = old;
  const Kinematics k = kinematics(t, y, ok ? vElastic : Eigen::VectorXd::Zero(vElastic.size()));
  PlasticMode next = PlasticMode::Elastic;
  const auto* jc = std::get_if<JohnsonCookHardening>(&law);
  const bool meltFired = jc && old != PlasticMode::Melted && fired == rootCount() - 1;
  const bool solidifyFired = old == PlasticMode::Melted && fired == 2;
  if (jc && m.G > 0.0 && (meltFired || (!solidifyFired && y[kT] >= meltT_))) {
    next = PlasticMode::Melted;
  } else if (!isElasticOnly(law) && m.G > 0.0) {
    const double seq = vonMises(fromVoigt(y + kS));
    const double sy = flowStress(law, FlowArgs{alpha, 0.0, y[kT], model_.eos().pressure(k.J, y[kU]), k.J});
    if (rateDependent_ && seq > sy * (1.0 + kSurfaceTol)) {
      // Outside the static surface a rate-dependent law flows at its overstress rate, whatever the
      // loading direction (unloading from a shocked or fast-loaded state keeps flowing until seq
      // falls to sigma_y; the Viscoplastic event then hands over).
      next = PlasticMode::Viscoplastic;
    } else if (seq >= sy * (1.0 - kSurfaceTol)) {
      // Evaluate the consistency rate in the form RateIndependent uses (xi = alpha^n when n < 1: at
      // alpha = 0 the plastic rate is 0 but xi grows, so loading is judged on xi').
      mode_ = PlasticMode::RateIndependent;
      const double a = y[kA];
      y[kA] = usesXi() ? std::pow(alpha, xiN_) : alpha;
      double xiRate = 0.0;
      const double c = consistencyRate(t, y, k, xiRate);
      const bool loading = usesXi() ? xiRate > 0.0 : c > 0.0;
      y[kA] = a;
      if (loading) next = (rateDependent_ && c > ep0_) ? PlasticMode::Viscoplastic : PlasticMode::RateIndependent;
    }
  }
  // Leaving Viscoplastic because seq fell to the static flow stress: not straight back.
  if (old == PlasticMode::Viscoplastic && fired == 2 && next == PlasticMode::Viscoplastic) next = PlasticMode::RateIndependent;
  mode_ = next;
  y[kA] = usesXi() ? std::pow(alpha, xiN_) : alpha;
  if (mode_ == PlasticMode::Melted && old != PlasticMode::Melted)
    for (int i = 0; i < 6; ++i) y[kS + i] = 0.0;  // melt: the deviator relaxes at once (as incremental)
  return mode_ != old;
}

int OdeSystem::rootCount() const { return static_cast<int>(rootDirections().size()); }

std::vector<int> OdeSystem::rootDirections() const {
  // Order: [compression limit, T -> 0], then the mode's own events, then melt.
  std::vector<int> dir = {-1, -1};
  const bool plastic = !isElasticOnly(model_.hardening()) && model_.spec().G > 0.0;
  const bool melts = std::holds_alternative<JohnsonCookHardening>(model_.hardening()) && model_.spec().G > 0.0;
  switch (mode_) {
    case PlasticMode::Elastic:
      if (plastic) dir.push_back(+1);  // seq - sigma_y rises through 0: yield onset
      break;
    case PlasticMode::RateIndependent:
      dir.push_back(-1);                     // consistency rate falls through 0: elastic unloading
      if (rateDependent_) dir.push_back(+1); // consistency rate exceeds ep0: viscoplastic
      break;
    case PlasticMode::Viscoplastic:
      dir.push_back(-1);  // seq falls to the static flow stress
      break;
    case PlasticMode::Melted:
      dir.push_back(+1);  // Tm - T rises through 0: solid again
      return dir;
  }
  if (melts) dir.push_back(+1);  // T* reaches 1
  return dir;
}

bool OdeSystem::rootIsFailure(int i) const { return i < 2; }

std::string OdeSystem::rootFailureMessage(int i) const {
  std::ostringstream o;
  if (i == 0)
    o << "compression limit reached: eta -> eta_max = " << etaMax_
      << " (the MG denominator 1 - S1 eta - S2 eta^2 - S3 eta^3 vanishes)";
  else
    o << "temperature reached 0 K";
  return o.str();
}

void OdeSystem::roots(double t, const double* y, double* g) const {
  bool ok = true;
  const Eigen::VectorXd v = freeRates(t, y, ok);
  const Kinematics k = kinematics(t, y, ok ? v : Eigen::VectorXd::Zero(v.size()));
  g[0] = std::isfinite(etaMax_) ? kEtaLimitFraction * etaMax_ - (1.0 - k.J) : 1.0;
  g[1] = y[kT];
  int i = 2;
  const HardeningLaw& law = model_.hardening();
  const double alpha = alphaOf(y);
  const double T = y[kT];
  const double p = model_.eos().pressure(k.J, y[kU]);
  auto seqMinusYield = [&]() {
    return vonMises(fromVoigt(y + kS)) - flowStress(law, FlowArgs{alpha, 0.0, T, p, k.J});
  };
  const bool plastic = !isElasticOnly(law) && model_.spec().G > 0.0;
  const auto* jc = std::get_if<JohnsonCookHardening>(&law);
  switch (mode_) {
    case PlasticMode::Elastic:
      if (plastic) g[i++] = seqMinusYield();
      break;
    case PlasticMode::RateIndependent: {
      double xiRate = 0.0;
      const double c = consistencyRate(t, y, k, xiRate);
      g[i++] = usesXi() ? xiRate : c;
      if (rateDependent_) g[i++] = c - ep0_;
      break;
    }
    case PlasticMode::Viscoplastic: g[i++] = seqMinusYield(); break;
    case PlasticMode::Melted:
      g[i++] = jc ? meltT_ - T : 1.0;
      return;
  }
  if (jc && model_.spec().G > 0.0) g[i++] = T - meltT_;
}

std::vector<int> OdeSystem::activeComponents() const {
  std::vector<int> a;
  for (int i = 0; i < size(); ++i) {
    const bool deviatoric = (i >= kS && i < kS + 6) || i == kA || i == kPhi || (i >= kEp && i < kEp + 6);
    if (deviatoric && !model_.deviatoricActive()) continue;
    if (i == kT && !model_.temperatureActive()) continue;
    a.push_back(i);
  }
  return a;
}

std::vector<double> OdeSystem::scales() const {
  const MieGruneisen& e = model_.eos();
  std::vector<double> sc(static_cast<std::size_t>(size()), 1.0);
  for (int i = 0; i < 6; ++i) sc[static_cast<std::size_t>(kS + i)] = e.K0();
  sc[kU] = e.C0 * e.C0;
  sc[kT] = model_.Tref();
  sc[kPhi] = e.C0 * e.C0;
  sc[kQ] = e.C0 * e.C0;
  return sc;
}

}  // namespace mgd
