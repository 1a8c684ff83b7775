// A deformation path (SPEC §4): the material it drives, the initial (= reference) temperature, the
// thermal mode, a list of segments, and what to output.  A segment prescribes F(t) linearly in time
// from the state where the previous one ended.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mgd/io/diagnostics.hpp"
#include "mgd/tensor.hpp"
#include "mgd/thermo/thermal.hpp"

namespace mgd {

/// Ramp of any of the 9 F components (row-major F11..F33) to target values over a duration; the
/// components not named keep their value (a Hold is a Ramp with no targets).
struct Segment {
  SourceLoc loc;
  std::string kind = "Ramp";                   ///< "Ramp" or "Hold", as written
  double duration = 0.0;                       ///< s
  std::array<std::optional<double>, 9> Ftarget;
  std::optional<ThermalMode> thermal;          ///< per-segment override
};

struct OutputControl {
  enum class Mode { EveryStep, Rows, Times };
  Mode mode = Mode::Rows;
  long rows = 101;              ///< Rows: evenly spaced over the whole path, both ends included
  std::vector<double> times;    ///< Times: ascending, within the path
  SourceLoc loc;
};

struct PathSpec {
  SourceLoc loc;                ///< the Path line
  std::string materialId;
  double T0 = 298.0;            ///< initial and reference temperature, K
  SourceLoc T0loc;
  ThermalMode thermal = ThermalMode::Adiabatic;
  std::optional<long> steps;    ///< incremental step count for the whole path
  OutputControl output;
  std::vector<Segment> segments;

  double duration() const;
};

/// F(t) of a path, piecewise linear in time: segment k runs over [start[k], start[k+1]].
class Trajectory {
 public:
  explicit Trajectory(const PathSpec& path);
  std::size_t size() const { return segEnd_.size(); }
  double startTime(std::size_t k) const { return k == 0 ? 0.0 : segEnd_[k - 1]; }
  double endTime(std::size_t k) const { return segEnd_[k]; }
  const Mat3& Fstart(std::size_t k) const { return Fstart_[k]; }
  const Mat3& Fend(std::size_t k) const { return Fend_[k]; }
  /// F at time t within segment k (t clamped to the segment).
  Mat3 F(std::size_t k, double t) const;
  ThermalMode thermal(std::size_t k) const { return thermal_[k]; }
  double duration() const { return segEnd_.empty() ? 0.0 : segEnd_.back(); }

 private:
  std::vector<double> segEnd_;
  std::vector<Mat3> Fstart_, Fend_;
  std::vector<ThermalMode> thermal_;
};

}  // namespace mgd
