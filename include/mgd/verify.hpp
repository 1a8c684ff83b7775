// `mgdriver verify PATHFILE RUN.csv` (issue #8 item 3): an independent check of a finished result file
// against the model's invariants, using only the scene (material and path) and the rows of the file:
//   eos              p = p(J, U) on every row (SPEC §3.1, Cauchy pressure)
//   energy           U(t) - U(0) - int (J/rho0) sigma:D dt - q(t) = 0, trapezoid over the rows with
//                    D = sym(dF F_mid^-1); shock intervals by the Rankine-Hugoniot energy (SPEC §3.6)
//   rankine-hugoniot mass and momentum of shock rows from rest (Us, up columns)
//   yield-bound      sigma_eq <= sigma_y(alpha, alphaDot, T, p, J) on every row
//   yield-flow       sigma_eq = sigma_y while alpha increases on both sides of the row
//   alpha-monotone   alpha non-decreasing;   phi-monotone: dissipation non-negative
//   stress-targets   every stress-controlled component (and a shock's target) equals its target
// Each check reports its worst row (largest residual / tolerance); tolerances come from the row
// spacing where the rows limit the check (trapezoid error, row-averaged rates) and are scaled by
// VerifyOptions::tolScale.  The checks read nothing but the two files (and the CSV's provenance
// sidecar, when there is one, to learn which integrator wrote it).
#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mgd/io/csv.hpp"
#include "mgd/io/scene.hpp"

namespace mgd {

struct VerifyOptions {
  double tolScale = 1.0;  ///< multiplies every tolerance (--tol)
  /// Missing SPEC §6 columns skip the checks that need them (else a missing column is an InputError);
  /// absent F components are taken as the identity's where the path never changes them.
  bool allowMissing = false;
  /// SPEC column name -> the file's column holding it (other codes' CSVs), e.g. U_J_kg -> work_J_per_kg.
  std::map<std::string, std::string> aliases;
  /// The rows hold p from U at the start of the step (mgdriver `incremental`, NairnMPM): the EOS and
  /// energy tolerances include one row's energy change.  Unset: from the provenance sidecar.
  std::optional<bool> laggedPressure;
  /// The run's rtol (an error-controlled integrator's): the stress targets are then allowed 100 rtol of
  /// the file's stress scale, what such a run promises (README "Integrators").  Unset: from the
  /// provenance sidecar; none there: the fixed tolerance alone.
  std::optional<double> runRtol;
};

/// TooCoarse: the rows are too coarse to check the invariant anywhere (each row or interval it would
/// check lacks what the check needs between rows: a plastic rate, a segment boundary's state); neither a
/// pass nor a failure.  A check that passes or fails on some rows says how many others were too coarse.
enum class CheckStatus { Pass, Fail, Skipped, TooCoarse };

struct CheckResult {
  std::string name;
  CheckStatus status = CheckStatus::Skipped;
  std::string unit;          ///< of residual and tolerance ("" = relative)
  double residual = 0.0;     ///< at the worst row (largest residual / tolerance)
  double tolerance = 0.0;    ///< at that row
  double worstTime = 0.0;
  std::size_t worstRow = 0;  ///< 1-based data row (the file's line is worstRow + 1)
  std::size_t checked = 0;   ///< rows (or intervals) checked
  std::size_t tooCoarse = 0; ///< rows (or intervals) the rows were too coarse to check
  std::size_t firstCoarseRow = 0;  ///< 1-based, the first of them
  std::string coarseWhy;     ///< what the rows lack there
  std::string note;          ///< why skipped, or what was assumed
};

struct VerifyResult {
  std::string file;
  std::vector<CheckResult> checks;
  std::vector<std::string> notes;  ///< assumptions (derived columns, aliases, provenance)
  bool pass() const;               ///< no check failed (skipped and too-coarse checks do not fail)
  const CheckResult* find(const std::string& name) const;
};

/// The SPEC §6 columns verify needs (t_s, F11..F33, J, the stresses, p, seq, U, T, alpha, phi).
const std::vector<std::string>& verifyRequiredColumns();

/// Check table (read from fileName) against scene.  integrator: the provenance's integrator name if
/// known ("" otherwise).  Throws InputError (file, column) on a missing required column (unless
/// allowMissing), times that decrease, a segment index outside the path, no data rows.
VerifyResult verifyTable(const Scene& scene, const CsvTable& table, const std::string& fileName,
                         const VerifyOptions& options, const std::string& integrator = "");

/// Read csvFile (text cells read as missing) and its provenance sidecar if present, then verifyTable.
VerifyResult verifyFile(const Scene& scene, const std::string& csvFile, const VerifyOptions& options);

/// One line per check: NAME  residual  tolerance  PASS/FAIL/SKIP  (worst at t=..., row ...), then the
/// notes and "verify: N checks, K failed, S skipped".
std::string verifyReport(const VerifyResult& result);

}  // namespace mgd
