#include <cctype>
#include "mgd/hugoniot.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

#include "mgd/hardening/johnson_cook.hpp"
#include "mgd/run/driver.hpp"
#include "mgd/integrate/shock.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/lexer.hpp"

namespace mgd {

namespace {

/// A shock row's jump quantity within this relative distance of its target is written as the target.
constexpr double kTargetEcho = 1e-10;

std::optional<double> meltTemperature(const MaterialSpec& m) {
  if (const auto* jc = std::get_if<JohnsonCookHardening>(&m.hardening)) return jc->Tm;
  return std::nullopt;
}

Segment shockSegment(ShockTarget by, double value, double rise, bool single) {
  Segment s;
  s.kind = SegmentKind::Shock;
  s.keyword = "Shock";
  s.shockBy = by;
  s.shockValue = value;
  s.duration = rise;
  s.shockSingle = single;
  return s;
}

HugoniotState stateOf(const OutputRow& r) {
  HugoniotState h;
  h.up = r.up;
  h.Us = r.Us;
  h.p = r.state.p;
  h.sigL = -r.state.sigma()(0, 0);
  h.eta = 1.0 - r.state.J();
  h.U = r.state.U;
  h.T = r.state.T;
  h.alpha = r.state.alpha;
  return h;
}

HugoniotPoint onePoint(const Scene& base, const HugoniotOptions& opt, double target, std::optional<double> Tm) {
  const auto t0 = std::chrono::steady_clock::now();
  HugoniotPoint pt;
  pt.target = target;
  auto fail = [&](const std::string& what, const std::string& why) {
    pt.ok = false;
    pt.message = what + ": " + why;
    return pt;
  };
  Scene sc = base;
  sc.path.segments = {shockSegment(opt.by, target, opt.rise, opt.single)};
  sc.path.output.mode = OutputControl::Mode::Rows;
  sc.path.output.rows = 2;
  if (opt.release) {
    Segment rel;
    rel.kind = SegmentKind::Ramp;
    rel.keyword = "Ramp";
    rel.duration = opt.releaseTime;
    rel.stressTarget[0] = 0.0;  // sxx -> 0 (mixed control: F11 free)
    sc.path.segments.push_back(rel);
    sc.path.output.rows = opt.releaseRows + 2;
  }
  const RunReport rep = runScene(sc, opt.run);
  if (!rep.result.ok) return fail("shock", rep.result.failure);
  const auto& rows = rep.result.rows;
  std::size_t last = rows.size();
  for (std::size_t i = 0; i < rows.size(); ++i)
    if (rows[i].shock) last = i;
  if (last == rows.size()) return fail("shock", "no shock row");
  pt.shock = stateOf(rows[last]);
  // The jump's condition holds to the shock solve's tolerance (up 600.00000000001 for --up 600, 5e-12
  // relative for a split point): where it agrees with the target to kTargetEcho, the target is written.
  const double reached = opt.by == ShockTarget::ParticleVelocity ? pt.shock.up
                         : opt.by == ShockTarget::LongitudinalStress ? pt.shock.sigL
                                                                      : pt.shock.eta;
  if (std::abs(reached - target) <= kTargetEcho * std::abs(target)) {
    if (opt.by == ShockTarget::ParticleVelocity) pt.shock.up = target;
    else if (opt.by == ShockTarget::LongitudinalStress) pt.shock.sigL = target;
    else pt.shock.eta = target;
  }
  pt.dUs = rows[last].dUs;
  if (last > 0 && rows[last - 1].shock) {
    pt.split = true;
    pt.UsPrecursor = rows[last - 1].Us;
    pt.upPrecursor = rows[last - 1].up;
    pt.sigLPrecursor = -rows[last - 1].state.sigma()(0, 0);
  }
  if (Tm) pt.melt = pt.shock.T >= *Tm ? 1 : 0;
  if (opt.release) {
    const double rho0 = sc.material().eos.rho0;
    double ufs = pt.shock.up;
    for (std::size_t i = last; i + 1 < rows.size(); ++i) {
      const double dS = -rows[i].state.sigma()(0, 0) + rows[i + 1].state.sigma()(0, 0);  // decrease of sigma_L
      const double dJ = rows[i + 1].state.J() - rows[i].state.J();
      ufs += std::sqrt(std::max(0.0, dS) * std::max(0.0, dJ) / rho0);
    }
    const PointState& e = rows.back().state;
    pt.released = true;
    pt.releaseJ = e.J();
    pt.releaseEta = 1.0 - e.J();
    pt.releaseT = e.T;
    pt.releaseU = e.U;
    pt.releaseAlpha = e.alpha;
    pt.releaseP = e.p;
    pt.ufs = ufs;
  }
  if (opt.reshock) {
    Scene rs = base;
    rs.path.segments = {shockSegment(opt.by, target, opt.rise, opt.single),
                        shockSegment(opt.by, target * *opt.reshock, opt.rise, opt.single)};
    if (opt.by == ShockTarget::Eta) rs.path.segments[1].shockValue = std::min(target * *opt.reshock, 0.999);
    rs.path.output.mode = OutputControl::Mode::Rows;
    rs.path.output.rows = 2;
    const RunReport rr = runScene(rs, opt.run);
    if (!rr.result.ok) return fail("reshock", rr.result.failure);
    pt.reshocked = true;
    pt.re = stateOf(rr.result.rows.back());
    if (Tm) pt.reMelt = pt.re.T >= *Tm ? 1 : 0;
  }
  pt.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return pt;
}

void num(std::string& out, double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, ",%.15g", v);
  out += buf;
}

/// Whether a line of the text starts (after blanks) with the word Path, any case, followed by a blank, a
/// quote or the line's end: the file has a path block.
bool hasPathLine(const std::string& text) {
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t j = i;
    while (j < text.size() && (text[j] == ' ' || text[j] == '\t')) ++j;
    if (j + 4 <= text.size()) {
      std::string w = text.substr(j, 4);
      for (char& c : w) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      const char after = j + 4 < text.size() ? text[j + 4] : '\n';
      if (w == "path" && (after == ' ' || after == '\t' || after == '"' || after == '\r' || after == '\n')) return true;
    }
    const std::size_t nl = text.find('\n', i);
    if (nl == std::string::npos) break;
    i = nl + 1;
  }
  return false;
}

}  // namespace

Scene hugoniotScene(const std::string& file, const std::string& materialId) {
  std::string text = readTextFile(file);
  const bool hasPath = hasPathLine(text);
  Scene sc;
  if (!hasPath) {
    // A materials file: a path block naming the material is appended (its segments are replaced per point).
    text += "\nPath" + (materialId.empty() ? std::string() : " \"" + materialId + "\"") + "\n  Shock up 1\nDone\n";
    sc = parseScene(text, file);
  } else {
    sc = parseScene(text, file);
    if (!materialId.empty()) {
      bool found = false;
      for (const auto& m : sc.materials) found = found || m.id == materialId;
      if (!found) throw InputError({file, 0}, "--material", "no material '" + materialId + "' in the file");
      sc.path.materialId = materialId;
    }
  }
  sc.path.rotation.reset();
  return sc;
}

std::vector<HugoniotPoint> computeHugoniot(const Scene& scene, const HugoniotOptions& given) {
  HugoniotOptions opt = given;
  if (!opt.run.precursors) opt.run.precursors = std::make_shared<PrecursorCache>();  // one precursor for all points
  Scene base = scene;
  const std::optional<double> Tm = meltTemperature(scene.material());
  if (opt.strengthless)
    for (auto& m : base.materials)
      if (m.id == scene.material().id) {
        m.G = 0.0;
        m.hardening = ElasticOnly{};
      }
  std::vector<double> targets;
  for (long i = 0; i < opt.count; ++i)
    targets.push_back(opt.count == 1 ? opt.from
                                     : opt.from + (opt.to - opt.from) * static_cast<double>(i) / static_cast<double>(opt.count - 1));
  std::vector<HugoniotPoint> pts(targets.size());
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const unsigned nth = static_cast<unsigned>(std::clamp<long>(opt.jobs > 0 ? opt.jobs : hw, 1, std::max<long>(1, opt.count)));
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i; (i = next++) < targets.size();) {
      try {
        pts[i] = onePoint(base, opt, targets[i], Tm);
      } catch (const std::exception& e) {
        pts[i].ok = false;
        pts[i].target = targets[i];
        pts[i].message = e.what();
      }
    }
  };
  std::vector<std::thread> th;
  for (unsigned k = 1; k < nth; ++k) th.emplace_back(worker);
  worker();
  for (auto& t : th) t.join();
  return pts;
}

std::string renderHugoniotCsv(const std::vector<HugoniotPoint>& pts, const HugoniotOptions& opt) {
  std::string out =
      "point,up_m_s,Us_m_s,Us_precursor_m_s,up_precursor_m_s,sigL_precursor_MPa,split,p_MPa,sigL_MPa,eta,U_J_kg,T_K,"
      "alpha,melt";
  if (opt.release) out += ",release_eta,release_T_K,release_U_J_kg,release_alpha,release_p_MPa,ufs_m_s,ufs_over_2up";
  if (opt.reshock)
    out += ",reshock_up_m_s,reshock_Us_m_s,reshock_p_MPa,reshock_sigL_MPa,reshock_eta,reshock_U_J_kg,reshock_T_K,"
           "reshock_alpha,reshock_melt";
  out += ",status,reason\n";
  const std::size_t nNum = 13 + (opt.release ? 7 : 0) + (opt.reshock ? 9 : 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const HugoniotPoint& p = pts[i];
    out += std::to_string(i + 1);
    if (!p.ok) {
      out += std::string(nNum, ',') + ",failed,\"";
      for (char c : p.message) out += c == '"' ? std::string("\"\"") : std::string(1, c);
      out += "\"\n";
      continue;
    }
    const HugoniotState& s = p.shock;
    num(out, s.up);
    num(out, s.Us);
    if (p.split) {
      num(out, p.UsPrecursor);
      num(out, p.upPrecursor);
      num(out, p.sigLPrecursor * 1e-6);
    } else {
      out += ",,,";
    }
    out += p.split ? ",1" : ",0";
    num(out, s.p * 1e-6);
    num(out, s.sigL * 1e-6);
    num(out, s.eta);
    num(out, s.U);
    num(out, s.T);
    num(out, s.alpha);
    out += ',';
    if (p.melt >= 0) out += std::to_string(p.melt);  // (not "," + to_string: GCC 12's -Wrestrict false positive)
    if (opt.release) {
      num(out, p.releaseEta);
      num(out, p.releaseT);
      num(out, p.releaseU);
      num(out, p.releaseAlpha);
      num(out, p.releaseP * 1e-6);
      num(out, p.ufs);
      num(out, p.ufs / (2.0 * s.up));
    }
    if (opt.reshock) {
      num(out, p.re.up);
      num(out, p.re.Us);
      num(out, p.re.p * 1e-6);
      num(out, p.re.sigL * 1e-6);
      num(out, p.re.eta);
      num(out, p.re.U);
      num(out, p.re.T);
      num(out, p.re.alpha);
      out += p.reMelt < 0 ? std::string(",") : "," + std::to_string(p.reMelt);
    }
    out += ",ok,\n";
  }
  return out;
}

std::vector<std::pair<double, double>> readUsUpData(const std::string& file) {
  const CsvTable t = parseCsv(readTextFile(file), file, true);
  double scale = 1.0;
  int iu = t.columnIndex("Up_km_s"), is = t.columnIndex("Us_km_s");
  if (iu >= 0 && is >= 0) {
    scale = 1e3;
  } else {
    iu = t.columnIndex("up_m_s");
    is = t.columnIndex("Us_m_s");
    if (iu < 0 || is < 0) {
      iu = t.columnIndex("up");
      is = t.columnIndex("Us");
    }
  }
  if (iu < 0 || is < 0)
    throw InputError({file, 1}, "--data",
                     "expected the columns Up_km_s and Us_km_s (Marsh format), up_m_s and Us_m_s, or up and Us (m/s)");
  std::vector<std::pair<double, double>> d;
  for (const auto& r : t.rows) {
    const double u = r[static_cast<std::size_t>(iu)] * scale, s = r[static_cast<std::size_t>(is)] * scale;
    if (std::isfinite(u) && std::isfinite(s)) d.emplace_back(u, s);
  }
  if (d.size() < 3) throw InputError({file, 1}, "--data", "fewer than 3 (up, Us) points");
  return d;
}

DataResiduals dataResiduals(const std::vector<HugoniotPoint>& pts, const std::vector<std::pair<double, double>>& data) {
  DataResiduals r;
  std::vector<std::pair<double, double>> m;
  double upSplit = -1.0;
  for (const auto& p : pts)
    if (p.ok) {
      m.emplace_back(p.shock.up, p.shock.Us);
      if (p.split) upSplit = std::max(upSplit, p.shock.up);
    }
  std::sort(m.begin(), m.end());
  if (m.size() < 2) return r;
  std::vector<double> x, y, res;
  for (const auto& [u, s] : data) {
    if (u < m.front().first || u > m.back().first) {
      ++r.outside;
      continue;
    }
    std::size_t j = 1;
    while (j + 1 < m.size() && m[j].first < u) ++j;
    const double model = m[j - 1].second + (m[j].second - m[j - 1].second) * (u - m[j - 1].first) / (m[j].first - m[j - 1].first);
    x.push_back(u);
    y.push_back(s);
    res.push_back(s - model);
  }
  r.n = x.size();
  if (r.n < 3) return r;
  const double n = static_cast<double>(r.n);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < r.n; ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  r.fitB = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  r.fitA = (sy - r.fitB * sx) / n;
  double sse = 0, ssm = 0, sum = 0, ssl = 0;
  for (std::size_t i = 0; i < r.n; ++i) {
    sse += std::pow(y[i] - r.fitA - r.fitB * x[i], 2);
    ssm += res[i] * res[i];
    sum += res[i];
    if (x[i] <= upSplit) {
      ssl += res[i] * res[i];
      ++r.nLow;
    }
  }
  const double s2 = sse / (n - 2.0);
  r.scatter = std::sqrt(s2);
  r.rms = std::sqrt(ssm / n);
  r.mean = sum / n;
  r.chi2 = ssm / s2;
  r.chi2q99 = n * std::pow(1.0 - 2.0 / (9.0 * n) + 2.3263 * std::sqrt(2.0 / (9.0 * n)), 3);  // Wilson-Hilferty
  if (r.nLow) r.rmsLow = std::sqrt(ssl / static_cast<double>(r.nLow));
  return r;
}

}  // namespace mgd
