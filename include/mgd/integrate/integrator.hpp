// Integrators behind one interface (SPEC §5): each drives a bound material along a path and returns
// the output rows, its statistics and, on failure, where and why it stopped.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mgd/material/mgeos.hpp"
#include "mgd/path/path.hpp"

namespace mgd {

/// The default integrator and tolerances, read off the work-precision bench (README "Integrators"):
/// cvode-bdf is the fastest integrator there; at rtol 1e-10 its largest error on the bench scenes is 5.4e-11,
/// well under the 1e-7 at which default results are compared with their references.
inline constexpr const char* kDefaultIntegrator = "cvode-bdf";
inline constexpr double kDefaultRtol = 1e-10;
/// Without --atol the absolute tolerance follows the relative one: atol = kAtolPerRtol * rtol (in units
/// of each state's natural scale), so a tighter rtol is not held back by a fixed floor (issue 8, G).
inline constexpr double kAtolPerRtol = 1e-3;
/// The loosest rtol (and atol) the CLI accepts.  Tolerance proportionality (error <= 100 rtol, or a clean
/// failure) is measured from 1e-3 down to 1e-12 (docs/tolerance); looser settings are not error-controlled
/// (issue 11 review: at rtol 1e-2 ... 1, 48 of 757 runs reported ok with errors beyond 100 rtol, and at
/// 5e-3 one cvode-adams run did), so they are refused as input rather than promised.
inline constexpr double kLoosestTolerance = 1e-3;
inline bool acceptedTolerance(double tol) { return tol > 0.0 && tol <= kLoosestTolerance; }  ///< NaN: false
/// What an input error about a tolerance says it expected.
inline constexpr const char* kToleranceExpected =
    "expected a number > 0 and <= 1e-3 (looser tolerances are not error-controlled: README, Integrators)";

/// The default floor of the sensitivities' relative tolerance (RunOptions::sensitivityRtol).
inline constexpr double kSensitivityRtol = 1e-8;

class PrecursorCache;
struct SensitivityHooks;

struct RunOptions {
  std::string integrator = kDefaultIntegrator;
  std::optional<long> steps;   ///< incremental: total step count (overrides the path's Steps)
  double rtol = kDefaultRtol;  ///< error-controlled integrators
  double atol = -1.0;          ///< absolute, in units of each state's natural scale (README); < 0: auto
  double effectiveAtol() const { return atol >= 0.0 ? atol : kAtolPerRtol * rtol; }
  bool noSkip = false;         ///< integrate every part of the physics (SPEC §5 skip rules off)
  bool integratorGiven = false;  ///< the user chose the integrator (else nairnCompat picks incremental)
  std::vector<std::string> columns;  ///< output columns (empty: all)
  /// Elastic precursors of Shock segments computed so far (shared by runs of one material and
  /// integrator: the hugoniot command); null: none kept.
  std::shared_ptr<PrecursorCache> precursors;
  /// Forward sensitivities (issue 13): material input keywords as in the Material block (e.g. "S1", "Ajc",
  /// "G"), or "Temperature" (the initial temperature); empty: none.
  std::vector<std::string> sensitivities;
  /// The caller reads only d(Us)/dp and d(up)/dp of a path that ends in a shock (the fit's shock data): where
  /// that last jump is algebraic (isAlgebraicJump: no deviator) they come from the implicit function theorem
  /// at the solution, and the shock row's other derivatives are not computed (its `sensitivities` empty).
  bool shockSpeedSensitivitiesOnly = false;
  /// The sensitivities' relative tolerance in the error test is max(rtol, this): their right-hand side
  /// is a difference quotient whose rounding noise a tighter test would chase (README "Sensitivities").  The
  /// fit loosens it for its Jacobians (kFitSensitivityRtol, src/fit.cpp).
  double sensitivityRtol = kSensitivityRtol;
  /// Forward differences in the sensitivities' right-hand side and output maps instead of central ones
  /// (SensitivityParameters::Differences): the fit's Jacobians.
  bool sensitivityForwardDifferences = false;
  /// The sensitivities in the error test (with the state's, src/integrate/sundials.cpp: kSteeringSensWeight):
  /// false only for the fit's steering Jacobians (kSteeringRtol, src/fit.cpp), whose steps are then the state's.
  bool sensitivityErrorControl = true;
  /// What the sensitivities need from the layers above the core (material properties by keyword, a
  /// row's columns); runScene sets it.  Null with sensitivities asked for: a logic error.
  std::shared_ptr<const SensitivityHooks> sensitivityHooks;
};

/// Default incremental step count for a whole path when neither the path nor the CLI sets one.
inline constexpr long kDefaultSteps = 10000;

struct IntegratorStats {
  long steps = 0;          ///< accepted steps
  long rhsEvals = 0;       ///< right-hand-side (or constitutive update) evaluations
  long jacEvals = 0;
  long errTestFails = 0;
  long convFails = 0;
  long events = 0;
  long plasticSteps = 0;   ///< steps that needed the return map
  /// Forward sensitivities (0 without): calls of their right-hand side (each 2 model evaluations per
  /// parameter, SegmentSensitivity::rhs).  They are integrated with the state as one system, so the steps,
  /// Newton iterations (convergence failures) and error-test failures above are theirs too.
  long sensRhsEvals = 0;
};

/// Largest residual of each model invariant over the accepted steps of a run (issue 8 item 2):
/// relative to the flow stress, the stress scale, or absolute as named.
struct InvariantResiduals {
  double yieldExcess = 0.0;      ///< max (seq - sigma_y)/sigma_y over steps (elastic or flowing)
  double surfaceDistance = 0.0;  ///< max |seq - sigma_y|/sigma_y while flowing rate-independently
  double alphaDecrease = 0.0;    ///< max decrease of alpha over a step
  double dissipationDecrease = 0.0;  ///< max decrease of phi over a step, J/kg
  double plasticJump = 0.0;      ///< max of the step's alpha increment over what its end rates allow
  /// max relative mismatch of the step's phi increment with its alpha increment times the dissipation
  /// per unit alpha at the step's ends (phi' = c alphaDot: the increments must agree)
  double dissipationMismatch = 0.0;
  double stressTarget = 0.0;     ///< max |sigma_c - target| / stress scale
  long rejected = 0;             ///< accepted steps rejected by an invariant and redone
  void merge(const InvariantResiduals& o);
};

struct OutputRow {
  PointState state;
  std::size_t segment = 0;  ///< 0-based index of the segment the row ends
  bool shock = false;       ///< the end state of a shock segment: Us and up are set
  double Us = 0.0;          ///< shock velocity relative to the lab (material ahead at up0), m/s
  double up = 0.0;          ///< particle velocity behind the shock, m/s
  /// d(value)/d(parameter) of this row: sensitivities[k][c] is the derivative of csvValues(row)[c]
  /// (csvColumns() order, shock columns excluded) with respect to RunOptions::sensitivities[k], the
  /// parameter in its Material-block input units (the same units the user writes, e.g. MPa for Ajc).
  std::vector<std::vector<double>> sensitivities{};
  std::vector<double> dUs{}, dup{};  ///< shock rows: d(Us)/dp, d(up)/dp per parameter (else empty)
};

/// A change of the material's regime along the path (issue 15 item 5), with its time: listed in the
/// provenance and by --stats.
struct RunEvent {
  double t = 0.0;
  std::string name;  ///< "yield onset", "unloading", "re-yield", "melt", "solidify", "shock", "segment end"
  std::size_t segment = 0;  ///< 0-based
};

/// Turns what an integrator observes after each accepted step (flowing or not, melted or not) into the
/// run's events.  At most kMaxListed are kept; the rest are counted.
class EventLog {
 public:
  static constexpr std::size_t kMaxListed = 1000;
  /// The state after an accepted step ending at t in segment seg.
  void observe(double t, std::size_t seg, bool flowing, bool melted);
  void add(double t, std::size_t seg, std::string name);
  /// A Reset: the material starts afresh (its next yield is an onset again).
  void reset() { flowing_ = melted_ = yielded_ = false; }
  std::vector<RunEvent> events;
  long unlisted = 0;

 private:
  bool flowing_ = false, melted_ = false, yielded_ = false;
};

struct RunResult {
  bool ok = true;
  std::string failure;                  ///< time, segment and state where the run stopped
  std::vector<OutputRow> rows;
  IntegratorStats stats;
  InvariantResiduals invariants;        ///< error-controlled integrators: the largest residuals
  std::string integrator;
  std::vector<std::string> notes;       ///< facts about the result a user must know (provenance)
  EventLog events;                      ///< yield onset, unloading, melt, shocks, segment ends
  long stepsUsed = 0;
  std::vector<std::string> sensitivityParams;  ///< = RunOptions::sensitivities when computed
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string_view name() const = 0;
  virtual RunResult run(const MGEOSModel& model, const PathSpec& path, const RunOptions& opt) const = 0;
};

/// One integrator the CLI offers: its name, a line for the help, whether it is error controlled.
struct IntegratorEntry {
  std::string_view name;
  std::string_view summary;
  bool errorControlled;
  bool forwardSensitivities;  ///< CVODES carries d(state)/d(parameter) with the state (run --sensitivity, fit)
  std::unique_ptr<Integrator> (*make)(std::string_view name);
};
/// The one list of integrators (incremental.cpp).
const std::vector<IntegratorEntry>& integratorTable();
/// Whether the integrator of that name computes forward sensitivities; `names` gets those that do
/// ("cvode-bdf or cvode-adams"), for messages.
bool hasForwardSensitivities(std::string_view name, std::string* names = nullptr);
/// The integrator of that name, or nullptr.
std::unique_ptr<Integrator> makeIntegrator(std::string_view name);
std::vector<std::string> integratorNames();

/// Output times of a path other than "every step" (sorted, within [0, duration]).
std::vector<double> outputTimes(const PathSpec& path);

/// Times closer than this fraction of the path duration are the same time.
inline constexpr double kTimeMerge = 1e-12;

/// The requested output times of a path, consumed in order as an integrator advances.
class OutputSchedule {
 public:
  explicit OutputSchedule(const PathSpec& path)
      : times_(outputTimes(path)), every_(path.output.mode == OutputControl::Mode::EveryStep),
        tol_(kTimeMerge * path.duration()) {}
  bool every() const { return every_; }
  const std::vector<double>& times() const { return times_; }
  std::size_t next() const { return next_; }
  /// Consume the times up to t (the same time within the merge tolerance); true if any was due.
  bool takeUpTo(double t) {
    bool hit = false;
    while (next_ < times_.size() && times_[next_] <= t + tol_) {
      hit = true;
      ++next_;
    }
    return hit;
  }
  /// Consume the times strictly before t (output already emitted, or inside a skipped interval).
  void skipBefore(double t) {
    while (next_ < times_.size() && times_[next_] < t - tol_) ++next_;
  }

 private:
  std::vector<double> times_;
  bool every_;
  double tol_;
  std::size_t next_ = 0;
};

/// "segment K (Keyword, line L)" for failure messages.
std::string segmentLabel(const PathSpec& path, std::size_t k);

/// Step counts of the incremental scheme per segment: N shared by duration, at least one each.
std::vector<long> stepsPerSegment(const PathSpec& path, long N);

}  // namespace mgd
