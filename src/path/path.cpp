#include "mgd/path/path.hpp"

#include <algorithm>

namespace mgd {

double PathSpec::duration() const {
  double d = 0.0;
  for (const auto& s : segments) d += s.duration;
  return d;
}

Trajectory::Trajectory(const PathSpec& path) {
  Mat3 F = Mat3::Identity();
  double t = 0.0;
  for (const auto& seg : path.segments) {
    Mat3 Fe = F;
    for (int c = 0; c < 9; ++c)
      if (seg.Ftarget[static_cast<std::size_t>(c)]) Fe(c / 3, c % 3) = *seg.Ftarget[static_cast<std::size_t>(c)];
    t += seg.duration;
    segEnd_.push_back(t);
    Fstart_.push_back(F);
    Fend_.push_back(Fe);
    thermal_.push_back(seg.thermal.value_or(path.thermal));
    F = Fe;
  }
}

Mat3 Trajectory::F(std::size_t k, double t) const {
  const double t0 = startTime(k), t1 = endTime(k);
  if (t1 <= t0) return Fend_[k];
  const double w = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
  return (1.0 - w) * Fstart_[k] + w * Fend_[k];
}

}  // namespace mgd
