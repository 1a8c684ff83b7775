#include "mgd/io/material_parser.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "mgd/units.hpp"

namespace mgd {

namespace {

std::string lowerCase(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// A scalar property of the material itself (not of its hardening law).
struct MaterialProperty {
  std::string_view name;
  std::string_view help;
  std::function<void(MaterialSpec&, double)> set;
  std::function<std::optional<double>(const MaterialSpec&)> get;  ///< the value in input units (none: unset)
};

const std::vector<MaterialProperty>& materialProperties() {
  static const std::vector<MaterialProperty> props = {
      {"C0", "bulk sound speed, m/s (default 4004); K0 = rho C0^2",
       [](MaterialSpec& m, double v) { m.eos.C0 = v; },
       [](const MaterialSpec& m) { return m.eos.C0; }},
      {"gamma0", "Grueneisen gamma0 (default 1.64)", [](MaterialSpec& m, double v) { m.eos.gamma0 = v; },
       [](const MaterialSpec& m) { return m.eos.gamma0; }},
      {"S1", "Us-up slope S1 (default 1.35)", [](MaterialSpec& m, double v) { m.eos.S1 = v; },
       [](const MaterialSpec& m) { return m.eos.S1; }},
      {"S2", "S2 (default 0)", [](MaterialSpec& m, double v) { m.eos.S2 = v; },
       [](const MaterialSpec& m) { return m.eos.S2; }},
      {"S3", "S3 (default 0)", [](MaterialSpec& m, double v) { m.eos.S3 = v; },
       [](const MaterialSpec& m) { return m.eos.S3; }},
      {"rho", "density, g/cm^3 (required)", [](MaterialSpec& m, double v) { m.eos.rho0 = v * units::g_per_cm3; },
       [](const MaterialSpec& m) { return m.eos.rho0 / units::g_per_cm3; }},
      {"G", "shear modulus, MPa (required; 0 = strengthless)", [](MaterialSpec& m, double v) { m.G = v * units::MPa; },
       [](const MaterialSpec& m) { return m.G / units::MPa; }},
      {"Cv", "heat capacity, J/(kg K) (required)", [](MaterialSpec& m, double v) { m.Cv = v; },
       [](const MaterialSpec& m) { return m.Cv; }},
      {"kCond", "thermal conductivity, W/(m K): stored, unused at a single point",
       [](MaterialSpec& m, double v) { m.kCond = v; },
       [](const MaterialSpec& m) { return m.kCond; }},
      {"TaylorQuinney", "Taylor-Quinney fraction beta in [0,1]: dissipation = beta sigma_eq alphaDot",
       [](MaterialSpec& m, double v) { m.taylorQuinney = v; },
       [](const MaterialSpec& m) { return m.taylorQuinney; }},
      {"nairnCompat", "1 = reproduce NairnMPM's own MGEOS conventions (README), 0 = SPEC (default)",
       [](MaterialSpec& m, double v) { m.nairnCompat = v != 0.0 ? NairnConventions::all() : NairnConventions{}; },
       [](const MaterialSpec& m) { return m.nairnCompat.any() ? 1.0 : 0.0; }},
      {"Kmax", "HEMGEOSMaterial: cap on K/K0 in compression", [](MaterialSpec& m, double v) { m.Kmax = v; },
       [](const MaterialSpec& m) { return m.Kmax; }},
      {"UJOption", "HEMGEOSMaterial: tension volumetric energy option 0, 1 or 2",
       [](MaterialSpec& m, double v) { m.UJOption = (v == 0.0 || v == 1.0 || v == 2.0) ? static_cast<int>(v) : -1; },
       [](const MaterialSpec& m) { return static_cast<double>(m.UJOption); }},
  };
  return props;
}

/// Accepted for compatibility, with a warning saying what happens to them.
struct IgnoredKeyword {
  std::string_view name;
  std::string_view why;
};
const std::vector<IgnoredKeyword>& ignoredKeywords() {
  static const std::vector<IgnoredKeyword> ign = {
      {"E", "only G of the isotropic elastic properties is used (SPEC §2)"},
      {"nu", "only G of the isotropic elastic properties is used (SPEC §2)"},
      {"alpha", "thermal expansion comes from gamma0 and Cv, not alpha (SPEC §2)"},
      {"ArtificialVisc", "artificial viscosity is an MPM grid regularisation; a single point has none"},
      {"avA1", "artificial viscosity is an MPM grid regularisation; a single point has none"},
      {"avA2", "artificial viscosity is an MPM grid regularisation; a single point has none"},
  };
  return ign;
}

std::vector<std::string> allLawPropertyNames() {
  std::vector<std::string> names;
  for (const auto& h : hardeningNames()) {
    HardeningLaw law;
    if (makeHardening(h.name, law))
      for (auto& n : hardeningPropertyNames(law)) names.push_back(n);
  }
  return names;
}

double singleNumber(const Command& c) {
  if (c.args.size() != 1)
    throw InputError(c.loc, c.keyword, "expected exactly one value, got " + std::to_string(c.args.size()));
  return parseNumber(c.args[0], c, "the value");
}

void requireSet(const MaterialSpec& m, const char* lowerKey, const char* display, const char* why) {
  if (!m.wasSet(lowerKey))
    throw InputError(m.loc, display, std::string("missing required property in material '") + m.id + "': " + why);
}

}  // namespace

void validateMaterial(const MaterialSpec& m) {
  requireSet(m, "rho", "rho", "the density (g/cm^3)");
  requireSet(m, "g", "G", "the shear modulus (MPa; 0 for a strengthless material)");
  requireSet(m, "cv", "Cv", "the heat capacity (J/(kg K)); thermal expansion is wrong without it");
  auto fail = [&](const char* lowerKey, const char* display, const std::string& msg) {
    throw InputError(m.locOf(lowerKey), display, msg);
  };
  auto finite = [&](double v, const char* lowerKey, const char* display) {
    if (!std::isfinite(v)) fail(lowerKey, display, "is too large (not finite in SI units)");
  };
  finite(m.eos.rho0, "rho", "rho");
  finite(m.eos.C0, "c0", "C0");
  finite(m.G, "g", "G");
  finite(m.Cv, "cv", "Cv");
  finite(m.eos.K0(), "c0", "C0");
  finite(m.eos.rho0 * m.eos.gamma0 * m.eos.C0 * m.eos.C0, "gamma0", "gamma0");
  if (!(m.eos.rho0 > 0.0)) fail("rho", "rho", "must be > 0");
  if (!(m.eos.C0 > 0.0)) fail("c0", "C0", "must be > 0");
  if (!(m.Cv > 0.0)) fail("cv", "Cv", "must be > 0");
  if (m.G < 0.0) fail("g", "G", "must be >= 0");
  if (m.kCond < 0.0) fail("kcond", "kCond", "must be >= 0");
  if (m.eos.gamma0 < 0.0) fail("gamma0", "gamma0", "must be >= 0");
  if (m.taylorQuinney && (*m.taylorQuinney < 0.0 || *m.taylorQuinney > 1.0))
    fail("taylorquinney", "TaylorQuinney", "must be in [0, 1]");
  if (!hasEosTensionOptions(m.type) && (m.wasSet("kmax") || m.wasSet("ujoption"))) {
    std::string owners;  // the types that have them (kMaterialTypes)
    for (const MaterialTypeEntry& e : kMaterialTypes)
      if (hasEosTensionOptions(e.type)) owners += std::string(owners.empty() ? "" : " or ") + std::string(e.name);
    fail(m.wasSet("kmax") ? "kmax" : "ujoption", m.wasSet("kmax") ? "Kmax" : "UJOption", "applies to " + owners + " only");
  }
  if (m.UJOption < 0 || m.UJOption > 2) fail("ujoption", "UJOption", "must be 0, 1 or 2");
  finite(m.Kmax, "kmax", "Kmax");

  if (const auto* lin = std::get_if<LinearHardening>(&m.hardening); lin && m.wasSet("ep") && lin->Ep < 0.0)
    fail("ep", "Ep", "must be >= 0 (use Khard < 0 with yieldMin for softening)");
  if (auto msg = validateHardening(m.hardening); !msg.empty()) {
    // Name the line of the offending property when the message starts with its keyword.
    const std::string key = msg.substr(0, msg.find(' '));
    fail(lowerCase(key).c_str(), key.c_str(),
         msg.substr(msg.find(' ') + 1) + " (" + std::string(hardeningName(m.hardening)) + " hardening)");
  }
}


bool setMaterialProperty(MaterialSpec& m, const std::string& key, double value) {
  const std::string k = lowerCase(key);
  const std::string canonical = k == "s0" ? "s1" : k == "cp" ? "cv" : k;
  for (const auto& p : materialProperties())
    if (lowerCase(std::string(p.name)) == canonical) {
      p.set(m, value);
      m.setAt.emplace(canonical, m.loc);
      return true;
    }
  if (setHardeningProperty(m.hardening, key, value)) {
    m.setAt.emplace(k, m.loc);
    return true;
  }
  return false;
}

std::optional<double> materialPropertyValue(const MaterialSpec& m, const std::string& key) {
  const std::string k = lowerCase(key);
  const std::string canonical = k == "s0" ? "s1" : k == "cp" ? "cv" : k;
  for (const auto& p : materialProperties())
    if (lowerCase(std::string(p.name)) == canonical) return p.get(m);
  return hardeningPropertyValue(m.hardening, key);
}

std::vector<std::string> materialKeywords() {
  std::vector<std::string> k = {"hardening", "Done", "S0", "Cp"};
  for (const auto& p : materialProperties()) k.emplace_back(p.name);
  for (const auto& p : ignoredKeywords()) k.emplace_back(p.name);
  for (auto& n : allLawPropertyNames()) k.push_back(n);
  return k;
}

std::vector<std::pair<std::string, std::string>> materialKeywordHelp() {
  std::vector<std::pair<std::string, std::string>> h;
  for (const auto& p : materialProperties()) h.emplace_back(p.name, p.help);
  h.emplace_back("S0", "deprecated alias of S1 (the seed page's misprint), with a warning");
  h.emplace_back("Cp", "alias of Cv");
  h.emplace_back("hardening", "NAME or number: Linear 1, Nonlinear 2, JohnsonCook 3, SCGL 4, SL 5, Nonlinear2 6; before its properties");
  for (const auto& p : ignoredKeywords()) h.emplace_back(p.name, "accepted and ignored: " + std::string(p.why));
  return h;
}

MaterialSpec parseMaterialBlock(const std::vector<Command>& cmds, std::size_t& i, std::vector<Warning>& warnings) {
  const Command& head = cmds[i];
  MaterialSpec m;
  m.loc = head.loc;
  // The material types, from their table (kMaterialTypes): "A or B", and "\"A\" or \"B\"".
  std::vector<std::string> typeNames;
  std::string typeList, quotedTypeList;
  for (const MaterialTypeEntry& e : kMaterialTypes) {
    const std::string sep = typeNames.empty() ? "" : " or ";
    typeNames.emplace_back(e.name);
    typeList += sep + typeNames.back();
    quotedTypeList += sep + "\"" + typeNames.back() + "\"";
  }
  if (head.args.size() != 3)
    throw InputError(head.loc, head.keyword, "expected three arguments: \"id\",\"display name\"," + quotedTypeList);
  m.id = head.args[0].text;
  m.displayName = head.args[1].text;
  const std::string& type = head.args[2].text;
  const auto typeEntry = std::find_if(std::begin(kMaterialTypes), std::end(kMaterialTypes),
                                      [&](const MaterialTypeEntry& e) { return iequals(type, e.name); });
  if (typeEntry == std::end(kMaterialTypes))
    throw InputError(head.loc, head.keyword,
                     "unknown material type '" + type + "'; expected " + typeList + suggestion(type, typeNames));
  m.type = typeEntry->type;
  if (m.id.empty()) throw InputError(head.loc, head.keyword, "the material id must not be empty");

  bool hardeningSeen = false;
  for (++i; i < cmds.size(); ++i) {
    const Command& c = cmds[i];
    const std::string key = lowerCase(c.keyword);
    if (key == "done") {
      validateMaterial(m);
      configureEos(m);
      ++i;
      return m;
    }
    if (key == "material" || key == "path")
      throw InputError(c.loc, c.keyword,
                       "material '" + m.id + "' (line " + std::to_string(m.loc.line) + ") has no 'Done' before this line");
    auto markSet = [&](const std::string& k) {
      if (auto it = m.setAt.find(k); it != m.setAt.end())
        throw InputError(c.loc, c.keyword, "is repeated (already set on line " + std::to_string(it->second.line) + ")");
      m.setAt[k] = c.loc;
    };
    if (key == "hardening") {
      if (c.args.size() != 1)
        throw InputError(c.loc, c.keyword, "expected one law name or number, e.g. hardening \"JohnsonCook\"");
      markSet("hardening");
      std::vector<std::string> names;
      for (const auto& h : hardeningNames()) names.emplace_back(h.name);
      const std::string& law = c.args[0].text;
      bool known = false;
      for (const auto& h : hardeningNames())
        if (iequals(h.name, law) || (h.number > 0 && law == std::to_string(h.number))) {
          known = true;
          if (!h.available)
            throw InputError(c.loc, c.keyword,
                             "the " + std::string(h.name) + " law is not available in this version of mgdriver");
        }
      if (!known || !makeHardening(law, m.hardening)) {
        std::string expected;  // every law hardeningNames() knows, so the list cannot fall behind
        const auto& all = hardeningNames();
        for (std::size_t h = 0; h < all.size(); ++h)
          expected += std::string(h == 0 ? "" : h + 1 == all.size() ? " or " : ", ") + std::string(all[h].name) +
                      (all[h].number > 0 ? " (" + std::to_string(all[h].number) + ")" : "");
        throw InputError(c.loc, c.keyword,
                         "unknown hardening law '" + law + "'; expected " + expected + suggestion(law, names));
      }
      hardeningSeen = true;
      continue;
    }
    // Material properties (S0 is the page's misprint for S1; Cp an alias of Cv).
    std::string canonical = key == "s0" ? "s1" : key == "cp" ? "cv" : key;
    if (key == "s0")
      warnings.push_back({c.loc, "'S0' is a deprecated alias of S1 (the seed page's table misprint); use S1"});
    bool handled = false;
    for (const auto& p : materialProperties()) {
      if (lowerCase(std::string(p.name)) != canonical) continue;
      const double v = singleNumber(c);
      markSet(canonical);
      p.set(m, v);
      handled = true;
      break;
    }
    if (handled) continue;
    for (const auto& ig : ignoredKeywords()) {
      if (!iequals(ig.name, key)) continue;
      if (key != "artificialvisc") singleNumber(c);
      markSet(key);
      warnings.push_back({c.loc, "'" + c.keyword + "' is ignored: " + std::string(ig.why)});
      handled = true;
      break;
    }
    if (handled) continue;
    // Hardening-law properties.
    const std::string owner = lawOwning(c.keyword);
    if (!owner.empty()) {
      if (!hardeningSeen)
        throw InputError(c.loc, c.keyword,
                         "hardening property before the hardening line; put 'hardening \"" + owner +
                             "\"' (or the law it belongs to) before it");
      const double v = singleNumber(c);
      if (!setHardeningProperty(m.hardening, c.keyword, v)) {
        auto names = hardeningPropertyNames(m.hardening);
        throw InputError(c.loc, c.keyword,
                         "is not a property of " + std::string(hardeningName(m.hardening)) +
                             " hardening (it belongs to " + owner + ")" + suggestion(c.keyword, names));
      }
      markSet(key);
      continue;
    }
    throw InputError(c.loc, c.keyword,
                     "unknown material property" + suggestion(c.keyword, materialKeywords()));
  }
  throw InputError(head.loc, head.keyword, "material '" + m.id + "' has no closing 'Done'");
}

}  // namespace mgd
