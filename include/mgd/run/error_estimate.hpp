// `run --estimate-error` (issue: estimated global error per column): a second solution of the same scene
// with the same integrator at a tighter setting, compared with the first column by column.
//   error-controlled integrators: rtol/1000 and atol/1000 (floored at 1e-14 and 1e-17); the second
//     solution's error is about 1000x smaller, so |a - b| estimates the first one's error;
//   incremental (first order): 4x the steps; with e_N = C/N, a - b = (3/4) C/N, so Richardson's
//     estimate of the first solution's error is (4/3) |a - b|.
// The measure per column is max |a - b| / scale over the output rows (a interpolated onto b's times),
// scale = max |b| of the column, except that the stress columns share the largest |stress| of the run
// (at least 1e-3 K0),
// the energies (U, phi, q) the largest energy, and F, J use at least 1, so a component that is zero by
// prescription is measured against the stress scale, not its own round-off; `overall` is the largest.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "mgd/integrate/integrator.hpp"

namespace mgd {

struct Scene;
struct RunReport;

struct ErrorEstimate {
  bool ok = false;                  ///< false: the second run failed (`note` says why)
  std::string method;               ///< e.g. "second run at rtol 1e-13, atol 1e-14 (cvode-bdf)"
  std::vector<std::pair<std::string, double>> columns;  ///< column -> estimated max |err| / max |value|
  double overall = 0.0;             ///< the largest column estimate
  std::string worstColumn;
  std::string note;
};

/// The tighter options of the second run (see the header comment).
RunOptions refinedOptions(const RunOptions& used, const RunResult& first, bool& richardson);

/// Estimate the global error of `first` (a finished run of scene with options `used`).
ErrorEstimate estimateError(const Scene& scene, const RunOptions& used, const RunReport& first);

/// Per-column scaled differences max |a - b| / scale (above) of two runs' rows (a interpolated onto b's
/// times; every column of both but t_s and segment).  Used by estimateError and by its tests.
std::vector<std::pair<std::string, double>> scaledDifferences(const Scene& scene, const RunReport& a, const RunReport& b);

}  // namespace mgd
