#include "mgd/verify.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "mgd/integrate/integrator.hpp"
#include "mgd/integrate/ode_system.hpp"
#include "mgd/io/lexer.hpp"
#include "mgd/run/provenance.hpp"
#include "mgd/material/mgeos.hpp"

namespace mgd {

namespace {

constexpr double kMPa = 1e6;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();  ///< no such row or interval

// Base tolerances (each times VerifyOptions::tolScale).  They sit above what a consistent,
// error-controlled run produces (round-off, the integrators' tolerances) and far below a physical
// error; the row-spacing parts (trapezoid error, row-averaged rates) are added where they apply.
constexpr double kEosRel = 1e-9;          ///< |p - p(J,U)| / pressure scale of the row
constexpr double kEnergyFloorRel = 1e-6;  ///< of the energy scale (max |U|, |q|, accumulated |work|)
constexpr double kRichardsonSafety = 2.0; ///< times |fine - coarse| (>= the fine error at a kink, 3x if smooth)
constexpr double kShockRel = 1e-9;        ///< Rankine-Hugoniot relations (exact jumps)
constexpr double kYieldRel = 1e-5;        ///< of sigma_y, plus the spread over the row-averaged rates
constexpr double kSteadyRatio = 2.0;      ///< flowing rows: the neighbouring intervals' rates within this factor
constexpr double kOnSurfaceRel = 0.1;     ///< a row this far below sigma_y is elastic (rate resolution, yield)
constexpr double kYieldFloorRel = 1e-9;   ///< of the file's stress scale (melt: sigma_y = 0)
constexpr double kMonotoneRel = 1e-12;    ///< of the column's largest value (round-off)
constexpr double kTargetRel = 1e-6;       ///< of the file's stress scale
constexpr double kShockTargetRel = 1e-7;  ///< of a shock's target (the jump solver accepts 1e-8)
constexpr double kTemperatureRel = 1e-9;  ///< of the file's largest T, the temperature law per interval
constexpr double kColumnsRel = 1e-7;        ///< p and seq against the stress columns, of the stress scale
/// A row-to-row decrease of alpha or phi allowed to an error-controlled run, in rtol of the column's
/// maximum: its rows come from the integrator's interpolant, within its tolerance of the solution (151
/// runs of a review at rtol 1e-3 ... 1e-12: at most 0.55 rtol, at 1e-3; none at 1e-6 or tighter).
constexpr double kMonotonePerRtol = 2.0;
constexpr double kErrorPerRtol = 100.0;    ///< an error-controlled run is within this many rtol (issue 11 item 1)

const std::array<const char*, 9> kFNames = {"F11", "F12", "F13", "F21", "F22", "F23", "F31", "F32", "F33"};
const std::array<const char*, 6> kSNames = {"sxx_MPa", "syy_MPa", "szz_MPa", "syz_MPa", "sxz_MPa", "sxy_MPa"};

std::string fmt(double v, const char* f = "%.3g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// The file's columns in SI, and which ones it has.
struct Data {
  std::size_t n = 0;
  std::vector<double> t;
  std::array<std::vector<double>, 9> F;
  std::vector<double> J;
  std::array<std::vector<double>, 6> s;  // Pa, Voigt order sxx syy szz syz sxz sxy
  std::vector<double> p, seq, U, T, alpha, phi, q, Us, up;
  std::vector<std::size_t> seg;  // 0-based
  bool hasF = false, hasJ = false, hasS = false, hasP = false, hasSeq = false, hasU = false, hasT = false,
       hasAlpha = false, hasPhi = false, hasQ = false, hasShock = false;

  Mat3 Fm(std::size_t i) const {
    Mat3 m;
    for (int c = 0; c < 9; ++c) m(c / 3, c % 3) = F[static_cast<std::size_t>(c)][i];
    return m;
  }
  Mat3 sigma(std::size_t i) const {
    Mat3 m;
    m(0, 0) = s[0][i];
    m(1, 1) = s[1][i];
    m(2, 2) = s[2][i];
    m(1, 2) = m(2, 1) = s[3][i];
    m(0, 2) = m(2, 0) = s[4][i];
    m(0, 1) = m(1, 0) = s[5][i];
    return m;
  }
  /// The smallest alpha increase above round-off: kMonotoneRel of the column's largest |alpha| (NaN cells
  /// left out).  "alpha grows" in an interval means an increase above it (energy kinks, yield-flow).
  double alphaRoundoff() const {
    double amax = 0.0;
    for (double a : alpha) amax = std::isnan(a) ? amax : std::max(amax, std::abs(a));
    return kMonotoneRel * amax;
  }
};

/// Tracks the row with the largest residual / tolerance, and the rows too coarse to check.
struct Worst {
  double ratio = -1.0, res = 0.0, tol = 0.0, t = 0.0;
  std::size_t row = 0, count = 0, coarse = 0, firstCoarse = 0;
  std::string coarseWhy;
  void tooCoarse(std::size_t r, const std::string& why) {
    if (coarse++ == 0) {
      firstCoarse = r;
      coarseWhy = why;
    }
  }
  void add(double residual, double tolerance, std::size_t r, double time) {
    ++count;
    double q = residual == 0.0 ? 0.0 : (tolerance > 0.0 ? residual / tolerance : kInf);
    if (std::isnan(residual)) q = kInf;
    if (q > ratio) {
      ratio = q;
      res = residual;
      tol = tolerance;
      row = r;
      t = time;
    }
  }
};

CheckResult finish(const std::string& name, const std::string& unit, const Worst& w, const std::string& note = {}) {
  CheckResult c;
  c.name = name;
  c.unit = unit;
  c.note = note;
  c.checked = w.count;
  c.tooCoarse = w.coarse;
  c.firstCoarseRow = w.firstCoarse + 1;
  c.coarseWhy = w.coarseWhy;
  if (w.count == 0 && w.coarse > 0) {
    c.status = CheckStatus::TooCoarse;
    return c;
  }
  if (w.count == 0) {
    c.status = CheckStatus::Skipped;
    if (c.note.empty()) c.note = "no row to check";
    return c;
  }
  c.status = w.ratio <= 1.0 ? CheckStatus::Pass : CheckStatus::Fail;
  c.residual = w.res;
  c.tolerance = w.tol;
  c.worstRow = w.row + 1;
  c.worstTime = w.t;
  return c;
}

CheckResult skipped(const std::string& name, const std::string& why) {
  CheckResult c;
  c.name = name;
  c.status = CheckStatus::Skipped;
  c.note = why;
  return c;
}

/// What lies between two consecutive rows.
enum class Gap {
  Smooth,      ///< one segment, or the first row is the segment boundary itself
  Boundary,    ///< one segment boundary inside the interval (not in the file)
  Shock,       ///< the second row ends a shock whose start state is the first row
  Reset,       ///< a Reset (fresh sample) inside: nothing carries over
  Unresolved,  ///< a jump or several segments inside that the rows do not resolve
};

struct Timeline {
  std::vector<double> start, end;
  std::vector<double> knots;  ///< a Table segment's interior points: kinks in the prescribed path
  double tol = 0.0;
  /// A Table point strictly inside (t0, t1): the path's rate changes there.
  bool knotInside(double t0, double t1) const {
    return std::any_of(knots.begin(), knots.end(), [&](double k) { return k > t0 + tol && k < t1 - tol; });
  }
  /// The path's rate changes somewhere in [t0, t1], ends excluded: a segment boundary or a Table point.
  bool kinkInside(double t0, double t1) const {
    const auto inside = [&](double k) { return k > t0 + tol && k < t1 - tol; };
    return knotInside(t0, t1) || std::any_of(end.begin(), end.end() - 1, inside);
  }
  /// The path's rate changes at t: a segment boundary (not the path's end) or a Table point.
  bool kinkAt(double t) const { return kinkInside(t - 2.0 * tol, t + 2.0 * tol); }
  std::size_t segmentAt(double t) const {
    for (std::size_t k = 0; k < end.size(); ++k)
      if (t <= end[k] + tol) return k;
    return end.empty() ? 0 : end.size() - 1;
  }
};

Gap classify(const PathSpec& path, const Timeline& tl, const Data& d, std::size_t i) {
  const std::size_t a = d.seg[i], b = d.seg[i + 1];
  const auto kind = [&](std::size_t k) { return path.segments[k].kind; };
  const bool atEnd = d.t[i] >= tl.end[a] - tl.tol;  // row i is the end of its segment
  // The second row ends a shock segment whose start state is row i?
  if (kind(b) == SegmentKind::Shock) {
    // A split shock (elastic precursor, then plastic wave) has two shock rows in its segment: the
    // precursor's row (inside the rise) ends the first jump and starts the second.
    const bool shockRow = d.hasShock && !std::isnan(d.Us[i + 1]);
    const bool precursorAhead = a == b && d.hasShock && !std::isnan(d.Us[i]);
    const bool endRow = d.t[i + 1] >= tl.end[b] - tl.tol || shockRow;
    const bool startKnown = (a == b && d.t[i] <= tl.start[b] + tl.tol) || precursorAhead ||
                            (a + 1 == b && (atEnd || kind(a) == SegmentKind::Reset));
    if (endRow && startKnown) return Gap::Shock;
    for (std::size_t k = a + 1; k <= b; ++k)
      if (kind(k) == SegmentKind::Reset) return Gap::Reset;
    return Gap::Unresolved;
  }
  for (std::size_t k = a + 1; k <= b; ++k) {
    if (kind(k) == SegmentKind::Reset) return Gap::Reset;
    if (kind(k) == SegmentKind::Shock) return Gap::Unresolved;
  }
  if (a == b) return Gap::Smooth;
  if (a + 1 == b) return atEnd ? Gap::Smooth : Gap::Boundary;
  return Gap::Unresolved;  // several boundaries between two rows
}

/// Work per unit initial mass over one interval: trapezoid of tau = J sigma on sym(dF F_mid^-1) / rho0.
double trapezoidWork(const Mat3& F0, const Mat3& tau0, const Mat3& F1, const Mat3& tau1, double rho0) {
  const Mat3 Fmid = 0.5 * (F0 + F1);
  const Mat3 dE = sym((F1 - F0) * Fmid.inverse());
  return ddot(0.5 * (tau0 + tau1), dE) / rho0;
}

bool adiabaticPath(const PathSpec& path) {
  for (const auto& s : path.segments) {
    const ThermalSpec th = s.thermal.value_or(path.thermal);
    if (s.kind == SegmentKind::Shock) continue;  // the shock's heat is checked by Rankine-Hugoniot
    if (th.mode != ThermalMode::Adiabatic) return false;
    if (s.kind == SegmentKind::Table && !s.tableTemperature.empty()) return false;
  }
  return true;
}

/// Can an F component absent from the file be taken as the identity's?  Only if no segment changes it.
bool pathKeepsIdentity(const PathSpec& path, int c) {
  const double id = (c % 4 == 0) ? 1.0 : 0.0;
  if (path.rotation) return false;
  for (const auto& s : path.segments) {
    if (s.kind == SegmentKind::Velgrad) return false;
    if (s.kind == SegmentKind::Shock && c == 0) return false;
    if (s.kind == SegmentKind::Table && s.tableHasF[static_cast<std::size_t>(c)]) return false;
    const auto& ft = s.Ftarget[static_cast<std::size_t>(c)];
    if (ft && *ft != id) return false;
    for (std::size_t j = 0; j < 6; ++j)
      if (s.stressTarget[j] && kStressComponentF[j] == c) return false;
  }
  return true;
}

}  // namespace

const std::vector<std::string>& verifyRequiredColumns() {
  static const std::vector<std::string> cols = {
      "t_s",     "F11",     "F12",     "F13",     "F21",     "F22",     "F23",   "F31",   "F32",
      "F33",     "J",       "sxx_MPa", "syy_MPa", "szz_MPa", "syz_MPa", "sxz_MPa", "sxy_MPa", "p_MPa",
      "seq_MPa", "U_J_kg",  "T_K",     "alpha",   "phi_J_kg"};
  return cols;
}

bool VerifyResult::pass() const {
  return std::none_of(checks.begin(), checks.end(), [](const CheckResult& c) { return c.status == CheckStatus::Fail; });
}

const CheckResult* VerifyResult::find(const std::string& name) const {
  for (const auto& c : checks)
    if (c.name == name) return &c;
  return nullptr;
}

VerifyResult verifyTable(const Scene& scene, const CsvTable& table, const std::string& fileName,
                         const VerifyOptions& opt, const std::string& integrator) {
  if (!(opt.tolScale > 0.0) || !std::isfinite(opt.tolScale))
    throw InputError({}, "--tol", "the tolerance scale must be a positive number");
  const PathSpec& path = scene.path;
  const MaterialSpec& mat = scene.material();
  const MGEOSModel model(mat, path.T0);
  const MieGruneisen& eos = model.eos();
  const double rho0 = eos.rho0, K0 = eos.K0();
  const double ts = opt.tolScale;
  VerifyResult res;
  res.file = fileName;

  // ------------------------------------------------------------------ columns
  std::vector<std::string> fileCols = table.columns;
  for (const auto& [specName, fileCol] : opt.aliases) {
    if (std::find(verifyRequiredColumns().begin(), verifyRequiredColumns().end(), specName) ==
            verifyRequiredColumns().end() &&
        specName != "q_J_kg" && specName != "segment" && specName != "Us_m_s" && specName != "up_m_s")
      throw InputError({}, "--alias", "'" + specName + "' is not a column verify reads" +
                                          suggestion(specName, verifyRequiredColumns()));
    if (table.columnIndex(fileCol) < 0)
      throw InputError({fileName, 1}, fileCol, "--alias " + specName + "=" + fileCol + ": no column '" + fileCol +
                                                   "' in the file" + suggestion(fileCol, fileCols));
    res.notes.push_back(specName + " read from the file's column '" + fileCol + "' (--alias)");
  }
  auto colIndex = [&](const std::string& name) {
    const auto it = opt.aliases.find(name);
    return table.columnIndex(it != opt.aliases.end() ? it->second : name);
  };
  std::vector<std::string> missing;
  for (const auto& c : verifyRequiredColumns())
    if (colIndex(c) < 0) missing.push_back(c);
  if (colIndex("t_s") < 0)
    throw InputError({fileName, 1}, "t_s", "missing the time column 't_s' (SPEC §6)" + suggestion("t_s", fileCols));
  if (!missing.empty() && !opt.allowMissing) {
    std::vector<std::string> others;  // the file's columns that are not SPEC's: candidates for a misspelling
    for (const auto& c : fileCols)
      if (std::find(verifyRequiredColumns().begin(), verifyRequiredColumns().end(), c) == verifyRequiredColumns().end())
        others.push_back(c);
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
    throw InputError({fileName, 1}, missing.front(),
                     "missing required column" + std::string(missing.size() > 1 ? "s " : " ") + list +
                         " (SPEC §6)" + suggestion(missing.front(), others) +
                         "; --allow-missing skips the checks that need them, --alias NAME=COLUMN reads one from "
                         "another column");
  }
  if (table.rows.empty()) throw InputError({fileName, 0}, "", "no data rows");

  Data d;
  d.n = table.rows.size();
  auto column = [&](const std::string& name, double factor, std::vector<double>& out) {
    const int c = colIndex(name);
    if (c < 0) return false;
    out.resize(d.n);
    for (std::size_t i = 0; i < d.n; ++i) out[i] = table.rows[i][static_cast<std::size_t>(c)] * factor;
    return true;
  };
  column("t_s", 1.0, d.t);
  for (std::size_t i = 0; i < d.n; ++i) {
    if (!std::isfinite(d.t[i]))
      throw InputError({fileName, static_cast<int>(i + 2)}, "t_s", "the time is empty or not finite");
    if (i > 0 && d.t[i] < d.t[i - 1])
      throw InputError({fileName, static_cast<int>(i + 2)}, "t_s", "times decrease (" + fmt(d.t[i - 1], "%.17g") +
                                                                       " then " + fmt(d.t[i], "%.17g") + ")");
  }
  // F: absent components are the identity's where the path never changes them (--allow-missing).
  {
    bool all = true;
    std::string assumed, impossible;
    for (int c = 0; c < 9; ++c) {
      auto& v = d.F[static_cast<std::size_t>(c)];
      if (column(kFNames[static_cast<std::size_t>(c)], 1.0, v)) continue;
      if (pathKeepsIdentity(path, c)) {
        v.assign(d.n, c % 4 == 0 ? 1.0 : 0.0);
        assumed += std::string(assumed.empty() ? "" : ", ") + kFNames[static_cast<std::size_t>(c)];
      } else {
        all = false;
        impossible += std::string(impossible.empty() ? "" : ", ") + kFNames[static_cast<std::size_t>(c)];
      }
    }
    d.hasF = all;
    if (!assumed.empty()) res.notes.push_back(assumed + " not in the file: taken as the identity's (the path never changes them)");
    if (!impossible.empty()) res.notes.push_back(impossible + " not in the file and changed by the path: F unknown");
  }
  d.hasJ = column("J", 1.0, d.J);
  if (!d.hasJ && d.hasF) {
    d.J.resize(d.n);
    for (std::size_t i = 0; i < d.n; ++i) d.J[i] = d.Fm(i).determinant();
    d.hasJ = true;
    res.notes.push_back("J not in the file: det F");
  }
  d.hasS = true;
  for (std::size_t j = 0; j < 6; ++j) d.hasS = column(kSNames[j], kMPa, d.s[j]) && d.hasS;
  d.hasP = column("p_MPa", kMPa, d.p);
  const bool pInFile = d.hasP;
  if (!d.hasP && d.hasS) {
    d.p.resize(d.n);
    for (std::size_t i = 0; i < d.n; ++i) d.p[i] = -(d.s[0][i] + d.s[1][i] + d.s[2][i]) / 3.0;
    d.hasP = true;
    res.notes.push_back("p_MPa not in the file: -tr(sigma)/3");
  }
  d.hasSeq = column("seq_MPa", kMPa, d.seq);
  const bool seqInFile = d.hasSeq;
  if (!d.hasSeq && d.hasS) {
    d.seq.resize(d.n);
    for (std::size_t i = 0; i < d.n; ++i) d.seq[i] = vonMises(dev(d.sigma(i)));
    d.hasSeq = true;
    res.notes.push_back("seq_MPa not in the file: von Mises of the stress columns");
  }
  d.hasU = column("U_J_kg", 1.0, d.U);
  d.hasT = column("T_K", 1.0, d.T);
  d.hasAlpha = column("alpha", 1.0, d.alpha);
  d.hasPhi = column("phi_J_kg", 1.0, d.phi);
  d.hasQ = column("q_J_kg", 1.0, d.q);
  d.hasShock = column("Us_m_s", 1.0, d.Us) && column("up_m_s", 1.0, d.up);

  // Segments: the file's `segment` column (1-based) or the path's time line.
  Timeline tl;
  {
    double t0 = 0.0;
    for (const auto& s : path.segments) {
      tl.start.push_back(t0);
      for (std::size_t k = 1; k + 1 < s.tableTime.size(); ++k) tl.knots.push_back(t0 + s.tableTime[k] - s.tableTime.front());
      t0 += s.duration;
      tl.end.push_back(t0);
    }
    tl.tol = kTimeMerge * std::max(path.duration(), 1e-300);
    if (tl.end.empty()) throw InputError({scene.file, path.loc.line}, "Path", "the path has no segment");
  }
  d.seg.resize(d.n);
  std::vector<double> segCol;
  if (column("segment", 1.0, segCol)) {
    for (std::size_t i = 0; i < d.n; ++i) {
      const double v = segCol[i];
      if (!(v >= 1.0 && v <= static_cast<double>(path.segments.size()) && v == std::floor(v)))
        throw InputError({fileName, static_cast<int>(i + 2)}, "segment",
                         "segment " + fmt(v, "%.17g") + " is not one of the path's " +
                             std::to_string(path.segments.size()) + " segments (wrong PATHFILE?)");
      d.seg[i] = static_cast<std::size_t>(v) - 1;
      if (i > 0 && d.seg[i] < d.seg[i - 1])
        throw InputError({fileName, static_cast<int>(i + 2)}, "segment", "segment numbers decrease");
    }
  } else {
    for (std::size_t i = 0; i < d.n; ++i) d.seg[i] = tl.segmentAt(d.t[i]);
    res.notes.push_back("no segment column: rows assigned to segments by time");
  }
  if (d.t.back() > path.duration() * (1.0 + 1e-6))
    res.notes.push_back("the file ends at t = " + fmt(d.t.back(), "%.6g") + " s, after the path's end at " +
                        fmt(path.duration(), "%.6g") + " s");

  const bool lagged = opt.laggedPressure.value_or(integrator == "incremental");
  if (lagged)
    res.notes.push_back(std::string(opt.laggedPressure ? "--lagged-pressure" : "provenance: integrator incremental") +
                        ": p is from U at the start of each step; the eos and energy tolerances include one row's "
                        "energy change");

  std::vector<Gap> gap(d.n > 0 ? d.n - 1 : 0);
  for (std::size_t i = 0; i + 1 < d.n; ++i) gap[i] = classify(path, tl, d, i);
  auto carries = [&](std::size_t i) { return gap[i] != Gap::Reset; };  // state carries over interval i
  // A segment boundary tb inside interval i (Gap::Boundary) and the rows that extrapolate each side's state
  // to it: a second row in the same segment beside row i (left) or row i + 1 (right), kNone where none is.
  struct BoundarySides {
    double tb;
    std::size_t left, right;
  };
  auto boundarySides = [&](std::size_t i) {
    BoundarySides b{tl.end[d.seg[i]], kNone, kNone};
    if (i >= 1 && d.seg[i - 1] == d.seg[i] && gap[i - 1] == Gap::Smooth && d.t[i] > d.t[i - 1]) b.left = i - 1;
    if (i + 2 < d.n && d.seg[i + 2] == d.seg[i + 1] && gap[i + 1] == Gap::Smooth && d.t[i + 2] > d.t[i + 1]) b.right = i + 2;
    return b;
  };
  // get(near) extrapolated linearly through get(far) to time tb (exact for F of a ramp); get(near) if far is kNone.
  auto extrapolate = [&](double tb, std::size_t near, std::size_t far, auto get) {
    const auto xn = get(near);
    if (far == kNone) return xn;
    const auto xf = get(far);
    return decltype(xn)(xn + (xn - xf) * ((tb - d.t[near]) / (d.t[near] - d.t[far])));
  };

  // Under a superposed rotation R(t) the rows are in the lab's frame (sigma_lab = R sigma R^T, F_lab = R F);
  // the path's frame turns them back.  The stress targets are in it, and the energy's trapezoid is taken
  // there: tau:D is the same in both frames (D_lab = R D R^T, R' R^T is skew), but sym(dF F_mid^-1) of the lab
  // rows errs by the square of the turn over an interval (a review's `Rotation 1e5 axis y` at 201 rows, 0.53
  // rad per row: 7 % of each interval's work).
  auto sigmaPath = [&](std::size_t i) {
    if (!path.rotation) return d.sigma(i);
    const Mat3 R = path.rotation->R(d.t[i]);
    return Mat3(R.transpose() * d.sigma(i) * R);
  };
  auto Fpath = [&](std::size_t i) {
    if (!path.rotation) return d.Fm(i);
    return Mat3(path.rotation->R(d.t[i]).transpose() * d.Fm(i));
  };

  // Scales.
  double stressScale = 1e-3 * K0;  // Pa
  if (d.hasS)
    for (std::size_t i = 0; i < d.n; ++i)
      for (std::size_t j = 0; j < 6; ++j) stressScale = std::max(stressScale, std::abs(d.s[j][i]));
  if (d.hasP)
    for (double v : d.p) stressScale = std::max(stressScale, std::abs(v));
  // What an error-controlled run promises at its rtol (issue 11 item 1): every column within 100 rtol of
  // its scale.  The stress-column, energy, yield and temperature checks allow that on top of their own
  // tolerances, as the stress targets do, and alpha and phi may dip by kMonotonePerRtol rtol (0 when the rtol
  // is not known: incremental, another code's file; an atol looser than rtol stands in for it).
  const double promised = opt.runRtol ? kErrorPerRtol * *opt.runRtol : 0.0;
  const std::string promiseNote =
      promised > 0.0 ? "; + 100 rtol of the scale, the run's rtol " + fmt(*opt.runRtol) + " (provenance)" : "";
  // The file's p and seq agree with its stress columns: p = -tr(sigma)/3, seq = von Mises of the deviator
  // (a review: syy = szz = -1e5 MPa on one row of uniaxial strain, against -8100, passed every check: the
  // lateral stresses enter no other check where D_yy = D_zz = 0).  1e-7 of the stress scale leaves room for a
  // file printed to 8 digits.
  if (d.hasS && (pInFile || seqInFile)) {
    Worst w;
    for (std::size_t i = 0; i < d.n; ++i) {
      const Mat3 sig = d.sigma(i);
      double r = 0.0;
      if (pInFile) r = std::max(r, std::abs(d.p[i] + sig.trace() / 3.0));
      if (seqInFile) r = std::max(r, std::abs(d.seq[i] - vonMises(dev(sig))));
      if (std::isfinite(r)) w.add(r / kMPa, ts * (kColumnsRel + promised) * stressScale / kMPa, i, d.t[i]);
    }
    res.checks.push_back(finish("stress-columns", "MPa", w,
                                std::string(pInFile ? "|p + tr(sigma)/3|" : "") + (pInFile && seqInFile ? ", " : "") +
                                    (seqInFile ? "|seq - von Mises(sigma')|" : "") + " from the stress columns" + promiseNote));
  } else {
    res.checks.push_back(skipped("stress-columns", d.hasS ? "p and seq are computed from the stress columns"
                                                          : "needs the six stress columns"));
  }

  // ------------------------------------------------------------------ 0. the rows themselves
  // Every cell the checks read is a finite number: an empty, NaN or infinite cell would silently drop its
  // row from the checks below (a review: seq_MPa = nan, T_K = nan or alpha = inf passed every check).
  {
    Worst w;
    std::string first;
    std::size_t bad = 0;
    auto scan = [&](bool has, const std::vector<double>& v, const std::string& name) {
      if (!has) return;
      for (std::size_t i = 0; i < d.n; ++i)
        if (!std::isfinite(v[i]) && bad++ == 0) first = name + " = " + fmt(v[i]) + " at row " + std::to_string(i + 1);
    };
    for (std::size_t c = 0; c < 9 && d.hasF; ++c) scan(true, d.F[c], kFNames[c]);
    for (std::size_t j = 0; j < 6 && d.hasS; ++j) scan(true, d.s[j], kSNames[j]);
    scan(d.hasJ, d.J, "J");
    scan(d.hasP, d.p, "p_MPa");
    scan(d.hasSeq, d.seq, "seq_MPa");
    scan(d.hasU, d.U, "U_J_kg");
    scan(d.hasT, d.T, "T_K");
    scan(d.hasAlpha, d.alpha, "alpha");
    scan(d.hasPhi, d.phi, "phi_J_kg");
    scan(d.hasQ, d.q, "q_J_kg");
    w.add(static_cast<double>(bad), 0.0, 0, d.t.front());
    res.checks.push_back(finish("finite", "", w,
                                bad ? std::to_string(bad) + " empty or non-finite cell(s), the first " + first
                                    : "every cell of the columns read is a finite number"));
  }
  // The rows end at the path's end: a truncated file (a failed run's partial one) is not a result, nor
  // one with rows past it (a review: every t_s x 1.5 passed).
  {
    Worst w;
    const double D = path.duration();
    w.add(std::abs(D - d.t.back()), tl.tol, d.n - 1, d.t.back());
    for (std::size_t i = 0; i + 1 < d.n; ++i) w.add(std::max(0.0, d.t[i] - D), tl.tol, i, d.t[i]);
    res.checks.push_back(finish("path-end", "s", w, "the rows' times against the path's duration, " + fmt(D, "%.6g") +
                                                        " s: the last row at it, none after it"));
  }
  // J = det F on every row (J enters the EOS, the energy and the yield checks; F the energy's D dt: a
  // review's F11 x 0.999 on half the rows with J unchanged passed).  The tolerance is the round-off of a
  // determinant of 8-digit cells: kColumnsRel of the sum of the |products| in det F.
  if (d.hasF && d.hasJ) {
    Worst w;
    for (std::size_t i = 0; i < d.n; ++i) {
      const Mat3 F = d.Fm(i);
      double terms = 0.0;  // the sum of the six |products| of det F (the permanent of |F|)
      for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        terms += std::abs(F(0, a) * F(1, b) * F(2, c)) + std::abs(F(0, a) * F(1, c) * F(2, b));
      }
      const double r = std::abs(d.J[i] - F.determinant());
      if (std::isfinite(r)) w.add(r, ts * kColumnsRel * std::max(terms, 1e-300), i, d.t[i]);
    }
    res.checks.push_back(finish("kinematics", "", w, "|J - det F| on every row"));
  } else {
    res.checks.push_back(skipped("kinematics", "needs J and the nine F columns"));
  }

  // ------------------------------------------------------------------ 1. EOS
  if (!d.hasP || !d.hasJ || !d.hasU) {
    res.checks.push_back(skipped("eos", std::string("needs p_MPa, J and U_J_kg: ") +
                                            (!d.hasU ? "no U_J_kg" : !d.hasJ ? "no J" : "no p_MPa")));
  } else {
    Worst w;
    for (std::size_t i = 0; i < d.n; ++i) {
      const double J = d.J[i], U = d.U[i], p = d.p[i];
      if (std::isnan(J) || std::isnan(U) || std::isnan(p)) continue;
      const double pe = eos.pressure(J, U);
      const double scale = std::max({std::abs(p), std::abs(eos.coldPressure(J)), std::abs(eos.dPressure_dU(J) * U), 1e-12 * K0});
      double tol = kEosRel;
      if (lagged && i > 0 && carries(i - 1)) tol += eos.dPressure_dU(J) * std::abs(U - d.U[i - 1]) / scale;
      w.add(std::abs(p - pe) / scale, ts * tol, i, d.t[i]);
    }
    res.checks.push_back(finish("eos", "", w, "|p - p(J,U)| / max(|p|, |p_cold(J)|, |rho0 gamma0 U|)"));
  }

  // ------------------------------------------------------------------ 2. energy balance
  const bool qKnown = d.hasQ || adiabaticPath(path);
  if (!d.hasF || !d.hasJ || !d.hasS || !d.hasU || !qKnown) {
    res.checks.push_back(skipped("energy", !qKnown ? "no q_J_kg column and the path is not adiabatic"
                                                   : "needs F11..F33, J, the stress columns and U_J_kg"));
  } else {
    if (!d.hasQ) res.notes.push_back("no q_J_kg column: q = 0 (adiabatic path)");
    auto q = [&](std::size_t i) { return d.hasQ ? d.q[i] : 0.0; };
    auto tau = [&](std::size_t i) { return Mat3(d.J[i] * sigmaPath(i)); };  // J sigma in the path frame
    const std::size_t m = d.n - 1;
    std::vector<double> work(m, 0.0), est(m, 0.0), delta(m, 0.0);
    std::vector<bool> counted(m, false);
    std::vector<std::size_t> coarseRows;  // intervals too coarse to check (their end rows)
    std::size_t shocks = 0, skippedGaps = 0, boundaries = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const double dU = d.U[i + 1] - d.U[i], dq = q(i + 1) - q(i);
      switch (gap[i]) {
        case Gap::Smooth:
          work[i] = trapezoidWork(Fpath(i), tau(i), Fpath(i + 1), tau(i + 1), rho0);
          delta[i] = dU - work[i] - dq;
          counted[i] = true;
          break;
        case Gap::Boundary: {
          // The segment boundary tb lies inside: F and tau there, extrapolated linearly from each side's
          // rows (exact for F of a ramp); the two estimates' difference is the error estimate.
          ++boundaries;
          const BoundarySides b = boundarySides(i);
          // A side with no row pair: its piece's trapezoid has no error estimate (no curvature known in its
          // segment), unless its segment does no work (a Hold without stress targets: F fixed, D = 0).  Review 5:
          // JC copper at 1e6 /s for 0.1 us, then a 1 ms hold, at 151 rows: the whole compression lies in the first
          // interval, its trapezoid 3.9e3 J/kg off against an estimate of 771.  Too coarse to check.
          const auto doesWork = [&](std::size_t k) {
            const Segment& sg = path.segments[k];
            return sg.kind != SegmentKind::Hold || std::any_of(sg.stressTarget.begin(), sg.stressTarget.end(),
                                                               [](const auto& v) { return v.has_value(); });
          };
          if ((b.left == kNone && doesWork(d.seg[i])) || (b.right == kNone && doesWork(d.seg[i + 1]))) {
            coarseRows.push_back(i + 1);
            break;
          }
          auto Fget = [&](std::size_t k) { return Fpath(k); };
          auto tget = [&](std::size_t k) { return tau(k); };
          const Mat3 FL = extrapolate(b.tb, i, b.left, Fget), tL = extrapolate(b.tb, i, b.left, tget);
          const Mat3 FR = extrapolate(b.tb, i + 1, b.right, Fget), tR = extrapolate(b.tb, i + 1, b.right, tget);
          const double WL = trapezoidWork(Fpath(i), tau(i), FL, tL, rho0) + trapezoidWork(FL, tL, Fpath(i + 1), tau(i + 1), rho0);
          const double WR = trapezoidWork(Fpath(i), tau(i), FR, tR, rho0) + trapezoidWork(FR, tR, Fpath(i + 1), tau(i + 1), rho0);
          work[i] = 0.5 * (WL + WR);
          est[i] = std::abs(WL - WR);
          delta[i] = dU - work[i] - dq;
          counted[i] = true;
          break;
        }
        case Gap::Shock: {
          // Rankine-Hugoniot energy (SPEC §3.6): U1 - U0 = (sigL0 + sigL1)(J0 - J1) / (2 rho0), sigL = -sxx.
          ++shocks;
          const double sL0 = -d.s[0][i], sL1 = -d.s[0][i + 1];
          work[i] = 0.5 * (sL0 + sL1) * (d.J[i] - d.J[i + 1]) / rho0;
          est[i] = kShockRel * std::abs(work[i]);
          delta[i] = dU - work[i];
          counted[i] = true;
          break;
        }
        case Gap::Reset:
        case Gap::Unresolved:
          ++skippedGaps;
          break;
      }
    }
    // Trapezoid error: Richardson over pairs of smooth intervals without a kink (a segment boundary row)
    // between them.  For a smooth integrand (f'' about constant) over halves h1, h2 the fine rule errs by
    // (h1^3 + h2^3) f''/12 and |fine - coarse| is 3 h1 h2 (h1 + h2) f''/12: the fine error is
    // (h1^2 - h1 h2 + h2^2) / (3 h1 h2) of the difference, 1/3 at equal halves.  The estimate takes the
    // difference times kRichardsonSafety, times that ratio over its equal-halves value where the halves
    // differ (a review's Output times lists: halves 0.39 and 2.6 us, the fine error 1.9x the difference).
    std::vector<std::size_t> run;
    auto flush = [&]() {
      const std::size_t L = run.size();
      auto pairDiff = [&](std::size_t a) {  // intervals run[a], run[a+1] = rows r .. r+2
        const std::size_t r = run[a];
        const double coarse = trapezoidWork(Fpath(r), tau(r), Fpath(r + 2), tau(r + 2), rho0);
        const double h1 = d.t[r + 1] - d.t[r], h2 = d.t[r + 2] - d.t[r + 1];
        const double unequal = h1 > 0.0 && h2 > 0.0 ? (h1 * h1 - h1 * h2 + h2 * h2) / (h1 * h2) : 1.0;
        return std::abs(work[r] + work[r + 1] - coarse) * std::max(1.0, unequal);
      };
      for (std::size_t a = 0; a + 1 < L; a += 2) {
        const double e = kRichardsonSafety * pairDiff(a);
        est[run[a]] += 0.5 * e;
        est[run[a + 1]] += 0.5 * e;
      }
      if (L % 2 == 1) {
        if (L >= 3) est[run[L - 1]] += 0.5 * kRichardsonSafety * pairDiff(L - 2);
        else est[run[0]] += std::abs(work[run[0]]);  // a lone interval: no estimate, its whole work
      }
      run.clear();
    };
    for (std::size_t i = 0; i < m; ++i) {
      if (gap[i] != Gap::Smooth) {
        flush();
        continue;
      }
      // Row i is a kink if it ends its segment and the next interval starts a new one.
      if (!run.empty() && d.seg[i] != d.seg[i + 1]) flush();
      run.push_back(i);
    }
    flush();
    // Flow starting or stopping inside an interval (yield onset, unloading, re-yield) puts a kink in the
    // deviatoric stress power f = J s:D / rho0 that no pair of rows resolves (a review's case: seed copper
    // at 1e6 /s with yield 7 % into a 14 ns first interval, 63 J/kg off against a Richardson estimate of
    // 30, at every rtol).  f is monotone across such a kink (it rises to the surface and then hardens, or
    // falls from it), so the trapezoid's error on the deviatoric part is at most half the interval times
    // f's change, h |f1 - f0| / 2 = |dev(tau1 - tau0) : dE| / (2 rho0).  Flow is "alpha growing" between rows:
    // it started in the first interval where alpha grows, and stopped in the last.
    if (d.hasAlpha) {
      const double dA = d.alphaRoundoff();
      auto grows = [&](std::size_t i) { return d.alpha[i + 1] - d.alpha[i] > dA; };
      auto kinkBound = [&](std::size_t i) {
        const Mat3 Fmid = 0.5 * (Fpath(i) + Fpath(i + 1));
        const Mat3 dE = sym((Fpath(i + 1) - Fpath(i)) * Fmid.inverse());
        const double b = std::abs(ddot(dev(Mat3(tau(i + 1) - tau(i))), dE)) / (2.0 * rho0);
        return std::isfinite(b) ? b : 0.0;
      };
      for (std::size_t i = 0; i < m; ++i) {
        if (gap[i] != Gap::Smooth && gap[i] != Gap::Boundary) continue;
        const bool prev = i > 0 && carries(i - 1) && gap[i - 1] != Gap::Shock ? grows(i - 1) : false;
        if (grows(i) == prev) continue;
        if (grows(i)) est[i] += kinkBound(i);                                   // flow started in interval i
        else if (i > 0 && counted[i - 1]) est[i - 1] += kinkBound(i - 1);        // it stopped in interval i - 1
      }
    }
    if (lagged)
      for (std::size_t i = 0; i < m; ++i)
        if (counted[i] && gap[i] != Gap::Shock) est[i] += eos.gamma0 * std::abs(d.U[i + 1] - d.U[i]) * std::abs(d.J[i + 1] - d.J[i]);
    double escale = 0.0, wsum = 0.0;
    for (std::size_t i = 0; i < d.n; ++i) escale = std::max({escale, std::abs(d.U[i]), std::abs(q(i))});
    for (std::size_t i = 0; i < m; ++i) wsum += std::abs(work[i]);
    escale = std::max({escale, wsum, 1e-12 * eos.C0 * eos.C0});
    Worst w;
    for (const std::size_t row : coarseRows)
      w.tooCoarse(row, "a segment boundary inside the interval, and a side that does work has no second row in its "
                       "segment to extrapolate F and J sigma to it and to estimate its trapezoid (left out of the sum)");
    double r = 0.0, e = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      if (!counted[i]) continue;
      r += delta[i];
      e += est[i];
      w.add(std::abs(r), ts * (e + (kEnergyFloorRel + promised) * escale), i + 1, d.t[i + 1]);
    }
    std::string note = "U - U0 - W - q, trapezoid over the rows; tolerance: Richardson estimate of the trapezoid error";
    if (shocks) note += "; " + std::to_string(shocks) + " shock interval(s) by Rankine-Hugoniot";
    if (boundaries) note += "; " + std::to_string(boundaries) + " segment boundary(ies) between rows";
    if (skippedGaps) note += "; " + std::to_string(skippedGaps) + " interval(s) skipped (Reset or an unresolved jump)";
    res.checks.push_back(finish("energy", "J/kg", w, note + promiseNote));
  }

  // ------------------------------------------------------------------ Rankine-Hugoniot mass, momentum
  if (path.hasShocks()) {
    if (!d.hasShock || !d.hasS || !d.hasJ) {
      res.checks.push_back(skipped("rankine-hugoniot", "needs Us_m_s, up_m_s, sxx_MPa and J"));
    } else {
      Worst w;
      for (std::size_t i = 0; i + 1 < d.n; ++i) {
        if (gap[i] != Gap::Shock || std::isnan(d.Us[i + 1]) || std::isnan(d.up[i + 1])) continue;
        // From rest only (up ahead = 0): the path's start or a Reset.
        const bool rest = (i == 0 && d.t[0] <= tl.tol) || path.segments[d.seg[i]].kind == SegmentKind::Reset;
        if (!rest) continue;
        const double J0 = d.J[i], J1 = d.J[i + 1], Us = d.Us[i + 1], up = d.up[i + 1];
        const double sL0 = -d.s[0][i], sL1 = -d.s[0][i + 1];
        const double mass = std::abs(J1 / J0 - (1.0 - up / Us));
        const double mom = std::abs((sL1 - sL0) - rho0 * Us * up / J0) / std::max(std::abs(sL1 - sL0), 1e-12 * K0);
        w.add(std::max(mass, mom), ts * kShockRel, i + 1, d.t[i + 1]);
      }
      res.checks.push_back(finish("rankine-hugoniot", "", w, "J1/J0 = 1 - up/Us and sigL1 - sigL0 = rho0 Us up (shocks from rest)"));
    }
  }

  // ------------------------------------------------------------------ 3. yield
  const HardeningLaw& law = model.hardening();
  const bool kirchhoffYield = yieldsOnKirchhoff(model.elasticity());
  if (isElasticOnly(law)) {
    res.checks.push_back(skipped("yield-bound", "no hardening law: elastic"));
    res.checks.push_back(skipped("yield-flow", "no hardening law: elastic"));
  } else if (!d.hasSeq || !d.hasAlpha || !d.hasP || !d.hasJ || (isTemperatureDependent(law) && !d.hasT)) {
    const std::string why = std::string("needs seq_MPa, alpha, p_MPa, J") + (isTemperatureDependent(law) ? " and T_K" : "");
    res.checks.push_back(skipped("yield-bound", why));
    res.checks.push_back(skipped("yield-flow", why));
  } else {
    const double dA = d.alphaRoundoff();  // an increase above round-off
    // Plastic rate of each interval: the alpha increase over its duration (a shock's: its rise time).
    const std::size_t m = d.n - 1;
    std::vector<double> rate(m, 0.0);
    std::vector<bool> rateOk(m, false), grows(m, false);
    for (std::size_t i = 0; i < m; ++i) {
      // A shock's: its rise time (the part of it this jump took when the shock split into two waves).
      const bool splitPart = gap[i] == Gap::Shock && d.hasShock &&
                             (!std::isnan(d.Us[i]) && d.seg[i] == d.seg[i + 1] ? true : d.t[i + 1] < tl.end[d.seg[i + 1]] - tl.tol);
      const double dt = gap[i] == Gap::Shock && !splitPart ? path.segments[d.seg[i + 1]].duration : d.t[i + 1] - d.t[i];
      if (gap[i] == Gap::Reset || gap[i] == Gap::Unresolved || !(dt > tl.tol)) continue;  // repeated rows
      const double da = d.alpha[i + 1] - d.alpha[i];
      if (std::isnan(da)) continue;
      rateOk[i] = true;
      rate[i] = std::max(0.0, da / dt);
      grows[i] = da > dA;
    }
    // Neighbouring intervals with a duration, skipping repeated rows (zero-length intervals).
    auto zeroLength = [&](std::size_t j) { return gap[j] == Gap::Smooth && d.t[j + 1] - d.t[j] <= tl.tol; };
    auto before = [&](std::size_t row) {  // the interval ending at `row`, or kNone
      for (std::size_t j = row; j-- > 0;) {
        if (rateOk[j]) return j;
        if (!zeroLength(j)) return kNone;
      }
      return kNone;
    };
    auto after = [&](std::size_t row) {  // the interval starting at `row`, or kNone
      for (std::size_t j = row; j < m; ++j) {
        if (rateOk[j]) return j;
        if (!zeroLength(j)) return kNone;
      }
      return kNone;
    };
    // A rate-dependent law needs the row's plastic rate, and an interval's mean rate gives it only if the
    // flow runs through the interval at a smoothly varying rate: the interval is a shock's rise, or within one
    // segment without a Table point inside, where either alpha does not grow or it also grows beyond the far
    // row (flow did not start inside it).  A row with no such interval on either side is too
    // coarse to check (a review's coarse schedules: rows whose neighbouring intervals hold a reversal or a
    // yield onset put seq 30 to 100 MPa above sigma_y at their mean rates, rtol 1e-13 runs).
    // The far row must also sit on the surface at that rate, within kOnSurfaceRel (further below it is
    // elastic: flow stopped and restarted in between).  A row below sigma_y at rate 0 is below it at every
    // rate (sigma_y grows with the rate) and is checked whatever its intervals.
    const bool rateDependent = isRateDependent(law);
    auto yieldAt = [&](std::size_t row, double r) {
      return flowStress(law, FlowArgs{d.alpha[row], r, d.hasT ? d.T[row] : path.T0, d.p[row], d.J[row]});
    };
    auto resolvedRate = [&](std::size_t j, bool before_) {
      if (j == kNone || !rateOk[j] || (gap[j] != Gap::Smooth && gap[j] != Gap::Shock)) return false;
      if (tl.knotInside(d.t[j], d.t[j + 1])) return false;
      if (!grows[j] || gap[j] == Gap::Shock) return true;  // a shock's rate: its rise (the jump's own rate)
      const std::size_t far = before_ ? j : j + 1, beyond = before_ ? before(j) : after(j + 1);
      const double seqFar = d.seq[far] * (kirchhoffYield ? d.J[far] : 1.0);
      return beyond != kNone && grows[beyond] && seqFar >= (1.0 - kOnSurfaceRel) * yieldAt(far, rate[j]);
    };
    Worst bound, flow;
    std::size_t flowing = 0;
    // Melt (a law with the capability): the error-controlled integrators drop the deviator once the thermal
    // factor falls to kMeltTheta (ode_system.hpp), so near the band a row may lie that far, Theta sigma_y0,
    // off a surface that verify evaluates without it.  Rows hotter than twice the band's factor get it, and
    // so do the rows next to a row in the band: the interval between holds the melt, a kink in the plastic
    // rate, and the rate estimated from it is off (the run at rtol 1e-12 of a review's path: seq 8.9e-5 MPa
    // above sigma_y at the mean rates, 1e-3 of sigma_y, one row before the band).
    const std::optional<double> Tnear = meltOnset(law, 2.0 * kMeltTheta), Tband = meltOnset(law, kMeltTheta);
    std::size_t nearMelt = 0;
    for (std::size_t i = 0; i < d.n; ++i) {
      const double seq = d.seq[i] * (kirchhoffYield ? d.J[i] : 1.0);
      FlowArgs fa{d.alpha[i], 0.0, d.hasT ? d.T[i] : path.T0, d.p[i], d.J[i]};
      if (std::isnan(seq) || std::isnan(fa.alpha) || std::isnan(fa.T) || std::isnan(fa.p) || std::isnan(fa.J)) continue;
      auto sy = [&](double r) {
        FlowArgs a = fa;
        a.alphaRate = r;
        return flowStress(law, a);
      };
      const std::size_t bi = before(i), fi = after(i);
      const std::size_t bbi = bi != kNone ? before(bi) : kNone, ffi = fi != kNone ? after(fi + 1) : kNone;
      // sigma_y at the row's rate from one side: sigma_y at the two mean rates on that side (the row's state),
      // extrapolated linearly in time from the intervals' midpoints to the row.  Where the path's rate jumps
      // at the row (a segment boundary, a Table point) or flow runs on one side only, the plastic rate's slope
      // may jump there and the row's rate lies outside the means beside it (the tiny plastic ramps' end: the
      // rate peaks at the boundary, 2.57 /s against means of 2.06 and 2.23, seq 0.34 MPa above sigma_y at
      // them; extrapolated from the ramp's side, 2.59 /s).  Both intervals in one stretch of the path, flow
      // through both (the nearer giving the row's rate), else none (NaN).
      auto oneSided = [&](std::size_t near, std::size_t far, bool before_) {
        if (near == kNone || far == kNone || !resolvedRate(near, before_) || gap[far] != Gap::Smooth || !grows[far])
          return std::nan("");
        const double t0 = before_ ? d.t[far] : d.t[near], t1 = before_ ? d.t[near + 1] : d.t[far + 1];
        if (tl.kinkInside(t0, t1)) return std::nan("");
        const double hn = d.t[near + 1] - d.t[near], hf = d.t[far + 1] - d.t[far];
        const double sn = sy(rate[near]), sf = sy(rate[far]);
        return sn + (sn - sf) * hn / (hn + hf);
      };
      const double syLeft = rateDependent ? oneSided(bi, bbi, true) : std::nan("");
      const double syRight = rateDependent ? oneSided(fi, ffi, false) : std::nan("");
      const bool resolvedL = resolvedRate(bi, true), resolvedR = resolvedRate(fi, false);
      if (rateDependent && seq > sy(0.0)) {
        if (!resolvedL && !resolvedR) {
          bound.tooCoarse(i, "no interval beside the row gives its plastic rate (flow starts, stops or the path kinks inside "
                             "them, or they span segments); a rate-dependent law needs it");
          continue;
        }
        // The means bracket the row's rate only where the rate varies smoothly through the row.  Next to a
        // shock the rate lies between the jump's own (its rise) and the interval's beside the row.
        auto isShock = [&](std::size_t j) { return j != kNone && gap[j] == Gap::Shock; };
        const bool shockNear = isShock(bi) || isShock(fi) || isShock(bbi) || isShock(ffi);
        // A kink of the path inside the interval before the row (not at it) leaves the row in that kink's
        // transient, which the rows after it do not show (review 5: SL tungsten 35 ns into a tension ramp after
        // a release whose reverse flow lies inside the interval before, seq 49 MPa above sigma_y extrapolated
        // from the ramp's side, at rtol 1e-12).  A kink ahead does not reach the row; nor does a Reset.
        if (!resolvedL && i > 0 && carries(i - 1) && tl.kinkInside(d.t[i - 1], d.t[i])) {
          bound.tooCoarse(i, "the path kinks inside the interval before the row (not at it): its plastic rate may be in "
                             "that kink's transient, which the rows after it do not show");
          continue;
        }
        if ((tl.kinkAt(d.t[i]) || !resolvedL || !resolvedR) && std::isnan(syLeft) && std::isnan(syRight) && !shockNear) {
          bound.tooCoarse(i, "the row's plastic rate is known from one side only (the path kinks at the row, or flow runs "
                             "on one side), and no two intervals on a side within one segment extrapolate it to the row");
          continue;
        }
      }
      // The row's rate lies about between the rates of the intervals on either side; where one side is
      // missing, the next interval out on the other side stands in for the spread (second difference).
      std::vector<double> rates;
      if (bi != kNone) rates.push_back(rate[bi]);
      if (fi != kNone) rates.push_back(rate[fi]);
      double syMax = sy(0.0);
      for (double r : rates) syMax = std::max(syMax, sy(r));
      if (fi == kNone && bbi != kNone) rates.push_back(rate[bbi]);
      if (bi == kNone && ffi != kNone) rates.push_back(rate[ffi]);
      double lo = kInf, hi = -kInf;
      for (double r : rates) {
        lo = std::min(lo, sy(r));
        hi = std::max(hi, sy(r));
      }
      // ... and the one-sided extrapolations join the bound and the spread.
      for (const double s : {syLeft, syRight})
        if (!std::isnan(s)) {
          syMax = std::max(syMax, s);
          lo = std::min(lo, s);
          hi = std::max(hi, s);
        }
      double spread = hi > lo ? hi - lo : 0.0;
      if (lagged && bi != kNone) {
        // The explicit update's flow stress used T and p of the start of its step: one row's change bounds it.
        FlowArgs prev = fa;
        prev.T = d.hasT ? d.T[bi] : path.T0;
        prev.p = d.p[bi];
        prev.J = d.J[bi];
        prev.alphaRate = rate[bi];
        FlowArgs here = fa;
        here.alphaRate = rate[bi];
        spread += std::abs(flowStress(law, prev) - flowStress(law, here));
      }
      double floor = (kYieldFloorRel + promised) * stressScale;
      const bool bandNext = Tband && d.hasT && ((i + 1 < d.n && d.T[i + 1] >= *Tband) || (i > 0 && d.T[i - 1] >= *Tband));
      if (Tnear && Tband && d.hasT && (d.T[i] >= *Tnear || bandNext)) {
        FlowArgs band = fa;
        band.T = *Tband;
        band.alphaRate = rates.empty() ? 0.0 : *std::max_element(rates.begin(), rates.end());
        floor += flowStress(law, band);
        ++nearMelt;
      }
      bound.add(std::max(0.0, seq - syMax) / kMPa, ts * (kYieldRel * syMax + spread + floor) / kMPa, i, d.t[i]);
      // On the surface: alpha grows in the two intervals on each side at rates within a factor of
      // kSteadyRatio, within one stretch of the path (flow neither starts nor stops near the row, and the
      // path's rate does not jump there).
      if (bi == kNone || fi == kNone || bbi == kNone || ffi == kNone) continue;
      if (!(grows[bbi] && grows[bi] && grows[fi] && grows[ffi])) continue;
      if (tl.kinkInside(d.t[bbi], d.t[ffi + 1])) continue;  // the path's rate jumps near the row: so may the plastic rate
      const double rmin = std::min({rate[bbi], rate[bi], rate[fi], rate[ffi]});
      const double rmax = std::max({rate[bbi], rate[bi], rate[fi], rate[ffi]});
      if (rmax > kSteadyRatio * rmin) continue;
      ++flowing;
      const double rc = (d.alpha[fi + 1] - d.alpha[bi]) / (d.t[fi + 1] - d.t[bi]);
      const double syc = sy(rc);
      flow.add(std::abs(seq - syc) / kMPa, ts * (kYieldRel * syc + spread + floor) / kMPa, i, d.t[i]);
    }
    const std::string measure = kirchhoffYield ? "J seq (nairnCompat: Kirchhoff)" : "seq";
    const std::string meltNote =
        nearMelt ? "; " + std::to_string(nearMelt) + " row(s) near melt allowed the melt band's Theta sigma_y0" : "";
    res.checks.push_back(finish("yield-bound", "MPa", bound,
                                measure + " <= sigma_y(alpha, rate, T, p, J), rate = the larger of the rates to the neighbouring rows" +
                                    promiseNote + meltNote));
    res.checks.push_back(finish("yield-flow", "MPa", flow,
                                flowing ? "|" + measure + " - sigma_y| where alpha grows steadily on both sides (central rate; "
                                              "tolerance includes sigma_y's spread over the one-sided rates)" + promiseNote + meltNote
                                        : std::string("no row where alpha grows steadily on both sides")));
  }

  // ------------------------------------------------------------------ 4. monotone alpha and phi
  const double monotonePromise = opt.runRtol ? kMonotonePerRtol * *opt.runRtol : 0.0;
  auto monotone = [&](const std::string& name, bool has, const std::vector<double>& v, const std::string& col) {
    if (!has) {
      res.checks.push_back(skipped(name, "no " + col + " column"));
      return;
    }
    double vmax = 0.0;
    for (double x : v) vmax = std::max(vmax, std::isnan(x) ? 0.0 : std::abs(x));
    Worst w;
    std::size_t resets = 0;
    for (std::size_t i = 0; i + 1 < d.n; ++i) {
      if (!carries(i)) {
        ++resets;
        continue;
      }
      if (std::isnan(v[i]) || std::isnan(v[i + 1])) continue;
      w.add(std::max(0.0, v[i] - v[i + 1]), ts * std::max((kMonotoneRel + monotonePromise) * vmax, 1e-300), i + 1, d.t[i + 1]);
    }
    std::string note = "largest decrease between rows";
    if (monotonePromise > 0.0) note += "; + 2 rtol of the maximum, the run's rtol " + fmt(*opt.runRtol) + " (provenance)";
    if (resets) note += " (" + std::to_string(resets) + " interval(s) across a Reset skipped)";
    res.checks.push_back(finish(name, "", w, note));
  };
  monotone("alpha-monotone", d.hasAlpha, d.alpha, "alpha");
  monotone("phi-monotone", d.hasPhi, d.phi, "phi_J_kg");

  // ------------------------------------------------------------------ 4b. the temperature law
  // SPEC §3.3: T' = -gamma0 T J' + (Phi' + Q')/Cv.  With the integrating factor e^(gamma0 J), over an interval
  // T1 e^(gamma0 (J1 - J0)) - T0 = integral of w dH / Cv, w = e^(gamma0 (J - J0)), dH = dPhi + dq.  The check
  // takes the trapezoid of w's end values, wbar = (1 + w1)/2; it errs by at most max |w - wbar| over the
  // interval times the variation of H, |dPhi| + |dq| (Phi never decreases; q taken monotone inside an
  // interval).  w's range is its end values' unless J turns inside the interval (turnExcursion).  Each
  // interval is checked from the file's own T0.
  {
    const bool qKnownT = d.hasQ || adiabaticPath(path);
    if (!d.hasT || !d.hasJ || !d.hasPhi || !qKnownT) {
      res.checks.push_back(skipped("temperature", !qKnownT ? "no q_J_kg column and the path is not adiabatic"
                                                           : "needs T_K, J and phi_J_kg"));
    } else if (mat.nairnCompat.any()) {
      res.checks.push_back(skipped("temperature", "nairnCompat: NairnMPM's own temperature update"));
    } else {
      auto q = [&](std::size_t i) { return d.hasQ ? d.q[i] : 0.0; };
      double Tscale = 0.0;
      for (double T : d.T) Tscale = std::isfinite(T) ? std::max(Tscale, std::abs(T)) : Tscale;
      // J turning inside an interval (uniaxial stress as flow starts, a ramp's compression then a heated
      // hold's expansion) takes w outside its end values.  The rows show a turn as Delta J changing sign at
      // a row; it lies in one of the two intervals there.  Beyond the end value J moves at most |J'| at that
      // row times the interval's length h, and |J'| there is taken as at most the other interval's mean rate
      // (J' falling to 0 at the turn, or constant past a kink): x = |Delta J_nb| h / h_nb (a linear J' to
      // the turn would give half that).  One turn per interval at most (rows close enough to show turns).
      auto measured = [&](std::size_t j) {
        return (gap[j] == Gap::Smooth || gap[j] == Gap::Boundary) && d.t[j + 1] - d.t[j] > tl.tol;
      };
      // A segment boundary inside the interval: v' jumps there and v may turn at it unseen by the rows; v at
      // the boundary, extrapolated from each side's rows, joins v's range (none: too coarse to check).
      auto boundaryExcursion = [&](const std::vector<double>& v, std::size_t i) {
        const BoundarySides b = boundarySides(i);
        if (b.left == kNone && b.right == kNone) return kInf;
        auto get = [&](std::size_t k) { return v[k]; };
        const double lo = std::min(v[i], v[i + 1]), hi = std::max(v[i], v[i + 1]);
        double x = 0.0;
        for (const double vb : {extrapolate(b.tb, i, b.left, get), extrapolate(b.tb, i + 1, b.right, get)})
          x = std::max({x, lo - vb, vb - hi});
        return x;
      };
      // Flow starting inside interval j (phi starts growing: yield onset) changes J's rate there from the
      // elastic to the plastic one, and where J then turns at one of j's end rows, `row`, with no kink of the
      // path there, inside j or inside the interval on row's other side (there the path turns J:
      // boundaryExcursion), the turn is taken to lie in j, caused by the onset, at a rate the neighbour's mean
      // does not bound (review4's q13 at 7 rows: J falls elastically to 0.99705 at yield onset, 12.8 us into a
      // 25 us first interval, and recovers 1.75e-3 by its end against the 3.4e-4 that the next interval's rate
      // allows).  Such an interval is too coarse to check; its neighbour holds no turn there.
      double phiMax = 0.0;
      for (double f : d.phi) phiMax = std::isfinite(f) ? std::max(phiMax, std::abs(f)) : phiMax;
      auto heats = [&](std::size_t j) { return d.phi[j + 1] - d.phi[j] > kMonotoneRel * phiMax; };
      auto onsetTurn = [&](std::size_t j, std::size_t row) {
        const bool starts = heats(j) && (j == 0 || !carries(j - 1) || !heats(j - 1));
        const bool exists = row == j ? j > 0 : j + 2 < d.n;
        if (!measured(j) || !starts || !exists || tl.kinkInside(d.t[j], d.t[j + 1]) || tl.kinkAt(d.t[row])) return false;
        const std::size_t nb = row == j ? j - 1 : j + 1;  // the interval on the row's other side
        return measured(nb) && !tl.kinkInside(d.t[nb], d.t[nb + 1]) &&
               (d.J[nb + 1] - d.J[nb]) * (d.J[j + 1] - d.J[j]) < 0.0;
      };
      auto turnAtOnset = [&](std::size_t i) { return onsetTurn(i, i) || onsetTurn(i, i + 1); };
      auto turnExcursion = [&](const std::vector<double>& v, std::size_t i) {
        if (!measured(i)) return 0.0;
        const double h = d.t[i + 1] - d.t[i], dv = v[i + 1] - v[i];
        double x = 0.0;
        auto side = [&](std::size_t nb) {
          const double dnb = v[nb + 1] - v[nb];
          const bool turnInNb = onsetTurn(nb, nb == i - 1 ? i : i + 1);
          if (measured(nb) && dnb * dv < 0.0 && !turnInNb) x = std::max(x, std::abs(dnb) * h / (d.t[nb + 1] - d.t[nb]));
        };
        if (i > 0) side(i - 1);
        if (i + 2 < d.n) side(i + 1);
        if (gap[i] == Gap::Boundary) x = std::max(x, boundaryExcursion(v, i));
        return x;
      };
      // The path prescribes T over interval i, linear in t: one segment whose thermal mode sets T (a Table's
      // T column without a point inside).
      auto prescribedT = [&](std::size_t i) {
        if (gap[i] != Gap::Smooth) return false;
        const Segment& sg = path.segments[d.seg[i + 1]];
        if (sg.kind == SegmentKind::Table)
          return !sg.tableTemperature.empty() && !tl.knotInside(d.t[i], d.t[i + 1]);
        const ThermalMode mode = sg.thermal.value_or(path.thermal).mode;
        return mode == ThermalMode::Isothermal || mode == ThermalMode::PrescribedTemperature;
      };
      // Where the path's thermal law changes inside an interval the heat q may turn there unseen by the rows
      // (review 5: a heating hold then an isothermal compression, q up 505 J/kg to the boundary and down 172
      // after it, |dq| 333; a Table's T rising to a point and falling after it), so "q monotone inside an
      // interval" fails and neither bound holds: such an interval is too coarse to check.  That is a segment
      // boundary inside it with q moving on both sides (an adiabatic side keeps q constant: q is monotone
      // over the interval if it is over the other side), or a Table point inside a Table with heat (its T column, or
      // a thermal mode: the point changes T' or J', and q' with them).
      auto heatMoves = [&](std::size_t k) {
        const Segment& sg = path.segments[k];
        if (sg.kind == SegmentKind::Table && !sg.tableTemperature.empty()) return true;
        return sg.thermal.value_or(path.thermal).mode != ThermalMode::Adiabatic;
      };
      auto heatLawChangesInside = [&](std::size_t i) {
        if (gap[i] == Gap::Boundary) return heatMoves(d.seg[i]) && heatMoves(d.seg[i + 1]);
        return gap[i] == Gap::Smooth && tl.knotInside(d.t[i], d.t[i + 1]) && heatMoves(d.seg[i + 1]);
      };
      Worst w;
      std::size_t skippedGaps = 0;
      for (std::size_t i = 0; i + 1 < d.n; ++i) {
        if (gap[i] == Gap::Shock || gap[i] == Gap::Reset || gap[i] == Gap::Unresolved) {
          ++skippedGaps;
          continue;
        }
        if (heatLawChangesInside(i)) {
          w.tooCoarse(i + 1, "the path's thermal law changes inside the interval (a segment boundary with heat on both "
                             "sides, or a Table point with heat): q and T may turn there, unseen by the rows");
          continue;
        }
        const double dJ = d.J[i + 1] - d.J[i], dT = d.T[i + 1] - d.T[i], dPhi = d.phi[i + 1] - d.phi[i], dq = q(i + 1) - q(i);
        if (turnAtOnset(i)) {
          w.tooCoarse(i + 1, "flow starts inside the interval and J turns at its end (no kink of the path near): J's "
                             "excursion inside is not bounded by the neighbouring interval's rate");
          continue;
        }
        const double x = turnExcursion(d.J, i);
        if (!std::isfinite(x)) {
          w.tooCoarse(i + 1, "a segment boundary inside the interval with no second row on either side to "
                             "extrapolate J to it (J may turn there)");
          continue;
        }
        // (a) the integrating factor: the trapezoid of w's end values.
        const double w1 = std::exp(eos.gamma0 * dJ), wbar = 0.5 * (1.0 + w1);
        const double ra = d.T[i + 1] * w1 - d.T[i] - wbar * (dPhi + dq) / mat.Cv;
        const double wHi = std::exp(eos.gamma0 * (std::max(0.0, dJ) + x)), wLo = std::exp(eos.gamma0 * (std::min(0.0, dJ) - x));
        double tolA = std::max(wHi - wbar, wbar - wLo) * (std::abs(dPhi) + std::abs(dq)) / mat.Cv;
        // (b) the law itself, dT = -gamma0 T dJ + dH/Cv, with the trapezoid of T: the integral of (T - Tbar) dJ is
        // at most max |T - Tbar| over the interval times J's variation (|dJ| plus its turn, twice).  Where the
        // path prescribes T (isothermal, `thermal temperature`, a Table's T between its points) T is linear in
        // t and lies between its end values; elsewhere T's range follows from (a): T = N / w with
        // N = T0 + integral of w dH / Cv between T0 + wHi min(0, dq) / Cv and T0 + wHi (dPhi + max(0, dq)) / Cv.
        // Exact where T is constant (isothermal: there q carries the heat and (a)'s bound is loose).
        const double Tbar = 0.5 * (d.T[i] + d.T[i + 1]);
        double Tlo = std::min(d.T[i], d.T[i + 1]), Thi = std::max(d.T[i], d.T[i + 1]);
        if (!prescribedT(i)) {
          Tlo = std::min(Tlo, (d.T[i] + wHi * std::min(0.0, dq) / mat.Cv) / wHi);
          Thi = std::max(Thi, (d.T[i] + wHi * (std::abs(dPhi) + std::max(0.0, dq)) / mat.Cv) / wLo);
        }
        const double rb = dT + eos.gamma0 * Tbar * dJ - (dPhi + dq) / mat.Cv;
        double tolB = eos.gamma0 * std::max(Thi - Tbar, Tbar - Tlo) * (std::abs(dJ) + 2.0 * x);
        const double floorT = (kTemperatureRel + promised) * Tscale;
        tolA += floorT;
        tolB += floorT;
        // An explicit update (NairnMPM, `incremental`) lets a step's temperature change reach T a step later:
        // at most one row's change, and one row's heat (NairnMPM HEAD's PMMA archive, 50 steps a row: T is
        // 2 % of the first row's thermoelastic rise short, 0.0054 K).
        if (lagged) {
          tolA += std::abs(dPhi + dq) / mat.Cv + std::abs(dT);
          tolB += std::abs(dPhi + dq) / mat.Cv + std::abs(dT);
        }
        if (!std::isfinite(ra) || !std::isfinite(rb)) continue;
        // Both forms hold for a right file: the row's residual is the one further past its bound.
        if (std::abs(ra) * tolB >= std::abs(rb) * tolA) w.add(std::abs(ra), ts * tolA, i + 1, d.t[i + 1]);
        else w.add(std::abs(rb), ts * tolB, i + 1, d.t[i + 1]);
      }
      std::string note = "T1 e^(gamma0 dJ) - T0 - (1 + e^(gamma0 dJ)) (dPhi + dq) / (2 Cv) and dT + gamma0 (T0 + T1) dJ / 2 - "
                         "(dPhi + dq) / Cv per interval (SPEC §3.3), the worse of the two";
      if (skippedGaps) note += "; " + std::to_string(skippedGaps) + " interval(s) skipped (a shock, Reset or an unresolved jump)";
      res.checks.push_back(finish("temperature", "K", w, note + promiseNote));
    }
  }

  // ------------------------------------------------------------------ 5. stress (and shock) targets
  {
    bool anyTarget = false;
    for (const auto& s : path.segments) anyTarget = anyTarget || s.kind == SegmentKind::Shock ||
                                                    std::any_of(s.stressTarget.begin(), s.stressTarget.end(),
                                                                [](const auto& v) { return v.has_value(); });
    if (!anyTarget) {
      res.checks.push_back(skipped("stress-targets", "the path prescribes no stress"));
    } else if (!d.hasS) {
      res.checks.push_back(skipped("stress-targets", "needs the stress columns"));
    } else {
      Worst w;
      std::string note = "|sigma - target| of each stress-controlled component, MPa";
      // A run at rtol r is within 100 r of each column's scale (issue 11 item 1), its targets included.
      const double tolMPa = std::max(kTargetRel, promised) * stressScale / kMPa;
      if (promised > kTargetRel)
        note += "; the run's rtol " + fmt(*opt.runRtol) + " allows 100 rtol of the stress scale (of a shock's target)";
      // The targets are in the path's frame, the rows in the lab's (sigmaPath, Fpath: a review's Velgrad with
      // spin under `Rotation 5e4 axis z`, rtol 1e-13, was 63 MPa off its targets in the lab frame).
      for (std::size_t k = 0; k < path.segments.size(); ++k) {
        const Segment& seg = path.segments[k];
        std::vector<std::size_t> rows;
        for (std::size_t i = 0; i < d.n; ++i)
          if (d.seg[i] == k && d.t[i] > tl.start[k] + tl.tol) rows.push_back(i);
        if (rows.empty()) continue;
        if (seg.kind == SegmentKind::Shock) {
          const std::size_t i = rows.back();
          if (d.t[i] < tl.end[k] - tl.tol) continue;
          double got = 0.0;
          if (seg.shockBy == ShockTarget::LongitudinalStress) got = -d.s[0][i];
          else if (seg.shockBy == ShockTarget::Eta) got = d.hasJ ? 1.0 - d.J[i] : std::nan("");
          else got = d.hasShock ? d.up[i] : std::nan("");
          if (std::isnan(got)) continue;
          const double scale = seg.shockBy == ShockTarget::LongitudinalStress ? kMPa : 1.0;
          // The rise is integrated: a run at rtol r reaches the target within 100 r of it, as the ramps'
          // targets (a review's cvode-adams run at rtol 1e-4 was 1.6e-7 of a 40 GPa target off).
          const double rel = std::max(kShockTargetRel, promised);
          w.add(std::abs(got - seg.shockValue) / scale, ts * rel * std::abs(seg.shockValue) / scale, i, d.t[i]);
          continue;
        }
        if (std::none_of(seg.stressTarget.begin(), seg.stressTarget.end(), [](const auto& v) { return v.has_value(); }))
          continue;
        // The target ramps from the stress at the segment's start (SegmentPlan): the row there, if any.
        std::optional<std::size_t> anchor;
        for (std::size_t i = 0; i < d.n; ++i)
          if (std::abs(d.t[i] - tl.start[k]) <= tl.tol && (d.seg[i] + 1 == k || d.seg[i] == k)) anchor = i;
        Mat3 sigma0 = anchor ? sigmaPath(*anchor) : sigmaPath(rows.front());
        const double dur = seg.duration;
        if (!anchor && dur > 0.0) {
          // No row at the start: infer the start value from the first row (the others are checked).
          const double wgt = std::clamp((d.t[rows.front()] - tl.start[k]) / dur, 0.0, 1.0);
          if (wgt < 1.0)
            for (std::size_t j = 0; j < 6; ++j) {
              if (!seg.stressTarget[j]) continue;
              const int f = kStressComponentF[j];
              const double v = (voigt(sigmaPath(rows.front()), j) - wgt * *seg.stressTarget[j]) / (1.0 - wgt);
              sigma0(f / 3, f % 3) = sigma0(f % 3, f / 3) = v;
            }
          note = "|sigma - target|, MPa (segment " + std::to_string(k + 1) +
                 ": no row at its start, the ramp's start value inferred from its first row)";
        }
        const SegmentPlan plan(path, k, d.hasF ? Fpath(rows.front()) : Mat3(Mat3::Identity()), sigma0,
                               d.hasT ? d.T[rows.front()] : path.T0, tl.start[k]);
        const auto& ctrl = plan.controlledStress();
        for (std::size_t i : rows)
          for (std::size_t j = 0; j < ctrl.size(); ++j) {
            const double target = plan.stressTarget(j, d.t[i]);
            const double got = voigt(sigmaPath(i), static_cast<std::size_t>(ctrl[j]));
            if (std::isnan(got)) continue;
            // incremental meets the targets with its step's end state, p(J, U); its rows' normal stresses
            // carry the lagged p, off by up to one row's change of U.
            double lag = 0.0;
            if (lagged && ctrl[j] < 3 && i > 0 && carries(i - 1) && d.hasU && d.hasJ)
              lag = eos.dPressure_dU(d.J[i]) * std::abs(d.U[i] - d.U[i - 1]) / kMPa;
            w.add(std::abs(got - target) / kMPa, ts * (tolMPa + lag), i, d.t[i]);
          }
      }
      if (path.rotation) note += "; the rows turned to the path's frame, R(t)^T sigma R(t)";
      res.checks.push_back(finish("stress-targets", "MPa", w, note));
    }
  }
  return res;
}

VerifyResult verifyFile(const Scene& scene, const std::string& csvFile, const VerifyOptions& options) {
  const CsvTable table = parseCsv(readTextFile(csvFile), csvFile, /*textCellsAsMissing=*/true);
  std::string integrator;
  VerifyOptions opt = options;
  const std::string prov = provenancePathFor(csvFile);
  std::vector<std::string> notes;
  if (std::filesystem::exists(prov)) {
    std::ifstream in(prov);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    // The sidecar mgdriver writes, read by key (no regex: GCC 12's <regex> trips -Wmaybe-uninitialized
    // under the sanitizer build): where the value of "key" starts, or npos.
    auto valueOf = [&](const char* key) {
      std::string quoted(1, '"');
      quoted.append(key).push_back('"');
      const std::size_t at = text.find(quoted);
      const std::size_t colon = at == std::string::npos ? at : text.find(':', at);
      return colon == std::string::npos ? colon : colon + 1;
    };
    // "integrator": "NAME"
    if (const std::size_t v = valueOf("integrator"); v != std::string::npos) {
      const std::size_t open = text.find('"', v);
      const std::size_t close = open == std::string::npos ? open : text.find('"', open + 1);
      if (close != std::string::npos) {
        integrator = text.substr(open + 1, close - open - 1);
        notes.push_back("provenance " + prov + ": integrator " + integrator);
      }
    }
    // "rtol": NUMBER, the tolerance of an error-controlled run (incremental's rows carry no such promise).
    const std::size_t v = valueOf("rtol");
    if (!opt.runRtol && v != std::string::npos && !integrator.empty() && integrator != "incremental") {
      char* end = nullptr;
      const double rtol = std::strtod(text.c_str() + v, &end);
      if (end != text.c_str() + v && rtol > 0.0 && std::isfinite(rtol)) {
        opt.runRtol = rtol;
        notes.push_back("provenance " + prov + ": rtol " + fmt(rtol));
        // An absolute tolerance looser than rtol (atol is in units of each state's scale) is the promise.
        if (const std::size_t a = valueOf("atol"); a != std::string::npos) {
          char* aend = nullptr;
          const double atol = std::strtod(text.c_str() + a, &aend);
          if (aend != text.c_str() + a && atol > rtol && std::isfinite(atol)) {
            opt.runRtol = atol;
            notes.push_back("provenance " + prov + ": atol " + fmt(atol) + ", looser than rtol: the run's tolerance");
          }
        }
      }
    }
  }
  VerifyResult r = verifyTable(scene, table, csvFile, opt, integrator);
  r.notes.insert(r.notes.begin(), notes.begin(), notes.end());
  return r;
}

std::string verifyReport(const VerifyResult& r) {
  std::ostringstream o;
  std::size_t failed = 0, skippedN = 0, coarseN = 0;
  char line[512];
  std::snprintf(line, sizeof line, "%-17s %-14s %-14s %-5s %s\n", "check", "residual", "tolerance", "", "worst row");
  o << line;
  for (const auto& c : r.checks) {
    const std::string unit = c.unit.empty() ? "" : " " + c.unit;
    if (c.status == CheckStatus::Skipped) {
      ++skippedN;
      std::snprintf(line, sizeof line, "%-17s %-14s %-14s %-5s (%s)\n", c.name.c_str(), "-", "-", "SKIP", c.note.c_str());
      o << line;
      continue;
    }
    const std::string coarse = c.tooCoarse ? std::to_string(c.tooCoarse) + " row(s) or interval(s) too coarse to check, the first at row " +
                                                 std::to_string(c.firstCoarseRow) + ": " + c.coarseWhy
                                           : "";
    if (c.tooCoarse) ++coarseN;
    if (c.status == CheckStatus::TooCoarse) {
      std::snprintf(line, sizeof line, "%-17s %-14s %-14s %-5s (%s)\n", c.name.c_str(), "-", "-", "COARSE", coarse.c_str());
      o << line;
      if (!c.note.empty()) o << "                  " << c.note << "\n";
      continue;
    }
    if (c.status == CheckStatus::Fail) ++failed;
    std::snprintf(line, sizeof line, "%-17s %-14s %-14s %-5s (worst at t=%.6g s, row %zu; %zu checked)\n", c.name.c_str(),
                  (fmt(c.residual, "%.3g") + unit).c_str(), (fmt(c.tolerance, "%.3g") + unit).c_str(),
                  c.status == CheckStatus::Pass ? "PASS" : "FAIL", c.worstTime, c.worstRow, c.checked);
    o << line;
    if (!c.note.empty()) o << "                  " << c.note << "\n";
    if (c.tooCoarse) o << "                  not checked: " << coarse << "\n";
  }
  for (const auto& n : r.notes) o << "note: " << n << "\n";
  o << "verify: " << r.file << ": " << r.checks.size() << " checks, " << failed << " failed, " << skippedN << " skipped";
  if (coarseN) o << ", " << coarseN << " with rows too coarse to check (not a pass there)";
  o << "\n";
  return o.str();
}

}  // namespace mgd
