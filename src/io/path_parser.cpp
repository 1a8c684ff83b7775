#include "mgd/io/lexer.hpp"
#include "mgd/io/material_parser.hpp"
#include "mgd/io/scene.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mgd {

namespace {

const std::vector<std::pair<std::string, std::string>>& pathHelp() {
  static const std::vector<std::pair<std::string, std::string>> h = {
      {"Path", "Path \"material-id\": starts the path block (the id may be omitted when the file has one material)"},
      {"Temperature", "Temperature T: initial and reference (stress-free) temperature, K (default 298)"},
      {"Thermal", "Thermal adiabatic|isothermal: thermal mode of every segment (default adiabatic)"},
      {"Steps", "Steps N: incremental step count for the whole path (default 10000; --steps overrides)"},
      {"Output", "Output every | Output rows N | Output times t1 t2 ...: which states become CSV rows"},
      {"Ramp", "Ramp DURATION F11 v [F12 v ...] [thermal MODE]: F components linear in time to targets"},
      {"Hold", "Hold DURATION [thermal MODE]: F fixed for a time"},
      {"Done", "Done: ends the path block"},
  };
  return h;
}

std::vector<std::string> keywordsOf(const std::vector<std::pair<std::string, std::string>>& h) {
  std::vector<std::string> k;
  for (const auto& [name, help] : h) k.push_back(name);
  return k;
}

int parseFComponent(const std::string& w) {
  if (w.size() == 3 && (w[0] == 'F' || w[0] == 'f') && w[1] >= '1' && w[1] <= '3' && w[2] >= '1' && w[2] <= '3')
    return 3 * (w[1] - '1') + (w[2] - '1');
  return -1;
}

ThermalMode thermalArg(const Command& c, const Token& t) {
  auto m = parseThermalMode(t.text);
  if (!m)
    throw InputError(c.loc, c.keyword,
                     "unknown thermal mode '" + t.text + "'; expected adiabatic or isothermal" +
                         suggestion(t.text, {"adiabatic", "isothermal"}));
  return *m;
}

Segment parseSegment(const Command& c) {
  Segment s;
  s.loc = c.loc;
  s.kind = iequals(c.keyword, "Hold") ? "Hold" : "Ramp";
  if (c.args.empty())
    throw InputError(c.loc, c.keyword, "expected a duration in seconds first, e.g. '" + s.kind + " 1e-4" +
                                           (s.kind == "Ramp" ? " F11 0.9'" : "'"));
  s.duration = parseNumber(c.args[0], c, "the duration (s)");
  if (!(s.duration > 0.0)) throw InputError(c.loc, c.keyword, "the duration must be > 0 s");
  for (std::size_t a = 1; a < c.args.size(); ++a) {
    const std::string& w = c.args[a].text;
    if (iequals(w, "thermal")) {
      if (a + 1 >= c.args.size()) throw InputError(c.loc, c.keyword, "'thermal' needs a mode (adiabatic or isothermal)");
      s.thermal = thermalArg(c, c.args[++a]);
      continue;
    }
    const int comp = parseFComponent(w);
    if (comp < 0 || s.kind == "Hold") {
      std::vector<std::string> opts = {"thermal"};
      if (s.kind == "Ramp")
        for (const char* f : {"F11", "F12", "F13", "F21", "F22", "F23", "F31", "F32", "F33"}) opts.emplace_back(f);
      throw InputError(c.loc, c.keyword,
                       "unexpected '" + w + "'; expected " +
                           (s.kind == "Ramp" ? "an F component (F11..F33) followed by its target, or 'thermal MODE'"
                                             : "only 'thermal MODE' after the duration") +
                           suggestion(w, opts));
    }
    if (a + 1 >= c.args.size()) throw InputError(c.loc, c.keyword, "'" + w + "' needs a target value");
    auto& slot = s.Ftarget[static_cast<std::size_t>(comp)];
    if (slot) throw InputError(c.loc, c.keyword, "'" + w + "' is given twice");
    slot = parseNumber(c.args[++a], c, w);
  }
  if (s.kind == "Ramp" && std::none_of(s.Ftarget.begin(), s.Ftarget.end(), [](auto& v) { return v.has_value(); }))
    throw InputError(c.loc, c.keyword, "a Ramp needs at least one F component target (use Hold to keep F fixed)");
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
    out.rows = parseCount(c.args[1], c, "the row count");
    if (out.rows < 2) throw InputError(c.loc, c.keyword, "'Output rows' needs at least 2 rows (start and end)");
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

PathSpec parsePathBlock(const std::vector<Command>& cmds, std::size_t& i) {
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
    if (iequals(c.keyword, "Done")) {
      ++i;
      if (p.segments.empty()) throw InputError(head.loc, head.keyword, "the path has no segments (Ramp, Hold)");
      return p;
    }
    if (iequals(c.keyword, "Ramp") || iequals(c.keyword, "Hold")) {
      p.segments.push_back(parseSegment(c));
      continue;
    }
    if (!p.segments.empty() &&
        (iequals(c.keyword, "Temperature") || iequals(c.keyword, "Thermal") || iequals(c.keyword, "Steps") ||
         iequals(c.keyword, "Output")))
      throw InputError(c.loc, c.keyword, "path settings must come before the first segment");
    if (iequals(c.keyword, "Temperature")) {
      once(c);
      if (c.args.size() != 1) throw InputError(c.loc, c.keyword, "expected one temperature in K");
      p.T0 = parseNumber(c.args[0], c, "the temperature (K)");
      p.T0loc = c.loc;
      if (!(p.T0 > 0.0)) throw InputError(c.loc, c.keyword, "the temperature must be > 0 K");
    } else if (iequals(c.keyword, "Thermal")) {
      once(c);
      if (c.args.size() != 1) throw InputError(c.loc, c.keyword, "expected one mode: adiabatic or isothermal");
      p.thermal = thermalArg(c, c.args[0]);
    } else if (iequals(c.keyword, "Steps")) {
      once(c);
      if (c.args.size() != 1) throw InputError(c.loc, c.keyword, "expected one step count");
      p.steps = parseCount(c.args[0], c, "the step count");
    } else if (iequals(c.keyword, "Output")) {
      once(c);
      parseOutput(c, p.output);
    } else if (iequals(c.keyword, "Material") || iequals(c.keyword, "Path")) {
      throw InputError(c.loc, c.keyword, "the path (line " + std::to_string(head.loc.line) + ") has no 'Done' before this line");
    } else {
      throw InputError(c.loc, c.keyword, "unknown path keyword" + suggestion(c.keyword, keywordsOf(pathHelp())));
    }
  }
  throw InputError(head.loc, head.keyword, "the path has no closing 'Done'");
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
  // det F > 0 and the compression limit along every segment (F is linear in t: sample it).
  const double etaMax = m.eos.etaMax();
  const Trajectory traj(p);
  for (std::size_t k = 0; k < traj.size(); ++k) {
    constexpr int kSamples = 64;
    for (int j = 1; j <= kSamples; ++j) {
      const double w = static_cast<double>(j) / kSamples;
      const Mat3 F = (1.0 - w) * traj.Fstart(k) + w * traj.Fend(k);
      const double J = F.determinant();
      std::ostringstream o;
      o.precision(6);
      if (!(J > 0.0)) {
        o << "det F = " << J << " <= 0 along this segment (F must stay invertible)";
        throw InputError(p.segments[k].loc, p.segments[k].kind, o.str());
      }
      if (1.0 - J >= etaMax) {
        o << "the prescribed F compresses to eta = " << 1.0 - J << ", beyond the compression limit eta_max = "
          << etaMax << " of material '" << m.id << "' (1 - S1 eta - S2 eta^2 - S3 eta^3 = 0)";
        throw InputError(p.segments[k].loc, p.segments[k].kind, o.str());
      }
    }
  }
}

}  // namespace

const MaterialSpec& Scene::material() const {
  for (const auto& m : materials)
    if (m.id == path.materialId) return m;
  return materials.front();  // validated by parseScene: never reached with an unknown id
}

std::vector<std::pair<std::string, std::string>> pathKeywordHelp() { return pathHelp(); }

Scene parseScene(const std::string& text, const std::string& fileName) {
  Scene s;
  s.file = fileName;
  s.text = text;
  const std::vector<Command> cmds = lexCommands(text, fileName);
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
      s.path = parsePathBlock(cmds, i);
      havePath = true;
    } else {
      std::vector<std::string> blockWords = keywordsOf(pathHelp());
      for (auto& k : materialKeywords()) blockWords.push_back(k);
      const bool inBlockWord = std::any_of(blockWords.begin(), blockWords.end(),
                                           [&](const std::string& k) { return iequals(k, c.keyword); });
      throw InputError(c.loc, c.keyword,
                       inBlockWord ? "is only valid inside a Material or Path block"
                                   : "unknown command; a path file holds 'Material' blocks and one 'Path' block" +
                                         suggestion(c.keyword, {"Material", "Path"}));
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
  validateScene(s);
  return s;
}

Scene loadScene(const std::string& fileName) { return parseScene(readTextFile(fileName), fileName); }

}  // namespace mgd
