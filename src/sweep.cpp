#include "mgd/sweep.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "mgd/run/driver.hpp"
#include "mgd/io/csv.hpp"
#include "mgd/io/material_parser.hpp"
#include "mgd/units.hpp"

namespace mgd {

namespace {

double number(const std::string& s, const std::string& spec) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(v))
    throw InputError({}, "--param", "expected a number, got '" + s + "' in '" + spec + "'");
  return v;
}

std::string fmt17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v == 0.0 ? 0.0 : v);
  return b;
}

/// The shortest decimal that reads back as v (1.4, not 1.3999999999999999; 1500, not 1.5e+03: review 5):
/// parameter values.  std::to_chars without a precision gives the shortest round trip, in fixed or
/// scientific notation whichever is shorter.
std::string fmtShort(double v) {
  char b[40];
  const auto res = std::to_chars(b, b + sizeof b, v == 0.0 ? 0.0 : v);
  return std::string(b, res.ptr);
}

/// v rounded to 15 significant digits: START + i (STOP - START)/(COUNT - 1) lands on the decimal a
/// user means (1.34, not 1.3400000000000001) when it is within round-off of one.
double snap15(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.15g", v);
  return std::strtod(b, nullptr);
}

/// "F11".."F33" for row-major index 0..8 (built without operator+ on temporaries: GCC 12's
/// -Wrestrict false positive, GCC bug 105329).
std::string fName(int c) {
  std::string n(3, 'F');
  n[1] = static_cast<char>('1' + c / 3);
  n[2] = static_cast<char>('1' + c % 3);
  return n;
}

/// Append ",text" (again without operator+ on temporaries, for GCC 12's -Wrestrict).
void cell(std::string& row, const std::string& text) {
  row += ',';
  row += text;
}

std::string csvQuote(const std::string& s) {
  std::string o = "\"";
  for (char c : s) o += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

}  // namespace

SweepParam parseSweepParam(const std::string& spec) { return parseSweepParam(spec, SweepSampling::Grid); }

SweepParam parseSweepParam(const std::string& spec, SweepSampling sampling) {
  const bool lhs = sampling == SweepSampling::LatinHypercube;
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
    throw InputError({}, "--param", lhs ? "expected NAME=LO:HI (a range; --count N sets the members), got '" + spec + "'"
                                        : "expected NAME=START:STOP:COUNT or NAME=v1,v2,..., got '" + spec + "'");
  SweepParam p;
  p.name = spec.substr(0, eq);
  const std::string v = spec.substr(eq + 1);
  if (v.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(v);
    std::string part;
    while (std::getline(ss, part, ':')) parts.push_back(part);
    if (lhs) {  // a Latin hypercube samples a range; its member count is --count, not a per-parameter COUNT
      if (parts.size() == 3)
        throw InputError({}, "--param", "under --sample lhs a parameter is a range NAME=LO:HI and --count N sets the "
                                        "number of members; drop ':" + parts[2] + "' from '" + spec + "'");
      if (parts.size() != 2) throw InputError({}, "--param", "expected NAME=LO:HI (--sample lhs) in '" + spec + "'");
      p.lo = number(parts[0], spec);
      p.hi = number(parts[1], spec);
      if (!(p.hi > p.lo)) throw InputError({}, "--param", "the range needs LO < HI in '" + spec + "'");
      return p;
    }
    if (parts.size() != 3) throw InputError({}, "--param", "expected START:STOP:COUNT in '" + spec + "'");
    p.lo = number(parts[0], spec);
    p.hi = number(parts[1], spec);
    const double c = number(parts[2], spec);
    if (c < 1 || c != std::floor(c) || c > 1e7) throw InputError({}, "--param", "COUNT must be a whole number >= 1 in '" + spec + "'");
    const long n = static_cast<long>(c);
    for (long i = 0; i < n; ++i)
      p.values.push_back(n == 1 ? p.lo
                                : snap15(p.lo + (p.hi - p.lo) * static_cast<double>(i) / static_cast<double>(n - 1)));
  } else {
    if (lhs)
      throw InputError({}, "--param", "a value list cannot be Latin-hypercube sampled (it is not a range): give "
                                      "NAME=LO:HI, or use --sample grid for the values '" + spec + "'");
    std::stringstream ss(v);
    std::string part;
    while (std::getline(ss, part, ',')) p.values.push_back(number(part, spec));
    if (p.values.empty()) throw InputError({}, "--param", "no values in '" + spec + "'");
    p.lo = *std::min_element(p.values.begin(), p.values.end());
    p.hi = *std::max_element(p.values.begin(), p.values.end());
  }
  return p;
}

std::vector<std::vector<double>> sweepMembers(const std::vector<SweepParam>& params, SweepSampling sampling, long count,
                                              unsigned long long seed) {
  std::vector<std::vector<double>> members;
  if (params.empty()) return {{}};
  if (sampling == SweepSampling::Grid) {
    std::vector<std::size_t> idx(params.size(), 0);
    while (true) {
      std::vector<double> m;
      for (std::size_t k = 0; k < params.size(); ++k) m.push_back(params[k].values[idx[k]]);
      members.push_back(std::move(m));
      std::size_t k = params.size();
      while (k > 0) {
        --k;
        if (++idx[k] < params[k].values.size()) break;
        idx[k] = 0;
        if (k == 0) return members;
      }
    }
  }
  // Latin hypercube: stratum j of parameter k holds exactly one member; positions within a stratum and
  // the pairing of strata across parameters come from one seeded generator, so the sample is
  // reproducible and independent of how the members are later run.
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t N = static_cast<std::size_t>(count);
  members.assign(N, std::vector<double>(params.size(), 0.0));
  for (std::size_t k = 0; k < params.size(); ++k) {
    std::vector<std::size_t> perm(N);
    for (std::size_t i = 0; i < N; ++i) perm[i] = i;
    for (std::size_t i = N; i > 1; --i) {  // Fisher-Yates with the seeded generator (portable)
      const std::size_t j = static_cast<std::size_t>(u(rng) * static_cast<double>(i));
      std::swap(perm[i - 1], perm[std::min(j, i - 1)]);
    }
    for (std::size_t i = 0; i < N; ++i)
      members[i][k] = params[k].lo + (params[k].hi - params[k].lo) * (static_cast<double>(perm[i]) + u(rng)) / static_cast<double>(N);
  }
  return members;
}

std::vector<std::string> sweepParameterNames(const Scene& scene) {
  std::vector<std::string> names = materialKeywords();
  // Not suggested: S0, the deprecated alias of S1 (accepted, with a warning, but never the one to type).
  names.erase(std::remove(names.begin(), names.end(), std::string("S0")), names.end());
  names.push_back("Temperature");
  for (std::size_t k = 0; k < scene.path.segments.size(); ++k) {
    const std::string seg = "seg" + std::to_string(k + 1) + ".";
    names.push_back(seg + "duration");
    names.push_back(seg + "shock");
    for (int c = 0; c < 9; ++c) names.push_back(seg + fName(c));
    for (const char* s : kStressNames) names.push_back(seg + s);
  }
  return names;
}

Scene applySweepMember(const Scene& base, const std::vector<SweepParam>& params, const std::vector<double>& values) {
  Scene s = base;
  MaterialSpec* mat = nullptr;
  for (auto& m : s.materials)
    if (m.id == s.path.materialId) mat = &m;
  for (std::size_t k = 0; k < params.size(); ++k) {
    const std::string& name = params[k].name;
    const double v = values[k];
    if (iequals(name, "Temperature")) {
      s.path.T0 = v;
      if (!(v > 0.0)) throw InputError({}, name, "the temperature must be > 0 K");
      continue;
    }
    if (name.rfind("seg", 0) == 0 && name.find('.') != std::string::npos) {
      const std::string idx = name.substr(3, name.find('.') - 3), what = name.substr(name.find('.') + 1);
      std::size_t used = 0;
      long n = 0;
      try {
        n = std::stol(idx, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != idx.size() || n < 1 || static_cast<std::size_t>(n) > s.path.segments.size())
        throw InputError({}, name, "no segment " + idx + " (the path has " + std::to_string(s.path.segments.size()) + ")");
      Segment& seg = s.path.segments[static_cast<std::size_t>(n - 1)];
      if (iequals(what, "duration")) {
        if (!(v > 0.0)) throw InputError({}, name, "a duration must be > 0 s");
        seg.duration = v;
        seg.rateForm = Segment::RateForm::None;  // a duration given replaces one from a rate or target
        seg.untilComponent = -1;
        continue;
      }
      if (iequals(what, "shock")) {
        if (seg.kind != SegmentKind::Shock) throw InputError(seg.loc, name, "segment " + idx + " is not a Shock");
        seg.shockValue = seg.shockBy == ShockTarget::LongitudinalStress ? v * units::MPa : v;
        continue;
      }
      bool done = false;
      for (int c = 0; c < 9 && !done; ++c)
        if (iequals(what, fName(c))) {
          if (!seg.Ftarget[static_cast<std::size_t>(c)]) throw InputError(seg.loc, name, "segment " + idx + " has no target " + what);
          seg.Ftarget[static_cast<std::size_t>(c)] = v;
          done = true;
        }
      for (std::size_t j = 0; j < 6 && !done; ++j)
        if (iequals(what, kStressNames[j])) {
          if (!seg.stressTarget[j]) throw InputError(seg.loc, name, "segment " + idx + " has no target " + what);
          seg.stressTarget[j] = v * units::MPa;
          done = true;
        }
      if (!done) throw InputError({}, name, "unknown segment quantity '" + what + "'; expected duration, shock, Fij or sij");
      continue;
    }
    if (!mat || !setMaterialProperty(*mat, name, v))
      throw InputError({}, name, "not a property of material '" + (mat ? mat->id : s.path.materialId) + "' nor a path quantity" +
                                     (mat ? otherLawNote(mat->hardening, name) : std::string{}) +
                                     suggestion(name, sweepParameterNames(s)));
  }
  if (mat) validateMaterial(*mat);
  resolveRateDurations(s);  // a changed target changes the duration of a Ramp by rate
  validateScene(s);
  return s;
}

SweepSummary runSweep(const Scene& base, const std::vector<SweepParam>& params,
                      const std::vector<std::vector<double>>& members, const SweepOptions& opt,
                      const std::vector<std::size_t>& mineIn) {
  // One value per parameter and member: a name given twice would label the members with one --param's
  // values while the other's were applied (a review: S1=1.4:1.6:3 with S1=1:2:2 ran 6 members of 2 values).
  for (std::size_t i = 0; i < params.size(); ++i)
    for (std::size_t j = i + 1; j < params.size(); ++j)
      if (iequals(params[i].name, params[j].name))
        throw InputError({}, "--param", "'" + params[j].name + "' is given twice (parameters " + std::to_string(i + 1) +
                                            " and " + std::to_string(j + 1) + "): one --param per parameter");
  SweepSummary sum;
  const auto cols = csvColumns(false);
  const std::size_t nState = 23;  // t_s .. phi_J_kg: the required columns of SPEC §6
  std::string h = "member";
  for (const auto& p : params) h += "," + p.name;
  h += ",status,reason";
  for (std::size_t c = 0; c < nState; ++c) h += "," + cols[c];
  h += ",peak_abs_sxx_MPa,peak_p_MPa,peak_T_K,final_alpha";
  // Each shock's Us and up (Us_m_s_1, up_m_s_1, ... in path order): a Hugoniot from a sweep.
  std::size_t nShocks = 0;
  for (const auto& seg : base.path.segments) nShocks += seg.kind == SegmentKind::Shock ? 1 : 0;
  for (std::size_t k = 1; k <= nShocks; ++k) h += ",Us_m_s_" + std::to_string(k) + ",up_m_s_" + std::to_string(k);
  h += ",wall_s";
  if (opt.estimateError) h += ",error_estimate";
  // --sensitivity: the final state's derivatives, per parameter every final-state column but t_s.
  const std::vector<std::string>& sensParams = opt.run.sensitivities;
  for (const auto& p : sensParams)
    for (std::size_t c = 1; c < nState; ++c) {
      h += ',';
      h += sensitivityColumn(cols[c], p);
    }
  sum.header = h;
  sum.rows.assign(members.size(), std::string());
  std::vector<std::size_t> mine = mineIn;
  if (mine.empty())
    for (std::size_t i = 0; i < members.size(); ++i) mine.push_back(i);
  if (!opt.eachDir.empty()) std::filesystem::create_directories(opt.eachDir);

  std::vector<char> okOf(members.size(), 0);  // per member, by its one worker: 0 no file, 1 ok, 2 partial
  std::atomic<std::size_t> next{0}, done{0};
  std::atomic<long> failed{0};
  std::mutex progressMutex;
  const bool tty = ::isatty(::fileno(stderr)) == 1;
  auto lastLine = std::chrono::steady_clock::now();
  auto worker = [&]() {
    for (std::size_t w = next++; w < mine.size(); w = next++) {
      const std::size_t i = mine[w];
      std::string row = std::to_string(i);
      for (double v : members[i]) cell(row, fmtShort(v));
      const auto t0 = std::chrono::steady_clock::now();
      std::string status = "ok", reason, estimate;
      RunResult res;
      try {
        const Scene s = applySweepMember(base, params, members[i]);
        RunReport rep = runScene(s, opt.run);
        if (opt.onMember) opt.onMember(i, s, rep);
        if (opt.estimateError && rep.result.ok) {
          const ErrorEstimate e = estimateError(s, rep.options, rep);
          if (e.ok) estimate = fmt17(e.overall);
        }
        res = std::move(rep.result);
        if (!res.ok) status = "failed", reason = res.failure;
        if (!opt.eachDir.empty()) {
          char name[64];
          std::snprintf(name, sizeof name, "/member_%06zu%s.csv", i, res.ok ? "" : ".partial");
          writeFileAtomically(opt.eachDir + name, renderCsv(res.rows, s.path.hasShocks(), rep.physics.columns,
                                                            res.sensitivityParams));
          okOf[i] = res.ok ? 1 : 2;
        }
      } catch (const std::exception& e) {
        status = "failed";
        reason = e.what();
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      cell(row, status);
      cell(row, csvQuote(reason));
      if (!res.rows.empty()) {
        const auto v = csvValues(res.rows.back());
        for (std::size_t c = 0; c < nState; ++c) cell(row, fmt17(v[c]));
        double peakSxx = 0.0, peakP = -1e300, peakT = 0.0;
        for (const auto& r : res.rows) {
          peakSxx = std::max(peakSxx, std::abs(r.state.sigma()(0, 0)) * 1e-6);
          peakP = std::max(peakP, r.state.p * 1e-6);
          peakT = std::max(peakT, r.state.T);
        }
        for (double x : {peakSxx, peakP, peakT, res.rows.back().state.alpha}) cell(row, fmt17(x));
      } else {
        for (std::size_t c = 0; c < nState + 4; ++c) row += ",";
      }
      std::size_t shocksSeen = 0;  // a failed member leaves the shocks it did not reach empty
      for (std::size_t k = 0; k < res.rows.size(); ++k) {
        const auto& r = res.rows[k];
        // A shock split into an elastic precursor and a plastic wave has two rows: the segment's last is its wave.
        const bool precursor = k + 1 < res.rows.size() && res.rows[k + 1].shock && res.rows[k + 1].segment == r.segment;
        if (r.shock && !precursor && shocksSeen < nShocks) {
          cell(row, fmt17(r.Us));
          cell(row, fmt17(r.up));
          ++shocksSeen;
        }
      }
      for (; shocksSeen < nShocks; ++shocksSeen) row += ",,";
      char wb[32];
      std::snprintf(wb, sizeof wb, ",%.6g", wall);
      row += wb;
      if (opt.estimateError) row += "," + estimate;  // empty: no estimate (the run or its second run failed)
      const bool hasSens = res.ok && !res.rows.empty() && res.rows.back().sensitivities.size() == sensParams.size();
      for (std::size_t k = 0; k < sensParams.size(); ++k)
        for (std::size_t c = 1; c < nState; ++c) {
          if (hasSens) cell(row, fmt17(res.rows.back().sensitivities[k][c]));
          else row += ",";  // a failed member: none
        }
      if (status != "ok") ++failed;
      sum.rows[i] = std::move(row);
      const std::size_t d = ++done;
      if (opt.progress && (d % 10 == 0 || d == mine.size())) {
        std::lock_guard<std::mutex> lock(progressMutex);
        if (tty) {  // one line redrawn in place
          std::fprintf(stderr, "\rsweep: %zu/%zu members done", d, mine.size());
          if (d == mine.size()) std::fprintf(stderr, "\n");
        } else if (d == mine.size() || std::chrono::steady_clock::now() - lastLine > std::chrono::seconds(5)) {
          // a log: whole lines, at most one per 5 s and the last
          std::fprintf(stderr, "sweep: %zu/%zu members done\n", d, mine.size());
          lastLine = std::chrono::steady_clock::now();
        }
      }
    }
  };
  int jobs = opt.jobs > 0 ? opt.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::min<int>(jobs, static_cast<int>(std::max<std::size_t>(1, mine.size())));
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  sum.failed = failed;
  if (!opt.eachDir.empty()) {
    // DIR/members.csv: which file holds which member and its parameter values (`plot DIR` overlays
    // them with a legend of the values).  Under MPI each rank lists its own: members.partK.csv, K its
    // first member.
    std::string index = "member,file,status";
    for (const auto& p : params) cell(index, p.name);
    index += '\n';
    for (std::size_t i : mine) {
      char name[80];
      if (okOf[i] == 0) std::snprintf(name, sizeof name, "%zu,,failed", i);  // failed before any row
      else std::snprintf(name, sizeof name, "%zu,member_%06zu%s.csv,%s", i, i, okOf[i] == 1 ? "" : ".partial",
                         okOf[i] == 1 ? "ok" : "failed");
      index += name;
      for (double v : members[i]) cell(index, fmtShort(v));
      index += '\n';
    }
    const std::string file = mine.size() == members.size() ? "/members.csv"
                                                           : "/members.part" + std::to_string(mine.front()) + ".csv";
    writeFileAtomically(opt.eachDir + file, index);
  }
  return sum;
}

}  // namespace mgd
