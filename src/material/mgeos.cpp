#include "mgd/material/mgeos.hpp"

#include "mgd/material/hyperelastic.hpp"

#include <cmath>
#include <limits>
#include <sstream>

namespace mgd {

namespace {

/// Relative tolerance of the return map on Delta alpha; far below any step error.
constexpr double kReturnTolerance = 1e-13;
constexpr int kReturnMaxIterations = 200;

/// Hughes-Winget incremental rotation Q = (I - dW/2)^-1 (I + dW/2): exactly orthogonal, so rigid
/// rotations rotate the stress and change no invariant (SPEC §3.5).
Mat3 hughesWinget(const Mat3& dW) {
  const Mat3 I = Mat3::Identity();
  return (I - 0.5 * dW).inverse() * (I + 0.5 * dW);
}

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

MGEOSModel::MGEOSModel(const MaterialSpec& spec, double Tref)
    : spec_(spec), law_(spec.hardening), Tref_(Tref), etaMax_(0.0) {
  configureEos(spec_);
  etaMax_ = spec_.eos.etaMax();
  bindReferenceTemperature(law_, Tref);
  if (auto* jc = std::get_if<JohnsonCookHardening>(&law_)) jc->nairnRateFloor = spec.nairnCompat;
}

PointState MGEOSModel::initialState() const {
  PointState s;
  s.T = Tref_;
  return s;
}

StepStatus MGEOSModel::incrementalStep(const PointState& n, const Mat3& F1, double dt, const ThermalStep& th,
                                       PointState& out) const {
  const MieGruneisen& eos = spec_.eos;
  const double rho0 = eos.rho0;
  const double G = spec_.G;
  const double Jn = n.F.determinant();
  const double J1 = F1.determinant();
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

  // Strain and spin increments.
  //   SPEC: midpoint velocity gradient dL = (F1 - Fn) Fmid^-1, deviatoric strain on the Cauchy deviator.
  //   nairnCompat: Delta F itself is the strain increment and the deviator is Kirchhoff (tau' = J s).
  const bool hyper = spec_.type == MaterialType::HEMGEOS;
  const bool compat = spec_.nairnCompat;
  const bool kirchhoffIncrements = compat && !hyper;
  const Mat3 dF = F1 - n.F;
  const Mat3 dL = kirchhoffIncrements ? dF : Mat3(dF * (0.5 * (F1 + n.F)).inverse());
  const Mat3 dD = sym(dL);
  const Mat3 dDdev = dev(dD);
  const Mat3 Q = hughesWinget(skew(dL));

  const double Jscale_n = kirchhoffIncrements ? Jn : 1.0;  // deviator carried by the update: tau' or s
  const double Jscale_1 = kirchhoffIncrements ? J1 : 1.0;
  const Mat3 devStart = Jscale_n * n.s;

  // Yield check at the start-of-step state with no plastic rate (NairnMPM: d alpha = 0); the shear
  // modulus G(p, T)/G0 of SCGL/SL at the same state.
  FlowArgs atStart{n.alpha, 0.0, n.T, p1, J1};
  const double Gn = G * shearRatio(law_, atStart);
  Mat3 trial, BeTrial;
  double Greturn = Gn;  // modulus of the radial return: seq = seqTrial - 3 Greturn dAlpha
  if (hyper) {
    // Elastic predictor: Be_bar_trial = fbar Be_bar_n fbar^T with the isochoric relative deformation
    // gradient fbar = (J1/Jn)^(-1/3) F1 Fn^-1 (Simo & Hughes Box 9.1).  s = G dev(Be_bar)/J; the return
    // scales tau' by the same factor as Be_bar's deviator, with mu_bar = G tr(Be_bar_trial)/3, so on the
    // Cauchy level Greturn = mu_bar/J1.
    const Mat3 fbar = std::cbrt(Jn / J1) * (F1 * n.F.inverse());
    BeTrial = fbar * n.Be * fbar.transpose();
    trial = hyperelasticDeviator(BeTrial, Gn, J1);
    Greturn = Gn * BeTrial.trace() / 3.0 / J1;
    // NairnMPM HEAD solves the Cauchy-level return with the Kirchhoff-level mu_bar (notes §4.3 step 8).
    if (compat) Greturn *= J1;
  } else {
    trial = Q * devStart * Q.transpose() + 2.0 * Gn * dDdev;
  }
  const double seqTrial = vonMises(trial);

  double dAlpha = 0.0;
  Mat3 devEnd = trial;
  Mat3 flowDir = Mat3::Zero();
  if (!deviatoricActive_) {
    devEnd = Mat3::Zero();
  } else if (Gn > 0.0 && seqTrial > flowStress(law_, atStart)) {
    const ReturnMapResult rr = radialReturn(law_, seqTrial, Greturn, atStart, dt);
    if (!rr.converged)
      return {StepStatus::Code::ReturnMapFailed,
              "radial return did not converge in " + std::to_string(rr.iterations) + " iterations; " +
                  describe(n)};
    dAlpha = rr.dAlpha;
    flowDir = trial / seqTrial;  // Dp dt = (3/2) dAlpha s/seq
    devEnd = trial - 3.0 * Greturn * dAlpha * flowDir;
  }
  out.s = devEnd / Jscale_1;
  out.p = p1;
  out.alpha = n.alpha + dAlpha;
  out.alphaRate = dAlpha / dt;
  if (hyper) {
    if (!(Gn > 0.0) || !deviatoricActive_) {
      out.Be = Mat3::Identity();  // no shear stiffness: nothing elastic is stored
    } else if (dAlpha == 0.0) {
      out.Be = BeTrial;
    } else if (compat) {
      // NairnMPM HEAD (notes §4.3 step 8, §7.3): Be = Be_trial - 2 lambda Ie1bar n with lambda solved
      // on the Cauchy level, i.e. the Be correction lacks the J^(5/3) of the stress correction (the
      // stress written is on the yield surface, the Be kept is below it).
      // With Be_bar = Be/J^(2/3): Be_bar = Be_bar_trial - 3 dAlpha (tr Be_bar_trial/3) flowDir / J^(2/3),
      // not renormalised (NairnMPM does not restore det Be).
      out.Be = BeTrial - (dAlpha * BeTrial.trace() / std::cbrt(J1 * J1)) * flowDir;
    } else {
      // Consistent with the stress: dev(Be_bar) = J s/G exactly, det Be_bar = 1.
      out.Be = unimodularWithDeviator((J1 / Gn) * devEnd, BeTrial.trace() / 3.0);
    }
    out.plasticStrain = henckyPlasticStrain(F1, out.Be);
  } else {
    out.plasticStrain = Q * n.plasticStrain * Q.transpose() + 1.5 * dAlpha * flowDir;
  }

  // Mechanical work per unit initial mass (SPEC §3.2), trapezoidal in the step.
  double dWork = 0.0;
  if (kirchhoffIncrements) {
    // NairnMPM: -Pbar delV with P = J p/rho0, delV = 1 - Jn/J1; deviatoric 1/2 (tau_n + tau_1):dEps/rho0.
    const double delV = 1.0 - Jn / J1;
    dWork = -0.5 * (Jn * n.p + J1 * p1) / rho0 * delV + 0.5 * ddot(devStart + devEnd, dD) / rho0;
  } else {
    dWork = -0.5 * (n.p + p1) * (J1 - Jn) / rho0 + 0.5 * ddot(Jn * n.s + J1 * out.s, dDdev) / rho0;
  }

  // Dissipation (SPEC §3.3).
  double dPhi = 0.0;
  if (dAlpha > 0.0) {
    FlowArgs virgin{0.0, out.alphaRate, n.T, p1, J1};
    if (spec_.taylorQuinney)
      dPhi = *spec_.taylorQuinney * (J1 / rho0) * vonMises(out.s) * dAlpha;
    else
      dPhi = (kirchhoffIncrements ? 1.0 : J1) / rho0 * flowStress(law_, virgin) * dAlpha;
  }

  // Temperature: thermoelastic part -gamma0 T dJ (the page's -J T gamma0 dV/V), then heat (SPEC §3.3-3.4).
  const double Cv = spec_.Cv;
  const double dTthermoelastic = -eos.gamma0 * n.T * (J1 - Jn);
  double dQ = 0.0;
  if (th.Uend) {
    dQ = *th.Uend - (n.U + dWork);
    out.T = n.T + dTthermoelastic + (dPhi + dQ) / Cv;
  } else switch (th.mode) {
    case ThermalMode::Adiabatic: out.T = n.T + dTthermoelastic + dPhi / Cv; break;
    case ThermalMode::Isothermal:
      out.T = n.T;
      dQ = -Cv * dTthermoelastic - dPhi;
      break;
    case ThermalMode::PrescribedTemperature:
      out.T = th.Tend;
      dQ = Cv * (th.Tend - n.T - dTthermoelastic) - dPhi;
      break;
    case ThermalMode::PrescribedHeating:
      dQ = th.heat;
      out.T = n.T + dTthermoelastic + (dPhi + dQ) / Cv;
      break;
  }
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
