// `mgdriver bench`: the work-precision report (SPEC §5).  For each bench scene and integrator, a ladder
// of settings (steps for incremental, rtol for the SUNDIALS integrators); error = the largest over
// output rows and over sxx, syy, p, U, T, alpha of |x - x_ref| / max|x_ref|; wall_s = the median of
// at least 5 repeats.  x_ref is a closed form where one exists, else a converged run agreed by two
// different integrators (cvode-bdf and arkode-dirk at rtol 1e-12).
#pragma once

#include <string>
#include <vector>

namespace mgd {

struct BenchOptions {
  std::string pathsDir = "paths";  ///< where the shipped scenes are
  std::string output = "bench.csv";
  std::string plotDir;             ///< work-precision SVGs (empty: next to the output)
  bool quick = false;              ///< 3 settings per integrator (ctest)
  int repeats = 5;
};

struct BenchRow {
  std::string scene, integrator, setting;
  double error, wall_s;
  long steps, rhs_evals;
};

/// Runs the bench, writes the CSV (and plots if gnuplot is available), prints the summary on `log`;
/// returns 0 if the speed target of SPEC §5 / the bench's own checks hold, 1 otherwise.
int runBench(const BenchOptions& opt, std::string& log);

}  // namespace mgd
