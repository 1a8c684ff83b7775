// Error-controlled integrators of the continuous equations (SPEC §5) from SUNDIALS: CVODE (BDF and
// Adams, Newton with a dense linear solver) and ARKODE (explicit ERK, diagonally implicit).  Events
// (root functions) switch the plastic mode at yield onset, unloading, the viscoplastic threshold and
// melt, and stop the run at the compression limit; segment ends are stop times; CVODE's rows inside a
// step come from its interpolant, ARKODE lands on each row.  The names are integratorTable()'s.
#pragma once

#include "mgd/integrate/integrator.hpp"

namespace mgd {

enum class OdeMethod { CvodeBdf, CvodeAdams, ArkodeErk, ArkodeDirk };

class SundialsIntegrator final : public Integrator {
 public:
  SundialsIntegrator(OdeMethod method, std::string_view name) : method_(method), name_(name) {}
  std::string_view name() const override { return name_; }
  RunResult run(const MGEOSModel& model, const PathSpec& path, const RunOptions& opt) const override;

 private:
  OdeMethod method_;
  std::string_view name_;  ///< integratorTable()'s name for the method
};

}  // namespace mgd
