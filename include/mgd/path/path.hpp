// A deformation path (SPEC §4): the material it drives, the initial (= reference) temperature, the
// thermal mode, an optional superposed rigid rotation, a list of segments and what to output.
// Each segment starts from the state where the previous one ended; its plan (SegmentPlan) says
// which F components are prescribed as functions of time, which are solved for so that Cauchy
// stress components follow their targets (mixed control), and how heat is supplied.
#pragma once

#include <algorithm>
#include <cmath>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mgd/diagnostics.hpp"
#include "mgd/tensor.hpp"
#include "mgd/thermo/thermal.hpp"

namespace mgd {

/// Voigt order of the stress components a path may prescribe: sxx syy szz syz sxz sxy.  The F
/// component each one replaces: F11, F22, F33, F23, F13, F12.
inline constexpr std::array<int, 6> kStressComponentF = {0, 4, 8, 5, 2, 1};
inline constexpr std::array<const char*, 6> kStressNames = {"sxx", "syy", "szz", "syz", "sxz", "sxy"};
/// Component j (kStressNames order) of a symmetric tensor.
inline double voigt(const Mat3& s, std::size_t j) {
  const int f = kStressComponentF[j];
  return s(f / 3, f % 3);
}

/// Thermal control of a segment (SPEC §3.4).
struct ThermalSpec {
  ThermalMode mode = ThermalMode::Adiabatic;
  double Tend = 0.0;      ///< PrescribedTemperature: T at the end of the segment (linear in time), K
  double heat = 0.0;      ///< PrescribedHeating: total heat over the segment, J/kg
};

/// Reset: a fresh, undeformed sample at rest at the path temperature replaces the point, then holds.
enum class SegmentKind { Ramp, Hold, Velgrad, Shock, Table, Reset };

enum class ShockTarget { Eta, ParticleVelocity, LongitudinalStress };

struct Segment {
  SourceLoc loc;
  SegmentKind kind = SegmentKind::Ramp;
  std::string keyword = "Ramp";                 ///< as written, for messages
  double duration = 0.0;                        ///< s (a shock's rise time)
  std::array<std::optional<double>, 9> Ftarget; ///< Ramp: F components to reach (row-major)
  std::array<std::optional<double>, 6> stressTarget;  ///< Ramp/Hold: Cauchy components to reach, Pa
  Mat3 L = Mat3::Zero();                        ///< Velgrad: constant velocity gradient, 1/s
  ShockTarget shockBy = ShockTarget::Eta;       ///< Shock: what the target is
  double shockValue = 0.0;                      ///< eta, up (m/s) or sigma_L (Pa)
  bool shockSingle = false;                     ///< Shock: one jump even below overdrive (no precursor split)
  // Table: F(t) (and T(t)) piecewise linear between rows; times relative to the segment start.
  std::vector<double> tableTime;
  std::vector<std::array<double, 9>> tableF;
  std::array<bool, 9> tableHasF{};
  std::vector<double> tableTemperature;        ///< empty: no T column
  std::string tableFile;
  std::optional<ThermalSpec> thermal;           ///< per-segment override
  /// Ramp given by a rate instead of a duration ('Ramp rate R Fij V', true strain rate; 'Ramp erate R
  /// Fij V', engineering) and Velgrad given by a target ('Velgrad until Fij V L...'): the duration is
  /// derived from the start F (resolveRateDurations, io/scene.hpp).
  enum class RateForm { None, True, Engineering } rateForm = RateForm::None;
  double rate = 0.0;                            ///< 1/s
  int untilComponent = -1;                      ///< Velgrad until: row-major F component, or -1
  double untilValue = 0.0;
  /// A shock's rise, the uniaxial-strain ramp the integrator builds for the jump (not in a path file).
  bool shockRise = false;
};

struct OutputControl {
  enum class Mode { EveryStep, Rows, Times };
  Mode mode = Mode::Rows;
  long rows = 101;              ///< Rows: evenly spaced over the whole path, both ends included
  std::vector<double> times;    ///< Times: ascending, within the path
  SourceLoc loc;
};

/// Superposed rigid rotation R(t) = rotation by rate*t about a coordinate axis: F_lab = R F.
struct RigidRotation {
  double rate = 0.0;   ///< rad/s
  int axis = 2;        ///< 0 x, 1 y, 2 z
  double phase = 0.0;  ///< the angle at t = 0, rad (a clock started at another time: from())
  Mat3 R(double t) const;
  /// The same rotation on a clock that reads 0 at t0: from(t0).R(tau) = R(t0 + tau), with tau exact where
  /// t0 + tau would round (the integrators' segment clocks, sundials.cpp SegmentClock).
  RigidRotation from(double t0) const {
    RigidRotation r = *this;
    r.phase = phase + rate * t0;
    return r;
  }
};

struct PathSpec {
  SourceLoc loc;                ///< the Path line
  std::string materialId;
  double T0 = 298.0;            ///< initial and reference temperature, K
  SourceLoc T0loc;
  ThermalSpec thermal;          ///< default thermal mode of every segment
  std::optional<long> steps;    ///< incremental step count for the whole path
  std::optional<RigidRotation> rotation;
  OutputControl output;
  std::vector<Segment> segments;

  double duration() const;
  bool hasShocks() const;
  bool hasStressControl() const;
};

/// What a segment prescribes, once its start state is known.
class SegmentPlan {
 public:
  SegmentPlan(const PathSpec& path, std::size_t index, const Mat3& Fstart, const Mat3& sigmaStart, double Tstart,
              double tStart);
  /// A plan for a segment that is not in a path (it must outlive the plan).
  SegmentPlan(const Segment& segment, const ThermalSpec& pathThermal, const Mat3& Fstart, const Mat3& sigmaStart,
              double Tstart, double tStart);

  const Segment& segment() const { return *seg_; }
  /// The same plan on a clock that starts the segment at t0 (the integrators' segment clocks: 0).
  SegmentPlan startingAt(double t0) const {
    SegmentPlan p = *this;
    p.t0_ = t0;
    return p;
  }
  double tStart() const { return t0_; }
  double tEnd() const { return t0_ + seg_->duration; }
  /// F in the path's own (unrotated) frame at time t: prescribed components exact, free ones as at start.
  Mat3 Fprescribed(double t) const;
  /// dF/dt of the prescribed components at time t (0 for the free ones).
  Mat3 FdotPrescribed(double t) const;
  /// Free (stress-controlled) F components, row-major indices, and their stress targets at time t.
  const std::vector<int>& freeComponents() const { return freeF_; }
  const std::vector<int>& controlledStress() const { return stressIdx_; }
  double stressTarget(std::size_t j, double t) const;
  /// Largest |component| of the Cauchy stress at the segment's start (Voigt), Pa: the stress scale of
  /// its targets.
  double startStressScale() const {
    double m = 0.0;
    for (double v : sigma0_) m = std::max(m, std::abs(v));
    return m;
  }
  /// Frobenius norm |s0| of the Cauchy stress deviator at the segment's start, Pa.
  double startDeviatorNorm() const {
    const double mean = (sigma0_[0] + sigma0_[1] + sigma0_[2]) / 3.0;
    double ss = 0.0;
    for (std::size_t j = 0; j < 6; ++j) ss += j < 3 ? (sigma0_[j] - mean) * (sigma0_[j] - mean) : 2.0 * sigma0_[j] * sigma0_[j];
    return std::sqrt(ss);
  }
  /// Thermal control over [ta, tb].
  ThermalStep thermalStep(double ta, double tb, double Ta) const;
  ThermalMode thermalMode() const { return thermal_.mode; }
  /// Prescribed temperature at time t (PrescribedTemperature only) and its rate.
  double temperatureAt(double t) const;
  double temperatureRate(double t) const;
  /// PrescribedHeating: heat supply rate, W/kg.
  double heatRate() const { return seg_->duration > 0.0 ? thermal_.heat / seg_->duration : 0.0; }
  /// The thermal mode in force (a Table with a T column prescribes the temperature).
  ThermalMode effectiveThermalMode() const;

 private:
  const Segment* seg_;
  double t0_;
  Mat3 F0_;
  Mat3 Ftarget_;
  std::vector<int> freeF_;
  std::vector<int> stressIdx_;
  std::array<double, 6> sigma0_{};
  ThermalSpec thermal_;
  double T0_;
};

}  // namespace mgd
