// `mgdriver hugoniot`: the principal Hugoniot of a material as a table, one shock from rest per point
// (the path language's Shock, the same engine: src/integrate/shock.cpp), with or without strength,
// optionally each state's release to zero longitudinal stress and a reshock, and residuals against
// measured Us-up data.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mgd/integrate/integrator.hpp"
#include "mgd/io/scene.hpp"

namespace mgd {

struct HugoniotOptions {
  ShockTarget by = ShockTarget::ParticleVelocity;
  double from = 0.0, to = 0.0;  ///< targets: m/s, Pa or eta
  long count = 0;
  bool strengthless = false;    ///< G = 0 (hydrodynamic)
  bool single = false;          ///< one jump per point even below overdrive
  bool release = false;         ///< each state's release to sigma_L = 0
  std::optional<double> reshock;  ///< reshock target = FACTOR x the principal target (same quantity)
  double rise = 1e-9;           ///< shock rise time, s
  double releaseTime = 1e-7;    ///< release duration, s
  long releaseRows = 400;       ///< rows through the release (the free-surface velocity quadrature)
  int jobs = 0;                 ///< threads (0: all cores)
  RunOptions run;               ///< integrator and tolerances
};

struct HugoniotState {
  double up = 0, Us = 0, p = 0, sigL = 0, eta = 0, U = 0, T = 0, alpha = 0;
};

struct HugoniotPoint {
  bool ok = true;
  std::string message;
  double target = 0.0;
  HugoniotState shock;
  bool split = false;
  double UsPrecursor = 0.0, upPrecursor = 0.0, sigLPrecursor = 0.0;  ///< set when split
  // Release to sigma_L = 0 (when asked): end state, and the free-surface velocity
  // u_fs = up + integral over the release of d(sigma_L) / (rho0 C_L), C_L = sqrt(-d sigma_L / (rho0 dJ)),
  // by the midpoint rule over the release rows: the sum of sqrt(delta sigma_L delta J / rho0).
  bool released = false;
  double releaseJ = 0, releaseEta = 0, releaseT = 0, releaseU = 0, releaseAlpha = 0, releaseP = 0, ufs = 0;
  bool reshocked = false;
  HugoniotState re;  ///< the reshock state (Us in the lab, material ahead at the shocked up)
  int melt = -1;     ///< T >= the melt temperature (Johnson-Cook Tmjc): 1 / 0; -1 when the law has none
  int reMelt = -1;
  double wallSeconds = 0.0;
  /// d(Us)/d(parameter) of the (plastic) shock for RunOptions::sensitivities (issue 13; empty: none)
  std::vector<double> dUs;
};

/// The scene a MATERIAL-or-PATH file gives (a materials-only file gets an empty path; materialId picks one).
Scene hugoniotScene(const std::string& file, const std::string& materialId);

/// The points (threads over points; each independent).
std::vector<HugoniotPoint> computeHugoniot(const Scene& scene, const HugoniotOptions& opt);

/// The table as CSV (columns: docs in README).
std::string renderHugoniotCsv(const std::vector<HugoniotPoint>& pts, const HugoniotOptions& opt);

/// Residuals of measured Us-up data against the computed Us(up) (linear between the points, data inside
/// the computed range only): Us_data - Us_model.  scatter: the data's rms residual about their own
/// least-squares line over the same range.  chi2 = sum res^2 / s^2 (s^2 with n - 2 dof).
struct DataResiduals {
  std::size_t n = 0, outside = 0;
  double rms = 0, mean = 0, scatter = 0, chi2 = 0, chi2q99 = 0;
  double rmsLow = 0;  ///< rms over the data below the highest split point (0: none)
  std::size_t nLow = 0;
  double fitA = 0, fitB = 0;  ///< the data's own line Us = A + B up
};
/// Reads a Marsh-format CSV (columns Up_km_s, Us_km_s) or a plain one (up_m_s, Us_m_s; or up, Us in m/s).
std::vector<std::pair<double, double>> readUsUpData(const std::string& file);
DataResiduals dataResiduals(const std::vector<HugoniotPoint>& pts, const std::vector<std::pair<double, double>>& data);

}  // namespace mgd
