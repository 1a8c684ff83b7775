// `incremental` (SPEC §5): NairnMPM's explicit per-step update with a fixed step count, distributed
// over the segments in proportion to their durations; requested output times become step ends.
#pragma once

#include "mgd/integrate/integrator.hpp"

namespace mgd {

class IncrementalIntegrator final : public Integrator {
 public:
  std::string_view name() const override { return "incremental"; }
  RunResult run(const MGEOSModel& model, const PathSpec& path, const RunOptions& opt) const override;
};

}  // namespace mgd
