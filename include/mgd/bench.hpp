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
  bool quick = false;              ///< 3 settings per integrator, median of 3 repeats (ctest)
  int repeats = 5;
  bool outputGiven = false;        ///< -o given: bench --sweep writes its timings there too
};

struct BenchRow {
  std::string scene, integrator, setting;
  double error, wall_s;
  long steps, rhs_evals;
};

/// The sweep scaling bench (SPEC §7): a 400-member sweep of the copper uniaxial-strain path with 1 and
/// 2 threads (median of `repeats`), and 100/200/400 members with 2 threads (linearity).  Returns 0 if
/// 2 threads are at least 1.6x faster than 1.
int runSweepBench(const BenchOptions& opt, std::string& log);

/// Runs the bench, writes the CSV (and plots if gnuplot is available), prints the summary on `log`;
/// returns 0 if the speed target of SPEC §5 / the bench's own checks hold, 1 otherwise.
int runBench(const BenchOptions& opt, std::string& log);

}  // namespace mgd
