#include "mgd/path/path.hpp"

#include <algorithm>
#include <cmath>

namespace mgd {

namespace {
/// Linear interpolation in a table of times; clamped at both ends.
template <class Get>
double interp(const std::vector<double>& ts, double t, Get get) {
  if (!(t > ts.front())) return get(0);  // also NaN
  if (t >= ts.back()) return get(ts.size() - 1);
  const auto it = std::upper_bound(ts.begin(), ts.end(), t);
  const std::size_t j = static_cast<std::size_t>(it - ts.begin());
  const double w = (t - ts[j - 1]) / (ts[j] - ts[j - 1]);
  return (1.0 - w) * get(j - 1) + w * get(j);
}
}  // namespace

Mat3 RigidRotation::R(double t) const {
  const double a = phase + rate * t, c = std::cos(a), s = std::sin(a);
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  Mat3 Rm = Mat3::Identity();
  Rm(i, i) = c;
  Rm(j, j) = c;
  Rm(i, j) = -s;
  Rm(j, i) = s;
  return Rm;
}

double PathSpec::duration() const {
  double d = 0.0;
  for (const auto& s : segments) d += s.duration;
  return d;
}

bool PathSpec::hasShocks() const {
  return std::any_of(segments.begin(), segments.end(), [](const Segment& s) { return s.kind == SegmentKind::Shock; });
}

bool PathSpec::hasStressControl() const {
  return std::any_of(segments.begin(), segments.end(), [](const Segment& s) {
    return std::any_of(s.stressTarget.begin(), s.stressTarget.end(), [](auto& v) { return v.has_value(); });
  });
}

SegmentPlan::SegmentPlan(const PathSpec& path, std::size_t index, const Mat3& Fstart, const Mat3& sigmaStart,
                         double Tstart, double tStart)
    : SegmentPlan(path.segments[index], path.thermal, Fstart, sigmaStart, Tstart, tStart) {}

SegmentPlan::SegmentPlan(const Segment& segment, const ThermalSpec& pathThermal, const Mat3& Fstart,
                         const Mat3& sigmaStart, double Tstart, double tStart)
    : seg_(&segment), t0_(tStart), F0_(Fstart), Ftarget_(Fstart), thermal_(seg_->thermal.value_or(pathThermal)),
      T0_(Tstart) {
  for (int c = 0; c < 9; ++c)
    if (seg_->Ftarget[static_cast<std::size_t>(c)]) Ftarget_(c / 3, c % 3) = *seg_->Ftarget[static_cast<std::size_t>(c)];
  for (std::size_t j = 0; j < 6; ++j) {
    sigma0_[j] = voigt(sigmaStart, j);
    if (seg_->stressTarget[j]) {
      stressIdx_.push_back(static_cast<int>(j));
      freeF_.push_back(kStressComponentF[j]);
    }
  }
}

Mat3 SegmentPlan::Fprescribed(double t) const {
  const double d = seg_->duration;
  const double tau = std::clamp(t - t0_, 0.0, d);
  switch (seg_->kind) {
    case SegmentKind::Hold:
    case SegmentKind::Reset:
      return F0_;
    case SegmentKind::Velgrad: {
      // F(t) = exp(L tau) F0: scaling and squaring of the Taylor series, accurate to round-off.
      Mat3 A = seg_->L * tau;
      int squarings = 0;
      const double norm = A.cwiseAbs().rowwise().sum().maxCoeff();
      while (norm / std::pow(2.0, squarings) > 0.5) ++squarings;
      A /= std::pow(2.0, squarings);
      Mat3 E = Mat3::Identity(), term = Mat3::Identity();
      for (int k = 1; k <= 18; ++k) {
        term = term * A / static_cast<double>(k);
        E += term;
      }
      for (int k = 0; k < squarings; ++k) E = E * E;
      return E * F0_;
    }
    case SegmentKind::Table: {
      Mat3 F = F0_;
      for (int c = 0; c < 9; ++c)
        if (seg_->tableHasF[static_cast<std::size_t>(c)])
          F(c / 3, c % 3) = interp(seg_->tableTime, tau, [&](std::size_t r) { return seg_->tableF[r][static_cast<std::size_t>(c)]; });
      return F;
    }
    case SegmentKind::Ramp:
    case SegmentKind::Shock: {
      const double w = d > 0.0 ? tau / d : 1.0;
      Mat3 F = (1.0 - w) * F0_ + w * Ftarget_;
      for (int c : freeF_) F(c / 3, c % 3) = F0_(c / 3, c % 3);
      return F;
    }
  }
  return F0_;
}

Mat3 SegmentPlan::FdotPrescribed(double t) const {
  const double d = seg_->duration;
  switch (seg_->kind) {
    case SegmentKind::Hold:
    case SegmentKind::Reset: return Mat3::Zero();
    case SegmentKind::Velgrad: return seg_->L * Fprescribed(t);
    case SegmentKind::Table: {
      Mat3 Fd = Mat3::Zero();
      const double tau = std::clamp(t - t0_, 0.0, d);
      const auto& ts = seg_->tableTime;
      auto it = std::upper_bound(ts.begin(), ts.end(), tau);
      std::size_t j = std::min<std::size_t>(std::max<std::size_t>(static_cast<std::size_t>(it - ts.begin()), 1), ts.size() - 1);
      for (int c = 0; c < 9; ++c)
        if (seg_->tableHasF[static_cast<std::size_t>(c)])
          Fd(c / 3, c % 3) = (seg_->tableF[j][static_cast<std::size_t>(c)] - seg_->tableF[j - 1][static_cast<std::size_t>(c)]) /
                             (ts[j] - ts[j - 1]);
      return Fd;
    }
    case SegmentKind::Ramp:
    case SegmentKind::Shock: {
      Mat3 Fd = d > 0.0 ? Mat3((Ftarget_ - F0_) / d) : Mat3(Mat3::Zero());
      for (int c : freeF_) Fd(c / 3, c % 3) = 0.0;
      return Fd;
    }
  }
  return Mat3::Zero();
}

double SegmentPlan::stressTarget(std::size_t j, double t) const {
  const std::size_t comp = static_cast<std::size_t>(stressIdx_[j]);
  const double d = seg_->duration;
  const double w = d > 0.0 ? std::clamp((t - t0_) / d, 0.0, 1.0) : 1.0;
  return (1.0 - w) * sigma0_[comp] + w * *seg_->stressTarget[comp];
}

double SegmentPlan::temperatureAt(double t) const {
  if (seg_->kind == SegmentKind::Table && !seg_->tableTemperature.empty())
    return interp(seg_->tableTime, std::clamp(t - t0_, 0.0, seg_->duration),
                  [&](std::size_t r) { return seg_->tableTemperature[r]; });
  const double d = seg_->duration;
  const double w = d > 0.0 ? std::clamp((t - t0_) / d, 0.0, 1.0) : 1.0;
  return (1.0 - w) * T0_ + w * thermal_.Tend;
}

double SegmentPlan::temperatureRate(double t) const {
  const double d = seg_->duration;
  if (seg_->kind == SegmentKind::Table && !seg_->tableTemperature.empty()) {
    const auto& ts = seg_->tableTime;
    const double tau = std::clamp(t - t0_, 0.0, d);
    auto it = std::upper_bound(ts.begin(), ts.end(), tau);
    const std::size_t j =
        std::min<std::size_t>(std::max<std::size_t>(static_cast<std::size_t>(it - ts.begin()), 1), ts.size() - 1);
    return (seg_->tableTemperature[j] - seg_->tableTemperature[j - 1]) / (ts[j] - ts[j - 1]);
  }
  return d > 0.0 ? (thermal_.Tend - T0_) / d : 0.0;
}

ThermalMode SegmentPlan::effectiveThermalMode() const {
  if (seg_->kind == SegmentKind::Table && !seg_->tableTemperature.empty()) return ThermalMode::PrescribedTemperature;
  return thermal_.mode;
}

ThermalStep SegmentPlan::thermalStep(double ta, double tb, double) const {
  ThermalStep th;
  th.mode = effectiveThermalMode();
  if (th.mode == ThermalMode::PrescribedTemperature) th.Tend = temperatureAt(tb);
  if (th.mode == ThermalMode::PrescribedHeating) th.heat = thermal_.heat * (tb - ta) / seg_->duration;
  return th;
}

}  // namespace mgd
