#include "mgd/integrate/ode_system.hpp"

#include "mgd/material/hyperelastic.hpp"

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
}  // namespace

std::string_view plasticModeName(PlasticMode m) {
  switch (m) {
    case PlasticMode::Elastic: return "elastic";
    case PlasticMode::RateIndependent: return "rate-independent plastic";
    case PlasticMode::Viscoplastic: return "viscoplastic";
    case PlasticMode::RateCapped: return "rate-capped plastic";
    case PlasticMode::Melted: return "melted";
  }
  return "?";
}

OdeSystem::OdeSystem(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation)
    : model_(model), plan_(plan), rot_(rotation), etaMax_(model.eos().etaMax()) {
  const HardeningLaw& law = model.hardening();
  xiN_ = std::visit([](const auto& l) { return lawXiExponent(l); }, law);
  rateDependent_ = isRateDependent(law);
  hyper_ = model.spec().type == MaterialType::HEMGEOS;
  hasCap_ = std::isfinite(rateRange(law, FlowArgs{0.0, 0.0, model.Tref(), 0.0, 1.0}).high);
  if (const auto* jc = std::get_if<JohnsonCookHardening>(&law)) {
    meltT_ = jc->Tref + (jc->Tm - jc->Tref) * std::pow(1.0 - kMeltTheta, 1.0 / jc->m);
  }
}

double OdeSystem::alphaOf(const double* y) const {
  if (usesXi()) return std::pow(std::max(y[kA], 0.0), 1.0 / xiN_);
  return y[kA];
}

void OdeSystem::pack(const PointState& s, double t, double* y) const {
  toVoigt(hyper_ ? Mat3(s.Be - Mat3::Identity()) : s.s, y + kS);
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
  s.s = deviatorOf(y, k);
  s.U = y[kU];
  s.T = y[kT];
  s.p = model_.eos().pressure(k.J, s.U);
  s.alpha = alphaOf(y);
  s.phi = y[kPhi];
  s.q = y[kQ];
  if (hyper_) {
    s.Be = elasticTensor(y);
    s.plasticStrain = henckyPlasticStrain(k.F, s.Be);
  } else {
    s.plasticStrain = fromVoigt(y + kEp);
  }
  return s;
}

FlowArgs OdeSystem::flowArgs(const double* y, const Kinematics& k, double rate) const {
  return FlowArgs{alphaOf(y), rate, y[kT], model_.eos().pressure(k.J, y[kU]), k.J};
}

double OdeSystem::shearModulus(const double* y, const Kinematics& k) const {
  return model_.spec().G * shearRatio(model_.hardening(), flowArgs(y, k, 0.0));
}

Mat3 OdeSystem::elasticTensor(const double* y) const { return fromVoigt(y + kS) + Mat3::Identity(); }

Mat3 OdeSystem::deviatorOf(const double* y, const Kinematics& k) const {
  if (!hyper_) return fromVoigt(y + kS);
  return hyperelasticDeviator(elasticTensor(y), shearModulus(y, k), k.J);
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
  // On the surface seq = sigma_y(alpha, flowRate, T, p, J) and d/dt (seq - sigma_y) = 0.  Every rate is
  // affine in the plastic rate alphaDot (the dissipation is sigma_y(0; flowRate) alphaDot, the
  // heat of the thermal modes and U' follow linearly), so two evaluations of the rates give the gap
  // rate g(alphaDot) = g0 + (g1 - g0) alphaDot and its root.  With xi = alpha^n (n < 1) the unknown is
  // xi' and alphaDot = w xi' with w = alpha^(1-n)/n (0 at alpha = 0: xi' stays finite).
  const Mat3 s = deviatorOf(y, k);
  const double seq = vonMises(s);
  xiRate = 0.0;
  if (!(seq > 0.0)) return 0.0;
  const double flowRate = mode_ == PlasticMode::RateCapped ? std::numeric_limits<double>::infinity() : 0.0;
  const FlowArgs fa = flowArgs(y, k, flowRate);
  const HardeningLaw& law = model_.hardening();
  const FlowSlopes d = flowSlopes(law, fa);
  const bool xi = usesXi();
  const double Hxi = xi ? std::visit([&](const auto& l) { return lawXiSlope(l, fa); }, law) : 0.0;
  auto gapRate = [&](double adot, double xiDot) {
    Rates r;
    flowRates(t, y, k, adot, xiDot, flowRate, r);
    const double seqDot = 1.5 * ddot(s, r.sdot) / seq;
    const double hardening = xi ? Hxi * xiDot : d.dAlpha * adot;
    return seqDot - (hardening + d.dT * r.Tdot + d.dP * r.pdot + d.dJ * k.Jdot);
  };
  const double w = xi ? std::pow(alphaOf(y), 1.0 - xiN_) / xiN_ : 1.0;
  const double g0 = gapRate(0.0, 0.0);
  const double g1 = xi ? gapRate(w, 1.0) : gapRate(1.0, 0.0);
  const double slope = g1 - g0;  // < 0: flow relaxes the stress faster than it hardens
  if (!(slope < 0.0)) return 0.0;
  const double unit = -g0 / slope;
  if (xi) {
    xiRate = unit;
    return unit * w;
  }
  return unit;
}

void OdeSystem::rates(double t, const double* y, const Kinematics& k, Rates& r) const {
  double adot = 0.0, xiDot = 0.0, flowRate = 0.0;
  if (!rateless_) {
    switch (mode_) {
      case PlasticMode::Elastic: break;
      case PlasticMode::RateIndependent: {
        adot = consistencyRate(t, y, k, xiDot);
        const double cap = rateDependent_ ? rateRange(model_.hardening(), flowArgs(y, k, 0.0)).low
                                          : std::numeric_limits<double>::infinity();
        if ((usesXi() ? xiDot : adot) <= 0.0) adot = xiDot = 0.0;
        else if (adot > cap) {
          xiDot *= cap / adot;
          adot = cap;
        }
        break;
      }
      case PlasticMode::RateCapped: {
        adot = std::max(consistencyRate(t, y, k, xiDot), 0.0);
        flowRate = std::numeric_limits<double>::infinity();
        break;
      }
      case PlasticMode::Viscoplastic: {
        const Mat3 s = deviatorOf(y, k);
        adot = rateForStress(model_.hardening(), vonMises(s), flowArgs(y, k, 0.0));
        flowRate = adot;
        break;
      }
      case PlasticMode::Melted: {
        const Mat3 Dd = dev(k.D);
        adot = std::sqrt(2.0 / 3.0 * ddot(Dd, Dd));
        break;
      }
    }
  }
  flowRates(t, y, k, adot, xiDot, flowRate, r);
}

void OdeSystem::flowRates(double t, const double* y, const Kinematics& k, double adot, double xiDot,
                          double flowRate, Rates& r) const {
  const MaterialSpec& m = model_.spec();
  const MieGruneisen& eos = model_.eos();
  const double rho0 = eos.rho0, Cv = m.Cv, gamma0 = eos.gamma0;
  const HardeningLaw& law = model_.hardening();
  const double U = y[kU], T = y[kT];
  const double p = eos.pressure(k.J, U);
  const FlowArgs fa{alphaOf(y), 0.0, T, p, k.J};
  const double shear = shearRatio(law, fa);
  const double G = m.G * shear;
  const Mat3 Dd = dev(k.D);
  const Mat3 X = hyper_ ? elasticTensor(y) : fromVoigt(y + kS);  // s (MGEOS) or Be_bar (HEMGEOS)
  const Mat3 s = hyper_ ? hyperelasticDeviator(X, G, k.J) : X;
  const double seq = vonMises(s);
  const bool melted = mode_ == PlasticMode::Melted;

  Mat3 Dp = Mat3::Zero();
  if (melted) Dp = Dd;
  else if (adot > 0.0 && seq > 0.0) Dp = 1.5 * adot * s / seq;
  if (melted) {
    r.stateDot = Mat3::Zero();
  } else if (hyper_) {
    const Mat3 Lbar = k.D + k.W - (k.D.trace() / 3.0) * Mat3::Identity();
    r.stateDot = Lbar * X + X * Lbar.transpose();
    if (adot > 0.0 && seq > 0.0) {
      const Mat3 P = (adot * X.trace() / seq) * s;
      const Mat3 Xinv = X.inverse();
      const double c = (Xinv * P).trace() / Xinv.trace();
      r.stateDot -= P - c * Mat3::Identity();
    }
  } else {
    r.stateDot = 2.0 * G * (Dd - Dp) + k.W * s - s * k.W;
  }
  r.epdot = hyper_ ? Mat3(Mat3::Zero()) : Mat3(Dp + k.W * fromVoigt(y + kEp) - fromVoigt(y + kEp) * k.W);
  r.adot = usesXi() ? xiDot : adot;

  double phidot = 0.0;
  if (adot > 0.0 && !melted) {
    if (m.taylorQuinney) phidot = *m.taylorQuinney * (k.J / rho0) * seq * adot;
    else phidot = (k.J / rho0) * flowStress(law, FlowArgs{0.0, flowRate, T, p, k.J}) * adot;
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
  r.pdot = eos.dPressure_dJ(k.J) * k.Jdot + eos.dPressure_dU(k.J) * r.Udot;
  if (hyper_) {
    // s = G0 (G/G0)(p, T, J) dev(Be_bar)/J
    const FlowSlopes gs = shearRatioSlopes(law, fa);
    const double shearDot = gs.dP * r.pdot + gs.dT * Tdot + gs.dJ * k.Jdot;
    const Mat3 devX = dev(X);
    r.sdot = (m.G / k.J) * (shearDot * devX + shear * dev(r.stateDot)) - (k.Jdot / k.J) * s;
  } else {
    r.sdot = r.stateDot;
  }
  // sigma' in the path frame, for mixed control: d/dt (R^T sigma R).
  const Mat3 sig = s - p * Mat3::Identity();
  const Mat3 sigdot = r.sdot - r.pdot * Mat3::Identity();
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
  const Mat3 sigBase = R.transpose() * (deviatorOf(y, k0) - model_.eos().pressure(k0.J, y[kU]) * Mat3::Identity()) * R;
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
  toVoigt(r.stateDot, ydot + kS);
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
  const double alpha = alphaOf(y);
  auto storeAlpha = [&]() { y[kA] = usesXi() ? std::pow(alpha, xiN_) : alpha; };
  // Threshold events whose direction decides (root layout: see rootDirections()).
  if ((old == PlasticMode::RateIndependent && (fired == 2 || (fired == 3 && rateDependent_))) ||
      (old == PlasticMode::Viscoplastic && fired == 3 && hasCap_) || (old == PlasticMode::RateCapped && fired == 2)) {
    if (old == PlasticMode::RateIndependent)
      mode_ = fired == 2 ? PlasticMode::Elastic : PlasticMode::Viscoplastic;  // unloading / faster than low
    else if (old == PlasticMode::Viscoplastic)
      mode_ = PlasticMode::RateCapped;  // seq reached the capped surface
    else
      mode_ = PlasticMode::Viscoplastic;  // the consistency rate fell below high
    storeAlpha();
    return true;
  }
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
  // The consistency rate on the static (or capped) surface, in the form the mode uses (xi = alpha^n
  // when n < 1: at alpha = 0 the plastic rate is 0 but xi grows, so loading is judged on xi').
  auto consistencyIn = [&](PlasticMode trialMode, double& c) {
    mode_ = trialMode;
    const double a = y[kA];
    y[kA] = usesXi() ? std::pow(alpha, xiN_) : alpha;
    double xiRate = 0.0;
    c = consistencyRate(t, y, k, xiRate);
    const bool loading = usesXi() ? xiRate > 0.0 : c > 0.0;
    y[kA] = a;
    mode_ = old;
    return loading;
  };
  if (jc && m.G > 0.0 && (meltFired || (!solidifyFired && y[kT] >= meltT_))) {
    next = PlasticMode::Melted;
  } else if (!isElasticOnly(law) && m.G > 0.0) {
    const double seq = vonMises(deviatorOf(y, k));
    const FlowArgs fa = flowArgs(y, k, 0.0);
    const double sy = flowStress(law, fa);
    const RateRange range = rateDependent_ ? rateRange(law, fa) : RateRange{};
    double c = 0.0;
    if (hasCap_ && seq >= flowStress(law, flowArgs(y, k, std::numeric_limits<double>::infinity())) * (1.0 - kSurfaceTol) &&
        consistencyIn(PlasticMode::RateCapped, c) && c > range.high) {
      next = PlasticMode::RateCapped;  // on the capped surface and loading faster than its rate
    } else if (rateDependent_ && seq > sy * (1.0 + kSurfaceTol)) {
      // Outside the static surface a rate-dependent law flows at its overstress rate, whatever the
      // loading direction (unloading from a shocked or fast-loaded state keeps flowing until seq
      // falls to sigma_y; the Viscoplastic event then hands over).
      next = PlasticMode::Viscoplastic;
    } else if (seq >= sy * (1.0 - kSurfaceTol)) {
      if (consistencyIn(PlasticMode::RateIndependent, c))
        next = (rateDependent_ && c > range.low) ? PlasticMode::Viscoplastic : PlasticMode::RateIndependent;
    }
  }
  // Leaving Viscoplastic because seq fell to the static flow stress: not straight back.
  if (old == PlasticMode::Viscoplastic && fired == 2 && next == PlasticMode::Viscoplastic) next = PlasticMode::RateIndependent;
  mode_ = next;
  storeAlpha();
  if (mode_ == PlasticMode::Melted && old != PlasticMode::Melted) {
    // Melt: the deviator relaxes at once (as incremental): s = 0, or Be_bar = I.
    for (int i = 0; i < 6; ++i) y[kS + i] = 0.0;
  }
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
      if (rateDependent_) dir.push_back(+1); // consistency rate exceeds RateRange::low: viscoplastic
      break;
    case PlasticMode::Viscoplastic:
      dir.push_back(-1);             // seq falls to the static flow stress
      if (hasCap_) dir.push_back(+1); // seq reaches the capped flow stress
      break;
    case PlasticMode::RateCapped:
      dir.push_back(-1);  // consistency rate falls below RateRange::high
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
  const double T = y[kT];
  const double inf = std::numeric_limits<double>::infinity();
  auto seqMinusYield = [&](double rate) {
    return vonMises(deviatorOf(y, k)) - flowStress(law, flowArgs(y, k, rate));
  };
  const bool plastic = !isElasticOnly(law) && model_.spec().G > 0.0;
  const auto* jc = std::get_if<JohnsonCookHardening>(&law);
  switch (mode_) {
    case PlasticMode::Elastic:
      // Yield onset at seq = sigma_y (1 + kSurfaceTol): a state left on the surface by unloading (and
      // carried around by a rigid spin, where seq - sigma_y is round-off noise) does not re-fire.
      if (plastic) g[i++] = seqMinusYield(0.0) - kSurfaceTol * flowStress(law, flowArgs(y, k, 0.0));
      break;
    case PlasticMode::RateIndependent: {
      double xiRate = 0.0;
      const double c = consistencyRate(t, y, k, xiRate);
      g[i++] = usesXi() ? xiRate : c;
      if (rateDependent_) g[i++] = c - rateRange(law, flowArgs(y, k, 0.0)).low;
      break;
    }
    case PlasticMode::Viscoplastic:
      g[i++] = seqMinusYield(0.0);
      if (hasCap_) g[i++] = seqMinusYield(inf);
      break;
    case PlasticMode::RateCapped: {
      double xiRate = 0.0;
      g[i++] = consistencyRate(t, y, k, xiRate) - rateRange(law, flowArgs(y, k, 0.0)).high;
      break;
    }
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
    if (hyper_ && i >= kEp && i < kEp + 6) continue;  // HEMGEOS: computed from Be_bar
    if (i == kT && !model_.temperatureActive()) continue;
    a.push_back(i);
  }
  return a;
}

std::vector<double> OdeSystem::scales() const {
  const MieGruneisen& e = model_.eos();
  std::vector<double> sc(static_cast<std::size_t>(size()), 1.0);
  for (int i = 0; i < 6; ++i) sc[static_cast<std::size_t>(kS + i)] = hyper_ ? 1.0 : e.K0();
  sc[kU] = e.C0 * e.C0;
  sc[kT] = model_.Tref();
  sc[kPhi] = e.C0 * e.C0;
  sc[kQ] = e.C0 * e.C0;
  return sc;
}

}  // namespace mgd
