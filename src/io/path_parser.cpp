#include "mgd/io/csv.hpp"
#include "mgd/io/lexer.hpp"
#include "mgd/io/material_parser.hpp"
#include "mgd/io/scene.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <sstream>
#include <cstdlib>
#include <filesystem>

#include "mgd/units.hpp"

namespace mgd {

namespace {

const std::vector<std::pair<std::string, std::string>>& pathHelp() {
  static const std::vector<std::pair<std::string, std::string>> h = {
      {"Path", "Path \"material-id\": starts the path block (the id may be omitted when the file has one material)"},
      {"Temperature", "Temperature T: initial and reference (stress-free) temperature, K (default 298)"},
      {"Thermal", "Thermal adiabatic|isothermal: thermal mode of every segment (default adiabatic)"},
      {"Steps", "Steps N: incremental step count for the whole path (default 10000; --steps overrides)"},
      {"Output", "Output every | Output rows N | Output times t1 t2 ...: which states become CSV rows"},
      {"Rotation", "Rotation RATE [axis x|y|z]: superpose a rigid rotation at RATE rad/s on the whole path"},
      {"Ramp", "Ramp DURATION|rate R|erate R {Fij v | sij v} [thermal MODE [v]]: F components linear in time to "
               "targets; a Cauchy stress target sij (MPa) frees the matching F component (mixed control); 'rate R' "
               "takes the duration a true strain rate R (1/s) needs, 'erate R' an engineering rate"},
      {"Hold", "Hold DURATION {sij v} [thermal MODE [v]]: F fixed for a time (stress targets free components)"},
      {"Velgrad", "Velgrad DURATION|until Fij V  Lij v ... [thermal MODE [v]]: constant velocity gradient L (1/s) "
                  "for DURATION s, or until F component Fij reaches V"},
      {"Include", "Include \"FILE\": read FILE's commands here (relative to this file, else MGD_MATERIAL_PATH)"},
      {"Shock", "Shock eta V | up V | stress V [rise T] [single]: Rankine-Hugoniot jump in uniaxial strain along x to a "
                "compression eta, particle velocity up (m/s) or longitudinal stress (MPa), over rise time T (s)"},
      {"Table", "Table FILE.csv [thermal MODE [v]]: F(t) (and T(t)) from a CSV with columns t_s, Fij..., T_K"},
      {"Reset", "Reset DURATION: a fresh sample (F = I, at rest, at the path temperature) replaces the point and holds"},
      {"Repeat", "Repeat N ... End: the segments in between, N times"},
      {"End", "End: closes a Repeat"},
      {"Done", "Done: ends the path block"},
  };
  return h;
}

std::vector<std::string> keywordsOf(const std::vector<std::pair<std::string, std::string>>& h) {
  std::vector<std::string> k;
  for (const auto& [name, help] : h) k.push_back(name);
  return k;
}

/// Default shock rise time, s: rate-dependent hardening needs a finite strain rate (SPEC §3.6).
constexpr double kDefaultShockRise = 1e-9;

/// "F11".."F33" for row-major index 0..8.
std::string fComponentName(int comp) {
  std::string n(3, 'F');
  n[1] = static_cast<char>('1' + comp / 3);
  n[2] = static_cast<char>('1' + comp % 3);
  return n;
}

int parseFComponent(const std::string& w, char letter) {
  if (w.size() == 3 && std::tolower(static_cast<unsigned char>(w[0])) == letter && w[1] >= '1' && w[1] <= '3' &&
      w[2] >= '1' && w[2] <= '3')
    return 3 * (w[1] - '1') + (w[2] - '1');
  return -1;
}

int parseStressComponent(const std::string& w) {
  for (std::size_t j = 0; j < kStressNames.size(); ++j)
    if (iequals(w, kStressNames[j])) return static_cast<int>(j);
  return -1;
}

/// "thermal MODE [value]" starting at args[a] == "thermal"; returns the index of the last consumed arg.
std::size_t parseThermalClause(const Command& c, std::size_t a, ThermalSpec& out, bool segmentLevel,
                               bool* heatIsRate = nullptr) {
  if (a + 1 >= c.args.size()) throw InputError(c.loc, c.keyword, "'thermal' needs a mode");
  const Token& t = c.args[++a];
  auto m = parseThermalMode(t.text);
  const std::vector<std::string> modes = segmentLevel
      ? std::vector<std::string>{"adiabatic", "isothermal", "temperature", "heating", "heatrate"}
      : std::vector<std::string>{"adiabatic", "isothermal"};
  const bool allowed = m && (segmentLevel || *m == ThermalMode::Adiabatic || *m == ThermalMode::Isothermal);
  if (!allowed)
    throw InputError(c.loc, c.keyword,
                     "unknown thermal mode '" + t.text + "'; expected " +
                         (segmentLevel ? "adiabatic, isothermal, temperature T, heating Q (J/kg) or heatrate W (W/kg)"
                                       : "adiabatic or isothermal (temperature and heating are per segment)") +
                         suggestion(t.text, modes));
  out.mode = *m;
  if (*m == ThermalMode::PrescribedTemperature || *m == ThermalMode::PrescribedHeating) {
    if (a + 1 >= c.args.size()) throw InputError(c.loc, c.keyword, "'thermal " + t.text + "' needs a value");
    const double v = parseNumber(c.args[++a], c, "the " + t.text + " value");
    if (*m == ThermalMode::PrescribedTemperature) {
      if (!(v > 0.0)) throw InputError(c.loc, c.keyword, "the prescribed temperature must be > 0 K");
      out.Tend = v;
    } else {
      out.heat = v;
      if (heatIsRate) *heatIsRate = iequals(t.text, "heatrate");
    }
  }
  return a;
}

Segment parseSegment(const Command& c, const std::string& baseDir) {
  Segment s;
  s.loc = c.loc;
  s.keyword = c.keyword;
  const std::string kw = c.keyword;
  if (iequals(kw, "Hold")) s.kind = SegmentKind::Hold;
  else if (iequals(kw, "Reset")) s.kind = SegmentKind::Reset;
  else if (iequals(kw, "Velgrad")) s.kind = SegmentKind::Velgrad;
  else if (iequals(kw, "Shock")) s.kind = SegmentKind::Shock;
  else if (iequals(kw, "Table")) s.kind = SegmentKind::Table;
  else s.kind = SegmentKind::Ramp;

  std::size_t a = 0;
  if (s.kind == SegmentKind::Shock) {
    if (c.args.size() < 2)
      throw InputError(c.loc, kw, "expected a target: 'Shock eta 0.1', 'Shock up 500' (m/s) or 'Shock stress 20000' (MPa)");
    const std::string& by = c.args[0].text;
    const double v = parseNumber(c.args[1], c, "the shock target");
    if (iequals(by, "eta")) {
      s.shockBy = ShockTarget::Eta;
      if (!(v > 0.0 && v < 1.0)) throw InputError(c.loc, kw, "the target eta must be in (0, 1)");
    } else if (iequals(by, "up")) {
      s.shockBy = ShockTarget::ParticleVelocity;
      if (!(v > 0.0)) throw InputError(c.loc, kw, "the target particle velocity must be > 0 m/s");
    } else if (iequals(by, "stress")) {
      s.shockBy = ShockTarget::LongitudinalStress;
      if (!(v > 0.0)) throw InputError(c.loc, kw, "the target longitudinal stress must be > 0 MPa (compression)");
    } else {
      throw InputError(c.loc, kw, "unknown shock target '" + by + "'; expected eta, up or stress" +
                                      suggestion(by, {"eta", "up", "stress"}));
    }
    s.shockValue = s.shockBy == ShockTarget::LongitudinalStress ? v * units::MPa : v;
    if (!std::isfinite(s.shockValue)) throw InputError(c.loc, kw, "the shock target is too large");
    s.duration = kDefaultShockRise;
    for (a = 2; a < c.args.size(); ++a) {
      if (iequals(c.args[a].text, "rise") && a + 1 >= c.args.size()) {
        throw InputError(c.loc, kw, "'rise' needs a value (s)");
      } else if (iequals(c.args[a].text, "rise")) {
        s.duration = parseNumber(c.args[++a], c, "the rise time (s)");
        if (!(s.duration > 0.0)) throw InputError(c.loc, kw, "the rise time must be > 0 s");
      } else if (iequals(c.args[a].text, "single")) {
        s.shockSingle = true;
      } else {
        throw InputError(c.loc, kw, "unexpected '" + c.args[a].text + "'; expected 'rise T' or 'single'" +
                                        suggestion(c.args[a].text, {"rise", "single"}));
      }
    }
    return s;
  }

  if (s.kind == SegmentKind::Table) {
    if (c.args.empty()) throw InputError(c.loc, kw, "expected a CSV file name: 'Table history.csv'");
    s.tableFile = c.args[0].text;
    const std::string full = (!s.tableFile.empty() && s.tableFile[0] == '/') || baseDir.empty()
                                 ? s.tableFile : baseDir + "/" + s.tableFile;
    std::string tableText;
    try {
      tableText = readTextFile(full);
    } catch (const InputError&) {
      throw InputError(c.loc, kw, "cannot read the table file '" + s.tableFile + "' (looked for '" + full + "')");
    }
    const CsvTable t = parseCsv(tableText, full);
    const int it = t.columnIndex("t_s");
    if (it < 0) throw InputError({full, 1}, "t_s", "the table needs a time column 't_s'");
    if (t.rows.size() < 2) throw InputError({full, 0}, "", "the table needs at least two rows");
    const int iT = t.columnIndex("T_K");
    bool anyF = false;
    for (int comp = 0; comp < 9; ++comp) {
      const std::string name = fComponentName(comp);
      s.tableHasF[static_cast<std::size_t>(comp)] = t.columnIndex(name) >= 0;
      anyF = anyF || s.tableHasF[static_cast<std::size_t>(comp)];
    }
    if (!anyF && iT < 0) throw InputError({full, 1}, "", "the table has no F11..F33 or T_K column");
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      for (std::size_t cc = 0; cc < t.rows[r].size(); ++cc)
        if (!std::isfinite(t.rows[r][cc]))
          throw InputError({full, static_cast<int>(r) + 2}, t.columns[cc], "expected a finite number");
      const double tr = t.rows[r][static_cast<std::size_t>(it)];
      if (r == 0 && tr != 0.0) throw InputError({full, 2}, "t_s", "the first time must be 0 (times are relative to the segment start)");
      if (r > 0 && !(tr > s.tableTime.back()))
        throw InputError({full, static_cast<int>(r) + 2}, "t_s", "times must be increasing");
      s.tableTime.push_back(tr);
      std::array<double, 9> F{};
      for (int comp = 0; comp < 9; ++comp) {
        const std::string name = fComponentName(comp);
        const int ic = t.columnIndex(name);
        F[static_cast<std::size_t>(comp)] = ic >= 0 ? t.rows[r][static_cast<std::size_t>(ic)] : 0.0;
      }
      s.tableF.push_back(F);
      if (iT >= 0) {
        const double T = t.rows[r][static_cast<std::size_t>(iT)];
        if (!(T > 0.0)) throw InputError({full, static_cast<int>(r) + 2}, "T_K", "temperatures must be > 0 K");
        s.tableTemperature.push_back(T);
      }
    }
    s.duration = s.tableTime.back();
    a = 1;
  } else if (s.kind == SegmentKind::Ramp && !c.args.empty() &&
             (iequals(c.args[0].text, "rate") || iequals(c.args[0].text, "erate"))) {
    // 'Ramp rate R Fij V': the duration a constant true strain rate R takes from the start F to the
    // targets; 'Ramp erate R ...': at the engineering rate R = |dFij/dt| (resolveRateDurations).
    s.rateForm = iequals(c.args[0].text, "rate") ? Segment::RateForm::True : Segment::RateForm::Engineering;
    if (c.args.size() < 2) throw InputError(c.loc, kw, "'" + c.args[0].text + "' needs a strain rate (1/s)");
    s.rate = parseNumber(c.args[1], c, "the strain rate (1/s)");
    if (!(s.rate > 0.0)) throw InputError(c.loc, kw, "the strain rate must be > 0 /s (the targets give the direction)");
    s.duration = 1.0;  // until resolved
    a = 2;
  } else if (s.kind == SegmentKind::Velgrad && !c.args.empty() && iequals(c.args[0].text, "until")) {
    // 'Velgrad until Fij V L...': the duration is the first time F(t)_ij = exp(L t) F0 reaches V.
    if (c.args.size() < 3) throw InputError(c.loc, kw, "expected 'Velgrad until Fij VALUE Lij RATE ...'");
    s.untilComponent = parseFComponent(c.args[1].text, 'f');
    if (s.untilComponent < 0)
      throw InputError(c.loc, kw, "expected an F component (F11..F33) after 'until', got '" + c.args[1].text + "'");
    s.untilValue = parseNumber(c.args[2], c, "the target of " + c.args[1].text);
    s.duration = 1.0;  // until resolved
    a = 3;
  } else {
    if (c.args.empty())
      throw InputError(c.loc, kw, "expected a duration in seconds first, e.g. '" + kw + " 1e-4" +
                                      (s.kind == SegmentKind::Ramp ? " F11 0.9'" : "'"));
    s.duration = parseNumber(c.args[0], c, "the duration (s)");
    if (!(s.duration > 0.0)) throw InputError(c.loc, kw, "the duration must be > 0 s");
    a = 1;
  }
  bool anyTarget = false;
  std::vector<int> givenL;
  for (; a < c.args.size(); ++a) {
    const std::string& w = c.args[a].text;
    if (iequals(w, "thermal") && s.kind != SegmentKind::Reset) {
      if (s.thermal) throw InputError(c.loc, kw, "'thermal' is given twice");
      ThermalSpec th;
      bool rate = false;
      a = parseThermalClause(c, a, th, true, &rate);
      if (rate && (s.rateForm != Segment::RateForm::None || s.untilComponent >= 0))
        throw InputError(c.loc, kw, "'thermal heatrate' needs a duration given in seconds (this one comes from a rate "
                                    "or target); use 'thermal heating Q' (J/kg over the segment)");
      if (rate) th.heat *= s.duration;  // W/kg -> J/kg over the segment
      if (!std::isfinite(th.heat)) throw InputError(c.loc, kw, "the heat supplied over the segment is too large");
      s.thermal = th;
      continue;
    }
    const int fc = s.kind == SegmentKind::Ramp ? parseFComponent(w, 'f') : -1;
    const int lc = s.kind == SegmentKind::Velgrad ? parseFComponent(w, 'l') : -1;
    const int sc = (s.kind == SegmentKind::Ramp || s.kind == SegmentKind::Hold) ? parseStressComponent(w) : -1;
    if (fc < 0 && lc < 0 && sc < 0) {
      std::vector<std::string> opts = {"thermal"};
      std::string expected;
      if (s.kind == SegmentKind::Ramp) {
        for (const char* f : {"F11", "F12", "F13", "F21", "F22", "F23", "F31", "F32", "F33"}) opts.emplace_back(f);
        expected = "an F component (F11..F33) or a stress component (sxx syy szz syz sxz sxy) with its target, or 'thermal MODE'";
      } else if (s.kind == SegmentKind::Velgrad) {
        for (const char* f : {"L11", "L12", "L13", "L21", "L22", "L23", "L31", "L32", "L33"}) opts.emplace_back(f);
        expected = "a velocity-gradient component (L11..L33) with its value (1/s), or 'thermal MODE'";
      } else if (s.kind == SegmentKind::Hold) {
        expected = "a stress component (sxx ... sxy) with its target, or 'thermal MODE'";
      } else if (s.kind == SegmentKind::Table) {
        expected = "'thermal MODE' after the file name";
      } else {
        expected = "nothing after the duration";
      }
      if (s.kind == SegmentKind::Ramp || s.kind == SegmentKind::Hold)
        for (const char* n : kStressNames) opts.emplace_back(n);
      throw InputError(c.loc, kw, "unexpected '" + w + "'; expected " + expected + suggestion(w, opts));
    }
    if (a + 1 >= c.args.size()) throw InputError(c.loc, kw, "'" + w + "' needs a value");
    const double v = parseNumber(c.args[++a], c, w);
    if (fc >= 0) {
      auto& slot = s.Ftarget[static_cast<std::size_t>(fc)];
      if (slot) throw InputError(c.loc, kw, "'" + w + "' is given twice");
      slot = v;
    } else if (lc >= 0) {
      if (std::find(givenL.begin(), givenL.end(), lc) != givenL.end())
        throw InputError(c.loc, kw, "'" + w + "' is given twice");
      givenL.push_back(lc);
      s.L(lc / 3, lc % 3) = v;
    } else {
      auto& slot = s.stressTarget[static_cast<std::size_t>(sc)];
      if (slot) throw InputError(c.loc, kw, "'" + w + "' is given twice");
      slot = v * units::MPa;
      if (!std::isfinite(*slot)) throw InputError(c.loc, kw, "'" + w + "' is too large");
    }
    anyTarget = true;
  }
  for (std::size_t j = 0; j < 6; ++j)
    if (s.stressTarget[j] && s.Ftarget[static_cast<std::size_t>(kStressComponentF[j])])
      throw InputError(c.loc, kw,
                       std::string("'") + kStressNames[j] + "' and the F component it frees are both prescribed");
  if (s.kind == SegmentKind::Ramp && !anyTarget)
    throw InputError(c.loc, kw, "a Ramp needs at least one F or stress target (use Hold to keep F fixed)");
  if (s.rateForm != Segment::RateForm::None &&
      std::none_of(s.Ftarget.begin(), s.Ftarget.end(), [](const auto& v) { return v.has_value(); }))
    throw InputError(c.loc, kw, "a Ramp by 'rate' needs an F target (Fij VALUE) to take its duration from");
  if (s.untilComponent >= 0 && givenL.empty())
    throw InputError(c.loc, kw, "'Velgrad until' needs the velocity gradient (Lij RATE ...)");
  return s;
}

void parseOutput(const Command& c, OutputControl& out) {
  out.loc = c.loc;
  if (c.args.empty()) throw InputError(c.loc, c.keyword, "expected 'every', 'rows N' or 'times t1 t2 ...'");
  const std::string& mode = c.args[0].text;
  if (iequals(mode, "every")) {
    if (c.args.size() != 1) throw InputError(c.loc, c.keyword, "'Output every' takes no value");
    out.mode = OutputControl::Mode::EveryStep;
  } else if (iequals(mode, "rows")) {
    if (c.args.size() != 2) throw InputError(c.loc, c.keyword, "expected 'Output rows N'");
    out.mode = OutputControl::Mode::Rows;
    const double rows = parseNumber(c.args[1], c, "the row count");
    if (rows < 2 || rows != std::floor(rows) || rows > 1e9)
      throw InputError(c.loc, c.keyword, "'Output rows' needs a whole number >= 2 (the start and the end), got '" +
                                             c.args[1].text + "'");
    out.rows = static_cast<long>(rows);
  } else if (iequals(mode, "times")) {
    if (c.args.size() < 2) throw InputError(c.loc, c.keyword, "expected 'Output times t1 t2 ...'");
    out.mode = OutputControl::Mode::Times;
    out.times.clear();
    for (std::size_t a = 1; a < c.args.size(); ++a) {
      const double t = parseNumber(c.args[a], c, "an output time (s)");
      if (t < 0.0) throw InputError(c.loc, c.keyword, "output times must be >= 0");
      if (!out.times.empty() && t <= out.times.back())
        throw InputError(c.loc, c.keyword, "output times must be increasing ('" + c.args[a].text + "')");
      out.times.push_back(t);
    }
  } else {
    throw InputError(c.loc, c.keyword, "unknown output mode '" + mode + "'; expected every, rows or times" +
                                           suggestion(mode, {"every", "rows", "times"}));
  }
}

/// Limits that keep a path file's expansion bounded in memory and time (fuzzing found both).
constexpr int kMaxRepeatDepth = 100;
constexpr double kMaxPathSize = 1e6;  ///< segments plus table rows after Repeat expansion

double pathSize(const std::vector<Segment>& segs) {
  double n = 0.0;
  for (const auto& s : segs) n += static_cast<double>(std::max<std::size_t>(1, s.tableTime.size()));
  return n;
}

bool isSegmentKeyword(const std::string& k) {
  for (const char* s : {"Ramp", "Hold", "Velgrad", "Shock", "Table", "Reset"})
    if (iequals(k, s)) return true;
  return false;
}

/// Segments up to 'End' (inside a Repeat, depth > 0) or 'Done' (depth 0).
void parseSegments(const std::vector<Command>& cmds, std::size_t& i, const Command& head, int depth,
                   const std::string& baseDir, std::vector<Segment>& out) {
  double outSize = pathSize(out);
  for (; i < cmds.size(); ++i) {
    const Command& c = cmds[i];
    if (iequals(c.keyword, "Done")) {
      if (depth > 0) throw InputError(c.loc, c.keyword, "the Repeat on line " + std::to_string(head.loc.line) + " has no 'End'");
      return;
    }
    if (iequals(c.keyword, "End")) {
      if (depth == 0) throw InputError(c.loc, c.keyword, "'End' without a Repeat");
      return;
    }
    if (isSegmentKeyword(c.keyword)) {
      out.push_back(parseSegment(c, baseDir));
      outSize += pathSize({out.back()});
      if (outSize > kMaxPathSize)
        throw InputError(c.loc, c.keyword, "the path holds more than 1e6 segments and table rows");
      continue;
    }
    if (iequals(c.keyword, "Repeat")) {
      if (c.args.size() != 1) throw InputError(c.loc, c.keyword, "expected 'Repeat N'");
      if (depth >= kMaxRepeatDepth)
        throw InputError(c.loc, c.keyword, "Repeat blocks nest deeper than " + std::to_string(kMaxRepeatDepth));
      const long n = parseCount(c.args[0], c, "the repeat count");
      std::vector<Segment> body;
      ++i;
      parseSegments(cmds, i, c, depth + 1, baseDir, body);
      if (i >= cmds.size()) throw InputError(c.loc, c.keyword, "the Repeat has no 'End'");
      if (body.empty()) throw InputError(c.loc, c.keyword, "the Repeat holds no segments");
      const double added = static_cast<double>(n) * pathSize(body);
      if (added + outSize > kMaxPathSize)
        throw InputError(c.loc, c.keyword, "the path expands to more than 1e6 segments and table rows");
      for (long r = 0; r < n; ++r) out.insert(out.end(), body.begin(), body.end());
      outSize += added;
      continue;
    }
    if (iequals(c.keyword, "Temperature") || iequals(c.keyword, "Thermal") || iequals(c.keyword, "Steps") ||
        iequals(c.keyword, "Output") || iequals(c.keyword, "Rotation"))
      throw InputError(c.loc, c.keyword, "path settings must come before the first segment");
    if (iequals(c.keyword, "Material") || iequals(c.keyword, "Path"))
      throw InputError(c.loc, c.keyword, "the path (line " + std::to_string(head.loc.line) + ") has no 'Done' before this line");
    throw InputError(c.loc, c.keyword, "unknown path keyword" + suggestion(c.keyword, keywordsOf(pathHelp())));
  }
}

PathSpec parsePathBlock(const std::vector<Command>& cmds, std::size_t& i, const std::string& baseDir) {
  const Command& head = cmds[i];
  PathSpec p;
  p.loc = head.loc;
  if (head.args.size() > 1) throw InputError(head.loc, head.keyword, "expected at most one argument, the material id");
  if (!head.args.empty()) p.materialId = head.args[0].text;
  std::vector<std::string> seen;
  auto once = [&](const Command& c) {
    for (const auto& s : seen)
      if (iequals(s, c.keyword)) throw InputError(c.loc, c.keyword, "is repeated in the path");
    seen.push_back(c.keyword);
  };
  for (++i; i < cmds.size(); ++i) {
    const Command& c = cmds[i];
    if (iequals(c.keyword, "Done") || isSegmentKeyword(c.keyword) || iequals(c.keyword, "Repeat") ||
        iequals(c.keyword, "End"))
      break;
    if (iequals(c.keyword, "Temperature")) {
      once(c);
      if (c.args.size() != 1) throw InputError(c.loc, c.keyword, "expected one temperature in K");
      p.T0 = parseNumber(c.args[0], c, "the temperature (K)");
      p.T0loc = c.loc;
      if (!(p.T0 > 0.0)) throw InputError(c.loc, c.keyword, "the temperature must be > 0 K");
    } else if (iequals(c.keyword, "Thermal")) {
      once(c);
      if (c.args.size() != 1) throw InputError(c.loc, c.keyword, "expected one mode: adiabatic or isothermal");
      Command tc = c;
      tc.args.insert(tc.args.begin(), Token{"thermal", false});
      parseThermalClause(tc, 0, p.thermal, false);
    } else if (iequals(c.keyword, "Steps")) {
      once(c);
      if (c.args.size() != 1) throw InputError(c.loc, c.keyword, "expected one step count");
      p.steps = parseCount(c.args[0], c, "the step count");
    } else if (iequals(c.keyword, "Output")) {
      once(c);
      parseOutput(c, p.output);
    } else if (iequals(c.keyword, "Rotation")) {
      once(c);
      if (c.args.empty()) throw InputError(c.loc, c.keyword, "expected 'Rotation RATE [axis x|y|z]' (rad/s)");
      RigidRotation r;
      r.rate = parseNumber(c.args[0], c, "the rotation rate (rad/s)");
      if (c.args.size() == 3 && iequals(c.args[1].text, "axis")) {
        const std::string& ax = c.args[2].text;
        if (iequals(ax, "x")) r.axis = 0;
        else if (iequals(ax, "y")) r.axis = 1;
        else if (iequals(ax, "z")) r.axis = 2;
        else throw InputError(c.loc, c.keyword, "the axis must be x, y or z");
      } else if (c.args.size() != 1) {
        throw InputError(c.loc, c.keyword, "expected 'Rotation RATE [axis x|y|z]'");
      }
      p.rotation = r;
    } else if (iequals(c.keyword, "Material") || iequals(c.keyword, "Path")) {
      throw InputError(c.loc, c.keyword, "the path (line " + std::to_string(head.loc.line) + ") has no 'Done' before this line");
    } else {
      throw InputError(c.loc, c.keyword, "unknown path keyword" + suggestion(c.keyword, keywordsOf(pathHelp())));
    }
  }
  parseSegments(cmds, i, head, 0, baseDir, p.segments);
  if (i >= cmds.size()) throw InputError(head.loc, head.keyword, "the path has no closing 'Done'");
  ++i;
  if (p.segments.empty()) throw InputError(head.loc, head.keyword, "the path has no segments (Ramp, Hold, ...)");
  if (!std::isfinite(p.duration()))
    throw InputError(head.loc, head.keyword, "the segment durations add up to more than a finite time");
  return p;
}

/// The least value of det F(w) on w in [0, 1] for F(w) = FA + w (FB - FA): det is a cubic in w, so
/// its minimum is at an end or at a root of its derivative (exact, unlike sampling).
double minDetLinear(const Mat3& FA, const Mat3& FB) {
  auto det = [&](double w) { return (FA + w * (FB - FA)).determinant(); };
  // Cubic coefficients from values at w = 0, 1/3, 2/3, 1 (exact for a cubic up to round-off).
  const double f0 = det(0.0), f1 = det(1.0 / 3.0), f2 = det(2.0 / 3.0), f3 = det(1.0);
  const double c3 = 4.5 * (f3 - 3.0 * f2 + 3.0 * f1 - f0);
  const double c2 = 9.0 * (f2 - 2.0 * f1 + f0) / 2.0 - c3;
  const double c1 = f3 - f0 - c2 - c3;
  double least = std::min(f0, f3);
  // derivative 3 c3 w^2 + 2 c2 w + c1 = 0
  const double A = 3.0 * c3, B = 2.0 * c2, C = c1;
  // Stable roots of A w^2 + B w + C (A may vanish to round-off when det F is only quadratic in w).
  std::vector<double> roots;
  const double disc = B * B - 4.0 * A * C;
  if (disc >= 0.0) {
    const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
    if (q != 0.0) roots.push_back(C / q);
    if (A != 0.0) roots.push_back(q / A);
  }
  for (double w : roots)
    if (w > 0.0 && w < 1.0) least = std::min(least, det(w));
  return least;
}

}  // namespace

void resolveRateDurations(Scene& scene) {
  PathSpec& p = scene.path;
  Mat3 F = Mat3::Identity();
  std::array<bool, 9> known;  // F component known before the run at the current segment's start
  known.fill(true);
  const auto allKnown = [&] { return std::all_of(known.begin(), known.end(), [](bool b) { return b; }); };
  double t = 0.0;
  for (std::size_t k = 0; k < p.segments.size(); ++k) {
    Segment& seg = p.segments[k];
    if (seg.kind == SegmentKind::Reset) {
      F = Mat3::Identity();
      known.fill(true);
    }
    if (seg.rateForm != Segment::RateForm::None) {
      double d = 0.0;
      std::string startWords;  // "F11 0.9 -> 0.8" for the message below
      for (int c = 0; c < 9; ++c) {
        const auto& target = seg.Ftarget[static_cast<std::size_t>(c)];
        if (!target) continue;
        const std::string name = fComponentName(c);
        if (!known[static_cast<std::size_t>(c)])
          throw InputError(seg.loc, seg.keyword, "'rate' needs " + name + " at the segment's start, which the material's "
                                                 "response sets (after stress control or a shock); give a duration");
        const double F0 = F(c / 3, c % 3), F1 = *target;
        std::ostringstream w;
        w << (startWords.empty() ? "" : ", ") << name << " " << F0 << " -> " << F1;
        startWords += w.str();
        const bool diagonal = c % 4 == 0;
        if (seg.rateForm == Segment::RateForm::True && diagonal) {
          if (!(F0 > 0.0 && F1 > 0.0))
            throw InputError(seg.loc, seg.keyword, "a true strain rate needs " + name + " > 0 at the start and the target");
          d = std::max(d, std::abs(std::log(F1 / F0)) / seg.rate);
        } else {  // engineering form, and the shear components (F12 ...) in both forms: |dFij/dt| = rate
          d = std::max(d, std::abs(F1 - F0) / seg.rate);
        }
      }
      if (!(d > 0.0) || !std::isfinite(d))
        throw InputError(seg.loc, seg.keyword, "the F targets equal the start values (" + startWords +
                                                   "): a rate gives no duration (use Hold)");
      seg.duration = d;
    }
    if (seg.untilComponent >= 0) {
      const int c = seg.untilComponent;
      const std::string name = fComponentName(c);
      if (!allKnown())
        throw InputError(seg.loc, seg.keyword, "'until' needs F at the segment's start, which the material's response "
                                               "sets (after stress control or a shock); give a duration");
      const double F0 = F(c / 3, c % 3), V = seg.untilValue;
      const double rate0 = (seg.L * F)(c / 3, c % 3);
      if (V == F0) throw InputError(seg.loc, seg.keyword, name + " is already at the target: no duration");
      if (!(rate0 != 0.0) || (V - F0) * rate0 < 0.0)
        throw InputError(seg.loc, seg.keyword, "L moves " + name + " away from (or not toward) the target " +
                                                   std::to_string(V) + " at the segment's start");
      // The first crossing: march in steps of tau0/32 (tau0 the linear estimate) up to 64 tau0, then bisect.
      const double tau0 = std::abs(V - F0) / std::abs(rate0);
      Segment probe = seg;
      probe.duration = 65.0 * tau0;
      const SegmentPlan plan(probe, p.thermal, F, Mat3::Zero(), p.T0, 0.0);
      const auto g = [&](double tau) { return plan.Fprescribed(tau)(c / 3, c % 3) - V; };
      const double g0 = g(0.0);
      double lo = 0.0, hi = -1.0;
      for (int step = 1; step <= 32 * 64; ++step) {
        const double tau = tau0 * step / 32.0;
        if (g(tau) * g0 <= 0.0) {
          hi = tau;
          break;
        }
        lo = tau;
      }
      if (hi < 0.0)
        throw InputError(seg.loc, seg.keyword, name + " does not reach the target within 64 times the linear estimate "
                                                      "|target - start| / |(L F)ij|; give a duration");
      for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (g(mid) * g0 <= 0.0 ? hi : lo) = mid;
      }
      seg.duration = hi;
    }
    // Advance the start F and what is known of it.
    if (seg.kind == SegmentKind::Shock) {
      if (seg.shockBy == ShockTarget::Eta && allKnown() && F.determinant() > 0.0)
        F(0, 0) *= (1.0 - seg.shockValue) / F.determinant();
      else
        known[0] = false;
    } else {
      const bool wasAll = allKnown();
      const SegmentPlan plan(p, k, F, Mat3::Zero(), p.T0, t);
      const Mat3 Fend = plan.Fprescribed(t + seg.duration);
      for (int c : plan.freeComponents()) known[static_cast<std::size_t>(c)] = false;
      if (seg.kind == SegmentKind::Velgrad && !wasAll) known.fill(false);
      F = Fend;
    }
    t += seg.duration;
  }
}

/// Checks that need both the material and the path.
void validateScene(const Scene& s) {
  const MaterialSpec& m = s.material();
  const PathSpec& p = s.path;
  if (const auto* jc = std::get_if<JohnsonCookHardening>(&m.hardening); jc && !(jc->Tm > p.T0)) {
    std::ostringstream o;
    o << "Tmjc = " << jc->Tm << " K must exceed the reference temperature " << p.T0 << " K";
    if (p.T0loc.line > 0) o << " (Temperature, line " << p.T0loc.line << ")";
    throw InputError(m.locOf("tmjc"), "Tmjc", o.str());
  }
  if (p.output.mode == OutputControl::Mode::Times && p.output.times.back() > p.duration() * (1.0 + 1e-12)) {
    std::ostringstream o;
    o << "output time " << p.output.times.back() << " s is after the end of the path (" << p.duration() << " s)";
    throw InputError(p.output.loc, "Output", o.str());
  }
  // det F > 0 and the compression limit along every segment whose F is known before the run: all
  // segments up to the first stress-controlled one or a shock to a velocity or stress target (after
  // those, F depends on the material's response and the run checks it).
  const double etaMax = m.eos.etaMax();
  Mat3 F = Mat3::Identity();
  double t = 0.0;
  bool known = true;  // F at the segment start is known (until stress control or a non-eta shock; Reset restores it)
  for (std::size_t k = 0; k < p.segments.size(); ++k) {
    const Segment& seg = p.segments[k];
    std::ostringstream o;
    o.precision(6);
    if (seg.kind == SegmentKind::Shock) {
      if (seg.shockValue >= etaMax && seg.shockBy == ShockTarget::Eta) {
        o << "the shock target eta = " << seg.shockValue << " is beyond the compression limit eta_max = " << etaMax
          << " of material '" << m.id << "'";
        throw InputError(seg.loc, seg.keyword, o.str());
      }
      if (seg.shockBy != ShockTarget::Eta || !known) {
        known = false;
        t += seg.duration;
        continue;
      }
      if (1.0 - seg.shockValue >= F.determinant()) {
        o << "a shock must compress: eta = " << seg.shockValue << " is not beyond the current eta = " << 1.0 - F.determinant();
        throw InputError(seg.loc, seg.keyword, o.str());
      }
      F(0, 0) *= (1.0 - seg.shockValue) / F.determinant();
      t += seg.duration;
      continue;
    }
    if (seg.kind == SegmentKind::Reset) {
      F = Mat3::Identity();
      known = true;
    }
    const SegmentPlan plan(p, k, F, Mat3::Zero(), p.T0, t);
    if (!plan.freeComponents().empty()) known = false;
    if (!known) {
      t += seg.duration;
      continue;
    }
    if (seg.kind == SegmentKind::Table) {
      const Mat3 F0 = plan.Fprescribed(t);
      if ((F0 - F).cwiseAbs().maxCoeff() > 1e-9) {
        o << "the table's first row F differs from the F where the previous segment ends (max difference "
          << (F0 - F).cwiseAbs().maxCoeff() << ")";
        throw InputError(seg.loc, seg.keyword, o.str());
      }
    }
    // Least det F along the segment: exact for linear pieces (Ramp, each Table interval); a Velgrad
    // segment has det F = det F0 exp(tr L t), monotone, so its ends decide.
    std::vector<double> knots = {0.0, seg.duration};
    if (seg.kind == SegmentKind::Table) knots = seg.tableTime;
    for (std::size_t j = 1; j < knots.size(); ++j) {
      const Mat3 Fa = plan.Fprescribed(t + knots[j - 1]), Fb = plan.Fprescribed(t + knots[j]);
      const double J = seg.kind == SegmentKind::Velgrad ? std::min(Fa.determinant(), Fb.determinant())
                                                        : minDetLinear(Fa, Fb);
      // J falls continuously, so the compression limit (J = 1 - eta_max > 0) comes before det F = 0.
      if (1.0 - J >= etaMax) {
        o << "the prescribed F compresses to eta = " << 1.0 - J << ", beyond the compression limit eta_max = "
          << etaMax << " of material '" << m.id << "' (1 - S1 eta - S2 eta^2 - S3 eta^3 = 0)";
        throw InputError(seg.loc, seg.keyword, o.str());
      }
      if (!(J > 0.0)) {
        o << "det F = " << J << " <= 0 along this segment (F must stay invertible)";
        throw InputError(seg.loc, seg.keyword, o.str());
      }
    }
    F = plan.Fprescribed(t + seg.duration);
    t += seg.duration;
  }
}


const MaterialSpec& Scene::material() const {
  for (const auto& m : materials)
    if (m.id == path.materialId) return m;
  return materials.front();  // validated by parseScene: never reached with an unknown id
}

std::vector<std::pair<std::string, std::string>> pathKeywordHelp() { return pathHelp(); }

Scene parseCommands(const std::vector<Command>& cmds, const std::string& text, const std::string& fileName);

namespace {

constexpr int kMaxIncludeDepth = 32;

std::string dirOf(const std::string& file) {
  const auto slash = file.find_last_of('/');
  return slash == std::string::npos ? std::string{} : file.substr(0, slash);
}

/// "a.path:3 includes b.mat, b.mat:1 includes c.mat": the chain of Include lines, outermost first.
std::string chainWords(const std::vector<Command>& chain) {
  std::string w;
  for (const auto& c : chain)
    w += (w.empty() ? "" : ", ") + formatLoc(c.loc).substr(0, formatLoc(c.loc).size() - 2) + " includes '" +
         (c.args.empty() ? std::string{} : c.args[0].text) + "'";
  return w;
}

/// Where `Include NAME` on a line of `from` finds NAME: NAME itself if absolute; else relative to the
/// including file's folder, then to each folder of MGD_MATERIAL_PATH (':'-separated), first found wins.
/// Returns "" if none exists; `tried` lists the candidates in order.
std::string resolveInclude(const std::string& name, const std::string& from, std::vector<std::string>& tried) {
  std::error_code ec;
  auto found = [&](const std::string& cand) {
    tried.push_back(cand);
    return std::filesystem::is_regular_file(cand, ec);
  };
  if (!name.empty() && name[0] == '/') return found(name) ? name : std::string{};
  const std::string dir = dirOf(from);
  const std::string local = dir.empty() ? name : dir + "/" + name;
  if (found(local)) return local;
  if (const char* env = std::getenv("MGD_MATERIAL_PATH")) {
    const std::string path = env;
    std::size_t start = 0;
    while (start <= path.size()) {
      std::size_t end = path.find(':', start);
      if (end == std::string::npos) end = path.size();
      if (end > start) {
        const std::string cand = path.substr(start, end - start) + "/" + name;
        if (found(cand)) return cand;
      }
      start = end + 1;
    }
  }
  return {};
}

/// cmds with every `Include "FILE"` replaced by FILE's commands (recursively); `chain` holds the
/// Include commands being expanded (outermost first), `open` their files' canonical paths (the
/// including file first).  Included files' texts are appended to `included` (name, bytes).
void expandIncludes(const std::vector<Command>& cmds, std::vector<Command>& out, std::vector<Command>& chain,
                    std::vector<std::string>& open, std::vector<std::pair<std::string, std::string>>& included,
                    std::vector<std::pair<std::string, std::string>>& from) {
  for (const Command& c : cmds) {
    if (!iequals(c.keyword, "Include")) {
      out.push_back(c);
      continue;
    }
    chain.push_back(c);
    const std::string via = chain.size() > 1 ? " (include chain: " + chainWords(chain) + ")" : std::string{};
    if (c.args.size() != 1 || c.args[0].text.empty())
      throw InputError(c.loc, c.keyword, "expected one file name, e.g. Include \"materials/copper.mat\"" + via);
    if (static_cast<int>(chain.size()) > kMaxIncludeDepth)
      throw InputError(c.loc, c.keyword, "includes nest deeper than " + std::to_string(kMaxIncludeDepth) + via);
    std::vector<std::string> tried;
    const std::string file = resolveInclude(c.args[0].text, c.loc.file, tried);
    if (file.empty()) {
      std::string where;
      for (const auto& t : tried) where += (where.empty() ? "" : ", ") + t;
      throw InputError(c.loc, c.keyword,
                       "cannot find '" + c.args[0].text + "' (looked for " + where +
                           (std::getenv("MGD_MATERIAL_PATH") ? "" : "; MGD_MATERIAL_PATH is not set") + ")" +
                           (chain.size() > 1 ? via : " (include chain: " + chainWords(chain) + ")"));
    }
    std::error_code ec;
    const std::string canon = std::filesystem::weakly_canonical(file, ec).string();
    if (std::find(open.begin(), open.end(), canon) != open.end())
      throw InputError(c.loc, c.keyword, "include loop: " + chainWords(chain) + ", which is already open");
    const std::string text = readTextFile(file);
    included.emplace_back(file, text);
    from.emplace_back(file, chainWords(chain));
    open.push_back(canon);
    expandIncludes(lexCommands(text, file), out, chain, open, included, from);
    open.pop_back();
    chain.pop_back();
  }
}

}  // namespace

Scene parseScene(const std::string& text, const std::string& fileName) {
  std::vector<Command> chain, cmds;
  std::vector<std::string> open;
  std::vector<std::pair<std::string, std::string>> included, from;
  std::error_code ec;
  open.push_back(std::filesystem::weakly_canonical(fileName, ec).string());
  expandIncludes(lexCommands(text, fileName), cmds, chain, open, included, from);
  try {
    Scene s = parseCommands(cmds, text, fileName);
    s.includes = included;
    return s;
  } catch (const InputError& e) {
    // An error inside an included file: say how it was reached.
    for (const auto& [file, via] : from)
      if (e.where().file == file) throw InputError(e.where(), e.keyword(), e.detail() + " (include chain: " + via + ")");
    throw;
  }
}

Scene parseCommands(const std::vector<Command>& cmds, const std::string& text, const std::string& fileName) {
  Scene s;
  s.file = fileName;
  s.text = text;
  bool havePath = false;
  for (std::size_t i = 0; i < cmds.size();) {
    const Command& c = cmds[i];
    if (iequals(c.keyword, "Material")) {
      MaterialSpec m = parseMaterialBlock(cmds, i, s.warnings);
      for (const auto& other : s.materials)
        if (other.id == m.id)
          throw InputError(m.loc, "Material", "duplicate material id '" + m.id + "' (first defined on line " +
                                                  std::to_string(other.loc.line) + ")");
      s.materials.push_back(std::move(m));
    } else if (iequals(c.keyword, "Path")) {
      if (havePath) throw InputError(c.loc, c.keyword, "a path file holds one path; this is the second");
      s.path = parsePathBlock(cmds, i, dirOf(c.loc.file));
      havePath = true;
    } else {
      std::vector<std::string> blockWords = keywordsOf(pathHelp());
      for (auto& k : materialKeywords()) blockWords.push_back(k);
      const bool inBlockWord = std::any_of(blockWords.begin(), blockWords.end(),
                                           [&](const std::string& k) { return iequals(k, c.keyword); });
      throw InputError(c.loc, c.keyword,
                       inBlockWord ? "is only valid inside a Material or Path block"
                                   : "unknown command; a path file holds 'Material' blocks, 'Include \"FILE\"' lines "
                                     "and one 'Path' block" + suggestion(c.keyword, {"Material", "Path", "Include"}));
    }
  }
  if (s.materials.empty()) throw InputError({fileName, 0}, "Material", "the file defines no material");
  if (!havePath) throw InputError({fileName, 0}, "Path", "the file has no 'Path' block");
  if (s.path.materialId.empty()) {
    if (s.materials.size() > 1)
      throw InputError(s.path.loc, "Path", "the file defines several materials: name the one to drive, e.g. Path \"" +
                                               s.materials.front().id + "\"");
    s.path.materialId = s.materials.front().id;
  }
  std::vector<std::string> ids;
  bool found = false;
  for (const auto& m : s.materials) {
    ids.push_back(m.id);
    found = found || m.id == s.path.materialId;
  }
  if (!found)
    throw InputError(s.path.loc, "Path", "no material with id '" + s.path.materialId + "' in this file" +
                                             suggestion(s.path.materialId, ids));
  resolveRateDurations(s);
  if (!std::isfinite(s.path.duration()))
    throw InputError(s.path.loc, "Path", "the segment durations add up to more than a finite time");
  validateScene(s);
  return s;
}

Scene loadScene(const std::string& fileName) { return parseScene(readTextFile(fileName), fileName); }

}  // namespace mgd
