#include "mgd/integrate/sundials.hpp"

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_erkstep.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_dense.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "mgd/integrate/ode_system.hpp"
#include "mgd/integrate/path_driver.hpp"
#include "mgd/integrate/sensitivity.hpp"
#include "mgd/integrate/shock.hpp"

namespace mgd {

namespace {

constexpr long kMaxSolverSteps = 2000000;  ///< per segment: a hang becomes a clear failure
constexpr long kMaxEvents = 100000;        ///< per segment
constexpr double kLooseRtol = 1e-3;
constexpr double kMixedControlRtolFactor = 0.03; ///< see integrateSegment
constexpr double kTightestRtol = 1e-14;          ///< an internal tolerance is never tighter than this
/// Under stress control the sensitivities' error test is this much looser (RunOptions::sensitivityRtol).
/// It was set while the free-rate solve's noise (kControlRateBound in ode_system.cpp, then 1e-10) made the
/// test at 1e-8 chase it (copper_hugoniot with S1: 105300 steps at 1e-8, 45017 at 5e-8).  With that bound
/// at 1e-12: 32807 steps at 1e-8, 32486 at 5e-8 (S1, Ajc: 33604, 32719); pmma_uniaxial_stress_1e3 with S1
/// 832 and 477 (257 without), its dsxx/dS1 the same either way (tools/sensitivity_check.py).
constexpr double kMixedControlSensitivityRtolFactor = 5.0;
/// Without the sensitivities in the error test (RunOptions::sensitivityErrorControl false: the fit's steering
/// Jacobians) their blocks enter the augmented system's norm (blockMaxNorm) with weights this much smaller: the
/// Newton iteration still converges them, to this many times their tolerance, and the error test and the step
/// sizes are the state's but where a sensitivity's error exceeds that.  CVODES's SensErrCon false left them out
/// of the error test and converged its staggered corrector at their own weights.
constexpr double kSteeringSensWeight = 0.1;
constexpr double kArkNonlinConvCoef = 1e-3;  ///< ARKODE implicit stages: see setArkodeOptions
constexpr int kArkMaxNonlinIters = 6;        ///< ARKODE implicit stages: see setArkodeOptions        ///< at and above it a solver failure is blamed on the tolerance
/// Shock rises are integrated this much tighter than the path (the jump iterates on their end state).
/// 1e-1 is as accurate as 1e-2 on copper_hugoniot (cvode-bdf error 6.8e-9 vs 8.8e-9 at rtol 1e-10) and
/// 3.7x faster for arkode-dirk there.
constexpr double kRiseTolFactor = 1e-1;
/// CVODE BDF re-evaluates its (difference-quotient) Newton Jacobian at least every this many steps when
/// no stress is controlled (CVODE's default, 51, under stress control).  The stiff part of viscoplastic
/// flow, d(alphaDot)/d(seq) = alphaDot / (C sigma_static) for Johnson-Cook, changes by orders of
/// magnitude within a few steps after yield onset; with a Jacobian that old the Newton iterate's error
/// entered the error estimate of the deviator (its weighted estimate scattered 0.01 - 1.5 from step
/// to step at a constant step size) and held the steps down.  Copper 1e3 /s at rtol 1e-6: 191 steps
/// instead of 227, 1e-8: 330 instead of 395 (1e5 /s: 194 and 306 instead of 230 and 392), about 10 %
/// less time.  Under stress control each right-hand side is a Newton solve of its own (freeRates), the
/// Jacobian's n evaluations cost several times as much, and the Hugoniot took 30 % longer with it.
constexpr long kJacobianAge = 10;
/// cvode-bdf holds the internal energy U to this fraction of rtol (its relative tolerance; the absolute
/// one is the other components'). U' = (J/rho0)(s:D - p tr D) + q' (SPEC §3.3) is an integral: nothing
/// damps its error, so its global error is the sum of its local errors over the steps, while those of the
/// deviator and alpha decay in the plastic flow; and p(J, U) carries it into every stress.  Once the
/// deviator is steady the steps grow until U's own error test limits them (copper at 1e3 /s, rtol 1e-5,
/// U's relative tolerance 1e-6: the last 6 steps of 4.4 us each add about 1e-6 of U apiece).  At the
/// path's rtol U was the largest error on copper 1e3 and 1e5 /s at 16 of 20 tolerances (each) from 1e-6
/// to 3.2e-5, the largest error 0.10 rtol at the median and up to 1.9 rtol; with U 100x tighter that is
/// 0.04-0.06 rtol at the median and at most 0.14 rtol, for 7-8 % more steps (README, "The internal
/// energy's tolerance").  The
/// dissipation phi and the heat q are integrals too, but no rate reads them.
constexpr double kEnergyRtolFactor = 1e-2;
/// cvode-bdf's highest order at loose tolerances (its rtol >= kLowOrderRtol); CVODE's own limit, 5, at tighter
/// ones.  At a loose tolerance order 5's steps are not the longer ones: on the six bench scenes at rtol 1e-3,
/// 3e-4, 1e-4, 3e-5 and 1e-5, order 4 took fewer steps in 13 of the 17 cells where the two differ (copper
/// 1e3 /s at 1e-4: 106 instead of 137, 1e5 /s at 1e-3: 80 instead of 149) and at most 1 % more in the other 4,
/// and it was more accurate (the bench's error, copper 1e3 /s at 1e-4: 8.3e-7 instead of 9.2e-6; 1e5 /s at
/// 1e-3: 2.6e-5 instead of 9.2e-4).  At order 5 the deviator's weighted error estimate scattered 0.05 - 1.4
/// from step to step at a constant step (copper 1e5 /s in viscoplastic flow), and its error-test failures held
/// the steps down.  At 3e-6 order 5 takes fewer steps on 4 of the scenes (more on copper 1e3 /s), from 1e-6 down
/// on all six (1e-10: 667 instead of 1079 on copper 1e3 /s), so the cap ends between 1e-5 and 3e-6.
constexpr double kLowOrderRtol = 5e-6;
constexpr int kLooseMaxOrder = 4;
/// CVODE's error weights of the state block (the deviator, or Be_bar - I) follow each component's running
/// magnitude, and its absolute floor shrinks for a component far smaller than the block's largest (errorWeights):
///   tol_i = rtol peak_i + max(min(atol scale, max(atol P, kBlockFloorShare rtol peak_i)),
///                             kBlockFloorMin atol scale, kBlockRoundoff P),
/// peak_i = the largest |z_i| since the segment's start or the last restart (OdeSolver::reinit), P = max_i peak_i,
/// scale = K0/100 (OdeSystem::scales).
/// The error the issue and the fuzz measure is per column (max|x - ref| / max|ref|), and the normal stresses of
/// simple shear are 1e-2 .. 1e-4 of the shear stress: with the floor atol K0/100 alone they were held to it,
/// above rtol |s_xx| for a weak material (physics-fuzz 019: 0.16 Pa against rtol |s_xx| = 2.7e-3 Pa, 1.04x the
/// limit; 020: 123x).  peak_i keeps a component through zero (a reversal) at rtol of its size.  The floor stays
/// atol K0/100 where that is below a tenth of the component's own rtol part (every component of copper in
/// uniaxial strain: a floor of atol P there instead moved the step sequence and U's error at rtol 1e-4 from
/// 5.9e-7 to 5.1e-6 on copper 1e3 /s); else it falls to atol P, not below kBlockFloorMin of atol K0/100 (a
/// block at rest or melted: with 1e-6 there seed copper melted and cooled while compressed stayed melted, seq 0
/// for 205 MPa of flow stress, at the default rtol; with 1e-3 it passes verify as on main) nor below the largest
/// component's round-off, kBlockRoundoff P (physics fuzz --seed 1 --case 42's reference, cvode-bdf rtol 1e-12,
/// atol 1e-15: its first segment, shear under rotation, 262 steps with the plain weights, 517 without the bound,
/// 305 with it; the whole path's error against cvode-adams at 1e-13: 6.6e-10 with the plain weights, 1.7e-9 with
/// these).  Not under stress control: there the stresses are held by the control and carry the free F
/// components' error times K0 (hence kMixedControlRtolFactor), and the deviator of a stress-free state is
/// round-off, which a floor relative to it chases (physics fuzz --seed 6 --case 49, a stress-free hold at a
/// prescribed T, reference cvode-bdf rtol 1e-12: 318 steps with the plain weights, more than 2e6 with these;
/// --seed 1 --case 42, segment 2: 30781 steps and an error of 6.6e-10 against cvode-adams at 1e-13 with the
/// plain weights, 82368 and 1.6e-8 with these).
constexpr double kBlockFloorMin = 1e-3;
constexpr double kBlockRoundoff = 1e-13;
constexpr double kBlockFloorShare = 0.1;

// ------------------------------------------------------------------ the integrated problem
/// Forward sensitivities integrated with the state as one system (issue 13): CVODE's vector is
///   [z, s_1, ..., s_Ns],   z' = f(t, z),   s_k' = f_y s_k + f_p_k,
/// 1 + Ns blocks of the n active components, so each of CVODE's vector operations (the Nordsieck updates, the
/// corrector, the error norms) runs once over the long vector, not once per parameter as in CVODES's
/// sensitivity module (its staggered corrector: a predictor, Newton iteration, linear solve and error norms per
/// parameter on the 12-component state, about 0.7 runs per parameter besides the right-hand side, and one more
/// f per step at the corrected state).  Copper 1e3 /s with Ajc, S1, Temperature: 3.10 runs instead of 3.94
/// (README "Sensitivities", Cost).  The Newton matrix is blockdiag(I - gamma f_y, ...) (augmentedJacobian,
/// BlockDiagonalSolver), the norm the largest block's (blockMaxNorm), the weights per block (augmentedWeights).
struct Augmented {
  int n = 0;                  ///< the state block's length (the active components)
  double rtolS = 0.0;         ///< the sensitivity blocks' relative tolerance
  std::vector<double> atolS;  ///< their absolute tolerances, block after block (n Ns)
  /// The sensitivity blocks' weights' factor: 1 with the sensitivities in the error test, kSteeringSensWeight
  /// without (the fit's steering runs).
  double weight = 1.0;
  void* mem = nullptr;                 ///< CVODE's memory (the Jacobian reads h and the error weights)
  std::vector<double> zMoved, fMoved;  ///< the Jacobian's work vectors
};

/// The system restricted to its active components: the integrator's vector z holds those, the
/// others keep the values they had when the segment started (PhysicsPlan skips).
struct Problem {
  OdeSystem& sys;
  std::vector<int> active;
  mutable std::vector<double> y, yd;
  Problem(OdeSystem& s, const std::vector<double>& y0) : sys(s), active(s.activeComponents(y0.data())), y(y0), yd(y0.size(), 0.0) {}
  int n() const { return static_cast<int>(active.size()); }
  /// The error weights' relative and absolute tolerances per integrated component (errorWeights).
  std::vector<double> rtolOf, atolOf;
  /// The state block's running magnitudes (errorWeights): each active component's largest |z_i| since the
  /// segment's start or the last restart (empty: the block's weights are the plain ones), and the block's
  /// natural scale.
  std::vector<double> peakOf;
  std::vector<bool> inBlock;
  double blockScale = 0.0;
  void expand(const double* z) const {
    for (std::size_t i = 0; i < active.size(); ++i) y[static_cast<std::size_t>(active[i])] = z[i];
  }
  void compress(const std::vector<double>& full, double* z) const {
    for (std::size_t i = 0; i < active.size(); ++i) z[i] = full[static_cast<std::size_t>(active[i])];
  }
  int rhs(double t, const double* z, double* zd) const {
    expand(z);
    const int r = sys.rhs(t, y.data(), yd.data());
    compress(yd, zd);
    return r;
  }

  // Forward sensitivities (CVODE only; null: none), integrated with the state as one system (Augmented).
  SegmentSensitivity* sens = nullptr;
  Augmented* aug = nullptr;
  /// The full sensitivities into `full` from the integrator's (active) ones, block after block of n() in zs,
  /// the held components from sens.  `full` keeps its storage from call to call (no allocation once sized).
  void expandSens(const double* zs, std::vector<std::vector<double>>& full) const {
    const auto& held = sens->s();
    full.resize(held.size());
    for (std::size_t k = 0; k < held.size(); ++k) {
      if (&full != &held) full[k].assign(held[k].begin(), held[k].end());
      const double* zk = zs + k * active.size();
      for (std::size_t i = 0; i < active.size(); ++i) full[k][static_cast<std::size_t>(active[i])] = zk[i];
    }
  }
  /// s_k' = f_y s_k + f_p_k (SegmentSensitivity::rhs) for the integrator's sensitivities zs (block after block
  /// of n()) at (t, z), zd = f(t, z), into zsd (it runs with every right-hand side: its work vectors are kept
  /// from call to call).
  int sensRhs(double t, const double* z, const double* zd, const double* zs, double* zsd) const {
    expand(z);
    if (fFull_.size() != y.size()) fFull_.assign(y.size(), 0.0);  // the held components' stay 0 (not integrated)
    for (std::size_t i = 0; i < active.size(); ++i) fFull_[static_cast<std::size_t>(active[i])] = zd[i];
    expandSens(zs, sFull_);
    sdFull_.resize(sFull_.size());
    sIn_.clear();
    sOut_.clear();
    for (std::size_t k = 0; k < sFull_.size(); ++k) {
      sdFull_[k].resize(y.size());  // SegmentSensitivity::rhs writes every component
      sIn_.push_back(sFull_[k].data());
      sOut_.push_back(sdFull_[k].data());
    }
    const int r = sens->rhs(t, y.data(), fFull_.data(), sIn_, sOut_);
    for (std::size_t k = 0; k < sdFull_.size(); ++k) compress(sdFull_[k], zsd + k * active.size());
    return r;
  }

 private:
  mutable std::vector<std::vector<double>> sFull_, sdFull_;
  mutable std::vector<double> fFull_;
  mutable std::vector<const double*> sIn_;
  mutable std::vector<double*> sOut_;
};

int rhsFull(realtype t, N_Vector y, N_Vector yd, void* ud) {
  return static_cast<Problem*>(ud)->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(yd));
}
/// The augmented system's right-hand side: the state's f on block 0, then the sensitivities' (their
/// central differences of the model, SegmentSensitivity::rhs) at the same state on blocks 1 .. Ns.
int rhsAugmented(realtype t, N_Vector y, N_Vector yd, void* ud) {
  const auto* pb = static_cast<Problem*>(ud);
  const double* z = N_VGetArrayPointer(y);
  double* zd = N_VGetArrayPointer(yd);
  if (const int r = pb->rhs(t, z, zd)) return r;
  return pb->sensRhs(t, z, zd, z + pb->n(), zd + pb->n());
}
/// CVODE's error weights with a relative tolerance per component: 1 / (rtol_i |z_i| + atol_i); where the
/// state block follows its running magnitudes (peakOf), its components' are those of kBlockFloorMin's comment.
/// The state's n components of z into ew; -1 for a weight that is not positive (as CVODE's own tolerances).
int stateWeights(Problem& pb, const double* z, double* ew) {
  double largest = 0.0;
  for (std::size_t i = 0; i < pb.peakOf.size(); ++i) {
    if (!pb.inBlock[i]) continue;
    pb.peakOf[i] = std::max(pb.peakOf[i], std::abs(z[i]));
    largest = std::max(largest, pb.peakOf[i]);
  }
  for (std::size_t i = 0; i < pb.rtolOf.size(); ++i) {
    double tol = pb.rtolOf[i] * std::abs(z[i]) + pb.atolOf[i];
    if (!pb.peakOf.empty() && pb.inBlock[i]) {
      const double own = pb.rtolOf[i] * pb.peakOf[i];
      const double shrunk = std::max(pb.atolOf[i] / pb.blockScale * largest, kBlockFloorShare * own);
      tol = own + std::max({std::min(pb.atolOf[i], shrunk), kBlockFloorMin * pb.atolOf[i], kBlockRoundoff * largest});
    }
    if (!(tol > 0.0)) return -1;
    ew[i] = 1.0 / tol;
  }
  return 0;
}
int errorWeights(N_Vector y, N_Vector w, void* ud) {
  return stateWeights(*static_cast<Problem*>(ud), N_VGetArrayPointer(y), N_VGetArrayPointer(w));
}
/// The augmented system's weights: the state block's (stateWeights), then each sensitivity block's
/// 1 / (rtolS |s_k,i| + atolS_k,i) times Augmented::weight (CVODES's own sensitivity weights at weight 1).
int augmentedWeights(N_Vector y, N_Vector w, void* ud) {
  auto* pb = static_cast<Problem*>(ud);
  const Augmented& a = *pb->aug;
  const double* z = N_VGetArrayPointer(y);
  double* ew = N_VGetArrayPointer(w);
  if (stateWeights(*pb, z, ew) != 0) return -1;
  const std::size_t n = static_cast<std::size_t>(a.n);
  for (std::size_t j = 0; j < a.atolS.size(); ++j) {
    const double tol = a.rtolS * std::abs(z[n + j]) + a.atolS[j];
    if (!(tol > 0.0)) return -1;
    ew[n + j] = a.weight / tol;
  }
  return 0;
}
/// The weighted RMS norm of the augmented system's vectors (its ops' nvwrmsnorm: the error test, the Newton
/// iteration's convergence test, the order and step selection): the largest of its blocks' own weighted RMS
/// norms, as CVODES's error test of the state with its sensitivities (max over the state's norm and each
/// sensitivity's).  The layout is the one of the CVODE call running on this thread (AugmentedScope).
thread_local const Augmented* tlAugmented = nullptr;
realtype blockMaxNorm(N_Vector x, N_Vector w) {
  const double* xd = N_VGetArrayPointer(x);
  const double* wd = N_VGetArrayPointer(w);
  const sunindextype length = N_VGetLength(x);
  const sunindextype n = tlAugmented ? tlAugmented->n : length;
  double largest = 0.0;
  for (sunindextype b0 = 0; b0 < length; b0 += n) {
    double sum = 0.0;
    for (sunindextype i = b0; i < b0 + n; ++i) sum += (xd[i] * wd[i]) * (xd[i] * wd[i]);
    largest = std::max(largest, sum);
  }
  return std::sqrt(largest / static_cast<double>(n));
}
struct AugmentedScope {
  const Augmented* outer;
  explicit AugmentedScope(const Augmented* a) : outer(tlAugmented) { tlAugmented = a; }
  ~AugmentedScope() { tlAugmented = outer; }
  AugmentedScope(const AugmentedScope&) = delete;
  AugmentedScope& operator=(const AugmentedScope&) = delete;
};
/// The Newton matrix's J of the augmented system: its state block's f_y only (the sensitivity blocks' diagonal
/// blocks are the same f_y; their coupling d(f_y s)/dy is dropped, a modified Newton iteration, the system being
/// lower block-triangular with the s equations linear in s), into the n x n matrix the block-diagonal solver
/// (BlockDiagonalSolver) factors.  By forward differences of the state's f column by column, as CVODE's own dense
/// difference-quotient Jacobian (cvLsDenseDQJac: increment max(sqrt(eps) |z_j|, 1000 |h| eps n ||f|| / w_j)).
int augmentedJacobian(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* ud, N_Vector tmp1, N_Vector, N_Vector) {
  const auto* pb = static_cast<Problem*>(ud);
  Augmented& a = *pb->aug;
  const std::size_t n = static_cast<std::size_t>(a.n);
  CVodeGetErrWeights(a.mem, tmp1);
  double h = 0.0;
  CVodeGetCurrentStep(a.mem, &h);
  const double* w = N_VGetArrayPointer(tmp1);
  const double* f = N_VGetArrayPointer(fy);
  a.zMoved.assign(N_VGetArrayPointer(y), N_VGetArrayPointer(y) + n);
  a.fMoved.resize(n);
  double fnorm = 0.0;
  for (std::size_t i = 0; i < n; ++i) fnorm += (f[i] * w[i]) * (f[i] * w[i]);
  fnorm = std::sqrt(fnorm / static_cast<double>(n));
  const double eps = std::numeric_limits<double>::epsilon();
  const double minInc = fnorm != 0.0 ? 1000.0 * std::abs(h) * eps * static_cast<double>(n) * fnorm : 1.0;
  for (std::size_t j = 0; j < n; ++j) {
    const double zj = a.zMoved[j];
    const double inc = std::max(std::sqrt(eps) * std::abs(zj), minInc / w[j]);
    a.zMoved[j] = zj + inc;
    if (const int r = pb->rhs(t, a.zMoved.data(), a.fMoved.data())) return r;
    a.zMoved[j] = zj;
    double* column = SUNDenseMatrix_Column(J, static_cast<sunindextype>(j));
    for (std::size_t i = 0; i < n; ++i) column[i] = (a.fMoved[i] - f[i]) / inc;
  }
  return 0;
}

/// The linear solver of the augmented system's Newton matrix blockdiag(I - gamma J, ..., I - gamma J): J's
/// n x n block LU-factored once (SUNDIALS's dense GETRF, partial pivoting, as SUNLinSol_Dense for the state
/// alone), each block back-solved with the factors here: P b, then L (unit lower) and U by substitution.
/// SUNDIALS's own back-solve (GETRS) is unoptimised code in the installed build (with one parameter 3.1 M of
/// copper 1e3 /s's 32.5 M instructions, callgrind; Eigen's dynamic-size solve the same).
struct BlockDiagonalSolver {
  sunindextype n = 0;
  std::vector<sunindextype> pivots;
  sunindextype lastFlag = 0;  ///< GETRF's: 0, or the column of a zero pivot
  static BlockDiagonalSolver& of(SUNLinearSolver S) { return *static_cast<BlockDiagonalSolver*>(S->content); }
  static SUNLinearSolver_Type type(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
  static SUNLinearSolver_ID id(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
  static int initialize(SUNLinearSolver) { return SUNLS_SUCCESS; }
  static int setup(SUNLinearSolver S, SUNMatrix A) {
    BlockDiagonalSolver& me = of(S);
    me.lastFlag = SUNDlsMat_denseGETRF(SUNDenseMatrix_Cols(A), me.n, me.n, me.pivots.data());
    return me.lastFlag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;  // singular: CVODE retries with a smaller step
  }
  static int solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype) {
    const BlockDiagonalSolver& me = of(S);
    const sunindextype n = me.n;
    const double* const* lu = SUNDenseMatrix_Cols(A);  // column j: lu[j][0 .. n)
    if (x != b) N_VScale(1.0, b, x);
    double* xd = N_VGetArrayPointer(x);
    for (sunindextype b0 = 0; b0 < N_VGetLength(x); b0 += n) {
      double* v = xd + b0;
      for (sunindextype k = 0; k < n; ++k)  // the row interchanges of the factorisation, in its order
        if (me.pivots[k] != k) std::swap(v[k], v[me.pivots[k]]);
      for (sunindextype k = 0; k + 1 < n; ++k)  // L y = P b, L unit lower triangular
        for (sunindextype i = k + 1; i < n; ++i) v[i] -= lu[k][i] * v[k];
      for (sunindextype k = n - 1; k >= 0; --k) {  // U x = y
        v[k] /= lu[k][k];
        for (sunindextype i = 0; i < k; ++i) v[i] -= lu[k][i] * v[k];
      }
    }
    return SUNLS_SUCCESS;
  }
  static sunindextype lastFlagOf(SUNLinearSolver S) { return of(S).lastFlag; }
};
int rootFn(realtype t, N_Vector y, realtype* g, void* ud) {
  auto* pb = static_cast<Problem*>(ud);
  pb->expand(N_VGetArrayPointer(y));
  pb->sys.roots(t, pb->y.data(), g);
  return 0;
}
// Silence SUNDIALS' own stderr messages: failures are reported by mgdriver with context.
void quietCvode(int, const char*, const char*, char*, void*) {}
void quietArkode(int, const char*, const char*, char*, void*) {}

/// A segment's forward sensitivities and their error test (OdeSolver's constructor).
struct SensitivitySetup {
  SegmentSensitivity* sens;
  std::vector<double> pbar;  ///< the parameters' scales (their absolute tolerances' divisors)
  double rtolFloor;          ///< their relative tolerance is at least this
  bool errorControl;         ///< in the error test (false: the fit's steering runs)
};

/// One SUNDIALS solver instance for one segment (the system's size is fixed within it).
class OdeSolver {
 public:
  /// With sens (CVODE only) the forward sensitivities are integrated with the state (Augmented): their error
  /// test at relative tolerance max(rtol, sens->rtolFloor) (the difference quotient of their right-hand side
  /// carries rounding noise, amplified by the stiff surface relaxation: a tighter test would chase it), their
  /// absolute tolerances the state's divided by the parameter's scale; at a tenth of their weights
  /// (kSteeringSensWeight) when not sens->errorControl.
  OdeSolver(OdeMethod method, Problem& pb, double t0, double rtol, double atol, const SensitivitySetup* sens = nullptr)
      : method_(method), sys_(pb.sys), pb_(pb), n_(pb.n()), rtol_(rtol) {
    if (sens && !isCvode()) throw std::logic_error("forward sensitivities need a CVODE integrator");
    SUNContext_Create(nullptr, &ctx_);
    const int blocks = sens ? 1 + static_cast<int>(sens->sens->count()) : 1;
    y_ = N_VNew_Serial(n_ * blocks, ctx_);
    // Fused vector kernels (one pass over the vector for a linear combination of many): CVODE's
    // Nordsieck updates and its interpolant (CVodeGetDky, every row) combine q + 1 vectors, by default
    // one N_VLinearSum call each.  The solver's vectors are cloned from y_ and inherit the setting.
    N_VEnableFusedOps_Serial(y_, SUNTRUE);
    if (sens) y_->ops->nvwrmsnorm = blockMaxNorm;  // inherited by the clones too
    abstol_ = N_VNew_Serial(n_, ctx_);
    pb.compress(pb.y, N_VGetArrayPointer(y_));
    const auto sc = pb.sys.scales();
    for (int i = 0; i < n_; ++i)
      N_VGetArrayPointer(abstol_)[i] = atol * sc[static_cast<std::size_t>(pb.active[static_cast<std::size_t>(i)])];
    if (sens) {
      pb.sens = sens->sens;
      aug_.n = n_;
      aug_.weight = sens->errorControl ? 1.0 : kSteeringSensWeight;
      aug_.rtolS = std::max(rtol, sens->rtolFloor);
      for (std::size_t k = 0; k < sens->sens->count(); ++k)
        for (int i = 0; i < n_; ++i)
          aug_.atolS.push_back(N_VGetArrayPointer(abstol_)[i] * aug_.rtolS / (rtol * sens->pbar[k]));
      pb.aug = &aug_;
      loadSens();
    }
    const bool implicit = method != OdeMethod::ArkodeErk;
    if (implicit) {
      A_ = SUNDenseMatrix(n_, n_, ctx_);
      if (sens) {
        blockSolver_.n = n_;
        blockSolver_.pivots.assign(static_cast<std::size_t>(n_), 0);
        LS_ = SUNLinSolNewEmpty(ctx_);
        LS_->content = &blockSolver_;
        LS_->ops->gettype = BlockDiagonalSolver::type;
        LS_->ops->getid = BlockDiagonalSolver::id;
        LS_->ops->initialize = BlockDiagonalSolver::initialize;
        LS_->ops->setup = BlockDiagonalSolver::setup;
        LS_->ops->solve = BlockDiagonalSolver::solve;
        LS_->ops->lastflag = BlockDiagonalSolver::lastFlagOf;
      } else {
        LS_ = SUNLinSol_Dense(y_, A_, ctx_);
      }
    }
    switch (method) {
      case OdeMethod::CvodeBdf:
      case OdeMethod::CvodeAdams:
        mem_ = CVodeCreate(method == OdeMethod::CvodeBdf ? CV_BDF : CV_ADAMS, ctx_);
        CVodeSetErrHandlerFn(mem_, quietCvode, nullptr);
        CVodeInit(mem_, sens ? rhsAugmented : rhsFull, t0, y_);
        if (!sens) CVodeSVtolerances(mem_, rtol, abstol_);  // else setComponentTolerances: augmentedWeights
        CVodeSetUserData(mem_, &pb_);
        CVodeSetLinearSolver(mem_, LS_, A_);
        if (sens) {
          aug_.mem = mem_;
          CVodeSetJacFn(mem_, augmentedJacobian);
        }
        CVodeSetMaxNumSteps(mem_, kMaxSolverSteps);
        if (method == OdeMethod::CvodeAdams) CVodeSetMaxOrd(mem_, 12);
        if (method == OdeMethod::CvodeBdf && rtol >= kLowOrderRtol) CVodeSetMaxOrd(mem_, kLooseMaxOrder);
        if (method == OdeMethod::CvodeBdf && !pb.sys.mixedControl()) CVodeSetJacEvalFrequency(mem_, kJacobianAge);
        break;
      case OdeMethod::ArkodeErk:
        mem_ = ERKStepCreate(rhsFull, t0, y_, ctx_);
        ERKStepSetErrHandlerFn(mem_, quietArkode, nullptr);
        ERKStepSetTableNum(mem_, ARKODE_DORMAND_PRINCE_7_4_5);
        ERKStepSVtolerances(mem_, rtol, abstol_);
        ERKStepSetUserData(mem_, &pb_);
        ERKStepSetMaxNumSteps(mem_, kMaxSolverSteps);
        break;
      case OdeMethod::ArkodeDirk:
        mem_ = ARKStepCreate(nullptr, rhsFull, t0, y_, ctx_);
        ARKStepSetErrHandlerFn(mem_, quietArkode, nullptr);
        ARKStepSVtolerances(mem_, rtol, abstol_);
        ARKStepSetUserData(mem_, &pb_);
        ARKStepSetLinearSolver(mem_, LS_, A_);
        ARKStepSetMaxNumSteps(mem_, kMaxSolverSteps);
        ARKStepSetTableNum(mem_, ARKODE_ARK548L2SA_DIRK_8_4_5, ARKODE_ERK_NONE);
        setArkodeOptions();
        break;
    }
    setComponentTolerances(pb, t0, rtol, atol);
    setRoots();
  }
  ~OdeSolver() {
    if (mem_) {
      if (isCvode()) CVodeFree(&mem_);
      else if (method_ == OdeMethod::ArkodeErk) ERKStepFree(&mem_);
      else ARKStepFree(&mem_);
    }
    if (LS_ && LS_->content == &blockSolver_) LS_->content = nullptr;  // a member, not SUNDIALS's to free
    if (LS_) SUNLinSolFree(LS_);
    if (A_) SUNMatDestroy(A_);
    if (dky_) N_VDestroy(dky_);
    N_VDestroy(abstol_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }
  OdeSolver(const OdeSolver&) = delete;
  OdeSolver& operator=(const OdeSolver&) = delete;

  /// The full state (all components) after the last evolve.
  double* y() {
    pb_.expand(N_VGetArrayPointer(y_));
    return pb_.y.data();
  }
  /// Copy a modified full state back into the integrator's vector.
  void store() { pb_.compress(pb_.y, N_VGetArrayPointer(y_)); }

  /// Whether rows inside a step come from the solver's own interpolant rather than from a step landing on
  /// them: CVODE's Nordsieck array is the method's own polynomial (CVodeGetDky), as accurate as the steps;
  /// ARKODE's Hermite dense output is far less accurate than its steps, so ARKODE lands on every row.
  bool interpolatesRows() const { return isCvode(); }
  /// The full state at t inside the last step (interpolatesRows() only), valid until the next call; y() is
  /// left as it was.
  const std::vector<double>& at(double t) {
    interpolate(t);
    row_ = pb_.y;  // the held components (into the same buffer: no allocation per row)
    const double* z = N_VGetArrayPointer(dky_);
    for (std::size_t i = 0; i < pb_.active.size(); ++i) row_[static_cast<std::size_t>(pb_.active[i])] = z[i];
    return row_;
  }

  /// The sensitivities the integrator restarts from (pb.sens->s()), before a reinit.
  void loadSens() {
    for (std::size_t k = 0; k < pb_.sens->count(); ++k)
      pb_.compress(pb_.sens->s()[k], N_VGetArrayPointer(y_) + static_cast<std::size_t>(n_) * (k + 1));
  }
  /// pb.sens->s() from the integrator's after the last step.
  void readSens() { pb_.expandSens(N_VGetArrayPointer(y_) + n_, pb_.sens->s()); }
  /// pb.sens->s() from the integrator's at t inside the last step (at its start after an invariant rejected
  /// it; at the last step's end, readSens's values, after a failed step).
  void readSensAt(double t) {
    if (!interpolate(t))
      throw std::logic_error("the sensitivities at t = " + std::to_string(t) + " are outside CVODE's last step");
    pb_.expandSens(N_VGetArrayPointer(dky_) + n_, pb_.sens->s());
  }
  /// The full sensitivities at t inside the last step (with at(t): the same interpolation), valid until the
  /// next call (one buffer: no allocation per row).
  const std::vector<std::vector<double>>& sensAt(double t) {
    interpolate(t);
    pb_.expandSens(N_VGetArrayPointer(dky_) + n_, sensRow_);
    return sensRow_;
  }

  void setStopTime(double t) {
    tStop_ = t;
    if (isCvode()) CVodeSetStopTime(mem_, t);
    else if (method_ == OdeMethod::ArkodeErk) ERKStepSetStopTime(mem_, t);
    else ARKStepSetStopTime(mem_, t);
  }

  /// Largest internal step (0: no limit).
  void setMaxStep(double h) {
    hmax_ = h;
    if (isCvode()) CVodeSetMaxStep(mem_, h);
    else if (method_ == OdeMethod::ArkodeErk) ERKStepSetMaxStep(mem_, h);
    else ARKStepSetMaxStep(mem_, h);
  }

  /// Restart at (t, y()) after an event changed the mode (and maybe y).
  void reinit(double t) {
    collect();
    dkyAt_.reset();
    // The running magnitudes start again from the restart state (errorWeights): a mode change may map the
    // state (entering Melted sets s = 0), and the magnitudes before it say nothing about the state after.
    std::fill(pb_.peakOf.begin(), pb_.peakOf.end(), 0.0);
    if (isCvode()) {
      CVodeReInit(mem_, t, y_);  // with the sensitivities loadSens() gave (Augmented)
    } else if (method_ == OdeMethod::ArkodeErk) ERKStepReInit(mem_, rhsFull, t, y_);
    else ARKStepReInit(mem_, nullptr, rhsFull, t, y_);
    // SUNDIALS 6.4: ERKStepReInit/ARKStepReInit clear the stop time (CVodeReInit keeps it): set it again,
    // or the step after an event runs past the segment end.
    if (tStop_) setStopTime(*tStop_);
    if (hmax_ > 0.0) setMaxStep(hmax_);
    setArkodeOptions();
    setRoots();
  }

  /// Advance toward tout (or one internal step); returns the SUNDIALS flag, t reached in t.
  int evolve(double tout, double& t, bool oneStep) {
    dkyAt_.reset();
    if (isCvode() && pb_.aug) {
      const AugmentedScope scope(pb_.aug);
      return CVode(mem_, tout, y_, &t, oneStep ? CV_ONE_STEP : CV_NORMAL);
    }
    if (isCvode()) return CVode(mem_, tout, y_, &t, oneStep ? CV_ONE_STEP : CV_NORMAL);
    if (method_ == OdeMethod::ArkodeErk) return ERKStepEvolve(mem_, tout, y_, &t, oneStep ? ARK_ONE_STEP : ARK_NORMAL);
    return ARKStepEvolve(mem_, tout, y_, &t, oneStep ? ARK_ONE_STEP : ARK_NORMAL);
  }
  static bool isRoot(int flag) { return flag == CV_ROOT_RETURN; }  // == ARK_ROOT_RETURN (2)
  static bool isFailure(int flag) { return flag < 0; }

  std::vector<int> rootsFound() {
    std::vector<int> info(sys_.events().size(), 0);
    if (info.empty()) return info;
    if (isCvode()) CVodeGetRootInfo(mem_, info.data());
    else if (method_ == OdeMethod::ArkodeErk) ERKStepGetRootInfo(mem_, info.data());
    else ARKStepGetRootInfo(mem_, info.data());
    return info;
  }

  std::string flagName(int flag) const {
    if (isCvode()) {
      char* s = CVodeGetReturnFlagName(flag);
      std::string r = s ? s : "?";
      free(s);
      return r;
    }
    char* s = ARKStepGetReturnFlagName(flag);
    std::string r = s ? s : "?";
    free(s);
    return r;
  }

  /// Steps taken since creation (across reinits): the per-segment budget.
  long stepsSoFar() const {
    long nst = 0;
    if (isCvode()) CVodeGetNumSteps(mem_, &nst);
    else if (method_ == OdeMethod::ArkodeErk) ERKStepGetNumSteps(mem_, &nst);
    else ARKStepGetNumSteps(mem_, &nst);
    return nst + pending_.steps;
  }

  /// Add this solver's counters (since creation or the last reinit) to stats.
  void collect(IntegratorStats* into = nullptr) {
    long nst = 0, nfe = 0, nfi = 0, nje = 0, netf = 0, ncf = 0;
    if (isCvode()) {
      CVodeGetNumSteps(mem_, &nst);
      CVodeGetNumRhsEvals(mem_, &nfe);
      CVodeGetNumJacEvals(mem_, &nje);
      CVodeGetNumErrTestFails(mem_, &netf);
      CVodeGetNumNonlinSolvConvFails(mem_, &ncf);
    } else if (method_ == OdeMethod::ArkodeErk) {
      ERKStepGetNumSteps(mem_, &nst);
      ERKStepGetNumRhsEvals(mem_, &nfe);
      ERKStepGetNumErrTestFails(mem_, &netf);
    } else {
      ARKStepGetNumSteps(mem_, &nst);
      ARKStepGetNumRhsEvals(mem_, &nfe, &nfi);
      ARKStepGetNumJacEvals(mem_, &nje);
      ARKStepGetNumErrTestFails(mem_, &netf);
      ARKStepGetNumNonlinSolvConvFails(mem_, &ncf);
    }
    pending_.steps += nst;
    pending_.rhsEvals += nfe + nfi;
    pending_.jacEvals += nje;
    pending_.errTestFails += netf;
    pending_.convFails += ncf;
    if (pb_.aug) pending_.sensRhsEvals += nfe;  // each of the augmented system's evaluates the sensitivities'
    if (into) {
      into->steps += pending_.steps;
      into->rhsEvals += pending_.rhsEvals;
      into->jacEvals += pending_.jacEvals;
      into->errTestFails += pending_.errTestFails;
      into->convFails += pending_.convFails;
      into->sensRhsEvals += pending_.sensRhsEvals;
      pending_ = {};
    }
  }

 private:
  bool isCvode() const { return method_ == OdeMethod::CvodeBdf || method_ == OdeMethod::CvodeAdams; }
  /// Per-component tolerances (errorWeights) where one rtol misjudges a component, else the uniform ones:
  /// * cvode-bdf and cvode-adams outside stress control: the state block's weights from its running
  ///   magnitudes (kBlockFloorMin; arkode-dirk and arkode-erk met 019 and 020 with the plain weights: at most
  ///   1.1e-7 against 1.2e-6);
  /// * cvode-bdf: U's relative tolerance kEnergyRtolFactor x rtol (not below kTightestRtol);
  /// * arkode-erk under stress control (and the other three where it is tighter than rtol |F| + atol): the free F
  ///   components to the strain that moves the controlled stresses by their own tolerance
  ///   (OdeSystem::controlledStrainTolerance), an absolute one.  The
  ///   controlled stresses follow their targets through a relaxation of time tau (freeRates: sigma_c' =
  ///   target' + (target - sigma_c) / tau); BDF and the DIRK damp that fast mode within a step, whatever
  ///   the free components' error.  The explicit Runge-Kutta method has a bounded stability region: it
  ///   steps at its stability limit, about 2 tau, where the mode is not damped, and the controlled
  ///   stresses carry the free components' error times the modulus, K0 (rtol |F| + atol) with |F| ~ 1
  ///   (physics-fuzz cases 017, 018: a controlled normal stress of 0.15 MPa after shear, K0 = 5.3e5 MPa).
  ///   cvode-adams (Adams-Moulton, bounded above order 2) has the same mode, but there the tolerance at
  ///   F's round-off made the state the next segment starts from worse (physics fuzz --seed 1 --case 42:
  ///   1.35e-8 -> 2.7e-8 at rtol 1.4e-10, limit 1.38e-8), and it is left as it was.
  void setComponentTolerances(Problem& pb, double t0, double rtol, double atol) {
    const double* a = N_VGetArrayPointer(abstol_);
    pb.rtolOf.assign(static_cast<std::size_t>(n_), rtol);
    pb.atolOf.assign(a, a + n_);
    bool perComponent = false;
    if (isCvode() && !sys_.mixedControl()) {
      pb.inBlock.assign(pb.active.size(), false);
      pb.peakOf.assign(pb.active.size(), 0.0);
      pb.blockScale = sys_.scales()[OdeSystem::kS];
      for (std::size_t i = 0; i < pb.active.size(); ++i)
        pb.inBlock[i] = pb.active[i] >= OdeSystem::kS && pb.active[i] < OdeSystem::kS + 6;
      perComponent = true;
    }
    // The free F components' absolute tolerance (the same for each), computed once: not below F's round-off
    // (F ~ 1), so a stress-free start with zero targets leaves atol's floor alone.
    std::optional<double> freeStrain;
    auto freeStrainTolerance = [&] {
      if (!freeStrain) freeStrain = std::max(sys_.controlledStrainTolerance(t0, pb.y.data(), rtol, atol), kTightestRtol);
      return *freeStrain;
    };
    for (std::size_t i = 0; i < pb.active.size(); ++i) {
      if (method_ == OdeMethod::CvodeBdf && pb.active[i] == OdeSystem::kU) {
        pb.rtolOf[i] = std::max(kEnergyRtolFactor * rtol, std::min(rtol, kTightestRtol));
        perComponent = true;
      } else if (method_ == OdeMethod::ArkodeErk && pb.active[i] >= OdeSystem::kFree) {
        pb.rtolOf[i] = 0.0;
        pb.atolOf[i] = freeStrainTolerance();
        perComponent = true;
      } else if (pb.active[i] >= OdeSystem::kFree) {
        // The implicit methods and cvode-adams: the same strain where it is tighter than the plain tolerance
        // (F ~ 1).  A stiff material with a low flow stress (K0 = 7.2e5 MPa, yield 61 MPa; physics-fuzz case
        // 027, uniaxial stress at rtol 3.1e-4) carried cvode-bdf's free F22 error times K0 into syy, 12 MPa
        // off its target 0; case 030 (seed 359: uniaxial stress at sxx = -35 GPa, then a heated hold where
        // syy and szz grow to a few MPa) had cvode-adams 418 rtol and arkode-dirk 676 rtol off in szz at
        // rtol 1e-6 and 1e-8 (now 0.07 and 0.46 rtol).
        const double plain = rtol * std::abs(pb.y[static_cast<std::size_t>(pb.active[i])]) + pb.atolOf[i];
        const double strain = freeStrainTolerance();
        if (strain < plain) {
          pb.rtolOf[i] = 0.0;
          pb.atolOf[i] = strain;
          perComponent = true;
        }
      }
    }
    if (pb.aug) {
      CVodeWFtolerances(mem_, augmentedWeights);  // the plain weights too (stateWeights without peakOf)
      return;
    }
    if (!perComponent) return;
    if (isCvode()) CVodeWFtolerances(mem_, errorWeights);
    else if (method_ == OdeMethod::ArkodeErk) ERKStepWFtolerances(mem_, errorWeights);
    else ARKStepWFtolerances(mem_, errorWeights);
  }
  /// No rescaling of the Newton correction by the gamma ratio when the matrix is reused: with an
  /// implicit part that vanishes (elastic IMEX stages) the rescaled first iterate was accepted as
  /// converged, 6 % off (found by tests/verification/test_sundials.cpp).
  void setArkodeOptions() {
    if (method_ == OdeMethod::ArkodeDirk) {
      ARKStepSetLinearSolutionScaling(mem_, SUNFALSE);
      // The Newton iteration stops at this fraction of the error-test norm (ARKODE's default 0.1): with
      // the linear-solution scaling off, 0.1 left Newton errors of ~1e3 rtol in the smooth isentrope and
      // the power-law hardening cases of the physics fuzz (tests/physics_fuzz/cases/002, 011); 1e-2 left
      // them in copper_hugoniot's 2000 m/s rise once it ran on its own clock (a melted rise's last step
      // accepted after one Newton iteration on ARKODE's rate estimate from earlier steps: T 8e-3 K off, 132
      // rtol at rtol 1e-8, 20 at 1e-7; the embedded estimate is made of the same stages and does not see
      // it).  At 1e-3 within 0.11 rtol at rtol 1e-6 ... 1e-9, for 0-11 % more right-hand sides.
      ARKStepSetNonlinConvCoef(mem_, kArkNonlinConvCoef);
      // That tighter test needs more than ARKODE's default 3 Newton iterations: with 3, arkode-dirk had a
      // convergence failure (and a Jacobian update) on 90 % of its steps in the shock rises of
      // copper_hugoniot (244788 of 272832 at rtol 1e-8; with 6: 14121 of 79381, 3.4x faster).
      ARKStepSetMaxNonlinIters(mem_, kArkMaxNonlinIters);
    }
  }
  void setRoots() {
    const int nr = static_cast<int>(sys_.events().size());
    std::vector<int> dir;
    for (const ModeEvent& e : sys_.events()) dir.push_back(e.direction);
    if (isCvode()) {
      CVodeRootInit(mem_, nr, rootFn);
      if (nr) CVodeSetRootDirection(mem_, dir.data());
    } else if (method_ == OdeMethod::ArkodeErk) {
      ERKStepRootInit(mem_, nr, rootFn);
      if (nr) ERKStepSetRootDirection(mem_, dir.data());
    } else {
      ARKStepRootInit(mem_, nr, rootFn);
      if (nr) ARKStepSetRootDirection(mem_, dir.data());
    }
  }

  /// dky_ = the integrator's vector (with the sensitivities) at t inside the last step, once per t and step;
  /// false when t is outside it.
  bool interpolate(double t) {
    if (dkyAt_ && *dkyAt_ == t) return true;
    if (!dky_) dky_ = N_VClone(y_);  // with y_'s fused kernels
    if (CVodeGetDky(mem_, t, 0, dky_) != CV_SUCCESS) return false;
    dkyAt_ = t;
    return true;
  }

  OdeMethod method_;
  OdeSystem& sys_;
  Problem& pb_;
  int n_;
  double rtol_;
  Augmented aug_;                    ///< with sensitivities (pb_.aug)
  BlockDiagonalSolver blockSolver_;  ///< with sensitivities: the Newton matrix's solver (LS_'s content)
  std::vector<std::vector<double>> sensRow_;  ///< sensAt's
  std::optional<double> dkyAt_;      ///< the time of dky_'s interpolation in the last step (interpolate)
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr, abstol_ = nullptr, dky_ = nullptr;
  std::vector<double> row_;  ///< at()'s full state
  SUNMatrix A_ = nullptr;
  SUNLinearSolver LS_ = nullptr;
  void* mem_ = nullptr;
  IntegratorStats pending_;
  std::optional<double> tStop_;
  double hmax_ = 0.0;
};

/// Integrate one segment's system (its plan and rotation on the segment's clock, SegmentClock) from `start`
/// to the plan's end; calls emit(state) at each time in `outAbs` (the path's clock) within the segment
/// (every internal step if `every`), and at the end returns the state.
/// The solver takes one internal step at a time, landing on each output time (a stop time); after
/// each accepted step the model's
/// invariants are checked (OdeSystem::checkStep) and a step that violates one is redone from the last
/// good state with a smaller maximum step, the mode re-selected there.

/// The option a too-loose run should tighten: --atol where it is the looser of the two (the default atol is
/// 1e-3 rtol; review 5: `--rtol 1e-10 --atol 1e-3` was told to tighten --rtol).
std::string looserTolerance(const RunOptions& opt) { return opt.effectiveAtol() > opt.rtol ? "--atol" : "--rtol"; }

/// A segment's own clock.  The integrators run each segment on a clock that reads 0 at its start (the plan
/// and the rotation shifted to it: SegmentPlan::startingAt, RigidRotation::from): on the path's clock a
/// short segment late in a path had steps near the spacing of the doubles there (a segment of 1e-8 s at
/// t = 1 s: steps of 1e-11 s carry a rounding of 2e-5 of themselves in t + h), and every integrator's error
/// grew with the segment's start time over its duration and with a tighter rtol (review 5, D1: a JC copper
/// ramp at 1e6 /s after a 1 s hold at rest 426 rtol off at the default rtol with cvode-bdf, 3.3e5 at 1e-12).
/// The segment's clock runs from 0 to its own duration exactly (endAbs - origin on the path's clock rounds:
/// a 1e-7 s ramp from t = 1 s ended 2e-9 of itself early or late, all four integrators 926 rtol off at rtol
/// 1e-12 on review 5's path).  The rows, events and messages are on the path's clock: origin + the segment's
/// time, a scheduled row at its scheduled time exactly, the segment's end at endAbs.
struct SegmentClock {
  double origin = 0.0;    ///< the segment's start on the path's clock, s
  double duration = 0.0;  ///< its duration (the segment's own), s
  double endAbs = 0.0;    ///< its end on the path's clock, s
};

/// Consecutive rejections of one step before the run fails, and the factor each cuts hmax by.
constexpr int kMaxRejections = 25;
constexpr double kRejectionCut = 0.25;
/// Accepted steps after a rejection before the step limit is lifted again.
constexpr int kStepsToRelax = 20;
/// Consecutive accepted steps that leave T unchanged to its last bit before the state is checked for a singular
/// point of the flow stress in T (OdeSystem::thermalSingularity; physics fuzz --seed 400 --case 111: cvode-bdf
/// at rtol 1e-12 took 2e6 steps of 1e-23 s at T = Tref, 70 s, before the step limit failed it).
constexpr long kHeldTemperatureSteps = 1000;

template <class Emit>
SegmentOutcome integrateSegment(OdeMethod method, OdeSystem& sys, const PointState& startAbs, const SegmentClock& clock,
                                const std::vector<double>& outAbs, bool every, double D, const RunOptions& opt,
                                IntegratorStats& stats, InvariantResiduals& inv, EventLog* log, std::size_t seg,
                                SegmentSensitivity* sens, Emit&& emit) {
  SegmentOutcome out;
  // The segment's clock (SegmentClock): sys's plan and rotation read 0 at the segment's start.
  const double tStart = 0.0, tEnd = clock.duration;
  PointState start = startAbs;
  start.t = tStart;
  // Rows within kTimeMerge of the path's duration of the segment's ends are the path driver's (its start and
  // end rows); the segment's own times merge at kTimeMerge of the shorter of the path and the segment, and the
  // rejected-step floor is relative to it (on the path's duration a 1e-7 s ramp late in a 1 s path ended
  // 1e-12 s short of its end, arkode-erk 3.4e6 rtol off at rtol 1e-12; the event jumps' time step likewise).
  const double mergeAbs = kTimeMerge * D;
  const double Dseg = std::min(D, tEnd - tStart);
  std::vector<double> outT, outTAbs;  // the scheduled rows inside the segment, on its clock and on the path's
  for (double ta : outAbs)
    if (ta > clock.origin + mergeAbs && ta < clock.endAbs - mergeAbs) {
      outT.push_back(ta - clock.origin);
      outTAbs.push_back(ta);
    }
  std::vector<double> y(static_cast<std::size_t>(sys.size()));
  sys.pack(start, tStart, y.data());
  sys.setTolerance(opt.rtol, opt.effectiveAtol());
  if (sys.selectMode(tStart, y.data())) ++stats.events;
  auto observe = [&](double t) {
    if (!log) return;
    log->observe(clock.origin + t, seg, isFlowing(sys.mode()), sys.mode() == PlasticMode::Melted);
  };
  observe(tStart);
  if (sens) sens->enter(sys, start, tStart);
  Problem pb(sys, y);
  // Under stress control the stresses carry the free F components' error amplified by K0/sigma (a
  // weak or nearly stress-free state: 100-500x rtol at every rtol, physics-fuzz cases 004 and 009, the
  // Hugoniot's releases): such segments are integrated 1/kMixedControlRtolFactor tighter (10x held them
  // while CVODE stopped at every row; 30x since it steps freely: case 009, 134 -> 28 rtol at 1e-6).
  const double tighten = sys.mixedControl() ? kMixedControlRtolFactor : 1.0;
  std::optional<SensitivitySetup> sensSetup;
  if (sens) {
    sens->setActive(pb.active);
    sensSetup = SensitivitySetup{
        sens, sens->scales(), opt.sensitivityRtol * (sys.mixedControl() ? kMixedControlSensitivityRtolFactor : 1.0),
        opt.sensitivityErrorControl};
  }
  OdeSolver solver(method, pb, tStart, std::max(opt.rtol * tighten, kTightestRtol), opt.effectiveAtol() * tighten,
                   sensSetup ? &*sensSetup : nullptr);
  // A row at (tt, yy) (tAbs on the path's clock), with the state's tangents for the sensitivities sFull
  // (sens only).
  auto emitAt = [&](double tt, double tAbs, const double* yy, const std::vector<std::vector<double>>& sFull) {
    PointState st = sys.unpack(yy, tt);
    std::optional<StateTangents> d;
    if (sens) d = sens->tangents(tt, yy, st, sFull);
    st.t = tAbs;
    emit(st, d);
  };
  solver.setStopTime(tEnd);
  std::size_t next = 0;
  const double merge = kTimeMerge * Dseg;
  while (next < outT.size() && outT[next] <= tStart + merge) ++next;
  double t = tStart;
  long events = 0;
  // The last state that passed every check: where a rejected step restarts.
  double tGood = tStart;
  std::vector<double> yGood(pb.y);
  PlasticMode modeGood = sys.mode();
  std::vector<std::vector<double>> sGood = sens ? sens->s() : std::vector<std::vector<double>>{};
  // The sensitivities are read from the integrator (sens->s()) only where they are used (a row at a step's
  // end, an event, a restart, the segment's end), not after every step: reading them expands each parameter's
  // block of the augmented vector into the full state's layout.  sGood holds tGood's when sGoodHeld; else a
  // redo reads them from the integrator's interpolant at tGood (the step it rejected starts there).
  bool sensRead = true, sGoodHeld = true;
  auto readSens = [&]() -> const std::vector<std::vector<double>>& {
    if (!sensRead) solver.readSens();
    sensRead = true;
    return sens->s();
  };
  int rejections = 0, sinceRejection = 0;
  long heldSteps = 0;  ///< consecutive accepted steps that left T unchanged to its last bit
  const std::vector<double> breaks = sys.breakpoints();
  std::size_t nextBreak = 0;
  double hLast = 1e-6 * (tEnd - tStart);  ///< the last accepted step (what a retry after a failure cuts)
  auto fail = [&](const std::string& why) {
    solver.collect(&stats);
    out.ok = false;
    std::ostringstream o;
    o << "t = " << clock.origin + t << " s: " << why << "; state: " << plasticModeName(sys.mode()) << ", T = " << solver.y()[OdeSystem::kT]
      << " K, alpha = " << sys.unpack(solver.y(), t).alpha << ", J = " << sys.unpack(solver.y(), t).J();
    out.message = o.str();
    return out;
  };
  while (t < tEnd - merge) {
    // ARKODE lands on the next output time (a stop time): each of its rows is an accepted, checked step,
    // never an interpolant (its Hermite dense output is far less accurate than its steps). CVODE steps
    // freely and its rows inside a step come from its own interpolating polynomial, so the steps, and the
    // rows at common times, do not depend on the Output schedule (issue F of #8).
    const bool landOnRows = !every && !solver.interpolatesRows();
    double tStopNow = (landOnRows && next < outT.size() && outT[next] < tEnd - merge) ? outT[next] : tEnd;
    while (nextBreak < breaks.size() && breaks[nextBreak] <= t + merge) ++nextBreak;
    if (nextBreak < breaks.size()) tStopNow = std::min(tStopNow, breaks[nextBreak]);
    solver.setStopTime(tStopNow);
    double tr = t;
    const int flag = solver.evolve(tEnd, tr, true);
    // Redo from the last good state, the mode re-selected there, with at most hmax per step.
    auto redo = [&](double hmax) {
      pb.y = yGood;
      sys.restoreMode(modeGood);
      if (sens) {
        if (sGoodHeld) sens->s() = sGood;
        else solver.readSensAt(tGood);
        sensRead = sGoodHeld = true;
        sens->follow(modeGood);
      }
      if (sys.selectMode(tGood, pb.y.data())) {
        ++stats.events;
        if (sens) sens->jump(sys, modeGood, -1, tGood, yGood, pb.y, Dseg);
      }
      yGood = pb.y;  // in the representation of the mode selected now
      modeGood = sys.mode();
      if (sens) sGood = sens->s();
      solver.store();
      if (sens) solver.loadSens();
      solver.reinit(tGood);
      solver.setMaxStep(hmax);
      sinceRejection = 0;
      t = tGood;
    };
    if (OdeSolver::isFailure(flag)) {
      // A solver failure (an unrecoverable right-hand side, no Newton convergence, repeated error-test
      // failures) is retried like an invariant violation: from the last good state with smaller steps.
      if (++rejections <= kMaxRejections && hLast > 0.0 && kRejectionCut * hLast > 1e-14 * Dseg) {
        ++inv.rejected;
        hLast *= kRejectionCut;
        redo(hLast);
        continue;
      }
      t = tr;
      return fail("the integrator failed (" + solver.flagName(flag) + ")" +
                  (std::max(opt.rtol, opt.effectiveAtol()) >= kLooseRtol
                       ? ": the tolerance is too loose for this path; tighten " + looserTolerance(opt)
                       : std::string()));
    }
    if (solver.stepsSoFar() > kMaxSolverSteps) {
      t = tr;
      return fail("more than " + std::to_string(kMaxSolverSteps) + " integrator steps in one segment (the problem "
                  "is too stiff or chattering for this integrator and tolerance)");
    }
    // The model's invariants over the step (tGood, tr].
    InvariantResiduals stepRes;
    const auto bad = sys.checkStep(tGood, yGood.data(), tr, solver.y(), stepRes);
    if (bad) {
      ++inv.rejected;
      if (++rejections > kMaxRejections || tr - tGood < 1e-14 * Dseg) {
        t = tr;
        if (const auto why = sys.softeningInstability(tGood, yGood.data())) return fail(*why);
        std::ostringstream o;
        o << "invariant '" << bad->name << "' violated by " << bad->amount << " (limit " << bad->limit
          << ") and not repaired by smaller steps: the tolerance is too loose for this path (rtol " << opt.rtol
          << ", atol " << opt.effectiveAtol() << "); tighten " << looserTolerance(opt);
        return fail(o.str());
      }
      hLast = kRejectionCut * (tr - tGood);
      redo(hLast);
      continue;
    }
    inv.merge(stepRes);
    rejections = 0;
    // A temperature held to its last bit, each step too short to move it by a rounding: at a singular point of
    // the flow stress no longer step passes the error test (OdeSystem::thermalSingularity).
    if (tr > tGood && solver.y()[OdeSystem::kT] == yGood[OdeSystem::kT]) {
      if (++heldSteps % kHeldTemperatureSteps == 0)
        if (const auto why = sys.thermalSingularity(tr, solver.y(), tr - tGood, opt.rtol * tighten)) {
          t = tr;
          return fail(*why);
        }
    } else {
      heldSteps = 0;
    }
    sensRead = false;
    if (++sinceRejection == kStepsToRelax) solver.setMaxStep(0.0);
    // The rows at requested times within the step (tGood, tr]: the step's end where it landed on one,
    // else the solver's interpolant (CVODE only; ARKODE lands on every row).
    if (!every) {
      while (next < outT.size() && outT[next] < tEnd - merge && outT[next] <= tr + merge) {
        if (std::abs(outT[next] - tr) <= merge) {
          emitAt(tr, outTAbs[next], solver.y(), sens ? readSens() : sGood);
        } else if (solver.interpolatesRows()) {
          const std::vector<double>& yRow = solver.at(outT[next]);
          emitAt(outT[next], outTAbs[next], yRow.data(), sens ? solver.sensAt(outT[next]) : sGood);
        }
        ++next;
      }
    }
    t = tr;
    if (OdeSolver::isRoot(flag)) {
      ++stats.events;
      if (++events > kMaxEvents) return fail("more than " + std::to_string(kMaxEvents) + " events in one segment");
      const auto info = solver.rootsFound();
      const auto& ev = sys.events();
      std::vector<EventKind> fired;
      int firedIndex = -1;  // the guard whose root fired (the first): the sensitivities' jump condition
      for (std::size_t i = 0; i < info.size() && i < ev.size(); ++i) {
        if (info[i] == 0) continue;
        if (ev[i].failure) return fail(sys.failureMessage(ev[i].kind));
        fired.push_back(ev[i].kind);
        if (firedIndex < 0) firedIndex = static_cast<int>(i);
      }
      const PlasticMode before = sys.mode();
      const std::vector<double> yMinus = sens ? std::vector<double>(solver.y(), solver.y() + pb.y.size()) : std::vector<double>{};
      if (sys.selectMode(t, solver.y(), fired)) {
        if (sens) {
          readSens();
          sens->jump(sys, before, firedIndex, t, yMinus, pb.y, Dseg);
          solver.loadSens();
        }
        solver.store();
        solver.reinit(t);
        if (sinceRejection < kStepsToRelax) solver.setMaxStep(0.0);
        sinceRejection = kStepsToRelax;
      }
    }
    if (nextBreak < breaks.size() && std::abs(t - breaks[nextBreak]) <= merge) {
      solver.store();
      if (sens) {
        readSens();
        solver.loadSens();
      }
      solver.reinit(t);  // a kink of the prescribed data: restart rather than carry the history across
    }
    if (every && t < tEnd - merge) emitAt(t, clock.origin + t, solver.y(), sens ? readSens() : sGood);
    if (t > tGood) hLast = t - tGood;
    if (isFlowing(modeGood)) ++stats.plasticSteps;  // the step was taken in a flowing mode
    tGood = t;
    yGood.assign(solver.y(), solver.y() + yGood.size());
    modeGood = sys.mode();
    if (sens) {
      sGoodHeld = sensRead;  // else a redo reads tGood's from the integrator
      if (sGoodHeld) sGood = sens->s();
    }
    observe(t);
  }
  solver.collect(&stats);
  out.end = sys.unpack(solver.y(), tEnd);
  if (sens) out.endTangents = sens->tangents(tEnd, solver.y(), out.end, readSens());
  out.end.t = clock.endAbs;
  return out;
}

/// The SUNDIALS family's side of the path driver: each segment its own OdeSystem and solver.
class SundialsAdvancer final : public SegmentAdvancer {
 public:
  explicit SundialsAdvancer(OdeMethod method) : method_(method) {}

  SegmentOutcome advance(const SegmentContext& c, const PointState& start, const Emit& emit) override {
    // On the segment's clock (SegmentClock).
    const SegmentPlan plan = c.plan.startingAt(0.0);
    const RigidRotation rotation = c.rotation.from(c.tStart);
    OdeSystem sys(c.model, plan, rotation);
    std::optional<SegmentSensitivity> sens;
    if (c.sens) {
      PointState startLocal = start;
      startLocal.t = 0.0;
      sens.emplace(c.sens->params, c.path, c.index, rotation, startLocal, 0.0, c.sens->state, c.opt.rtol,
                   c.opt.effectiveAtol());
    }
    auto emitRow = [&](const PointState& s, const std::optional<StateTangents>& d) {
      emit(s);
      if (d) c.sens->attach(c.result.rows.back(), *d);
    };
    return integrateSegment(method_, sys, start, SegmentClock{c.tStart, c.plan.segment().duration, c.tEnd}, c.out.times(), c.out.every(), c.path.duration(), c.opt,
                            c.result.stats, c.result.invariants, &c.result.events, c.index, sens ? &*sens : nullptr,
                            emitRow);
  }

  /// The rise: a uniaxial-strain ramp to J1 integrated by this integrator, on the Rayleigh line or not.
  RiseRunner rise(const SegmentContext& c, const PointState& /*ahead: each call gives its own*/) override {
    return [this, &c](const PointState& ahead, double ta, double tb, double J1, const std::optional<RayleighLine>& line,
                      PointState& end, std::string& why) {
      const Mat3 Ra = c.rotation.R(ta);
      const Mat3 Fb0 = Ra.transpose() * ahead.F;
      const Mat3 sigB0 = Ra.transpose() * ahead.sigma() * Ra;
      Segment ramp;
      ramp.kind = SegmentKind::Ramp;
      ramp.keyword = "Shock";
      ramp.shockRise = true;
      ramp.duration = tb - ta;
      ramp.Ftarget[0] = Fb0(0, 0) * J1 / Fb0.determinant();
      ramp.thermal = ThermalSpec{};
      // On the rise's clock; the system keeps references to its plan and rotation: both outlive it.
      const SegmentPlan risePlan(ramp, c.path.thermal, Fb0, sigB0, ahead.T, 0.0);
      const RigidRotation riseRotation = c.rotation.from(ta);
      OdeSystem sys(c.model, risePlan, riseRotation);
      if (line) sys.setRayleigh(*line);
      // The shock solver iterates on the rise's end state: integrate it kRiseTolFactor tighter than the path
      // so the iteration converges well below the requested accuracy.
      RunOptions riseOpt = c.opt;
      riseOpt.rtol = std::max(c.opt.rtol * kRiseTolFactor, 1e-13);
      riseOpt.atol = std::max(c.opt.effectiveAtol() * kRiseTolFactor, 1e-16);
      // (the rise is the jump's construction, not a history: its mode changes are no events)
      const SegmentOutcome o = integrateSegment(method_, sys, ahead, SegmentClock{ta, ramp.duration, tb}, {}, false, c.path.duration(), riseOpt,
                                                c.result.stats, c.result.invariants, nullptr, c.index, nullptr,
                                                [](const PointState&, const std::optional<StateTangents>&) {});
      if (!o.ok) why = o.message;
      end = o.end;
      return o.ok;
    };
  }

  /// The jump iterates on rises integrated at the path's tolerance: at a loose one they are too noisy
  /// for the iteration to settle.
  std::string shockAdvice(const std::string& message) const override {
    return rtol_ >= kLooseRtol && message.find("too loose") == std::string::npos
               ? " (the tolerance is too loose for this path; tighten --rtol)"
               : "";
  }
  void setRtol(double rtol) { rtol_ = rtol; }

 private:
  OdeMethod method_;
  double rtol_ = 0.0;
};

}  // namespace

RunResult SundialsIntegrator::run(const MGEOSModel& model, const PathSpec& path, const RunOptions& opt) const {
  RunResult res;
  res.integrator = std::string(name());
  if (model.spec().nairnCompat.any()) {
    res.ok = false;
    res.failure = "nairnCompat reproduces NairnMPM's discrete update: use --integrator incremental";
    return res;
  }
  {
    // OdeSystem::scales: the floors of a 1 % strain, tightened per segment by the bounds on what the path can
    // change (README, Integrators, the `--atol` paragraph).
    char note[400];
    std::snprintf(note, sizeof note,
                  "%s: rtol %g, atol %g (absolute tolerances atol x a scale per component: K0/100 for stresses, "
                  "1e-4 C0^2 for energies or a segment's bound on their change if smaller, Tref for T, 1 for strains "
                  "and alpha, alpha and phi from their segment's bounds below 0.2 %% strain)",
                  std::string(name()).c_str(), opt.rtol, opt.effectiveAtol());
    res.notes.push_back(note);
  }
  SundialsAdvancer advancer(method_);
  advancer.setRtol(opt.rtol);
  drivePath(model, path, opt, advancer, res);
  return res;
}

}  // namespace mgd
