// `mgdriver fit` (issue 13 items 2-5): material parameters fitted to measured curves and Us-up shock data
// by bounded nonlinear least squares (Ceres Solver, Levenberg-Marquardt).
//
// A fit file (lexed like a path file: one command per line, '#' comments, blanks or commas between words):
//   Parameter NAME START LO:HI          a material property by its input keyword, in input units (as sweep
//                                       --param: S1, Ajc, G, ...), or Temperature; start value and bounds
//   Dataset curve PATHFILE DATA.csv x=RUNCOL[:DATACOL] y=RUNCOL[:DATACOL] [sigma=DATACOL] [weight=W]
//   Dataset shock MATERIAL-or-PATH DATA.csv [strengthless] [single] [up=LO:HI] [sigma=DATACOL] [weight=W]
//                 [material=ID]
//   Material FILE [ID]                  every dataset drives this material (a file of Material blocks, or a
//                                       path file's; ID picks one) instead of its own
//   Jacobian sensitivity|fd|auto        how the Jacobian is computed (default auto, below)
//   Integrator NAME, Rtol X             the runs' integrator and tolerance (defaults: run's)
//   MaxIterations N                     Levenberg-Marquardt iterations (default 50)
// File names are relative to the fit file.  Every dataset's material (the one its path drives) gets the
// parameters.  Residuals r_i = sqrt(W) (y_model(x_i) - y_i) / sigma_i (sigma_i = 1 in y's units without a
// sigma column), the model interpolated linearly in x between the run's rows (a curve) or one shock from rest
// to the datum's up (a shock datum: the `mgdriver hugoniot` engine).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mgd/integrate/integrator.hpp"
#include "mgd/diagnostics.hpp"
#include "mgd/io/scene.hpp"

namespace mgd {

/// Where the Jacobian dr/dp comes from.  Sensitivity: CVODES forward sensitivities of the runs
/// (RunOptions::sensitivities, issue 13 item 1); FiniteDifference: one extra run per parameter (forward
/// differences); CentralDifference: two extra runs per parameter (second-order differences, as accurate as
/// the sensitivities); Auto: Sensitivity where the integrator provides it (cvode-bdf, cvode-adams), else FD.
enum class JacobianSource { Auto, Sensitivity, FiniteDifference, CentralDifference };

struct FitParameter {
  std::string name;  ///< input keyword as written (sweep's names)
  double start = 0.0, lo = 0.0, hi = 0.0;
  SourceLoc loc;
};

struct FitDataset {
  enum class Kind { Curve, Shock } kind = Kind::Curve;
  std::string label;     ///< "dataset K (curve DATA.csv)" for messages and reports
  std::string name;      ///< file-name stem for outputs: "K_DATASTEM"
  SourceLoc loc;         ///< its Dataset line
  Scene scene;           ///< curve: the path file; shock: the material (hugoniotScene)
  std::string dataFile;
  std::vector<double> x, y, sigma;  ///< the data (shock: x = up, y = Us, m/s)
  double weight = 1.0;
  // curve
  std::string xColumn, yColumn;  ///< run columns (csvColumns())
  std::string xData, yData;      ///< data columns
  // shock
  bool strengthless = false, single = false;
};

struct FitSpec {
  std::string file;
  std::vector<FitParameter> params;
  std::vector<FitDataset> datasets;
  /// `Material FILE [ID]`: the material every dataset drives instead of its own (hugoniotScene of FILE);
  /// its block is the one the report prints fitted.  Empty file: each dataset keeps its own.
  Scene material;
  JacobianSource jacobian = JacobianSource::Auto;
  RunOptions run;            ///< integrator and tolerances of every run
  int maxIterations = 50;
  int jobs = 0;              ///< threads (0: all cores)
  /// The fit's economies with sensitivity Jacobians (README "Fitting", Speed): forward differences in the
  /// sensitivities (RunOptions::sensitivityForwardDifferences), and the Jacobians that only steer the steps
  /// from curve runs at a looser tolerance.  false: every Jacobian from the run at the fit's tolerance with
  /// central differences, as `run --sensitivity` (the tests compare the two fits' standard errors).
  bool economicalJacobians = true;
};

/// Read and check a fit file (parameters exist in every dataset's material, bounds ordered and around the
/// start, data columns present, datasets non-empty); throws InputError with file:line.
FitSpec loadFitSpec(const std::string& file);

struct FitDatasetResult {
  std::vector<double> model;  ///< the model at each datum (NaN where it failed)
  double rms = 0.0;           ///< rms of y_model - y (unweighted, y's units)
  double rmsResidual = 0.0;   ///< rms of the weighted residuals r_i
};

struct FitResult {
  bool converged = false;
  std::string message;                 ///< Ceres' termination message, or why the fit stopped
  std::vector<double> values;          ///< the best point found
  std::vector<double> stdErrors;       ///< sqrt(diag(s^2 (J^T J)^-1)); NaN if J^T J is singular
  std::vector<std::vector<double>> correlation;
  double s2 = 0.0;                     ///< sum r^2 / (m - n)
  double cost = 0.0;                   ///< sum r^2 / 2 at the best point
  std::size_t residuals = 0;
  int iterations = 0;
  long modelEvaluations = 0;           ///< evaluations of all datasets at one parameter vector
  long jacobianEvaluations = 0;
  JacobianSource jacobianUsed = JacobianSource::FiniteDifference;
  std::vector<double> singularValues;  ///< of the scaled Jacobian J diag(|p|) at the best point
  std::vector<FitDatasetResult> datasets;
  std::vector<std::string> notes;
  double wallSeconds = 0.0;
};

/// Run the fit.  Throws InputError for bad input found only while running (a parameter the data cannot
/// determine: the Jacobian's rank; --jacobian sensitivity where the build or the integrator has none).
/// A fit that does not converge returns converged = false with the best point and its report.
FitResult runFit(const FitSpec& spec);

/// The human report: values, standard errors, correlations, rms per dataset, counts.
std::string renderFitReport(const FitSpec& spec, const FitResult& res);

/// The Material block (the Material line's, else the first dataset's) with the fitted values, ready to paste.
std::string fittedMaterialBlock(const FitSpec& spec, const FitResult& res);

/// Data against fit for one dataset: x, y, sigma, model, residual.
std::string renderFitCsv(const FitDataset& ds, const FitDatasetResult& r);

/// The name of a JacobianSource ("sensitivity", "fd", "fd-central", "auto"), and its parse (InputError on others).
std::string jacobianSourceName(JacobianSource s);
JacobianSource parseJacobianSource(const std::string& text, const SourceLoc& loc);

/// `mgdriver fit`: writes OUTDIR/report.txt, OUTDIR/material.mat, OUTDIR/DATASET.csv (and with plotDir
/// DATASET.svg there, through gnuplot), prints the report.  Returns the exit code (0 converged, 1 not).
struct FitCliOptions {
  std::string fitFile, outDir, plotDir;
  std::optional<JacobianSource> jacobian;
  int maxIterations = 0;  ///< > 0: overrides the file's MaxIterations
  int jobs = 0;
};
int runFitCommand(const FitCliOptions& opt);

}  // namespace mgd
