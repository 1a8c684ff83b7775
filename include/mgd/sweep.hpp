// `mgdriver sweep` (SPEC §7): one path, many parameter sets.  Members come from the full product of
// the parameter lists (grid) or a seeded Latin hypercube over their ranges (lhs); each member is a
// copy of the scene with its parameters applied, run independently (threads; optionally MPI ranks),
// and summarised in one row.  A failing member never stops the others.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "mgd/integrate/integrator.hpp"
#include "mgd/io/scene.hpp"

namespace mgd {

struct RunReport;  // mgd/run/driver.hpp

/// --param NAME=START:STOP:COUNT or NAME=v1,v2,...
struct SweepParam {
  std::string name;
  std::vector<double> values;   ///< grid values (START:STOP:COUNT expanded, or the list)
  double lo = 0.0, hi = 0.0;    ///< range (lhs)
};

enum class SweepSampling { Grid, LatinHypercube };

/// Parse one --param; throws InputError naming the option.  Grid: NAME=START:STOP:COUNT (values
/// rounded to 15 significant digits) or NAME=v1,v2,...; Latin hypercube: NAME=LO:HI only (the member
/// count is --count; a COUNT or a value list is an error rather than quietly ignored or taken as a range).
SweepParam parseSweepParam(const std::string& spec, SweepSampling sampling);
SweepParam parseSweepParam(const std::string& spec);  ///< grid

/// Member parameter values: grid = product (last parameter fastest); lhs = `count` members, one per
/// stratum of every range, strata permuted with std::mt19937_64(seed).
std::vector<std::vector<double>> sweepMembers(const std::vector<SweepParam>& params, SweepSampling sampling,
                                              long count, unsigned long long seed);

/// The scene with one member's parameters applied (material properties by input keyword, in input
/// units; path quantities: Temperature, segK.duration, segK.Fij, segK.sij (MPa), segK.shock); revalidated.
/// Throws InputError for an unknown name or an invalid result.
Scene applySweepMember(const Scene& base, const std::vector<SweepParam>& params, const std::vector<double>& values);

/// Names a sweep may vary in this scene (for suggestions).
std::vector<std::string> sweepParameterNames(const Scene& scene);

struct SweepOptions {
  RunOptions run;
  int jobs = 0;              ///< 0: all cores
  std::string eachDir;       ///< write every member's CSV here (empty: no)
  bool progress = true;      ///< progress on stderr
  bool estimateError = false;  ///< add an error_estimate column (run --estimate-error's overall estimate)
  /// Called on the member's worker thread after its run (not for a member whose parameters were
  /// rejected): member index, its scene and report.  The Python module keeps the curves this way.
  std::function<void(std::size_t, const Scene&, const RunReport&)> onMember;
};

/// One summary row per member, as CSV lines without the header; index = member.
struct SweepSummary {
  std::string header;
  std::vector<std::string> rows;
  long failed = 0;
};

/// Run the members with indices in `mine` (all if empty) on `jobs` threads.
SweepSummary runSweep(const Scene& base, const std::vector<SweepParam>& params,
                      const std::vector<std::vector<double>>& members, const SweepOptions& opt,
                      const std::vector<std::size_t>& mine = {});

}  // namespace mgd
