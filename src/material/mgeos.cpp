#include "mgd/material/mgeos.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace mgd {

namespace {

/// Relative tolerance of the return map on Delta alpha; far below any step error.
constexpr double kReturnTolerance = 1e-13;
constexpr int kReturnMaxIterations = 200;

std::string describe(const PointState& s) {
  std::ostringstream o;
  o.precision(6);
  o << "t = " << s.t << " s, J = " << s.J() << ", p = " << s.p * 1e-6 << " MPa, T = " << s.T
    << " K, alpha = " << s.alpha;
  return o.str();
}

bool isLinearWithoutFloor(const HardeningLaw& law, double& H, double& y0) {
  const auto* lin = std::get_if<LinearHardening>(&law);
  if (!lin || lin->hardeningModulus() < 0.0 || lin->yield < lin->yieldMin) return false;
  H = lin->hardeningModulus();
  y0 = lin->yield;
  return true;
}

/// nairnCompat return map: NairnMPM 2015 HardeningLawBase::SolveForLambdaBracketed for the laws
/// without a closed form (notes §3.1, §7.8), in its variable lambda (Delta alpha = sqrt(2/3) lambda)
/// with g(lambda) = ||s_trial|| - 2G lambda - sqrt(2/3) K. Bracket [0, ||s_trial||/(2G sqrt(2/3))],
/// safe Newton started at the midpoint, stop when |step/lambda| < 1e-4 or after 21 iterations. As in
/// that code the bracket end is moved to the NEW iterate by the sign of g at the OLD one, so after a
/// Newton step that stops short of the root the bisections close in on that iterate: lambda is then
/// below the root and the stress stays above the flow stress at the step's rate.
double nairnLambda(const HardeningLaw& law, double sTrial, double G, const FlowArgs& atStart, double dt) {
  const double r23 = std::sqrt(2.0 / 3.0);
  double xl = sTrial / (2.0 * G * r23), xh = 0.0;  // g(xl) < 0, g(xh) > 0
  double lam = 0.5 * (xl + xh), dxOld = std::abs(xh - xl), dx = dxOld;
  for (int step = 1;; ++step) {
    FlowArgs a = atStart;
    a.alpha += r23 * lam;
    a.alphaRate = r23 * lam / dt;
    const FlowSlopes d = flowSlopes(law, a);
    const double g = sTrial - 2.0 * G * lam - r23 * flowStress(law, a);
    const double slope = -2.0 * G - (2.0 / 3.0) * (d.dAlpha + d.dRate / dt);
    if (((lam - xh) * slope - g) * ((lam - xl) * slope - g) >= 0.0 || std::abs(2.0 * g) > std::abs(dxOld * slope)) {
      dxOld = dx;
      dx = 0.5 * (xh - xl);
      lam = xl + dx;
      if (xl == lam) break;
    } else {
      dxOld = dx;
      dx = g / slope;
      const double previous = lam;
      lam -= dx;
      if (previous == lam) break;
    }
    if (step > 20 || std::abs(dx / lam) < 1e-4) break;
    if (g < 0.0) xl = lam; else xh = lam;
  }
  return lam;
}

}  // namespace

ReturnMapResult radialReturn(const HardeningLaw& law, double seqTrial, double G, const FlowArgs& atStart,
                             double dt) {
  ReturnMapResult r;
  const double threeG = 3.0 * G;
  // Closed form for linear hardening: exact in one step (notes/reference-data.md §5f).
  double H = 0.0, y0 = 0.0;
  if (isLinearWithoutFloor(law, H, y0)) {
    const double f = seqTrial - (y0 + H * atStart.alpha);
    r.dAlpha = f > 0.0 ? f / (threeG + H) : 0.0;
    return r;
  }
  auto residual = [&](double x, double& slope) {
    FlowArgs a = atStart;
    a.alpha = atStart.alpha + x;
    a.alphaRate = x / dt;
    const FlowSlopes d = flowSlopes(law, a);
    slope = -threeG - d.dAlpha - d.dRate / dt;
    return seqTrial - threeG * x - flowStress(law, a);
  };
  double lo = 0.0, hi = seqTrial / threeG;  // g(lo) > 0 (trial is plastic), g(hi) = -sigma_y <= 0
  double slope = 0.0;
  double ghi = residual(hi, slope);
  if (ghi >= 0.0) {  // sigma_y = 0 there (melt): full relaxation
    r.dAlpha = hi;
    return r;
  }
  double x = 0.5 * (lo + hi);
  for (r.iterations = 1; r.iterations <= kReturnMaxIterations; ++r.iterations) {
    const double g = residual(x, slope);
    if (g > 0.0) lo = x; else hi = x;
    double next = std::isfinite(slope) && slope < 0.0 ? x - g / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);  // Newton left the bracket: bisect
    const double change = std::abs(next - x);
    x = next;
    if (change <= kReturnTolerance * x || hi - lo <= kReturnTolerance * hi) {
      r.dAlpha = x;
      return r;
    }
  }
  r.dAlpha = x;
  r.converged = false;
  return r;
}

double overstressRelaxation(const HardeningLaw& law, double seqStart, double seqTrial, double G,
                            const FlowArgs& atStart, double dt) {
  // Along the step seq falls as the trial does, at 3G u with u = (seqStart - seqTrial)/(3G dt), and as the
  // point flows, at 3G r, r = alphaDot the law gives the overstress (SPEC §3.5: seq = sigma_y(alpha, r, T, p)
  // while flowing):  d seq/dt = -3G (u + r).  Parametrised by x = ln r, falling from the start's rate to
  // the top of the law's static range (JC: ep0; SL: edot(Y_Tmin)), where seq reaches the static surface
  // and the flow stops, the time and the plastic strain of the relaxation are
  //   dt = -(d sigma_y/dx) dx / (3G (u + e^x)),   d alpha = e^x dt,
  // integrated over panels in x on which sigma_y is taken linear (slope S = its secant; exact for JC,
  // whose sigma_y is linear in ln r):
  //   t = S/(3G u) [ln(1 + u/r_low) - ln(1 + u/r_high)],   alpha = S/(3G) ln((u + r_high)/(u + r_low)),
  // until the step's time is used up.  Right for any relaxation time tau = (d sigma_y/dr)/(3G) against
  // dt, where the backward-Euler return of the step's end state (no flow: it is inside the static
  // surface) misses the flow of the first ~tau of the step, and its error stays at that size until
  // dt < tau (physics-fuzz cases 021, 024: alpha 8e-6 off at 1e4 and 4e4 steps).
  const double threeG = 3.0 * G;
  const double u = (seqStart - seqTrial) / (threeG * dt);
  FlowArgs a = atStart;
  a.alphaRate = 0.0;
  const double rStatic = rateRange(law, a).low;
  const double rStart = rateForStress(law, seqStart, a);
  if (!(u > 0.0) || !(rStart > rStatic) || !(rStatic > 0.0)) return 0.0;
  constexpr double kPanelsPerELog = 32.0;  // panels per factor e of the rate (SL's sigma_y is curved in ln r)
  const double span = std::log(rStart / rStatic);
  const double h = span / std::ceil(kPanelsPerELog * span);
  double rHigh = rStart, sHigh = seqStart, time = 0.0, dAlpha = 0.0;
  while (rHigh > rStatic) {
    const double rLow = std::max(rHigh * std::exp(-h), rStatic);
    a.alphaRate = rLow;
    const double sLow = flowStress(law, a);
    const double slope = std::max(sHigh - sLow, 0.0) / std::log(rHigh / rLow);  // d sigma_y/d ln r
    const double logHigh = std::log1p(u / rHigh);
    const double panelTime = slope / (threeG * u) * (std::log1p(u / rLow) - logHigh);
    if (time + panelTime >= dt) {
      // The step ends inside the panel, at the rate where its time is used up.
      const double rEnd = u / std::expm1(logHigh + threeG * u * (dt - time) / slope);
      return std::min(dAlpha + slope / threeG * std::log((u + rHigh) / (u + rEnd)), seqTrial / threeG);
    }
    time += panelTime;
    dAlpha += slope / threeG * std::log((u + rHigh) / (u + rLow));
    rHigh = rLow;
    sHigh = sLow;
  }
  return std::min(dAlpha, seqTrial / threeG);  // the seq of the step's end, seqTrial - 3G dAlpha, stays >= 0
}

MGEOSModel::MGEOSModel(const MaterialSpec& spec, double Tref)
    : spec_(spec), law_(spec.hardening), elasticity_(makeElasticity(spec.type, spec.nairnCompat)), Tref_(Tref),
      etaMax_(0.0) {
  configureEos(spec_);
  etaMax_ = spec_.eos.etaMax();
  bindReferenceTemperature(law_, Tref);
  if (auto* jc = std::get_if<JohnsonCookHardening>(&law_)) jc->nairnRateFloor = spec.nairnCompat.rateFloor;
}

double MGEOSModel::dissipationPerAlpha(double J, double T, double p, double seq, double rate) const {
  const double rho0 = spec_.eos.rho0;
  if (spec_.taylorQuinney) return *spec_.taylorQuinney * (J / rho0) * seq;
  return (J / rho0) * flowStress(law_, FlowArgs{0.0, rate, T, p, J});
}

PointState MGEOSModel::initialState() const {
  PointState s;
  s.T = Tref_;
  return s;
}

template <class Kind>
StepStatus MGEOSModel::mechanicalPass(const Kind& elastic, const PointState& n, const Mat3& F1, const Mat3* usavgDF,
                                      double dt, double Tthermo, bool relaxOverstress, PointState& out,
                                      PassResult& r) const {
  const MieGruneisen& eos = spec_.eos;
  const double rho0 = eos.rho0;
  const double G = spec_.G;
  const NairnConventions& nc = spec_.nairnCompat;
  // The step as the kind's update takes it (the motion's F, or NairnMPM 2015's elastic-only F).
  const StepKinematics k = elastic.stepKinematics(n, F1, usavgDF);
  const double Jn = k.Jn;
  const double J1 = k.J1;
  out = n;
  out.t = n.t + dt;
  out.F = F1;
  if (!(J1 > 0.0))
    return {StepStatus::Code::NonPositiveJ, "det F = " + std::to_string(J1) + " <= 0 at the end of the step"};
  if (1.0 - J1 >= etaMax_) {
    std::ostringstream o;
    o << "compression limit reached: eta = " << 1.0 - J1 << " >= eta_max = " << etaMax_
      << " (the MG denominator 1 - S1 eta - S2 eta^2 - S3 eta^3 vanishes); " << describe(n);
    return {StepStatus::Code::CompressionLimit, o.str()};
  }

  // Pressure from U at the start of the step (NairnMPM, SPEC §5): p and U of a row agree to O(dt).
  const double p1 = eos.pressure(J1, n.U);

  // Strain and spin increments of the step.
  const StepIncrements inc = elastic.increments(k);

  // Yield check at the start-of-step state with no plastic rate (NairnMPM: d alpha = 0); the shear
  // modulus G(p, T)/G0 of SCGL/SL at the same state.
  FlowArgs atStart{n.alpha, 0.0, n.T, p1, J1};
  const double Gn = G * shearRatio(law_, atStart);
  const ElasticTrial predicted = elastic.predictor(n, k, inc, Gn);
  const Mat3& trial = predicted.s;
  const double Greturn = predicted.Greturn;
  const double seqTrial = vonMises(trial);

  double dAlpha = 0.0;
  Mat3 devEnd = trial;
  Mat3 flowDir = Mat3::Zero();
  // A step that unloads a point from viscoplastic overstress (its start above the static surface, the
  // trial below the start) flows while the overstress relaxes (overstressRelaxation); SPEC's update only:
  // NairnMPM's (nairnCompat) checks the trial against the static surface and stops the flow at once.  Not
  // in a stress-controlled step: the switch between this branch and the return (at seqTrial = seqStart, a
  // stress-free hold) is a jump of the response in the free F components that the stress solve's Newton
  // cannot cross to its 1e-2 Pa (physics-fuzz --seed 1 --case 3, --seed 3 --case 2: SL, stress-free holds).
  const double sigmaStatic = flowStress(law_, atStart);
  const double seqStart = vonMises(n.s);
  const bool relaxes = relaxOverstress && !nc.any() && isRateDependent(law_) && Gn > 0.0 && sigmaStatic > 0.0 &&
                       seqStart > sigmaStatic && seqTrial < seqStart && ddot(trial, n.s) > 0.0;
  if (!deviatoricActive_) {
    devEnd = Mat3::Zero();
  } else if (relaxes) {
    dAlpha = overstressRelaxation(law_, seqStart, seqTrial, Greturn, atStart, dt);
    if (dAlpha > 0.0) {
      flowDir = trial / seqTrial;
      devEnd = trial - 3.0 * Greturn * dAlpha * flowDir;
    }
  } else if (Gn > 0.0 && seqTrial > sigmaStatic) {
    double H = 0.0, y0 = 0.0;
    ReturnMapResult rr;
    if (nc.returnMap && !isLinearWithoutFloor(law_, H, y0))  // Linear: closed form in both codes
      rr.dAlpha = std::sqrt(2.0 / 3.0) * nairnLambda(law_, std::sqrt(2.0 / 3.0) * seqTrial, Greturn, atStart, dt);
    else
      rr = radialReturn(law_, seqTrial, Greturn, atStart, dt);
    if (!rr.converged)
      return {StepStatus::Code::ReturnMapFailed,
              "radial return did not converge in " + std::to_string(rr.iterations) + " iterations; " +
                  describe(n)};
    dAlpha = rr.dAlpha;
    flowDir = trial / seqTrial;  // Dp dt = (3/2) dAlpha s/seq
    devEnd = trial - 3.0 * Greturn * dAlpha * flowDir;
  }
  out.alpha = n.alpha + dAlpha;
  out.alphaRate = dAlpha / dt;
  // The kind's stored state: Be_bar or the plastic strain, the Cauchy deviator and the pressure.
  elastic.store(n, k, inc, predicted, ReturnedDeviator{dAlpha, flowDir, devEnd, Gn > 0.0 && deviatoricActive_}, Gn, p1,
                usavgDF != nullptr, out);

  r.dWork = elastic.work(n, rho0, k, inc, p1, devEnd, out.s);

  // Dissipation (SPEC §3.3): the rule both integrator families use (dissipationPerAlpha), but under
  // nairnCompat's dissipation convention (incremental only).
  double& dPhi = r.dPhi;
  dPhi = 0.0;
  if (dAlpha > 0.0) {
    if (nc.dissipation && !spec_.taylorQuinney) {
      // notes §3.1, §4.3: lambda (s_stored : n) - d alpha [K(alpha_1) - K(0)], K at the step's rate, with
      // s_stored = tau'/rho0 (2015: the Kirchhoff deviator it carries; HEAD: J times the Cauchy one).
      const double seqStored = elastic.kirchhoffSeq(devEnd, J1);
      dPhi = dAlpha / rho0 *
             (seqStored - flowStress(law_, {out.alpha, out.alphaRate, n.T, p1, J1}) +
              flowStress(law_, {0.0, out.alphaRate, n.T, p1, J1}));
    } else {
      dPhi = dissipationPerAlpha(J1, n.T, p1, vonMises(out.s), out.alphaRate) * dAlpha;
    }
  }

  // Thermoelastic part of the temperature: -gamma0 T dJ (the page's -J T gamma0 dV/V), with the step
  // start's T but in a USAVG step's second pass (Tthermo).
  const double dTthermoelastic = -eos.gamma0 * n.T * (J1 - Jn);
  r.dTthermoelastic = Tthermo == n.T ? dTthermoelastic : -eos.gamma0 * Tthermo * (J1 - Jn);
  return {};
}

StepStatus MGEOSModel::mechanicalPass(const PointState& n, const Mat3& F1, const Mat3* usavgDF, double dt,
                                      double Tthermo, bool relaxOverstress, PointState& out, PassResult& r) const {
  return std::visit([&](const auto& elastic) {
                      return mechanicalPass(elastic, n, F1, usavgDF, dt, Tthermo, relaxOverstress, out, r);
                    },
                    elasticity_);
}

StepStatus MGEOSModel::incrementalStep(const PointState& n, const Mat3& F1, double dt, const ThermalStep& th,
                                       PointState& out, bool relaxOverstress) const {
  PassResult r;
  double dTthermoelastic = 0.0;
  bool lagged = false;  // the adiabatic USAVG temperature (below) is already in out.T
  if (!twoPassStep(elasticity_)) {
    const StepStatus st = mechanicalPass(n, F1, nullptr, dt, n.T, relaxOverstress, out, r);
    if (!st.ok()) return st;
    dTthermoelastic = r.dTthermoelastic;
  } else {
    // nairnCompat usavg (the 2015 code's USAVG step, 262e8c33 NairnMPM.cpp strainTimestep = dt/2,
    // UpdateStrainsFirstTask / UpdateStrainsLastTask): two passes of dt/2. Both use the grid velocity
    // gradient at the step start, which for a prescribed motion is L = (F1 - F0) F0^-1 / dt (exact for
    // a Ramp), through the 2-term series dF = I + L dt/2 + (L dt/2)^2/2 (DefGradTerms 2); the first pass
    // ends at dF F0, the second at the motion's F1. The JC temperature is the step start's in both
    // (JohnsonCook::GetCopyOfHardeningProps reads pPreviousTemperature before the update), U is the one
    // after the first pass. Adiabatic: the heat of the previous step's second pass and of this step's
    // first pass reach T between the passes (UpdateParticlesTask); the second pass's thermoelastic term
    // uses that T and its own heat waits for the next step (pendingHeatK): the 2015 archive's T.
    const Mat3 dL = (F1 - n.F) * n.F.inverse() * 0.5;
    const Mat3 dFp = Mat3::Identity() + dL + 0.5 * dL * dL;
    const Mat3 Fa = dFp * n.F;
    const bool adiabatic = !th.Uend && th.mode == ThermalMode::Adiabatic && temperatureActive_;
    const double Cv0 = spec_.Cv;
    PointState a;
    PassResult ra;
    StepStatus st = mechanicalPass(n, Fa, &dFp, 0.5 * dt, n.T, false, a, ra);  // nairnCompat: no relaxation
    if (!st.ok()) return st;
    a.U = n.U + ra.dWork;  // the second pass's pressure uses the energy after the first
    double Tmid = n.T;
    if (adiabatic) Tmid = n.T + n.pendingHeatK + ra.dTthermoelastic + ra.dPhi / Cv0;
    PointState b;
    PassResult rb;
    st = mechanicalPass(a, F1, &dFp, 0.5 * dt, Tmid, false, b, rb);
    if (!st.ok()) return st;
    out = b;
    out.t = n.t + dt;
    out.alphaRate = (b.alpha - n.alpha) / dt;
    r.dWork = ra.dWork + rb.dWork;
    r.dPhi = ra.dPhi + rb.dPhi;
    dTthermoelastic = ra.dTthermoelastic + rb.dTthermoelastic;
    out.pendingHeatK = 0.0;
    if (adiabatic) {
      out.T = Tmid;
      out.pendingHeatK = rb.dTthermoelastic + rb.dPhi / Cv0;
      lagged = true;
    }
  }
  const double dWork = r.dWork;
  const double dPhi = r.dPhi;

  // Temperature: thermoelastic part -gamma0 T dJ (the page's -J T gamma0 dV/V), then heat (SPEC §3.3-3.4,
  // thermal.hpp heatBalance); Uend (the Rayleigh line of a shock) prescribes the heat that brings U there.
  const ThermalMode mode = th.Uend ? ThermalMode::PrescribedHeating : th.mode;
  const double heat = th.Uend ? *th.Uend - (n.U + dWork) : th.heat;
  const HeatBalance balance = heatBalance(mode, spec_.Cv, n.T, dTthermoelastic, dPhi, heat, th.Tend);
  if (!lagged) out.T = balance.T;
  const double dQ = balance.Q;
  if (!temperatureActive_) out.T = n.T;
  out.U = n.U + dWork + dQ;
  out.q = n.q + dQ;
  out.phi = n.phi + dPhi;
  if (!(out.T > 0.0)) {
    std::ostringstream o;
    o << "temperature would become " << out.T << " K (<= 0); " << describe(n);
    return {StepStatus::Code::NegativeTemperature, o.str()};
  }
  return {};
}

}  // namespace mgd
