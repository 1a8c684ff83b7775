#include "mgd/integrate/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "mgd/diagnostics.hpp"

namespace mgd {

namespace {

/// The flat layout: t, F, s, p, U, T, alpha, alphaRate, plasticStrain, phi, q, Be, pendingHeatK.
constexpr std::size_t kFlatSize = 1 + 9 + 9 + 6 + 9 + 2 + 9 + 1;

void putMat(const Mat3& m, std::vector<double>& v, std::size_t& i) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) v[i++] = m(r, c);
}
Mat3 getMat(const std::vector<double>& v, std::size_t& i) {
  Mat3 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = v[i++];
  return m;
}

/// Properties whose derivative means nothing (switches and options).
bool isSwitch(const std::string& key) { return iequals(key, "nairnCompat") || iequals(key, "UJOption"); }
bool isTemperature(const std::string& key) { return iequals(key, "Temperature"); }

/// (a - b) / h, in a's storage (a temporary passed in is not copied).
std::vector<double> difference(std::vector<double> a, const std::vector<double>& b, double h) {
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = (a[i] - b[i]) / h;
  return a;
}

}  // namespace

std::vector<double> flattenState(const PointState& s) {
  std::vector<double> v(kFlatSize);
  std::size_t i = 0;
  v[i++] = s.t;
  putMat(s.F, v, i);
  putMat(s.s, v, i);
  v[i++] = s.p;
  v[i++] = s.U;
  v[i++] = s.T;
  v[i++] = s.alpha;
  v[i++] = s.alphaRate;
  v[i++] = s.phi;
  putMat(s.plasticStrain, v, i);
  v[i++] = s.q;
  putMat(s.Be, v, i);
  v[i++] = s.pendingHeatK;
  return v;
}

PointState unflattenState(const std::vector<double>& v) {
  PointState s;
  std::size_t i = 0;
  s.t = v[i++];
  s.F = getMat(v, i);
  s.s = getMat(v, i);
  s.p = v[i++];
  s.U = v[i++];
  s.T = v[i++];
  s.alpha = v[i++];
  s.alphaRate = v[i++];
  s.phi = v[i++];
  s.plasticStrain = getMat(v, i);
  s.q = v[i++];
  s.Be = getMat(v, i);
  s.pendingHeatK = v[i++];
  return s;
}

PointState displacedState(const PointState& s, const std::vector<double>& d, double h) {
  std::vector<double> v = flattenState(s);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] += h * d[i];
  return unflattenState(v);
}

namespace {
/// The natural scale of each component of flattenState's layout, the floors of the column-by-column steps:
/// OdeSystem::scales' (a 1 % strain's stress K0/100 and energy 1e-4 C0^2, Tref; 1 for strains, Be_bar and alpha).
std::vector<double> flatScales(const MGEOSModel& m) {
  const double stress = 1e-2 * m.eos().K0(), energy = 1e-4 * m.eos().C0 * m.eos().C0;
  PointState sc;
  sc.t = 1.0;
  sc.F.setConstant(1.0);
  sc.s.setConstant(stress);
  sc.p = stress;
  sc.U = sc.phi = sc.q = energy;
  sc.T = sc.pendingHeatK = m.Tref();
  sc.alpha = sc.alphaRate = 1.0;
  sc.plasticStrain.setConstant(1.0);
  sc.Be.setConstant(1.0);
  return flattenState(sc);
}
}  // namespace

// ------------------------------------------------------------------ parameters
SensitivityParameters::SensitivityParameters(const MGEOSModel& model, const std::vector<std::string>& names,
                                             std::shared_ptr<const SensitivityHooks> hooks, Differences differences)
    : names_(names), differences_(differences), hooks_(std::move(hooks)) {
  if (!hooks_) throw std::logic_error("sensitivities without their hooks (RunOptions::sensitivityHooks)");
  for (const std::string& name : names) {
    if (std::count_if(names.begin(), names.end(), [&](const std::string& n) { return iequals(n, name); }) > 1)
      throw InputError({}, "--sensitivity", "parameter '" + name + "' given twice");
    if (isSwitch(name))
      throw InputError({}, "--sensitivity", "'" + name + "' is a switch of the material, not a numeric parameter");
    std::optional<double> v;
    if (isTemperature(name)) v = model.Tref();
    else v = hooks_->value(model.spec(), name);
    if (!v) {
      std::vector<std::string> keys = hooks_->keywords;
      keys.emplace_back("Temperature");
      throw InputError({}, "--sensitivity",
                       "'" + name + "' is not a numeric property of material '" + model.spec().id +
                           "' (a Material-block keyword the material has, or Temperature)" +
                           otherLawNote(model.hardening(), name) + suggestion(name, keys));
    }
    value_.push_back(*v);
    // The columns spell the parameter as the input keyword does (--sensitivity ajc -> dsxx_MPa/dAjc).
    std::string& spelled = names_[value_.size() - 1];
    if (isTemperature(name)) spelled = "Temperature";
    else
      for (const std::string& key : hooks_->keywords)
        if (iequals(key, name)) spelled = key;
    // The differences' steps and the tolerances scale with |p|, floored: a parameter at 1e-10 (an S2 set
    // near zero) would otherwise take steps in its round-off (issue 13 review: dsxx/dS2 came out 0).
    scale_.push_back(std::max(std::abs(*v), kScaleFloor));
  }
  for (std::size_t k = 0; k < names_.size(); ++k)
    for (int v = 0; v < kVariants; ++v) {
      const double p = value_[k] + step(k, static_cast<Variant>(v));
      MaterialSpec spec = model.spec();
      double Tref = model.Tref();
      if (isTemperature(names_[k])) Tref = p;
      else hooks_->set(spec, names_[k], p);
      auto m = std::make_unique<MGEOSModel>(spec, Tref);
      m->setActive(model.temperatureActive(), model.deviatoricActive(), model.reducedState());
      models_.push_back(std::move(m));
    }
}

double SensitivityParameters::step(std::size_t k, Variant v) const {
  switch (v) {
    case Plus: return kCentralStep * scale_[k];
    case Minus: return -kCentralStep * scale_[k];
    case RatePlus: return (differences_ == Differences::Forward ? kForwardRateStep : kRateStep) * scale_[k];
    case RateMinus: return -kRateStep * scale_[k];
    case ShockPlus: return kShockStep * scale_[k];
    case ShockMinus: return -kShockStep * scale_[k];
    case kVariants: break;
  }
  return 0.0;
}

StateTangents SensitivityParameters::initialTangents() const {
  StateTangents d;
  for (std::size_t k = 0; k < size(); ++k)
    d.push_back(difference(flattenState(model(k, Plus).initialState()), flattenState(model(k, Minus).initialState()),
                           2.0 * step(k, Plus)));
  return d;
}

std::vector<std::vector<double>> SensitivityParameters::columnDerivatives(const OutputRow& row,
                                                                          const StateTangents& d) const {
  std::vector<std::vector<double>> out;
  out.reserve(size());
  for (std::size_t k = 0; k < size(); ++k) out.push_back(hooks_->columnDerivatives(row, unflattenState(d[k])));
  return out;
}

// ------------------------------------------------------------------ one segment
SegmentSensitivity::SegmentSensitivity(const SensitivityParameters& params, const PathSpec& path, std::size_t index,
                                       const RigidRotation& rotation, const PointState& start, double tStart,
                                       const StateTangents& startTangents, double rtol, double atol)
    : params_(params), startTangents_(startTangents) {
  const Mat3 R0 = rotation.R(tStart);
  for (std::size_t k = 0; k < params.size(); ++k)
    for (auto v : {SensitivityParameters::Plus, SensitivityParameters::Minus, SensitivityParameters::RatePlus,
                   SensitivityParameters::RateMinus}) {
      // The plan depends on the start state (a stress target's ramp starts from sigma0, a prescribed
      // temperature from T0): built from the start displaced along its tangent.
      const PointState st = displacedState(start, startTangents[k], params.step(k, v));
      Moved m;
      m.plan = std::make_unique<SegmentPlan>(path, index, R0.transpose() * st.F, R0.transpose() * st.sigma() * R0,
                                             st.T, tStart);
      m.sys = std::make_unique<OdeSystem>(params.model(k, v), *m.plan, rotation);
      m.sys->setTolerance(rtol, atol);  // the surface guards depend on it
      moved_.push_back(std::move(m));
    }
}

void SegmentSensitivity::enter(const OdeSystem& sys, const PointState& start, double t) {
  nominal_ = &sys;
  s_.clear();
  const std::size_t n = static_cast<std::size_t>(sys.size());
  // s_k = d/dp_k [pack(start(p); p), in the mode the nominal system selected], in two parts as tangents(): the
  // parameter's, the moved systems packing the nominal start, and the start's, pack's Jacobian column by
  // column of the flat state (each component its own step; the mean of the two moved systems', O(h^2) off the
  // nominal one's) times d_k.  Along d_k with the parameter's step (kCentralStep) the hand-over to a
  // stress-controlled unload rounded off (F and Be_bar ~ 1 moved by 1e-10): alpha's and U's derivatives were
  // 7.2e-7 and 1.8e-6 of their differences off from there on, now 1.6e-7 and 5.8e-7 (docs/sensitivity/table.md).
  const std::vector<double> x = flattenState(start);
  const std::vector<double> scales = flatScales(params_.model(0, SensitivityParameters::Plus));
  auto packed = [&](const Moved& m, const std::vector<double>& v) {
    std::vector<double> y(n);
    m.sys->restoreMode(PlasticMode::Elastic);  // the mode a system is constructed in (pack's representation)
    m.sys->pack(unflattenState(v), t, y.data());
    m.sys->enterMode(sys.mode(), y.data());
    return y;
  };
  for (std::size_t k = 0; k < count(); ++k) {
    const Moved& a = moved(k, SensitivityParameters::Plus);
    const Moved& b = moved(k, SensitivityParameters::Minus);
    std::vector<double> sk = difference(packed(a, x), packed(b, x), 2.0 * params_.step(k, SensitivityParameters::Plus));
    std::vector<double> xa = x, xb = x;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double di = startTangents_[k][i];
      if (di == 0.0) continue;
      const double hi = SensitivityParameters::kCentralStep * std::max(std::abs(x[i]), scales[i]);
      xa[i] = x[i] + hi;
      xb[i] = x[i] - hi;
      const std::vector<double> ya = packed(a, xa), yb = packed(a, xb), za = packed(b, xa), zb = packed(b, xb);
      for (std::size_t j = 0; j < n; ++j) sk[j] += (ya[j] - yb[j] + za[j] - zb[j]) / (4.0 * hi) * di;
      xa[i] = xb[i] = x[i];
    }
    s_.push_back(std::move(sk));
  }
  follow(sys.mode());
}

void SegmentSensitivity::follow(PlasticMode m) {
  for (Moved& mv : moved_) mv.sys->restoreMode(m);
}

int SegmentSensitivity::rhs(double t, const double* y, const double* f, const std::vector<const double*>& sk,
                            const std::vector<double*>& sdot) const {
  const std::size_t n = s_.empty() ? 0 : s_[0].size();
  work_.resize(n);
  workRate_.resize(n);
  workMinus_.resize(n);
  const bool forward = params_.differences() == SensitivityParameters::Differences::Forward;
  for (std::size_t k = 0; k < count(); ++k) {
    const double h = params_.step(k, SensitivityParameters::RatePlus);
    for (std::size_t i = 0; i < n; ++i) work_[i] = y[i] + h * sk[k][i];
    if (const int r = moved(k, SensitivityParameters::RatePlus).sys->rhs(t, work_.data(), workRate_.data())) return r;
    if (forward) {  // [f(t, y + h s; p + h) - f(t, y; p)] / h
      for (std::size_t i = 0; i < n; ++i) sdot[k][i] = (workRate_[i] - f[i]) / h;
      continue;
    }
    for (std::size_t i = 0; i < n; ++i) work_[i] = y[i] - h * sk[k][i];
    if (const int r = moved(k, SensitivityParameters::RateMinus).sys->rhs(t, work_.data(), workMinus_.data())) return r;
    for (std::size_t i = 0; i < n; ++i) sdot[k][i] = (workRate_[i] - workMinus_[i]) / (2.0 * h);
  }
  return 0;
}

void SegmentSensitivity::jump(OdeSystem& sys, PlasticMode before, int eventIndex, double t,
                              const std::vector<double>& yMinus, const std::vector<double>& yPlus, double duration) {
  const PlasticMode after = sys.mode();
  const std::size_t n = yMinus.size();
  auto carried = [&](std::vector<double>& f) {  // the components held constant have no rate
    std::vector<double> g(n, 0.0);
    for (int i : active_) g[static_cast<std::size_t>(i)] = f[static_cast<std::size_t>(i)];
    f = g;
  };
  std::vector<double> fMinus(n), fPlus(n);
  sys.rhs(t, yPlus.data(), fPlus.data());
  sys.restoreMode(before);
  sys.rhs(t, yMinus.data(), fMinus.data());
  carried(fMinus);
  carried(fPlus);
  // g_t + g_y f-: the guard's rate along the trajectory, by a central difference in time.
  double gDot = 0.0;
  const std::size_t nEvents = sys.eventsOf(before).size();
  std::vector<double> ga(nEvents), gb(nEvents), ya(n), yb(n);
  if (eventIndex >= 0) {
    const double dt = 1e-7 * duration;
    for (std::size_t i = 0; i < n; ++i) {
      ya[i] = yMinus[i] + dt * fMinus[i];
      yb[i] = yMinus[i] - dt * fMinus[i];
    }
    sys.roots(t + dt, ya.data(), ga.data());
    sys.roots(t - dt, yb.data(), gb.data());
    gDot = (ga[static_cast<std::size_t>(eventIndex)] - gb[static_cast<std::size_t>(eventIndex)]) / (2.0 * dt);
  }
  sys.restoreMode(after);
  // The guard's and the state map's differences at the right-hand side's step (kRateStep), as tangents():
  // at kCentralStep pmma_uniaxial_stress_1e3's dsxx/dS1 (which yields once) was off by 2.5e-5 of the
  // differences, at kRateStep by 7.1e-6 (tools/sensitivity_check.py).  With forward differences in the
  // right-hand side (the fit's Jacobians) RatePlus is a one-sided step: the central pair at kCentralStep.
  const bool forward = params_.differences() == SensitivityParameters::Differences::Forward;
  const auto plus = forward ? SensitivityParameters::Plus : SensitivityParameters::RatePlus;
  const auto minus = forward ? SensitivityParameters::Minus : SensitivityParameters::RateMinus;
  for (std::size_t k = 0; k < count(); ++k) {
    const double h = params_.step(k, plus);
    const Moved& a = moved(k, plus);
    const Moved& b = moved(k, minus);
    std::vector<double>& sk = s_[k];
    double tauP = 0.0;  // dtau/dp = -(g_y s- + g_p) / (g_t + g_y f-)
    if (eventIndex >= 0 && gDot != 0.0) {
      for (std::size_t i = 0; i < n; ++i) {
        ya[i] = yMinus[i] + h * sk[i];
        yb[i] = yMinus[i] - h * sk[i];
      }
      a.sys->roots(t, ya.data(), ga.data());
      b.sys->roots(t, yb.data(), gb.data());
      const double gS = (ga[static_cast<std::size_t>(eventIndex)] - gb[static_cast<std::size_t>(eventIndex)]) / (2.0 * h);
      tauP = -gS / gDot;
    }
    // s+ = M_y (s- + f- tauP) + M_p - f+ tauP, the state map M differentiated along (s- + f- tauP, e_k).
    for (std::size_t i = 0; i < n; ++i) {
      const double v = sk[i] + fMinus[i] * tauP;
      ya[i] = yMinus[i] + h * v;
      yb[i] = yMinus[i] - h * v;
    }
    a.sys->enterMode(after, ya.data());
    b.sys->enterMode(after, yb.data());
    for (std::size_t i = 0; i < n; ++i) sk[i] = (ya[i] - yb[i]) / (2.0 * h) - fPlus[i] * tauP;
  }
  follow(after);
}

StateTangents SegmentSensitivity::tangents(double t, const double* y, const PointState& nominal,
                                           const std::vector<std::vector<double>>& sFull) const {
  // d/dp_k unpack(y(p), t; p) along (s_k, 1): the free F components' part (F ~ 1) column by column with the
  // nominal system, each moved by kCentralStep max(|y_i|, 1), times s_k; the rest along s_k with the parameter's
  // step (the moved systems).  Along s_k with the parameter's step a parameter that moves the free F
  // components little moved them in their round-off (gamma0 under uniaxial stress: dF22/dgamma0 = 1.6e-4,
  // F moved by 3e-9, and unpack's p(J, U) rounded off at eps K0 / (h |s|), 1e-6 MPa per unit gamma0: 3.4e-5 of
  // the stresses' derivatives; a review's JC copper in uniaxial stress, tests/verification/test_sensitivity.cpp).
  // One step scaled to s_k as a whole does the same where s_k's components differ by orders (dT/dTemperature
  // = 1 against dF22/dTemperature = 3e-9 per K).  The columns are shared by the parameters.
  StateTangents d;
  d.reserve(count());
  const std::size_t n = sFull.empty() ? 0 : sFull[0].size();
  const bool forward = params_.differences() == SensitivityParameters::Differences::Forward;
  const std::vector<double> base = forward ? flattenState(nominal) : std::vector<double>{};
  const std::size_t free0 = static_cast<std::size_t>(OdeSystem::kFree);
  std::vector<double>& ya = work_;  // the right-hand side's buffers (no allocation per row)
  std::vector<double>& yb = workMinus_;
  ya.resize(n);
  yb.resize(n);
  for (std::size_t k = 0; k < count(); ++k) {
    // Central: the right-hand side's variants (kRateStep); forward (the fit's Jacobians): the Plus variant
    // against the nominal state.
    const auto plus = forward ? SensitivityParameters::Plus : SensitivityParameters::RatePlus;
    const double h = params_.step(k, plus);
    for (std::size_t i = 0; i < n; ++i) {
      const double along = i < free0 ? h * sFull[k][i] : 0.0;
      ya[i] = y[i] + along;
      yb[i] = y[i] - along;
    }
    std::vector<double> a = flattenState(moved(k, plus).sys->unpack(ya.data(), t));
    if (forward) {
      d.push_back(difference(std::move(a), base, h));
      continue;
    }
    d.push_back(difference(std::move(a), flattenState(moved(k, SensitivityParameters::RateMinus).sys->unpack(yb.data(), t)),
                           2.0 * h));
  }
  ya.assign(y, y + n);
  yb.assign(y, y + n);
  for (std::size_t i = free0; i < n; ++i) {
    if (std::none_of(sFull.begin(), sFull.end(), [&](const std::vector<double>& sk) { return sk[i] != 0.0; }))
      continue;
    const double hi = (forward ? SensitivityParameters::kForwardRateStep : SensitivityParameters::kCentralStep) *
                      std::max(std::abs(y[i]), 1.0);
    ya[i] = y[i] + hi;
    yb[i] = y[i] - hi;
    const std::vector<double> column =
        forward ? difference(flattenState(nominal_->unpack(ya.data(), t)), base, hi)
                : difference(flattenState(nominal_->unpack(ya.data(), t)), flattenState(nominal_->unpack(yb.data(), t)),
                             2.0 * hi);
    ya[i] = yb[i] = y[i];
    for (std::size_t k = 0; k < count(); ++k)
      for (std::size_t j = 0; j < column.size(); ++j) d[k][j] += column[j] * sFull[k][i];
  }
  return d;
}

// ------------------------------------------------------------------ shocks
ShockSensitivity shockSensitivity(const SensitivityParameters& params, const ShockResult& nominal, const PointState& ahead,
                                  double upAhead, const StateTangents& aheadTangents, const std::vector<double>& dupAhead,
                                  const ShockSolve& solve) {
  ShockSensitivity out;
  for (std::size_t k = 0; k < params.size(); ++k) {
    ShockResult r[2];
    int j = 0;
    for (auto v : {SensitivityParameters::ShockPlus, SensitivityParameters::ShockMinus}) {
      const double h = params.step(k, v);
      r[j] = solve(params.model(k, v), displacedState(ahead, aheadTangents[k], h), upAhead + h * dupAhead[k]);
      if (!r[j].ok)
        throw std::runtime_error("the shock with " + params.names()[k] + " moved by " + std::to_string(h) +
                                 " failed: " + r[j].message);
      if (r[j].split != nominal.split)
        throw std::runtime_error("the shock with " + params.names()[k] + " moved by " + std::to_string(h) + " is " +
                                 (r[j].split ? "split" : "one wave") + " where the nominal one is not: at the "
                                 "overdrive point the sensitivity is not defined");
      ++j;
    }
    const double h2 = 2.0 * params.step(k, SensitivityParameters::ShockPlus);
    out.state.push_back(difference(flattenState(r[0].state), flattenState(r[1].state), h2));
    out.dUs.push_back((r[0].Us - r[1].Us) / h2);
    out.dup.push_back((r[0].up - r[1].up) / h2);
    if (nominal.split) {
      out.precursor.push_back(difference(flattenState(r[0].precursor), flattenState(r[1].precursor), h2));
      out.dUsPrecursor.push_back((r[0].UsPrecursor - r[1].UsPrecursor) / h2);
      out.dupPrecursor.push_back((r[0].upPrecursor - r[1].upPrecursor) / h2);
    }
  }
  return out;
}

ShockSensitivity implicitJumpSensitivity(const SensitivityParameters& params, const MGEOSModel& model, double z,
                                         double dz, const PointState& ahead, double upAhead,
                                         const StateTangents& aheadTangents, const std::vector<double>& dupAhead,
                                         SensitivityParameters::Variant plus, bool withState, const JumpEvaluator& at) {
  const SensitivityParameters::Variant minus =
      plus == SensitivityParameters::Plus ? SensitivityParameters::Minus : SensitivityParameters::ShockMinus;
  auto evaluated = [](JumpAt j, const std::string& what) {
    if (!j.ok) throw std::runtime_error("the shock's jump with " + what + " failed: " + j.message);
    return j;
  };
  // The partials in z at the nominal parameters and state ahead (one pair for every k).
  const JumpAt zPlus = evaluated(at(model, ahead, upAhead, z + dz), "its unknown moved by +" + std::to_string(dz));
  const JumpAt zMinus = evaluated(at(model, ahead, upAhead, z - dz), "its unknown moved by -" + std::to_string(dz));
  const double Rz = (zPlus.residual - zMinus.residual) / (2.0 * dz);
  if (!(Rz != 0.0) || !std::isfinite(Rz))
    throw std::runtime_error("the shock's residual does not change with its unknown: no derivative");
  const double Usz = (zPlus.Us - zMinus.Us) / (2.0 * dz), upz = (zPlus.up - zMinus.up) / (2.0 * dz);
  const std::vector<double> Ez =
      withState ? difference(flattenState(zPlus.state), flattenState(zMinus.state), 2.0 * dz) : std::vector<double>{};
  ShockSensitivity out;
  for (std::size_t k = 0; k < params.size(); ++k) {
    // The partials in p_k at fixed z: the jump with p_k and the state ahead (and its up) moved by +-h.
    const double h = params.step(k, plus);
    auto moved = [&](SensitivityParameters::Variant v, double sign) {
      return evaluated(at(params.model(k, v), displacedState(ahead, aheadTangents[k], sign * h),
                          upAhead + sign * h * dupAhead[k], z),
                       params.names()[k] + " moved by " + std::to_string(sign * h));
    };
    const JumpAt a = moved(plus, 1.0), b = moved(minus, -1.0);
    const double dzdp = -((a.residual - b.residual) / (2.0 * h)) / Rz;  // R(z(p); p) = 0
    out.dUs.push_back((a.Us - b.Us) / (2.0 * h) + Usz * dzdp);
    out.dup.push_back((a.up - b.up) / (2.0 * h) + upz * dzdp);
    if (withState) {
      std::vector<double> d = difference(flattenState(a.state), flattenState(b.state), 2.0 * h);
      for (std::size_t i = 0; i < d.size(); ++i) d[i] += Ez[i] * dzdp;
      out.state.push_back(std::move(d));
    }
  }
  return out;
}

ShockSensitivity algebraicShockSensitivity(const SensitivityParameters& params, const MGEOSModel& model,
                                           const ShockResult& nominal, ShockTarget by, double value,
                                           const RigidRotation& rot, const PointState& ahead, double upAhead,
                                           const StateTangents& aheadTangents, const std::vector<double>& dupAhead) {
  const double J1 = (rot.R(nominal.state.t).transpose() * nominal.state.F).determinant();
  const double J0 = (rot.R(ahead.t).transpose() * ahead.F).determinant();
  auto at = [&](const MGEOSModel& m, const PointState& a, double upA, double J) {
    const AlgebraicJump aj = algebraicJump(m, by, value, rot, a, upA, J);
    JumpAt j;
    j.ok = true;
    j.residual = aj.residual;
    j.Us = aj.Us;
    j.up = aj.up;
    return j;
  };
  return implicitJumpSensitivity(params, model, J1, SensitivityParameters::kCentralStep * (J0 - J1), ahead, upAhead,
                                 aheadTangents, dupAhead, SensitivityParameters::Plus, false, at);
}

}  // namespace mgd
