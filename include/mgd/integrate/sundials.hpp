// Error-controlled integrators of the continuous equations (SPEC §5) from SUNDIALS: CVODE (BDF and
// Adams, Newton with a dense linear solver) and ARKODE (explicit ERK, diagonally implicit, IMEX with
// the plastic flow implicit).  Events (root functions) switch the plastic mode at yield onset,
// unloading, the viscoplastic threshold and melt, and stop the run at the compression limit; segment
// ends are stop times; output rows come from the integrators' dense output.
#pragma once

#include "mgd/integrate/integrator.hpp"

namespace mgd {

enum class OdeMethod { CvodeBdf, CvodeAdams, ArkodeErk, ArkodeDirk };

class SundialsIntegrator final : public Integrator {
 public:
  explicit SundialsIntegrator(OdeMethod method) : method_(method) {}
  std::string_view name() const override;
  RunResult run(const MGEOSModel& model, const PathSpec& path, const RunOptions& opt) const override;

 private:
  OdeMethod method_;
};

}  // namespace mgd
