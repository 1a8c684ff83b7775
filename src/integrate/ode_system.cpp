#include "mgd/integrate/ode_system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace mgd {

namespace {

/// Relaxation time of the drift off the yield surface, as a fraction of the segment duration.
constexpr double kSurfaceRelaxation = 1e-3;
/// The invariants of an accepted step hold to this multiple of rtol (issue 8 item 2).
constexpr double kInvariantFactor = 100.0;
/// The strain of the absolute tolerances' floors (scales(), controlledStrainTolerance): 1 %.
constexpr double kStrainScale = 1e-2;
/// Squared strain of the energy scale of the absolute tolerances (scales()).
constexpr double kEnergyScaleStrain2 = kStrainScale * kStrainScale;
/// segmentBounds(): the prescribed F and T are sampled at this many intervals of the segment (and at a
/// Table's rows), and the bounds are not below those of a strain eps = kBoundFloorStrain (C0^2 eps^2 for
/// the energies, eps for alpha).
constexpr int kBoundSamples = 32;
constexpr double kBoundFloorStrain = 1e-8;
/// alpha's and phi's absolute scales follow their segment's bounds (scales()) where the bound on alpha is
/// below this strain.  At 1 % the first ramp of copper_cyclic_tension_compression (to F11 = 1.01, alpha's
/// bound 0.995 %) had arkode-dirk 463 rtol off in sxx at rtol 1e-12 (3.4 rtol with the old scales).
constexpr double kTinyStrain = 2e-3;
/// phi's absolute scale on a segment straining less than kTinyStrain, as a fraction of its bound: on
/// copper_tiny_plastic_adiabatic with 1e-2 cvode-adams was 82 and 117 rtol off in phi at rtol 1e-10 and
/// 1e-12, with 1e-3 at most 62 rtol for every integrator at rtol 1e-4 ... 1e-12 (and arkode-erk's 92 at
/// 1e-8, the same at any scale: the kink of phi' at the hold's static-surface root, which the integrators'
/// interpolant there missed; at most 36 rtol since dissipationPerAlpha continues it).
constexpr double kDissipationShare = 1e-3;
/// The stress targets are held by a relaxed control (kControlRelaxation) whose residual sits at the
/// absolute tolerance of the free F components: checked to this fraction of the stress scale.
constexpr double kStressTargetFloor = 1e-7;
/// Relaxation time of the stress-control drift correction, as a fraction of the segment duration.
constexpr double kControlRelaxation = 1e-2;
/// Newton iterations of the stress-control solve (freeRates).
constexpr int kControlIterations = 4;
/// freeRates' convergence bound on the controlled stress rates, relative to their targets' and their rates at
/// zero free rates.  The solve stops once within it, after one Newton step or two as the state moves, so its
/// result moves by up to the bound between nearby states: noise that the integrator at the state's tolerance
/// under stress control (rtol 3e-12) and the sensitivities' difference quotient (divided by its step, 1e-5)
/// chased.  At 1e-10 copper_hugoniot took 33585 steps, 45017 with --sensitivity S1 and 109480 with S1,Ajc;
/// at 1e-12 32299, 32639 and 32742 (1e-13, 1e-14: the same within 1 %), for 1.2 % more instructions without
/// sensitivities (callgrind, drivePath: 1.226 against 1.212 G).
constexpr double kControlRateBound = 1e-12;
/// freeRates' solve: sigma'_controlled is affine in the free F rates within a plastic regime, so the first
/// Jacobian (unit steps) is exact on its piece and one step meets the targets there; the map is kinked
/// where the consistency rate changes sign (loading <-> unloading), so up to kControlIterations steps,
/// each linearisation exact on its piece.  No line search: a step that stays short of the targets is
/// left to the integrator's error control.
constexpr ConstraintSolveSettings kRateSolve{.maxIterations = kControlIterations, .testStart = false, .lineSearch = false};
/// The compression-limit event fires at this fraction of eta_max.
constexpr double kEtaLimitFraction = 1.0 - 1e-6;
/// Under stress control a plastic mode fails when its plastic rate would take this plastic strain over the
/// segment's duration: the prescribed stresses exceed what the material carries (a review: a Johnson-Cook
/// hold at prescribed stresses heated towards melt, sigma_y -> 0 under a 40 MPa deviator, alpha 0.38 -> 1.8
/// in 0.4 us and the integrators stalling for minutes, or failing with "tighten --rtol").
constexpr double kRunawayStrain = 100.0;
/// The integrator's error on the alpha state (alpha or xi) over one step, as a multiple of its absolute
/// tolerance.  Right after yield onset with xi = alpha^n (n < 1) and a small B (physics-fuzz case 011:
/// B = 0.024 MPa, 3G = 5e3 MPa) xi' falls from 3G edot / B = 4e9 /s to edot / w within alpha ~ 1e-29:
/// arkode-dirk's first steps carry a xi error of 18 atol at rtol 1e-10 and 250 atol at 1e-12, in every
/// step down to 1e-20 s, where the rates allow an alpha of 1e-16.
constexpr double kAlphaNoiseFactor = 1000.0;
/// Relative room for a dissipation per unit alpha that is not monotone over one step (checkStep).  At 0.1
/// cvode-adams at rtol 1e-5 crossed the viscoplastic reloading of copper_jc_melt_solidify_1e6 (tests/
/// tolerance/) in steps of 1.8e-9 s whose phi increment exceeded max(c0, c1) x dalpha by 3 % and 9 %, alpha
/// right: phi ended 202 rtol off; at 0.02 86 rtol (the bench scenes' steps and rows unchanged).
constexpr double kDissipationSlack = 0.02;
/// checkStep's bound of a step's plastic increment by the strain it supplies: room on the bound, and the
/// alpha state's error per step as a multiple of its absolute tolerance.
constexpr double kReachSlack = 10.0;
constexpr double kReachNoiseFactor = 1.0;

/// The equivalent strain (rate) of a deviatoric strain (rate) e: sqrt(2/3 e:e), work-conjugate to vonMises.
double equivalentStrain(const Mat3& e) { return std::sqrt(2.0 / 3.0 * ddot(e, e)); }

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

namespace {
/// The state is carried in the path frame (pack, unpack), where the stress targets also live: constraints_
/// see no rotation, and the state's stress is the path-frame stress they control.
const RigidRotation kPathFrame{};
/// R a R^T: a path-frame tensor seen in the lab frame (R = R(t)).
Mat3 toLab(const Mat3& a, const Mat3& R) { return R * a * R.transpose(); }
}  // namespace

OdeSystem::OdeSystem(const MGEOSModel& model, const SegmentPlan& plan, const RigidRotation& rotation)
    : model_(model), elastic_(model.elasticity()), plan_(plan), rot_(rotation), constraints_(plan, kPathFrame),
      etaMax_(model.eos().etaMax()) {
  const HardeningLaw& law = model.hardening();
  xiN_ = xiExponent(law);
  rateDependent_ = isRateDependent(law);
  hasCap_ = std::isfinite(rateRange(law, FlowArgs{0.0, 0.0, model.Tref(), 0.0, 1.0}).high);
  plastic_ = !isElasticOnly(law) && model.spec().G > 0.0;
  if (const auto Tmelt = meltOnset(law, kMeltTheta); Tmelt && model.spec().G > 0.0) {
    meltT_ = *Tmelt;
    melts_ = true;
  }
  for (PlasticMode m : {PlasticMode::Elastic, PlasticMode::RateIndependent, PlasticMode::Viscoplastic,
                        PlasticMode::RateCapped, PlasticMode::Melted})
    events_[static_cast<int>(m)] = buildEvents(m);
  bounds_ = segmentBounds();
}

double OdeSystem::alphaOf(const double* y) const {
  if (usesXi()) return std::pow(std::max(y[kA], 0.0), 1.0 / xiN_);
  return y[kA];
}

void OdeSystem::pack(const PointState& s, double t, double* y) const {
  // The lab-frame tensors of s rotated back into the path frame: X_b = R^T X R, Fb = R^T F.
  const Mat3 R = rot_.R(t);
  const Mat3 block = std::visit([&](const auto& kind) { return kind.stateBlock(s); }, elastic_);
  toVoigt(rot_.rate == 0.0 ? block : Mat3(R.transpose() * block * R), y + kS);
  y[kU] = s.U;
  y[kT] = s.T;
  y[kA] = usesXi() ? std::pow(s.alpha, xiN_) : s.alpha;
  y[kPhi] = s.phi;
  y[kQ] = s.q;
  toVoigt(rot_.rate == 0.0 ? s.plasticStrain : Mat3(R.transpose() * s.plasticStrain * R), y + kEp);
  const Mat3 Fb = R.transpose() * s.F;
  const auto& freeF = plan_.freeComponents();
  for (std::size_t j = 0; j < freeF.size(); ++j) y[kFree + static_cast<int>(j)] = Fb(freeF[j] / 3, freeF[j] % 3);
}

PointState OdeSystem::unpack(const double* y, double t) const {
  PointState s;
  s.t = t;
  const Kinematics k = kinematics(t, y, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(plan_.freeComponents().size())));
  s.U = y[kU];
  s.T = y[kT];
  s.p = model_.eos().pressure(k.J, s.U);
  s.alpha = alphaOf(y);
  s.phi = y[kPhi];
  s.q = y[kQ];
  // The path-frame state seen in the lab frame, F = R Fb and X = R X_b R^T with R = R(t) in closed form.
  Mat3 X = elasticState(y), epsP = fromVoigt(y + kEp);
  s.F = k.F;
  s.s = deviatorOf(y, k);
  if (rot_.rate != 0.0) {
    const Mat3 R = rot_.R(t);
    s.F = R * k.F;
    s.s = toLab(s.s, R);
    X = toLab(X, R);
    epsP = toLab(epsP, R);
  }
  // The kind's own fields: Be_bar and its plastic strain, or the integrated plastic strain.
  std::visit([&](const auto& kind) { kind.unpack(X, s.F, epsP, s); }, elastic_);
  return s;
}

double OdeSystem::dissipationPerAlpha(double J, double T, double p, double seq, double flowRate, const double* y) const {
  const double c = model_.dissipationPerAlpha(J, T, p, seq, flowRate);
  // Viscoplastic flow (flowRate = alpha', finite and > 0; the other modes pass 0 or inf) below the law's
  // static range runs only past the StaticSurface root, inside the step that locates it: rateForStress
  // continues smoothly there (Johnson-Cook: ep0 exp((seq/sigma_y(alpha; 0) - 1)/C) < ep0), but sigma_y(0;
  // alpha') stops at its static value, a kink in phi' = c alpha' at the root that alpha' does not have.
  // The integrators restart from their interpolant at the root (ARKODE's Hermite one, CVODE's
  // Nordsieck polynomial), which a kink inside the step throws off: on copper_tiny_plastic_adiabatic
  // (tests/tolerance/) arkode-erk's phi was 92 rtol off at rtol 1e-8 after the hold's unloading, alpha
  // 2e-4 rtol.  Below the static range c is continued by the overstress ratio seq/sigma_y(alpha; 0),
  // 1 at the root: for Johnson-Cook exactly its rate factor 1 + C ln(alpha'/ep0) continued below ep0.
  if (!(flowRate > 0.0) || std::isinf(flowRate) || model_.spec().taylorQuinney) return c;
  const HardeningLaw& law = model_.hardening();
  const FlowArgs statics{alphaOf(y), 0.0, T, p, J};
  if (!(flowRate < rateRange(law, statics).low)) return c;
  const double sigmaStatic = flowStress(law, statics);
  return sigmaStatic > 0.0 ? c * seq / sigmaStatic : c;
}

double OdeSystem::dissipationPerAlpha(const double* y, const Kinematics& k, double flowRate) const {
  // seq for the Taylor-Quinney rule and for the continuation of viscoplastic flow (flowRate finite, > 0).
  const bool needsSeq = model_.spec().taylorQuinney.has_value() || (flowRate > 0.0 && !std::isinf(flowRate));
  return dissipationPerAlpha(k.J, y[kT], model_.eos().pressure(k.J, y[kU]), needsSeq ? vonMises(deviatorOf(y, k)) : 0.0,
                             flowRate, y);
}

FlowArgs OdeSystem::flowArgs(const double* y, const Kinematics& k, double rate) const {
  return FlowArgs{alphaOf(y), rate, y[kT], model_.eos().pressure(k.J, y[kU]), k.J};
}

double OdeSystem::shearModulus(const double* y, const Kinematics& k) const {
  return model_.spec().G * shearRatio(model_.hardening(), flowArgs(y, k, 0.0));
}

OdeSystem::PlasticReach OdeSystem::plasticReach(const double* y, const Kinematics& k, double seq) const {
  return {equivalentStrain(dev(k.D)), seq / (3.0 * std::max(shearModulus(y, k), 1e-300))};
}

Mat3 OdeSystem::elasticState(const double* y) const {
  return std::visit([&](const auto& kind) { return kind.elasticState(fromVoigt(y + kS)); }, elastic_);
}

Mat3 OdeSystem::deviatorOf(const double* y, const Kinematics& k) const {
  return std::visit(
      [&](const auto& kind) { return kind.deviator(kind.elasticState(fromVoigt(y + kS)), k.J, [&] { return shearModulus(y, k); }); },
      elastic_);
}

OdeSystem::Kinematics OdeSystem::kinematics(double t, const double* y, const Eigen::VectorXd& v) const {
  const auto& freeF = plan_.freeComponents();
  // Without stress control the motion is prescribed, a function of t alone: the Newton iterations of a step,
  // the difference-quotient Jacobian's columns and the guards and checks at its end share one t.
  const bool prescribed = freeF.empty();
  if (prescribed && prescribedAt_.valid && prescribedAt_.t == t) return prescribedAt_.k;
  Mat3 Fb = plan_.Fprescribed(t);
  Mat3 Fbd = plan_.FdotPrescribed(t);
  for (std::size_t j = 0; j < freeF.size(); ++j) {
    Fb(freeF[j] / 3, freeF[j] % 3) = y[kFree + static_cast<int>(j)];
    Fbd(freeF[j] / 3, freeF[j] % 3) = v[static_cast<Eigen::Index>(j)];
  }
  // The path frame's motion: a superposed rigid rotation R(t) (F = R Fb) adds the spin R' R^T to the lab
  // frame's L and rotates D and W by R; the rates of SPEC §3.5 are objective, so the path-frame state X_b =
  // R^T X R follows them with the path frame's own L = Fb' Fb^-1 (unpack rotates it back exactly).
  Kinematics k;
  k.F = Fb;
  const Mat3 L = Fbd * k.F.inverse();
  k.D = sym(L);
  k.W = skew(L);
  k.J = k.F.determinant();
  k.Jdot = k.J * k.D.trace();
  if (prescribed) prescribedAt_ = {true, t, k};
  return k;
}

double OdeSystem::consistencyRate(PlasticMode mode, double t, const double* y, const Kinematics& k,
                                  double& xiRate) const {
  // On the surface seq = sigma_y(alpha, flowRate, T, p, J) and d/dt (seq - sigma_y) = -(seq - sigma_y)/tau
  // (the exact solution has seq = sigma_y, so the relaxation only pulls integration drift back onto the
  // surface).  Every rate is affine in the plastic rate alphaDot (the dissipation is
  // sigma_y(0; flowRate) alphaDot, the heat of the thermal modes and U' follow linearly), so two
  // evaluations of the rates give the gap rate g(alphaDot) = g0 + (g1 - g0) alphaDot and its root.
  // With xi = alpha^n (n < 1) the unknown is xi' and alphaDot = w xi' with w = alpha^(1-n)/n (0 at
  // alpha = 0: xi' stays finite).
  const Mat3 s = deviatorOf(y, k);
  const double seq = vonMises(s);
  xiRate = 0.0;
  if (!(seq > 0.0)) return 0.0;
  const double flowRate = mode == PlasticMode::RateCapped ? std::numeric_limits<double>::infinity() : 0.0;
  const FlowArgs fa = flowArgs(y, k, flowRate);
  const HardeningLaw& law = model_.hardening();
  const FlowSlopes d = flowSlopes(law, fa);
  const bool xi = usesXiIn(mode);
  const double Hxi = xi ? std::visit([&](const auto& l) { return lawXiSlope(l, fa); }, law) : 0.0;
  auto gapRate = [&](double adot, double xiDot) {
    Rates r;
    flowRates(t, y, k, adot, xiDot, flowRate, r);
    const double seqDot = 1.5 * ddot(s, r.sdot) / seq;
    const double hardening = xi ? Hxi * xiDot : d.dAlpha * adot;
    return seqDot - (hardening + d.dT * r.Tdot + d.dP * r.pdot + d.dJ * k.Jdot);
  };
  const double alpha = alphaOf(y);
  const double w = xi ? std::pow(alpha, 1.0 - xiN_) / xiN_ : 1.0;
  const double g0 = gapRate(0.0, 0.0);
  // The slope from a probe rate of the size of the answer (the path's deviatoric strain rate, at least
  // 1 /s): with a unit probe, g1 - g0 = 3G x 1 /s is lost in g0 = 3G x edot at high rates (physics-fuzz
  // case 005: edot 4e8 /s, the slope to 6e-8 only, seq noisy by 1e-6 of sigma_y and the step chattering
  // between the surface invariant's rejections and yield onset).
  const Mat3 Dd = dev(k.D);
  const double probe = std::max(equivalentStrain(Dd), 1.0);
  const double g1 = xi ? gapRate(w * probe, probe) : gapRate(probe, 0.0);
  const double slope = (g1 - g0) / probe;  // < 0: flow relaxes the stress faster than it hardens
  if (!(slope < 0.0)) return 0.0;
  const double tau = std::max(kSurfaceRelaxation * (plan_.tEnd() - plan_.tStart()), 1e-300);
  const double drift = (seq - flowStress(law, fa)) / tau;
  const double unit = (-drift - g0) / slope;
  if (xi) {
    xiRate = unit;
    return unit * w;
  }
  return unit;
}

double OdeSystem::plasticRate(PlasticMode mode, double t, const double* y, const Kinematics& k, double& xiDot,
                              double& flowRate) const {
  double adot = 0.0;
  xiDot = 0.0;
  flowRate = 0.0;
  switch (mode) {
    case PlasticMode::Elastic: break;
    case PlasticMode::RateIndependent: {
      adot = consistencyRate(mode, t, y, k, xiDot);
      // Below RateRange::low the law is rate independent; the FasterThanStatic event hands over to
      // Viscoplastic when the consistency rate reaches it, so the cap acts only within that event's
      // location tolerance (and checkStep's surface invariant catches a miss).
      const double cap = rateDependent_ ? rateRange(model_.hardening(), flowArgs(y, k, 0.0)).low
                                        : std::numeric_limits<double>::infinity();
      if ((usesXiIn(mode) ? xiDot : adot) <= 0.0) adot = xiDot = 0.0;
      else if (adot > cap) {
        xiDot *= cap / adot;
        adot = cap;
      }
      break;
    }
    case PlasticMode::RateCapped: {
      adot = std::max(consistencyRate(mode, t, y, k, xiDot), 0.0);
      flowRate = std::numeric_limits<double>::infinity();
      break;
    }
    case PlasticMode::Viscoplastic: {
      adot = rateForStress(model_.hardening(), vonMises(deviatorOf(y, k)), flowArgs(y, k, 0.0));
      flowRate = adot;
      break;
    }
    case PlasticMode::Melted: {
      const Mat3 Dd = dev(k.D);
      adot = equivalentStrain(Dd);
      break;
    }
  }
  return adot;
}

void OdeSystem::rates(PlasticMode mode, double t, const double* y, const Kinematics& k, Rates& r) const {
  double xiDot = 0.0, flowRate = 0.0;
  const double adot = plasticRate(mode, t, y, k, xiDot, flowRate);
  flowRates(t, y, k, adot, xiDot, flowRate, r);
}

void OdeSystem::flowRates(double t, const double* y, const Kinematics& k, double adot, double xiDot,
                          double flowRate, Rates& r) const {
  std::visit([&](const auto& kind) { flowRates(kind, t, y, k, adot, xiDot, flowRate, r); }, elastic_);
}

template <class Kind>
void OdeSystem::flowRates(const Kind& elastic, double t, const double* y, const Kinematics& k, double adot,
                          double xiDot, double flowRate, Rates& r) const {
  const MaterialSpec& m = model_.spec();
  const MieGruneisen& eos = model_.eos();
  const double rho0 = eos.rho0, Cv = m.Cv, gamma0 = eos.gamma0;
  const HardeningLaw& law = model_.hardening();
  const double U = y[kU], T = y[kT];
  const double p = eos.pressure(k.J, U);
  const FlowArgs fa{0.0, 0.0, T, p, k.J};  // for the shear ratio G(p, T, J)/G0 only: alpha does not enter it
  const double shear = shearRatio(law, fa);
  const double G = m.G * shear;
  const Mat3 Dd = dev(k.D);
  const Mat3 X = elastic.elasticState(fromVoigt(y + kS));  // s (hypoelastic) or Be_bar (neo-Hookean)
  const Mat3 s = elastic.deviator(X, k.J, [G] { return G; });
  const double seq = vonMises(s);
  const bool melted = mode_ == PlasticMode::Melted;

  Mat3 Dp = Mat3::Zero();
  if (melted) Dp = Dd;
  else if (adot > 0.0 && seq > 0.0) Dp = 1.5 * adot * s / seq;
  // The kind's rate form: X' (s' = 2G (D' - Dp) + W s - s W, or Be_bar' of the multiplicative split), and
  // the plastic strain's rate where it is integrated.
  const ElasticRateInputs in{k.D, Dd, k.W, k.J, k.Jdot, G, adot, Dp};
  r.stateDot = melted ? Mat3(Mat3::Zero()) : elastic.stateRate(X, s, seq, in);
  r.epdot = elastic.plasticStrainRate(fromVoigt(y + kEp), in);
  r.adot = usesXi() ? xiDot : adot;

  // SPEC §3.3: phi' = (J/rho0) sigma_y(0; alphaDot, T, p) alphaDot, or beta seq alphaDot (TaylorQuinney).
  const double phidot = adot > 0.0 && !melted ? dissipationPerAlpha(k.J, T, p, seq, flowRate, y) * adot : 0.0;
  const double work = (k.J / rho0) * (ddot(s, k.D) - p * k.D.trace());
  const double Tthermoelastic = -gamma0 * T * k.Jdot;
  // The heat balance per unit time (thermal.hpp heatBalance, shared with incremental); the Rayleigh line of
  // a shock prescribes the heat.
  const RayleighLine* line = constraints_.rayleigh();
  const ThermalMode mode = line ? ThermalMode::PrescribedHeating : plan_.effectiveThermalMode();
  double heat = 0.0, Tprescribed = 0.0;
  if (line) heat = line->heatRate(k.J, k.Jdot, rho0, work);
  else if (mode == ThermalMode::PrescribedHeating) heat = plan_.heatRate();
  else if (mode == ThermalMode::PrescribedTemperature) Tprescribed = plan_.temperatureRate(t);
  const HeatBalance balance = heatBalance(mode, Cv, 0.0, Tthermoelastic, phidot, heat, Tprescribed);
  const double qdot = balance.Q;
  double Tdot = balance.T;
  if (!model_.temperatureActive()) Tdot = 0.0;
  r.phidot = phidot;
  r.qdot = qdot;
  r.Udot = work + qdot;
  r.Tdot = Tdot;
  r.pdot = eos.dPressure_dJ(k.J) * k.Jdot + eos.dPressure_dU(k.J) * r.Udot;
  // s' from X' (the neo-Hookean s = G0 (G/G0)(p, T, J) dev(Be_bar)/J also moves with (G/G0)').
  r.sdot = elastic.deviatorRate(X, r.stateDot, s, m.G, shear, in, [&] {
    const FlowSlopes gs = shearRatioSlopes(law, fa);
    return gs.dP * r.pdot + gs.dT * Tdot + gs.dJ * k.Jdot;
  });
  // sigma' in the path frame (the state's), for mixed control (freeRates only).
  if (!mixedControl()) return;
  r.sigmaDotBase = r.sdot - r.pdot * Mat3::Identity();
}

namespace {
/// freeRates' problem as solveConstraints sees it: x the free F rates, g(x) the controlled components of
/// sigma' in the path frame at (t, y).
template <class Rates>
struct RateControl {
  Rates controlledRates;  ///< (w, g): g = sigma'_controlled at free F rates w
  double bound;
  bool evaluate(const Eigen::VectorXd& w, Eigen::VectorXd& g) {
    controlledRates(w, g);
    return true;
  }
  void accept() {}
  double tolerance() const { return bound; }
  double fdStep(int iteration, const Eigen::VectorXd& v, std::size_t /*j*/) const {
    return iteration == 0 ? 1.0 : 1e-6 * std::max(v.lpNorm<Eigen::Infinity>(), 1.0);
  }
};
}  // namespace

Eigen::VectorXd OdeSystem::freeRates(PlasticMode mode, double t, const double* y, bool& ok) const {
  const std::size_t m = constraints_.size();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m));
  ok = true;
  if (m == 0) return v;
  const Kinematics k0 = kinematics(t, y, v);
  if (!(k0.J > 0.0)) {
    ok = false;
    return v;
  }
  Rates r;
  rates(mode, t, y, k0, r);
  // The targets of sigma'_controlled: the targets' own rates plus the drift from them relaxed over
  // kControlRelaxation of the segment.
  const Eigen::VectorXd b = constraints_.controlled(r.sigmaDotBase);
  const Mat3 sigBase = deviatorOf(y, k0) - model_.eos().pressure(k0.J, y[kU]) * Mat3::Identity();
  const double tau = std::max(kControlRelaxation * (plan_.tEnd() - plan_.tStart()), 1e-300);
  const Eigen::VectorXd target = constraints_.targetRates() - constraints_.residual(sigBase, t) / tau;
  auto controlledRates = [&](const Eigen::VectorXd& w, Eigen::VectorXd& g) {
    const Kinematics kw = kinematics(t, y, w);
    Rates rw;
    rates(mode, t, y, kw, rw);
    g = constraints_.controlled(rw.sigmaDotBase);
  };
  RateControl<decltype(controlledRates)> control{controlledRates,
                                                 kControlRateBound * (target.lpNorm<Eigen::Infinity>() + b.lpNorm<Eigen::Infinity>()) + 1e-300};
  const ConstraintSolveOutcome o = solveConstraints(control, v, b, target, kRateSolve);
  ok = o.status != ConstraintSolveOutcome::Status::NonFiniteStep && v.allFinite();
  return v;
}

int OdeSystem::rhs(double t, const double* y, double* ydot) const {
  const std::size_t m = plan_.freeComponents().size();
  bool ok = true;
  const Eigen::VectorXd v = freeRates(mode_, t, y, ok);
  if (!ok) return 1;
  Rates r;
  const Kinematics k = kinematics(t, y, v);
  if (!(k.J > 0.0)) return 1;
  rates(mode_, t, y, k, r);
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

// ------------------------------------------------------------------ events and modes

void OdeSystem::setTolerance(double rtol, double atol) {
  // Yield onset is located at seq = sigma_y (1 + surfaceTol): far below the requested accuracy, far
  // above round-off (a state left on the surface and carried by a rigid spin must not re-fire).
  surfaceTol_ = std::clamp(1e-3 * rtol, 1e-10, 1e-8);
  // Melt and solidification share the threshold meltT_; each fires a band's width past it, so the state an
  // event leaves exactly on one guard's root (the root is located to an ulp of t, where T no longer moves
  // by an ulp) is strictly inside the other's.  Without the band the opposite guard starts at exactly 0,
  // which CVODE reports as a root at t + 1 ulp: solidify | melt at one instant, and the point then stays
  // melted to the end of the segment, 224 K below Tm (review4 D1, cvode-bdf at rtol <= 1e-11).  The band
  // is far below the requested accuracy and about 1e3 ulps of T at its narrowest.
  meltBand_ = std::clamp(1e-3 * rtol, 1e-13, 1e-8);
  // The invariants hold to this relative amount after every accepted step.
  invariantTol_ = std::max(kInvariantFactor * rtol, 1e-8);
  // The noise of phi and of the alpha state at the 1 % strain's absolute scales (scales()), whatever
  // the segment's bounds: the thresholds validated before those bounds tightened phi's and alpha's tolerance.
  phiNoise_ = 10.0 * atol * energyScale();
  alphaNoise_ = kAlphaNoiseFactor * atol;
  reachNoise_ = kReachNoiseFactor * atol;
}

std::vector<ModeEvent> OdeSystem::buildEvents(PlasticMode m) const {
  using K = EventKind;
  using P = PlasticMode;
  std::vector<ModeEvent> e = {
      {K::CompressionLimit, "compression limit", -1, true, m},
      {K::ZeroTemperature, "zero temperature", -1, true, m},
  };
  switch (m) {
    case P::Elastic:
      if (plastic_) e.push_back({K::YieldOnset, "yield onset", +1, false, P::RateIndependent});
      break;
    case P::RateIndependent:
      e.push_back({K::Unloading, "elastic unloading", -1, false, P::Elastic});
      if (rateDependent_) e.push_back({K::FasterThanStatic, "rate above the static range", +1, false, P::Viscoplastic});
      break;
    case P::Viscoplastic:
      e.push_back({K::StaticSurface, "stress down to the static surface", -1, false, P::RateIndependent});
      if (hasCap_) e.push_back({K::CappedSurface, "stress up to the capped surface", +1, false, P::RateCapped});
      break;
    case P::RateCapped:
      e.push_back({K::SlowerThanCap, "rate below the cap", -1, false, P::Viscoplastic});
      break;
    case P::Melted:
      e.push_back({K::Solidify, "solidification", +1, false, P::Elastic});
      return e;
  }
  if (melts_) e.push_back({K::Melt, "melt", +1, false, P::Melted});
  if (m != P::Elastic && mixedControl()) e.push_back({K::FlowRunaway, "plastic flow running away", +1, true, m});
  return e;
}

const std::vector<ModeEvent>& OdeSystem::eventsOf(PlasticMode m) const {
  return events_[static_cast<int>(m)];
}

OdeSystem::Kinematics OdeSystem::modeKinematics(PlasticMode m, double t, const double* y) const {
  bool ok = true;
  const Eigen::VectorXd v = freeRates(m, t, y, ok);
  return kinematics(t, y, ok ? v : Eigen::VectorXd::Zero(v.size()));
}

double OdeSystem::guard(EventKind e, double t, const double* y, const Kinematics& k, ConsistencyAt* shared) const {
  const HardeningLaw& law = model_.hardening();
  auto seqMinusYield = [&](double rate) { return vonMises(deviatorOf(y, k)) - flowStress(law, flowArgs(y, k, rate)); };
  // The static surface's guards: seq - sigma_y(0) -/+ surfaceTol sigma_y(0), sigma_y(0) evaluated once.
  auto offStaticSurface = [&](double side) {
    const double sy = flowStress(law, flowArgs(y, k, 0.0));
    return (vonMises(deviatorOf(y, k)) - sy) + side * surfaceTol_ * sy;
  };
  ConsistencyAt own;
  ConsistencyAt& ri = shared ? *shared : own;
  auto riRate = [&] {
    if (!ri.known) {
      ri.rate = consistencyRate(PlasticMode::RateIndependent, t, y, k, ri.xiRate);
      ri.known = true;
    }
    return ri.rate;
  };
  switch (e) {
    case EventKind::CompressionLimit:
      return std::isfinite(etaMax_) ? kEtaLimitFraction * etaMax_ - (1.0 - k.J) : 1.0;
    case EventKind::ZeroTemperature: return y[kT];
    case EventKind::YieldOnset:
      // At seq = sigma_y (1 + surfaceTol): a state left on the surface by unloading does not re-fire.
      return offStaticSurface(-1.0);
    case EventKind::Unloading: {
      const double c = riRate();
      return usesXiIn(PlasticMode::RateIndependent) ? ri.xiRate : c;
    }
    case EventKind::FasterThanStatic:
      return riRate() - rateRange(law, flowArgs(y, k, 0.0)).low;
    case EventKind::StaticSurface:
      // At seq = sigma_y(0) (1 - surfaceTol), as YieldOnset's: a rate law whose overstress is within the
      // state's own noise (Johnson-Cook with Cjc 1e-8: C ln(edot/ep0) sigma_y = 6 Pa for copper) does not
      // cross back and forth at the restart point (CV_ILL_INPUT, "root found at and very near t").
      return offStaticSurface(+1.0);
    case EventKind::CappedSurface: return seqMinusYield(std::numeric_limits<double>::infinity());
    case EventKind::SlowerThanCap: {
      double xiRate = 0.0;
      return consistencyRate(PlasticMode::RateCapped, t, y, k, xiRate) - rateRange(law, flowArgs(y, k, 0.0)).high;
    }
    case EventKind::Melt: return y[kT] - meltT_ * (1.0 + meltBand_);
    case EventKind::Solidify: return meltT_ * (1.0 - meltBand_) - y[kT];
    case EventKind::FlowRunaway: {
      double xiDot = 0.0, flowRate = 0.0;
      const double adot = mode_ == PlasticMode::RateIndependent ? riRate() : plasticRate(mode_, t, y, k, xiDot, flowRate);
      return std::min(adot * plan_.segment().duration / kRunawayStrain - 1.0, 1e3);  // finite for the root finder
    }
  }
  return 1.0;
}

double OdeSystem::guardTolerance(EventKind e, const double* y, const Kinematics& k) const {
  const HardeningLaw& law = model_.hardening();
  switch (e) {
    case EventKind::YieldOnset:
    case EventKind::StaticSurface:
    case EventKind::CappedSurface:
      return 2.0 * surfaceTol_ * std::max(flowStress(law, flowArgs(y, k, 0.0)), 1.0);
    case EventKind::Unloading:
    case EventKind::FasterThanStatic:
    case EventKind::SlowerThanCap: {
      // A rate: against the deviatoric strain rate of the path and the law's own range.
      const Mat3 Dd = dev(k.D);
      const double edot = equivalentStrain(Dd);
      const RateRange r = rateDependent_ ? rateRange(law, flowArgs(y, k, 0.0)) : RateRange{};
      double scale = edot;
      if (std::isfinite(r.low)) scale = std::max(scale, r.low);
      return 1e-9 * std::max(scale, 1e-300);
    }
    default: return 0.0;
  }
}

PlasticMode OdeSystem::classify(double t, const double* y, bool solidifying, bool onSurface) const {
  const HardeningLaw& law = model_.hardening();
  const double inf = std::numeric_limits<double>::infinity();
  if (melts_ && !solidifying && y[kT] >= meltT_) return PlasticMode::Melted;
  if (!plastic_) return PlasticMode::Elastic;
  // Loading is judged on the elastic predictor (the free, stress-controlled F rates of an elastic step);
  // a consistency rate compared with a threshold of the law's rate range is the one the mode itself
  // flows at, with its own free F rates (as its guards see it once entered, roots()).  Under stress
  // control the two differ: the free components take up the plastic flow (uniaxial stress, perfectly
  // plastic: the elastic predictor's rate is 3K/(3K + G) of the flowing one, physics-fuzz case 023).
  const Kinematics k = modeKinematics(PlasticMode::Elastic, t, y);
  const bool mixed = mixedControl();
  const double seq = vonMises(deviatorOf(y, k));
  const FlowArgs fa = flowArgs(y, k, 0.0);
  const double sy = flowStress(law, fa);
  const RateRange range = rateDependent_ ? rateRange(law, fa) : RateRange{};
  double xiRate = 0.0;
  if (hasCap_ && seq >= flowStress(law, flowArgs(y, k, inf)) * (1.0 - surfaceTol_) &&
      consistencyRate(PlasticMode::RateCapped, t, y, mixed ? modeKinematics(PlasticMode::RateCapped, t, y) : k,
                      xiRate) > range.high)
    return PlasticMode::RateCapped;  // on the capped surface and loading faster than its rate
  // Outside the static surface a rate-dependent law flows at its overstress rate, whatever the
  // loading direction (unloading from a shocked state keeps flowing until seq falls to sigma_y).
  // A state an event put on the static surface is judged on its consistency rate alone.
  if (!onSurface && rateDependent_ && seq > sy * (1.0 + surfaceTol_)) return PlasticMode::Viscoplastic;
  if (!onSurface && seq < sy * (1.0 - surfaceTol_)) return PlasticMode::Elastic;
  const double c = consistencyRate(PlasticMode::RateIndependent, t, y, k, xiRate);
  const bool loading = usesXiIn(PlasticMode::RateIndependent) ? xiRate > 0.0 : c > 0.0;
  if (!loading) return PlasticMode::Elastic;
  if (!rateDependent_) return PlasticMode::RateIndependent;
  const double cFlowing =
      mixed ? consistencyRate(PlasticMode::RateIndependent, t, y, modeKinematics(PlasticMode::RateIndependent, t, y), xiRate)
            : c;
  return cFlowing > range.low ? PlasticMode::Viscoplastic : PlasticMode::RateIndependent;
}

bool OdeSystem::selectMode(double t, double* y, const std::vector<EventKind>& fired) {
  const PlasticMode old = mode_;
  // The candidate: the target of the event that fired (its guard sits on its threshold, so its
  // direction, not a re-evaluation to round-off, decides), else the state's own classification.
  auto firedKind = [&](EventKind e) { return std::find(fired.begin(), fired.end(), e) != fired.end(); };
  PlasticMode next = classify(t, y, firedKind(EventKind::Solidify),
                              firedKind(EventKind::YieldOnset) || firedKind(EventKind::StaticSurface));
  for (EventKind e : fired)
    for (const ModeEvent& ev : eventsOf(old))
      if (ev.kind == e && !ev.failure) {
        if (e == EventKind::Melt || e == EventKind::CappedSurface || e == EventKind::SlowerThanCap ||
            e == EventKind::FasterThanStatic || e == EventKind::Unloading)
          next = ev.target;
      }
  // Enter a mode only if every exit guard is on its inside; else follow the guard that is past.
  PlasticMode visited[8];
  int nVisited = 0;
  for (int iter = 0; iter < 8; ++iter) {
    visited[nVisited++] = next;
    const ModeEvent* past = nullptr;
    // The guards as roots() will evaluate them in that mode: with its own free F rates.
    const Kinematics k = modeKinematics(next, t, y);
    for (const ModeEvent& ev : eventsOf(next)) {
      if (ev.failure) continue;
      const double g = guard(ev.kind, t, y, k);
      if (ev.direction * g > guardTolerance(ev.kind, y, k)) {
        past = &ev;
        break;
      }
    }
    if (!past) break;
    PlasticMode to = past->target;
    if (past->kind == EventKind::StaticSurface || past->kind == EventKind::Solidify) to = classify(t, y, past->kind == EventKind::Solidify, false);
    if (to == PlasticMode::Viscoplastic && past->kind == EventKind::StaticSurface) to = PlasticMode::Elastic;
    if (std::find(visited, visited + nVisited, to) != visited + nVisited) {
      // No mode has every guard inside (the state is off the surface by more than the event
      // tolerance): below the static surface the point is elastic, above it it flows viscoplastically.
      const double seq = vonMises(deviatorOf(y, k));
      next = seq < flowStress(model_.hardening(), flowArgs(y, k, 0.0)) || !rateDependent_ ? PlasticMode::Elastic
                                                                                        : PlasticMode::Viscoplastic;
      break;
    }
    next = to;
  }
  enterMode(next, y);
  return mode_ != old;
}

void OdeSystem::enterMode(PlasticMode next, double* y) {
  const PlasticMode old = mode_;
  const double alpha = alphaOf(y);
  mode_ = next;
  y[kA] = usesXi() ? std::pow(alpha, xiN_) : alpha;
  if (mode_ == PlasticMode::Melted && old != PlasticMode::Melted) {
    // Melt: the deviator relaxes at once (as incremental): s = 0, or Be_bar = I.
    for (int i = 0; i < 6; ++i) y[kS + i] = 0.0;
  }
}

std::string OdeSystem::failureMessage(EventKind e) const {
  std::ostringstream o;
  if (e == EventKind::CompressionLimit)
    o << "compression limit reached: eta -> eta_max = " << etaMax_
      << " (the MG denominator 1 - S1 eta - S2 eta^2 - S3 eta^3 vanishes)";
  else if (e == EventKind::FlowRunaway)
    o << "the plastic flow ran away under the prescribed stresses: at its rate the segment would take a plastic "
         "strain above "
      << kRunawayStrain << " (the stress targets exceed what the material can carry, e.g. near melt)";
  else
    o << "temperature reached 0 K";
  return o.str();
}

std::optional<std::string> OdeSystem::softeningInstability(double t, const double* y) const {
  if (!plastic_) return std::nullopt;
  const Kinematics& k = kinematicsAt(t, y);
  const double H = flowSlopes(model_.hardening(), flowArgs(y, k, 0.0)).dAlpha;
  const double G = shearModulus(y, k);
  if (!(H <= -3.0 * G)) return std::nullopt;
  std::ostringstream o;
  constexpr double kMPa = 1e6;  // the model's stresses are in Pa
  o << "the hardening law softens faster than the material unloads elastically: d sigma_y/d alpha = " << H / kMPa
    << " MPa at alpha = " << alphaOf(y) << ", at or below -3G = " << -3.0 * G / kMPa
    << " MPa, so rate-independent flow has no continuous solution here (a snap-back) and no tolerance repairs it; "
       "soften more gently (e.g. a smaller |Khard|) or use --integrator incremental, whose return map jumps to the "
       "softened surface";
  return o.str();
}

std::optional<std::string> OdeSystem::thermalSingularity(double t, const double* y, double h, double rtol) const {
  const HardeningLaw& law = model_.hardening();
  const std::optional<double> Ts = infiniteThermalSlopeAt(law);
  if (!plastic_ || !isFlowing(mode_) || !model_.temperatureActive() || !Ts) return std::nullopt;
  // T within a rounding of Ts, and moving: T' h below half a rounding of T (its increments round to 0).
  const double T = y[kT];
  const double inf = std::numeric_limits<double>::infinity();
  const double ulp = std::nextafter(*Ts, inf) - *Ts;
  if (!(std::abs(T - *Ts) <= ulp)) return std::nullopt;
  const Kinematics& k = kinematicsAt(t, y);
  Rates r;
  rates(mode_, t, y, k, r);
  if (!(r.Tdot != 0.0 && std::abs(r.Tdot) * h < 0.5 * ulp)) return std::nullopt;
  // The flow stress's change between Ts and the next representable temperature above it (the slope is
  // infinite on that side, 0 on the other), whichever way T moves.
  FlowArgs atTs = flowArgs(y, k, 0.0), aboveTs = atTs;
  atTs.T = *Ts;
  aboveTs.T = *Ts + ulp;
  const double sy = flowStress(law, atTs);
  const double jump = sy > 0.0 ? std::abs(flowStress(law, aboveTs) - sy) / sy : 0.0;
  if (!(jump > rtol)) return std::nullopt;
  std::ostringstream o;
  o << "the flow stress has an infinite slope in T at T = " << *Ts
    << " K (Johnson-Cook with mjc < 1: Theta = 1 - T*^m at T* = 0), where it changes by " << jump
    << " of itself between T and the next representable temperature, " << jump / rtol
    << " times rtol: the integrator's error test passes no step that moves T by one rounding (T held at " << T
    << " K in steps of " << h << " s); loosen --rtol or use another integrator";
  return o.str();
}

const OdeSystem::Kinematics& OdeSystem::kinematicsAt(double t, const double* y) const {
  StateKinematics& c = lastKinematics_;
  const int n = size();
  if (c.valid && c.t == t && c.mode == mode_ && std::equal(y, y + n, c.y.begin())) return c.k;
  bool ok = true;
  const Eigen::VectorXd v = freeRates(mode_, t, y, ok);
  c.k = kinematics(t, y, ok ? v : Eigen::VectorXd::Zero(v.size()));
  c.valid = true;
  c.t = t;
  c.mode = mode_;
  c.y.assign(y, y + n);  // reuses the buffer
  return c.k;
}

void OdeSystem::roots(double t, const double* y, double* g) const {
  const Kinematics k = kinematicsAt(t, y);
  const auto& ev = events();
  ConsistencyAt shared;  // elastic unloading and the static range's end read the same rate
  for (std::size_t i = 0; i < ev.size(); ++i) g[i] = guard(ev[i].kind, t, y, k, &shared);
}

void InvariantResiduals::merge(const InvariantResiduals& o) {
  yieldExcess = std::max(yieldExcess, o.yieldExcess);
  surfaceDistance = std::max(surfaceDistance, o.surfaceDistance);
  alphaDecrease = std::max(alphaDecrease, o.alphaDecrease);
  dissipationDecrease = std::max(dissipationDecrease, o.dissipationDecrease);
  plasticJump = std::max(plasticJump, o.plasticJump);
  dissipationMismatch = std::max(dissipationMismatch, o.dissipationMismatch);
  stressTarget = std::max(stressTarget, o.stressTarget);
  rejected += o.rejected;
}

std::optional<InvariantViolation> OdeSystem::checkStep(double t0, const double* y0, double t1, const double* y1,
                                                       InvariantResiduals& res) const {
  const double eps = invariantTol_;
  std::optional<InvariantViolation> bad;
  auto report = [&](const char* name, double amount, double limit, double& worst) {
    worst = std::max(worst, amount);
    if (amount > limit && !bad) bad = InvariantViolation{name, amount, limit};
  };
  bool ok = true;
  const Kinematics k1 = kinematicsAt(t1, y1);  // as the guards at the step's end had it
  const HardeningLaw& law = model_.hardening();
  const double a0 = alphaOf(y0), a1 = alphaOf(y1);
  // alpha and phi never decrease (dissipation >= 0): only their local integration error, rtol of their
  // value, may take them back.
  const double rtol = eps / kInvariantFactor;
  report("alpha non-decreasing", std::max(a0 - a1, 0.0), rtol * std::max(a1, 1e-12), res.alphaDecrease);
  report("dissipation non-negative", std::max(y0[kPhi] - y1[kPhi], 0.0),
         rtol * std::max(std::abs(y1[kPhi]), 1e-12 * model_.eos().C0 * model_.eos().C0), res.dissipationDecrease);
  if (plastic_ && mode_ != PlasticMode::Melted) {
    const double seq = vonMises(deviatorOf(y1, k1));
    const double inf = std::numeric_limits<double>::infinity();
    double xiDot = 0.0, flowRate = 0.0;
    const double rate1 = plasticRate(mode_, t1, y1, k1, xiDot, flowRate);
    // seq <= sigma_y(alpha, alphaDot, T, p): the largest flow stress the law allows at this state: its
    // capped surface (SL: Y_T <= Y_P), else its value at the current rate.  Viscoplastic flow without a
    // cap (Johnson-Cook) has seq = sigma_y(rate) by construction: the bound is seq itself.  With a cap
    // the viscoplastic rate saturates at the cap's rate, and a seq above the capped surface is a
    // missed hand-over to RateCapped (physics-fuzz case 023: seq 397.5 MPa against 163.5).
    const double syMax = hasCap_ ? flowStress(law, flowArgs(y1, k1, inf))
                         : mode_ == PlasticMode::Viscoplastic ? seq
                                                              : flowStress(law, flowArgs(y1, k1, std::max(rate1, 0.0)));
    const double sy0 = std::max(flowStress(law, flowArgs(y1, k1, 0.0)), 1e-300);
    // Events are located in time to about 1e3 round-offs of t: a fast rise late in a path moves the
    // stress by |seq'| times that while the event is being located.  That widening of eps costs a
    // second evaluation of the rates, so it is computed only for a residual beyond eps (the limit
    // and the verdict are the same as if it were always computed).
    double locatedWidth = -1.0;
    auto located = [&](double amount, double margin) {
      if (amount <= eps + margin) return eps + margin;
      if (locatedWidth < 0.0) {
        Rates r1;
        flowRates(t1, y1, k1, 0.0, 0.0, 0.0, r1);  // the elastic rate bounds how fast seq moves toward the surface
        const Mat3 s1 = deviatorOf(y1, k1);
        const double seqRate =
            seq > 0.0 ? std::abs(1.5 * ddot(s1, r1.sdot) / seq) : std::sqrt(1.5 * ddot(r1.sdot, r1.sdot));
        locatedWidth = seqRate * 1e3 * std::numeric_limits<double>::epsilon() * std::abs(t1) / sy0;
      }
      return eps + locatedWidth + margin;
    };
    const double excess = std::max(seq - syMax, 0.0) / sy0;
    report("seq <= sigma_y", excess, located(excess, 0.0), res.yieldExcess);
    if (mode_ == PlasticMode::Viscoplastic) {
      // Viscoplastic flow is overstress flow: seq stays on or above the static surface (its exit event
      // fires where it falls to it), so a step that lands below it has jumped past the event.
      const double below = std::max(sy0 - seq, 0.0) / sy0;
      report("seq on or above the static surface while flowing viscoplastically", below,
             located(below, 2.0 * surfaceTol_), res.surfaceDistance);
    }
    if (mode_ == PlasticMode::RateIndependent || mode_ == PlasticMode::RateCapped) {
      const double syFlow = flowStress(law, flowArgs(y1, k1, mode_ == PlasticMode::RateCapped ? inf : 0.0));
      const double off = std::abs(seq - syFlow) / std::max(syFlow, 1e-300);
      report("seq on the yield surface while flowing", off, located(off, 0.0), res.surfaceDistance);
    }
    // The step's plastic increment is one its end rates allow (catches a blow-up inside one step).
    if (t1 > t0) {
      // The step-start values are the last accepted step's end values when the step continues it.
      const int n = size();
      const bool cached = stepEnd_.valid && stepEnd_.t == t0 && stepEnd_.mode == mode_ &&
                          static_cast<int>(stepEnd_.y.size()) == n && std::equal(y0, y0 + n, stepEnd_.y.begin());
      double rate0 = stepEnd_.rate, c0 = stepEnd_.c;
      PlasticReach reach0 = stepEnd_.reach;
      if (!cached) {
        const Eigen::VectorXd v0 = freeRates(mode_, t0, y0, ok);
        const Kinematics k0 = kinematics(t0, y0, ok ? v0 : Eigen::VectorXd::Zero(v0.size()));
        double x0 = 0.0, f0 = 0.0;
        rate0 = plasticRate(mode_, t0, y0, k0, x0, f0);
        c0 = dissipationPerAlpha(y0, k0, f0);
        reach0 = plasticReach(y0, k0, vonMises(deviatorOf(y0, k0)));
      }
      // Plus the integrator's error on the alpha state, in alpha: near alpha = 0 with xi = alpha^n (n < 1), a xi
      // error e is an alpha of (xi0 + e)^(1/n) - alpha0 whatever the step (physics-fuzz case 011: xi 1.8e-12
      // after yield onset, alpha 3.8e-15 in every step down to 1e-20 s).
      const double alphaNoise = usesXi() ? std::pow(std::max(y0[kA], 0.0) + alphaNoise_, 1.0 / xiN_) - a0 : alphaNoise_;
      const double allowed = 10.0 * std::max({rate0, rate1, 0.0}) * (t1 - t0) + eps * std::max(a1, 1e-9) + alphaNoise;
      const double jump = a1 - a0;
      report("plastic increment within the step's rates", jump > 0.0 ? jump / allowed : 0.0, 1.0, res.plasticJump);
      // The plastic strain comes out of the deviatoric strain: Dp = Dd - s'/(2G) (hypoelastic, SPEC §3.5;
      // the neo-Hookean Be_bar' likewise), so alpha' = eps_eq(Dp) <= eps_eq(Dd) + seq(s')/(3G) and over the
      // step Delta alpha <= int eps_eq(Dd) dt + the elastic strain the deviator gives back, at most
      // seq0/(3G0) + seq1/(3G1) for a deviator that turns by less than a radian (both with room
      // kReachSlack).  A rate-based bound does not see an alpha that runs far ahead of the stress relaxation
      // its rates imply: a viscoplastic law next to melt, sigma_y ~ 0.3 MPa, flows at rates that allow any
      // increment while the deviator it relaxes holds an alpha of 4e-6 (review4 D1b: at rtol = atol = 1e-3
      // alpha 0.089 -> 0.278 in 1e-14 s after solidification, phi unchanged, seq 15 % high to the end).
      // Its noise is the alpha state's own local tolerance, rtol |y| + atol, kReachNoiseFactor x (not
      // alphaNoise_: that one covers xi's error near alpha = 0, where the elastic reach, the yield
      // strain, is far larger than any increment; nor eps alpha: the drift is made of such steps).
      const PlasticReach reach1 = plasticReach(y1, k1, seq);
      const double stateNoise = reachNoise_ + kReachNoiseFactor * rtol * std::abs(y1[kA]);
      const double reachNoise = usesXi() ? std::pow(std::max(y0[kA], 0.0) + stateNoise, 1.0 / xiN_) - a0 : stateNoise;
      const double reachable = kReachSlack * (std::max(reach0.strainRate, reach1.strainRate) * (t1 - t0) +
                                              reach0.elasticStrain + reach1.elasticStrain) +
                               reachNoise;
      report("plastic increment within the strain the step supplies", jump > 0.0 ? jump / reachable : 0.0, 1.0,
             res.plasticJump);
      // phi' = c alphaDot with c = dissipationPerAlpha > 0, so the step's increments satisfy
      // dphi = c(tau) dalpha for some tau in the step: dphi / dalpha lies between c at the ends (up to
      // kDissipationSlack for a c that is not monotone over the step). alpha (carried as xi = alpha^n
      // for n < 1) and phi are integrated separately, so this catches an alpha that runs ahead of its
      // own rate (physics-fuzz case 015: alpha 2.3x off at rtol 1e-4 with phi right).
      const double c1 = dissipationPerAlpha(y1, k1, flowRate);
      stepEnd_.valid = true;
      stepEnd_.t = t1;
      stepEnd_.mode = mode_;
      stepEnd_.y.assign(y1, y1 + n);  // reuses the buffer: no allocation per step
      stepEnd_.rate = rate1;
      stepEnd_.c = c1;
      stepEnd_.reach = reach1;
      const double dphi = y1[kPhi] - y0[kPhi];
      const double noise = rtol * std::abs(y1[kPhi]) + phiNoise_;
      if (jump > 0.0 && c0 > 0.0 && c1 > 0.0) {
        const double lo = (1.0 - kDissipationSlack) * std::min(c0, c1) * jump - noise;
        const double hi = (1.0 + kDissipationSlack) * std::max(c0, c1) * jump + noise;
        const double scale = std::max(c0, c1) * jump + noise;
        const double off = dphi < lo ? lo - dphi : dphi > hi ? dphi - hi : 0.0;
        report("dissipation increment matches the plastic increment", off / scale, eps, res.dissipationMismatch);
      }
    }
  }
  // Stress targets met.
  if (constraints_.stressControlled()) {
    const Mat3 sig = deviatorOf(y1, k1) - model_.eos().pressure(k1.J, y1[kU]) * Mat3::Identity();
    const double scale = std::max({sig.norm(), plan_.startStressScale(), plastic_ ? initialYield(law) : 0.0,
                                   1e-3 * model_.eos().K0()});
    const Eigen::VectorXd r = constraints_.residual(sig, t1);
    for (Eigen::Index j = 0; j < r.size(); ++j)
      report("stress target", std::abs(r[j]) / scale, std::max(eps, kStressTargetFloor), res.stressTarget);
  }
  return bad;
}

std::vector<double> OdeSystem::breakpoints() const {
  std::vector<double> b;
  const Segment& seg = plan_.segment();
  if (seg.kind != SegmentKind::Table) return b;
  for (double tau : seg.tableTime)
    if (tau > 0.0 && tau < seg.duration) b.push_back(plan_.tStart() + tau);
  return b;
}

std::vector<int> OdeSystem::activeComponents(const double* y0) const {
  const bool reduce = model_.reducedState();
  // No heat enters an adiabatic segment (a shock rise's Rayleigh-line energy control is heat): q' = 0.
  const bool noHeat = reduce && !constraints_.rayleigh() && plan_.effectiveThermalMode() == ThermalMode::Adiabatic;
  // On a Ramp or Hold whose path-frame F (start, target, free components) and deviator are diagonal, D is
  // diagonal and W = 0 in the path frame, so s' (or Be_bar') and the flow direction stay diagonal (SPEC §3.5).
  bool diagonal = reduce &&
                  (plan_.segment().kind == SegmentKind::Ramp || plan_.segment().kind == SegmentKind::Hold);
  if (diagonal) {
    for (double t : {plan_.tStart(), plan_.tEnd()}) {
      const Mat3 F = plan_.Fprescribed(t);
      diagonal = diagonal && F(0, 1) == 0.0 && F(0, 2) == 0.0 && F(1, 0) == 0.0 && F(1, 2) == 0.0 && F(2, 0) == 0.0 &&
                 F(2, 1) == 0.0;
    }
    for (int c : plan_.freeComponents()) diagonal = diagonal && c / 3 == c % 3;
    for (int i = 3; i < 6; ++i) diagonal = diagonal && y0[kS + i] == 0.0;
  }
  std::vector<int> a;
  for (int i = 0; i < size(); ++i) {
    const bool deviatoric = (i >= kS && i < kS + 6) || i == kA || i == kPhi || (i >= kEp && i < kEp + 6);
    if (deviatoric && !model_.deviatoricActive()) continue;
    // The plastic strain: the neo-Hookean kind computes it from Be_bar; for the hypoelastic one no output reads it (only
    // nairnCompat's 2015 F, an `incremental` feature, does).
    if (i >= kEp && i < kEp + 6 && (!carriesPlasticStrain(elastic_) || reduce)) continue;
    if (i == kT && !model_.temperatureActive()) continue;
    if (i == kQ && noHeat) continue;
    if (diagonal && i >= kS + 3 && i < kS + 6) continue;
    a.push_back(i);
  }
  return a;
}

std::vector<double> OdeSystem::scales() const {
  const MieGruneisen& e = model_.eos();
  std::vector<double> sc(static_cast<std::size_t>(size()), 1.0);
  // The absolute floors are those of a 1 % strain: K0/100 for the deviator, the elastic energy
  // K0 (1e-2)^2 / rho0 = 1e-4 C0^2 for U, phi and q (a floor of C0^2 held small-strain paths, whose
  // energies are hundreds of J/kg, to 1e-6 of their U: issue 8, G), 1 for alpha.  Each column's error is
  // judged against its own largest value, so U, q and phi are not above what the segment can change them by
  // (segmentBounds): U starts at 0 and on a path of strains ~1e-5 reaches 1e-3 J/kg, a millionth of
  // 1e-4 C0^2 (review 3, D1: cvode-bdf at the default rtol 1e-10 was 1.2e-6 off in U, 1.2e4 rtol, and
  // verify's energy check failed).  Every segment straining more than ~0.6 % keeps 1e-4 C0^2.
  const double energy = energyScale();
  const double stateScale = std::visit([&](const auto& kind) { return kind.stateScale(e.K0()); }, elastic_);
  for (int i = 0; i < 6; ++i) sc[static_cast<std::size_t>(kS + i)] = stateScale;
  sc[kU] = std::min(energy, bounds_.energy);
  sc[kT] = model_.Tref();
  sc[kPhi] = std::min(energy, bounds_.dissipation);
  sc[kQ] = sc[kU];
  // alpha likewise on a segment straining less than kTinyStrain (its bound below it): copper yielding
  // in a 0.1 % compression reaches alpha = 3e-6, and with atol x 1 it and phi were 100 - 2300 rtol off
  // for every integrator at rtol 1e-4 ... 1e-12 (tests/tolerance/copper_tiny_plastic_*.path).  The same
  // scale serves xi = alpha^n where it is carried (xi <= bound^n: tighter than xi needs).  There phi's
  // scale is kDissipationShare of its bound: phi = int (J/rho0) sigma_y alpha' dt is a quadrature that no
  // rate reads, so nothing damps its error (its global error is the sum of its local errors, over
  // hundreds of steps), and a barely yielding segment dissipates 1e-3 of its bound (the plastic strain is
  // that fraction of the strain path).  Above kTinyStrain alpha and phi keep their scales: the
  // tolerances of the paths that yield fully are as they were.
  if (bounds_.plasticStrain < kTinyStrain) {
    sc[kA] = bounds_.plasticStrain;
    sc[kPhi] *= kDissipationShare;
  }
  return sc;
}

double OdeSystem::energyScale() const {
  const MieGruneisen& e = model_.eos();
  return kEnergyScaleStrain2 * e.C0 * e.C0;
}

OdeSystem::SegmentBounds OdeSystem::segmentBounds() const {
  const Segment& seg = plan_.segment();
  // Under stress control the free F components' strain is not known beforehand.  A shock's rise is the
  // jump's construction, integrated tighter than the path and iterated on (no row of it is output): the
  // elastic precursor's search integrates rises of strains ~1e-3 (copper_shock_release), where a tighter U
  // took 8-16 % more cvode-bdf steps (up to 4 % for the others) for byte-identical rows.
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (mixedControl() || seg.kind == SegmentKind::Shock || seg.shockRise) return {inf, inf, inf};
  const MieGruneisen& e = model_.eos();
  const double t0 = plan_.tStart(), t1 = plan_.tEnd();
  std::vector<double> ts = breakpoints();
  for (int k = 0; k <= kBoundSamples; ++k) ts.push_back(t0 + (t1 - t0) * k / kBoundSamples);
  std::sort(ts.begin(), ts.end());
  const bool prescribedT = plan_.effectiveThermalMode() == ThermalMode::PrescribedTemperature;
  const auto temperature = [&](double t) { return prescribedT ? plan_.temperatureAt(t) : plan_.temperatureAt(t0); };
  // delta = int |F'| dt (Frobenius; the chords of the samples, exact on Ramps and Tables), the strain
  // path: |D| ~ |F'| for F ~ I, where the energy bound is the one in force.  strainPath = int |D| dt with
  // D = sym(F' F^-1) (each chord's at its midpoint's F), for alpha, whose bound may be in force at any F.
  double delta = 0.0, strainPath = 0.0, Tpath = 0.0, Tmax = temperature(t0);
  for (std::size_t k = 1; k < ts.size(); ++k) {
    const Mat3 dF = plan_.Fprescribed(ts[k]) - plan_.Fprescribed(ts[k - 1]);
    const Mat3 L = dF * plan_.Fprescribed(0.5 * (ts[k] + ts[k - 1])).inverse();
    delta += dF.norm();
    strainPath += (0.5 * (L + L.transpose())).norm();
    Tpath += std::abs(temperature(ts[k]) - temperature(ts[k - 1]));
    Tmax = std::max(Tmax, temperature(ts[k]));
  }
  // The mechanical work |int (J/rho0) sigma:D dt| <= max|sigma| delta / rho0, with |sigma| <= |sigma_0| + 3K |eps|
  // (isotropic elasticity: |lambda tr(eps) I + 2G eps| <= (3 lambda + 2G) |eps| = 3K |eps|, SPEC §3.1's K0 at
  // small strain), |sigma_0| <= 3 max|sigma_0,ij| (Frobenius of a 3x3 matrix).
  const double sigma0 = 3.0 * plan_.startStressScale();
  const double work = (sigma0 + 3.0 * e.K0() * delta) * delta / e.rho0;
  // The dissipation is at most the work plus the deviator's stored elastic energy s:s / (4 G rho0) that a
  // relaxing deviator gives up (|s| <= |sigma_0|).
  const double G = model_.spec().G;
  const double stored = G > 0.0 ? sigma0 * sigma0 / (4.0 * G * e.rho0) : 0.0;
  double heat = 0.0;
  const double Cv = model_.spec().Cv;
  switch (plan_.effectiveThermalMode()) {
    case ThermalMode::Adiabatic: break;  // q = 0: U' = (J/rho0) sigma:D
    case ThermalMode::PrescribedHeating: heat = std::abs(plan_.heatRate()) * seg.duration; break;
    case ThermalMode::Isothermal:
    case ThermalMode::PrescribedTemperature:
      // q holds T to its prescription (SPEC §3.3: Cv T' = -Cv gamma0 T J' + phi' + q'): Cv times T's path, the
      // thermoelastic heat Cv gamma0 T |J'| with |J'| = J |tr D| <= sqrt(3) |D|, and the dissipation.
      heat = Cv * (Tpath + e.gamma0 * Tmax * std::sqrt(3.0) * delta) + work + stored;
      break;
  }
  // The plastic strain: s' = 2G (D' - D^p) with D^p = lambda s/|s|, lambda >= 0 (SPEC §3.2, G constant), so
  // |s|' = 2G (D':s/|s| - lambda) and alpha' = sqrt(2/3) lambda <= |D| - |s|'/2G: over the segment at most the
  // strain path plus the start deviator's elastic strain |s_0| / 2G, all of which relaxation can turn plastic
  // (a scale, not a guarantee where G varies or for the neo-Hookean kind).
  const double plastic = G > 0.0 ? strainPath + plan_.startDeviatorNorm() / (2.0 * G) : 0.0;
  const double energyFloor = kBoundFloorStrain * kBoundFloorStrain * e.C0 * e.C0;
  return {std::max(work + heat, energyFloor), std::max(work + stored, energyFloor), std::max(plastic, kBoundFloorStrain)};
}

double OdeSystem::controlledStrainTolerance(double t, const double* y, double rtol, double atol) const {
  const Kinematics k = kinematics(t, y, Eigen::VectorXd::Zero(static_cast<Eigen::Index>(constraints_.size())));
  const MieGruneisen& e = model_.eos();
  const Mat3 sigma = deviatorOf(y, k) - e.pressure(k.J, y[kU]) * Mat3::Identity();
  const double stress = std::max({constraints_.controlled(sigma).lpNorm<Eigen::Infinity>(),
                                  constraints_.targets(plan_.tStart()).lpNorm<Eigen::Infinity>(),
                                  constraints_.targets(plan_.tEnd()).lpNorm<Eigen::Infinity>()});
  // The bulk modulus K = -J dp/dJ (SPEC §3.1) at the state, not below K0; one free normal component alone
  // meets the uniaxial-strain modulus K + 4G/3.
  const double modulus = std::max(-k.J * e.dPressure_dJ(k.J), e.K0()) + 4.0 / 3.0 * model_.spec().G;
  return std::min((rtol * stress + atol * kStrainScale * e.K0()) / modulus, rtol + atol);
}

}  // namespace mgd
