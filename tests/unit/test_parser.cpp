// The input layer (SPEC §2, §4, §7): the seed material blocks are accepted verbatim and converted to
// SI, and every invalid input is an InputError naming the file, the line and the keyword (with a
// suggestion for misspellings).  Each error test changes one thing in a small valid file.
#include <gtest/gtest.h>

#include <string>
#include <variant>
#include <vector>

#include "mgd/hardening/hardening.hpp"
#include "mgd/diagnostics.hpp"
#include "mgd/io/scene.hpp"
#include "mgd/material/material.hpp"
#include "mgd/path/path.hpp"

namespace {

const std::string kFile = "test.path";

// The seed page's blocks, verbatim (as in paths/*.path).
const char* const kCopperBlock = R"(Material "copper","Copper","MGEOSMaterial"
  C0 3933
  S1 1.5
  gamma0 1.99
  rho 8.96
  G 48000
  Cv 385
  kCond 401
  hardening "JohnsonCook"
  Ajc 90
  Bjc 292
  njc .31
  Cjc 0.025
  ep0jc 1
  Tmjc 1356
  mjc 1.09
Done
)";

const char* const kPmmaBlock = R"(Material "pmma","PMMA","MGEOSMaterial"
  C0 2300
  S1 1.82
  gamma0 1.82
  rho 1.18
  G 1075
  Cv 1466
  kCond 0.2
  hardening "Linear"
  yield 40
  Ep 1500
Done
)";

std::string pathBlock(const std::string& id) {
  return "Path \"" + id + "\"\n  Temperature 298\n  Thermal adiabatic\n  Output rows 201\n  Ramp 1e-4 F11 0.9\nDone\n";
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

/// A path file as lines, edited one thing at a time; lines are matched by their trimmed content.
class SceneText {
 public:
  explicit SceneText(const std::string& text) {
    std::size_t start = 0;
    while (start < text.size()) {
      const std::size_t nl = text.find('\n', start);
      const std::size_t end = nl == std::string::npos ? text.size() : nl;
      lines_.push_back(text.substr(start, end - start));
      start = end + 1;
    }
  }

  /// 1-based number of the first line whose trimmed content is `content` (0 and a failure if none).
  int line(const std::string& content) const {
    for (std::size_t i = 0; i < lines_.size(); ++i)
      if (trim(lines_[i]) == content) return static_cast<int>(i) + 1;
    ADD_FAILURE() << "no line '" << content << "' in the test file";
    return 0;
  }
  /// 1-based number of the last such line.
  int lastLine(const std::string& content) const {
    for (std::size_t i = lines_.size(); i > 0; --i)
      if (trim(lines_[i - 1]) == content) return static_cast<int>(i);
    ADD_FAILURE() << "no line '" << content << "' in the test file";
    return 0;
  }

  SceneText& replace(const std::string& content, const std::string& with) {
    const int n = line(content);
    if (n > 0) lines_[static_cast<std::size_t>(n - 1)] = with;
    return *this;
  }
  SceneText& replaceLast(const std::string& content, const std::string& with) {
    const int n = lastLine(content);
    if (n > 0) lines_[static_cast<std::size_t>(n - 1)] = with;
    return *this;
  }
  SceneText& erase(const std::string& content) {
    const int n = line(content);
    if (n > 0) lines_.erase(lines_.begin() + (n - 1));
    return *this;
  }
  SceneText& eraseLast(const std::string& content) {
    const int n = lastLine(content);
    if (n > 0) lines_.erase(lines_.begin() + (n - 1));
    return *this;
  }
  SceneText& insertAfter(const std::string& content, const std::string& newLine) {
    const int n = line(content);
    if (n > 0) lines_.insert(lines_.begin() + n, newLine);
    return *this;
  }

  std::string text() const {
    std::string s;
    for (const auto& l : lines_) s += l + "\n";
    return s;
  }

 private:
  std::vector<std::string> lines_;
};

/// Copper block (lines 1-17), a blank line, the path (lines 19-24).
SceneText copperScene() { return SceneText(std::string(kCopperBlock) + "\n" + pathBlock("copper")); }
SceneText pmmaScene() { return SceneText(std::string(kPmmaBlock) + "\n" + pathBlock("pmma")); }

/// A material with only the required properties and no hardening line.
const char* const kMinimalBlock = R"(Material "m","Minimal","MGEOSMaterial"
  rho 2.7
  G 26000
  Cv 900
Done
)";
SceneText minimalScene() { return SceneText(std::string(kMinimalBlock) + "Path\n  Ramp 1e-4 F11 0.9\nDone\n"); }

/// parseScene(text) throws an InputError at (kFile, line) naming keyword, whose message contains
/// every fragment and has the form "file:line: error: 'keyword': ...".
testing::AssertionResult failsWith(const std::string& text, int line, const std::string& keyword,
                                   const std::vector<std::string>& fragments) {
  try {
    (void)mgd::parseScene(text, kFile);
  } catch (const mgd::InputError& e) {
    const std::string what = e.what();
    if (e.where().file != kFile)
      return testing::AssertionFailure() << "file '" << e.where().file << "' != '" << kFile << "' in: " << what;
    if (e.where().line != line)
      return testing::AssertionFailure() << "line " << e.where().line << " != " << line << " in: " << what;
    if (e.keyword() != keyword)
      return testing::AssertionFailure() << "keyword '" << e.keyword() << "' != '" << keyword << "' in: " << what;
    const std::string prefix = (line > 0 ? kFile + ":" + std::to_string(line) + ": " : kFile + ": ") +
                               "error: " + (keyword.empty() ? std::string{} : "'" + keyword + "': ");
    if (what.rfind(prefix, 0) != 0)
      return testing::AssertionFailure() << "message does not start with \"" << prefix << "\": " << what;
    for (const auto& f : fragments)
      if (what.find(f) == std::string::npos)
        return testing::AssertionFailure() << "message lacks \"" << f << "\": " << what;
    return testing::AssertionSuccess();
  } catch (const std::exception& e) {
    return testing::AssertionFailure() << "threw a non-InputError: " << e.what();
  }
  return testing::AssertionFailure() << "no InputError was thrown";
}

/// Parses without throwing (reports the error otherwise).
mgd::Scene parseOk(const std::string& text) {
  try {
    return mgd::parseScene(text, kFile);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "unexpected error: " << e.what();
    return {};
  }
}

std::string sourcePath(const std::string& rel) { return std::string(MGD_SOURCE_DIR) + "/" + rel; }

}  // namespace

// ================================================================== seed blocks, SI conversion, defaults

TEST(ParserSeed, CopperFileVerbatimConvertsToSI) {
  const mgd::Scene s = mgd::loadScene(sourcePath("paths/copper_uniaxial_strain_1e3.path"));
  ASSERT_EQ(s.materials.size(), 1u);
  const mgd::MaterialSpec& m = s.material();
  EXPECT_EQ(m.id, "copper");
  EXPECT_EQ(m.displayName, "Copper");
  EXPECT_EQ(m.type, mgd::MaterialType::of<mgd::HypoelasticJaumann>());
  EXPECT_EQ(m.loc.line, 3);  // after two comment lines
  EXPECT_DOUBLE_EQ(m.eos.C0, 3933.0);
  EXPECT_DOUBLE_EQ(m.eos.S1, 1.5);
  EXPECT_DOUBLE_EQ(m.eos.S2, 0.0);
  EXPECT_DOUBLE_EQ(m.eos.S3, 0.0);
  EXPECT_DOUBLE_EQ(m.eos.gamma0, 1.99);
  EXPECT_DOUBLE_EQ(m.eos.rho0, 8960.0);  // g/cm^3 -> kg/m^3
  EXPECT_DOUBLE_EQ(m.G, 48e9);           // MPa -> Pa
  EXPECT_DOUBLE_EQ(m.Cv, 385.0);
  EXPECT_DOUBLE_EQ(m.kCond, 401.0);
  EXPECT_FALSE(m.taylorQuinney.has_value());
  EXPECT_FALSE(m.nairnCompat.any());
  EXPECT_EQ(mgd::hardeningName(m.hardening), "JohnsonCook");
  const auto* jc = std::get_if<mgd::JohnsonCookHardening>(&m.hardening);
  ASSERT_NE(jc, nullptr);
  EXPECT_DOUBLE_EQ(jc->A, 90e6);
  EXPECT_DOUBLE_EQ(jc->B, 292e6);
  EXPECT_DOUBLE_EQ(jc->n, 0.31);
  EXPECT_DOUBLE_EQ(jc->C, 0.025);
  EXPECT_DOUBLE_EQ(jc->ep0, 1.0);
  EXPECT_DOUBLE_EQ(jc->Tm, 1356.0);
  EXPECT_DOUBLE_EQ(jc->m, 1.09);
  EXPECT_EQ(m.locOf("tmjc").line, 17);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ParserSeed, CopperFilePath) {
  const mgd::Scene s = mgd::loadScene(sourcePath("paths/copper_uniaxial_strain_1e3.path"));
  EXPECT_EQ(s.path.materialId, "copper");
  EXPECT_EQ(s.path.loc.line, 21);
  EXPECT_DOUBLE_EQ(s.path.T0, 298.0);
  EXPECT_EQ(s.path.T0loc.line, 22);
  EXPECT_EQ(s.path.thermal.mode, mgd::ThermalMode::Adiabatic);
  EXPECT_EQ(s.path.output.mode, mgd::OutputControl::Mode::Rows);
  EXPECT_EQ(s.path.output.rows, 201);
  EXPECT_FALSE(s.path.steps.has_value());
  ASSERT_EQ(s.path.segments.size(), 1u);
  const mgd::Segment& seg = s.path.segments[0];
  EXPECT_EQ(seg.kind, mgd::SegmentKind::Ramp);
  EXPECT_EQ(seg.keyword, "Ramp");
  EXPECT_DOUBLE_EQ(seg.duration, 1e-4);
  ASSERT_TRUE(seg.Ftarget[0].has_value());
  EXPECT_DOUBLE_EQ(*seg.Ftarget[0], 0.9);
  for (std::size_t c = 1; c < 9; ++c) EXPECT_FALSE(seg.Ftarget[c].has_value()) << "component " << c;
  EXPECT_FALSE(seg.thermal.has_value());
  EXPECT_DOUBLE_EQ(s.path.duration(), 1e-4);
}

TEST(ParserSeed, PmmaFileVerbatimConvertsToSI) {
  const mgd::Scene s = mgd::loadScene(sourcePath("paths/pmma_uniaxial_strain_1e3.path"));
  ASSERT_EQ(s.materials.size(), 1u);
  const mgd::MaterialSpec& m = s.material();
  EXPECT_EQ(m.id, "pmma");
  EXPECT_EQ(m.displayName, "PMMA");
  EXPECT_DOUBLE_EQ(m.eos.C0, 2300.0);
  EXPECT_DOUBLE_EQ(m.eos.S1, 1.82);
  EXPECT_DOUBLE_EQ(m.eos.S2, 0.0);
  EXPECT_DOUBLE_EQ(m.eos.S3, 0.0);
  EXPECT_DOUBLE_EQ(m.eos.gamma0, 1.82);
  EXPECT_DOUBLE_EQ(m.eos.rho0, 1180.0);
  EXPECT_DOUBLE_EQ(m.G, 1075e6);
  EXPECT_DOUBLE_EQ(m.Cv, 1466.0);
  EXPECT_DOUBLE_EQ(m.kCond, 0.2);
  EXPECT_EQ(mgd::hardeningName(m.hardening), "Linear");
  const auto* lin = std::get_if<mgd::LinearHardening>(&m.hardening);
  ASSERT_NE(lin, nullptr);
  EXPECT_DOUBLE_EQ(lin->yield, 40e6);
  EXPECT_DOUBLE_EQ(lin->Ep, 1500e6);
  EXPECT_DOUBLE_EQ(lin->hardeningModulus(), 1500e6);
  EXPECT_EQ(s.path.materialId, "pmma");
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ParserSeed, EmbeddedSeedBlocksParseAndRecordLines) {
  const mgd::Scene s = parseOk(copperScene().text());
  EXPECT_EQ(s.file, kFile);
  EXPECT_EQ(s.text, copperScene().text());
  ASSERT_EQ(s.materials.size(), 1u);
  const mgd::MaterialSpec& m = s.materials[0];
  EXPECT_EQ(m.loc.file, kFile);
  EXPECT_EQ(m.loc.line, 1);
  EXPECT_EQ(m.locOf("rho").line, 5);
  EXPECT_EQ(m.locOf("ajc").line, 10);
  EXPECT_EQ(m.locOf("hardening").line, 9);
  EXPECT_TRUE(m.wasSet("kcond"));
  EXPECT_FALSE(m.wasSet("s2"));
  EXPECT_EQ(s.path.loc.line, 19);
  EXPECT_EQ(s.path.segments.at(0).loc.line, 23);

  const mgd::Scene p = parseOk(pmmaScene().text());
  EXPECT_EQ(mgd::hardeningName(p.material().hardening), "Linear");
}

TEST(ParserSeed, DefaultsWhenNotGiven) {
  const mgd::Scene s = parseOk(minimalScene().text());
  const mgd::MaterialSpec& m = s.material();
  EXPECT_DOUBLE_EQ(m.eos.rho0, 2700.0);
  EXPECT_DOUBLE_EQ(m.G, 26e9);
  EXPECT_DOUBLE_EQ(m.Cv, 900.0);
  EXPECT_DOUBLE_EQ(m.eos.gamma0, 1.64);
  EXPECT_DOUBLE_EQ(m.eos.C0, 4004.0);
  EXPECT_DOUBLE_EQ(m.eos.S1, 1.35);
  EXPECT_DOUBLE_EQ(m.eos.S2, 0.0);
  EXPECT_DOUBLE_EQ(m.eos.S3, 0.0);
  EXPECT_DOUBLE_EQ(m.kCond, 0.0);
  EXPECT_TRUE(mgd::isElasticOnly(m.hardening));
  EXPECT_FALSE(m.wasSet("c0"));
  // Path defaults: the only material, 298 K, adiabatic, 101 rows.
  EXPECT_EQ(s.path.materialId, "m");
  EXPECT_DOUBLE_EQ(s.path.T0, 298.0);
  EXPECT_EQ(s.path.T0loc.line, 0);
  EXPECT_EQ(s.path.thermal.mode, mgd::ThermalMode::Adiabatic);
  EXPECT_EQ(s.path.output.mode, mgd::OutputControl::Mode::Rows);
  EXPECT_EQ(s.path.output.rows, 101);
}

TEST(ParserSeed, JohnsonCookDefaultsForPropertiesNotGiven) {
  const std::string text = SceneText(kMinimalBlock).insertAfter("Cv 900", "  hardening \"JohnsonCook\"").text() +
                           "Path\n  Ramp 1e-4 F11 0.9\nDone\n";
  const mgd::Scene scene = parseOk(text);  // keep it alive: jc points into it
  const auto* jc = std::get_if<mgd::JohnsonCookHardening>(&scene.material().hardening);
  ASSERT_NE(jc, nullptr);
  EXPECT_DOUBLE_EQ(jc->B, 0.0);
  EXPECT_DOUBLE_EQ(jc->n, 1.0);
  EXPECT_DOUBLE_EQ(jc->C, 0.0);
  EXPECT_DOUBLE_EQ(jc->ep0, 1.0);
  EXPECT_DOUBLE_EQ(jc->Tm, 1000.0);
  EXPECT_DOUBLE_EQ(jc->m, 1.0);
}

TEST(ParserSeed, OptionalMaterialProperties) {
  const std::string text = copperScene()
                               .insertAfter("mjc 1.09", "  TaylorQuinney 0.9")
                               .insertAfter("TaylorQuinney 0.9", "  nairnCompat 1")
                               .insertAfter("nairnCompat 1", "  S2 0.1")
                               .insertAfter("S2 0.1", "  S3 0.01")
                               .text();
  const mgd::MaterialSpec m = parseOk(text).material();
  ASSERT_TRUE(m.taylorQuinney.has_value());
  EXPECT_DOUBLE_EQ(*m.taylorQuinney, 0.9);
  EXPECT_TRUE(m.nairnCompat.any());
  EXPECT_DOUBLE_EQ(m.eos.S2, 0.1);
  EXPECT_DOUBLE_EQ(m.eos.S3, 0.01);
}

TEST(ParserSeed, CpIsAnAliasOfCv) {
  const mgd::Scene s = parseOk(copperScene().replace("Cv 385", "  Cp 390").text());
  EXPECT_DOUBLE_EQ(s.material().Cv, 390.0);
  EXPECT_TRUE(s.warnings.empty());
}

// ================================================================== lexical rules

TEST(ParserLexer, KeywordsAreCaseInsensitive) {
  const std::string text = copperScene()
                               .replace("rho 8.96", "  RHO 8.96")
                               .replace("hardening \"JohnsonCook\"", "  Hardening \"johnsoncook\"")
                               .replace("Ajc 90", "  AJC 90")
                               .replace("gamma0 1.99", "  GAMMA0 1.99")
                               .replace("Done", "DONE")
                               .replace("Thermal adiabatic", "  THERMAL Isothermal")
                               .replace("Output rows 201", "  output ROWS 11")
                               .replace("Ramp 1e-4 F11 0.9", "  ramp 1e-4 f11 0.9")
                               .text();
  const mgd::Scene s = parseOk(text);
  const mgd::MaterialSpec& m = s.material();
  EXPECT_DOUBLE_EQ(m.eos.rho0, 8960.0);
  EXPECT_DOUBLE_EQ(m.eos.gamma0, 1.99);
  ASSERT_TRUE(std::holds_alternative<mgd::JohnsonCookHardening>(m.hardening));
  EXPECT_DOUBLE_EQ(std::get<mgd::JohnsonCookHardening>(m.hardening).A, 90e6);
  EXPECT_EQ(s.path.thermal.mode, mgd::ThermalMode::Isothermal);
  EXPECT_EQ(s.path.output.rows, 11);
  ASSERT_EQ(s.path.segments.size(), 1u);
  ASSERT_TRUE(s.path.segments[0].Ftarget[0].has_value());
  EXPECT_DOUBLE_EQ(*s.path.segments[0].Ftarget[0], 0.9);
}

TEST(ParserLexer, NumberForms) {
  const std::string text = copperScene()
                               .replace("C0 3933", "  C0 3.933e3")
                               .replace("S1 1.5", "  S1 +1.5")
                               .insertAfter("S1 +1.5", "  S2 -2.2e-4")
                               .replace("Cv 385", "  Cv 385.")
                               .replace("njc .31", "  njc .31")
                               .replace("Bjc 292", "  Bjc 2.92E2")
                               .insertAfter("Output rows 201", "  Steps 1e5")
                               .replace("Ramp 1e-4 F11 0.9", "  Ramp 1E-4 F11 9e-1 F12 -2.2e-4")
                               .text();
  const mgd::Scene s = parseOk(text);
  const mgd::MaterialSpec& m = s.material();
  EXPECT_DOUBLE_EQ(m.eos.C0, 3933.0);
  EXPECT_DOUBLE_EQ(m.eos.S1, 1.5);
  EXPECT_DOUBLE_EQ(m.eos.S2, -2.2e-4);
  EXPECT_DOUBLE_EQ(m.Cv, 385.0);
  const auto& jc = std::get<mgd::JohnsonCookHardening>(m.hardening);
  EXPECT_DOUBLE_EQ(jc.n, 0.31);
  EXPECT_DOUBLE_EQ(jc.B, 292e6);
  ASSERT_TRUE(s.path.steps.has_value());
  EXPECT_EQ(*s.path.steps, 100000);
  const mgd::Segment& seg = s.path.segments.at(0);
  EXPECT_DOUBLE_EQ(seg.duration, 1e-4);
  EXPECT_DOUBLE_EQ(seg.Ftarget[0].value_or(0.0), 0.9);
  EXPECT_DOUBLE_EQ(seg.Ftarget[1].value_or(0.0), -2.2e-4);
}

TEST(ParserLexer, CommentsAndBlankLinesAreIgnoredAndLinesStillCount) {
  const std::string text =
      "# a path file\n"
      "\n"
      "Material \"copper\",\"Copper\",\"MGEOSMaterial\"   # the seed block\n"
      "  # a comment inside the block\n"
      "\t\n"
      "  rho 8.96 # g/cm^3\n"
      "  G 48000\n"
      "  Cv 385\n"
      "  Bogus 1\n"
      "Done\n";
  // The first error is on physical line 9: comments and blank lines are counted, not parsed.
  EXPECT_TRUE(failsWith(text, 9, "Bogus", {"unknown material property"}));

  const std::string ok = "# header\n" + SceneText(kCopperBlock).insertAfter("Cv 385", "  # comment").text() +
                         "\n\n   \n# between blocks\n" + pathBlock("copper") + "# trailing comment\n";
  const mgd::Scene s = parseOk(ok);
  EXPECT_EQ(s.material().loc.line, 2);
  EXPECT_EQ(s.material().locOf("kcond").line, 10);
  EXPECT_DOUBLE_EQ(s.material().eos.rho0, 8960.0);
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ParserLexer, CommasAndBlanksBothSeparateArguments) {
  const std::string text = copperScene()
                               .replace("Material \"copper\",\"Copper\",\"MGEOSMaterial\"",
                                        "Material \"copper\" \"Copper\"\t\"MGEOSMaterial\"")
                               .replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4,F11,0.9 , F22, 1.0")
                               .replace("Output rows 201", "  Output times 1e-5,2e-5 3e-5")
                               .text();
  const mgd::Scene s = parseOk(text);
  EXPECT_EQ(s.material().id, "copper");
  EXPECT_EQ(s.material().displayName, "Copper");
  const mgd::Segment& seg = s.path.segments.at(0);
  EXPECT_DOUBLE_EQ(seg.duration, 1e-4);
  EXPECT_DOUBLE_EQ(seg.Ftarget[0].value_or(0.0), 0.9);
  EXPECT_DOUBLE_EQ(seg.Ftarget[4].value_or(0.0), 1.0);
  EXPECT_EQ(s.path.output.mode, mgd::OutputControl::Mode::Times);
  EXPECT_EQ(s.path.output.times, (std::vector<double>{1e-5, 2e-5, 3e-5}));
}

TEST(ParserLexer, QuotedStringsKeepBlanksCommasAndHashes) {
  const std::string text = copperScene()
                               .replace("Material \"copper\",\"Copper\",\"MGEOSMaterial\"",
                                        "Material \"cu#1\",\"Copper, OFHC  annealed\",\"MGEOSMaterial\"")
                               .replace("Path \"copper\"", "Path \"cu#1\"")
                               .text();
  const mgd::Scene s = parseOk(text);
  EXPECT_EQ(s.material().id, "cu#1");
  EXPECT_EQ(s.material().displayName, "Copper, OFHC  annealed");
  EXPECT_EQ(s.path.materialId, "cu#1");
}

TEST(ParserLexer, CrLfLineEndings) {
  std::string text;
  for (char c : copperScene().text()) {
    if (c == '\n') text += '\r';
    text += c;
  }
  const mgd::Scene s = parseOk(text);
  EXPECT_EQ(s.material().displayName, "Copper");
  EXPECT_DOUBLE_EQ(s.material().eos.C0, 3933.0);
  EXPECT_EQ(s.path.segments.size(), 1u);
}

TEST(ParserLexer, UnterminatedQuotedString) {
  const std::string text =
      copperScene().replace("Material \"copper\",\"Copper\",\"MGEOSMaterial\"",
                            "Material \"copper\",\"Copper\",\"MGEOSMaterial").text();
  try {
    (void)mgd::parseScene(text, kFile);
    FAIL() << "no InputError";
  } catch (const mgd::InputError& e) {
    EXPECT_EQ(e.where().file, kFile);
    EXPECT_EQ(e.where().line, 1);
    EXPECT_NE(std::string(e.what()).find("unterminated quoted string"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(kFile + ":1: error: ", 0), 0u) << e.what();
  }
}

// ================================================================== hardening laws

TEST(ParserHardening, ByNumberThreeIsJohnsonCook) {
  const mgd::Scene byName = parseOk(copperScene().text());
  const mgd::Scene byNumber = parseOk(copperScene().replace("hardening \"JohnsonCook\"", "  hardening 3").text());
  EXPECT_EQ(mgd::hardeningName(byNumber.material().hardening), "JohnsonCook");
  const auto& a = std::get<mgd::JohnsonCookHardening>(byName.material().hardening);
  const auto& b = std::get<mgd::JohnsonCookHardening>(byNumber.material().hardening);
  EXPECT_DOUBLE_EQ(a.A, b.A);
  EXPECT_DOUBLE_EQ(a.B, b.B);
  EXPECT_DOUBLE_EQ(a.n, b.n);
  EXPECT_DOUBLE_EQ(a.C, b.C);
  EXPECT_DOUBLE_EQ(a.Tm, b.Tm);
  EXPECT_DOUBLE_EQ(a.m, b.m);
}

TEST(ParserHardening, ByNumberOneIsLinear) {
  const mgd::Scene s = parseOk(pmmaScene().replace("hardening \"Linear\"", "  hardening \"1\"").text());
  const auto* lin = std::get_if<mgd::LinearHardening>(&s.material().hardening);
  ASSERT_NE(lin, nullptr);
  EXPECT_DOUBLE_EQ(lin->yield, 40e6);
  EXPECT_DOUBLE_EQ(lin->Ep, 1500e6);
}

TEST(ParserHardening, NonlinearLawsByNameAndNumber) {
  auto withLaw = [](const std::string& law) {
    return pmmaScene().replace("hardening \"Linear\"", "  hardening " + law).erase("Ep 1500").text();
  };
  EXPECT_TRUE(std::holds_alternative<mgd::NonlinearHardening>(parseOk(withLaw("2")).material().hardening));
  EXPECT_TRUE(std::holds_alternative<mgd::NonlinearHardening>(parseOk(withLaw("Nonlinear")).material().hardening));
  EXPECT_TRUE(std::holds_alternative<mgd::Nonlinear2Hardening>(parseOk(withLaw("6")).material().hardening));
  EXPECT_TRUE(
      std::holds_alternative<mgd::Nonlinear2Hardening>(parseOk(withLaw("\"Nonlinear2\"")).material().hardening));
}

TEST(ParserHardening, MisspelledLawNameSuggests) {
  const SceneText t = copperScene().replace("hardening \"JohnsonCook\"", "  hardening \"JohnsonCok\"");
  EXPECT_TRUE(failsWith(t.text(), 9, "hardening",
                        {"unknown hardening law 'JohnsonCok'", "(did you mean 'JohnsonCook'?)"}));
}

TEST(ParserHardening, UnknownLawNumber) {
  EXPECT_TRUE(failsWith(copperScene().replace("hardening \"JohnsonCook\"", "  hardening 9").text(), 9, "hardening",
                        {"unknown hardening law '9'"}));
}

/// The copper scene with the SCGL tungsten-like example of tests/data/README.md N6 in place of its JC lines
/// (hardening on line 9, yield 10, yieldMax 11, betahard 12, nhard 13, GPpG0 14, GTpG0 15).
SceneText scglScene(const std::string& law = "SCGL") {
  return copperScene()
      .replace("hardening \"JohnsonCook\"", "  hardening " + law)
      .replace("Ajc 90", "  yield 2200")
      .replace("Bjc 292", "  yieldMax 4000")
      .replace("njc .31", "  betahard 7.7")
      .replace("Cjc 0.025", "  nhard .13")
      .replace("ep0jc 1", "  GPpG0 1e-5")
      .replace("Tmjc 1356", "  GTpG0 -2.2e-4")
      .erase("mjc 1.09");
}

TEST(ParserHardening, SCGLParsesInSI) {
  for (const std::string law : {"SCGL", "\"scgl\"", "4"}) {
    const mgd::Scene s = parseOk(scglScene(law).text());
    const auto* l = std::get_if<mgd::SCGLHardening>(&s.material().hardening);
    ASSERT_NE(l, nullptr) << law;
    EXPECT_DOUBLE_EQ(l->yield, 2200e6);
    EXPECT_DOUBLE_EQ(l->yieldMax, 4000e6);
    EXPECT_DOUBLE_EQ(l->betahard, 7.7);
    EXPECT_DOUBLE_EQ(l->nhard, 0.13);
    EXPECT_DOUBLE_EQ(l->GPpG0, 1e-11);  // 1/MPa -> 1/Pa
    EXPECT_DOUBLE_EQ(l->GTpG0, -2.2e-4);
  }
}

TEST(ParserHardening, SLParsesInSI) {
  SceneText t = scglScene("5")
                    .insertAfter("GTpG0 -2.2e-4", "  C1SL .71e6")
                    .insertAfter("C1SL .71e6", "  C2SL .012")
                    .insertAfter("C2SL .012", "  YP 3")
                    .insertAfter("YP 3", "  Uk .31");
  const mgd::Scene s = parseOk(t.text());
  const auto* l = std::get_if<mgd::SLHardening>(&s.material().hardening);
  ASSERT_NE(l, nullptr);
  EXPECT_DOUBLE_EQ(l->yieldMax, 4000e6);
  EXPECT_DOUBLE_EQ(l->C1, 0.71e6);
  EXPECT_DOUBLE_EQ(l->C2, 0.012e6);          // MPa s -> Pa s, and not written into YP (tests/data/README.md N7.9)
  EXPECT_DOUBLE_EQ(l->YP, 3e6);
  EXPECT_DOUBLE_EQ(l->UkOverk, 0.31 / 8.617332478e-5);  // eV -> K
  EXPECT_EQ(mgd::hardeningName(parseOk(scglScene("\"SL\"").text()).material().hardening), "SL");
  // An SL keyword under SCGL names the law it belongs to.
  SceneText u = scglScene().insertAfter("GTpG0 -2.2e-4", "  C2SL .012");
  EXPECT_TRUE(failsWith(u.text(), u.line("C2SL .012"), "C2SL",
                        {"is not a property of SCGL hardening", "belongs to SL"}));
}

TEST(ParserHardening, YieldMaxBelowYield) {
  // NairnMPM rejects yieldMax < yield (tests/data/README.md N3.5, N7.13); the error names the yieldMax line ...
  SceneText t = scglScene().replace("yieldMax 4000", "  yieldMax 1000");
  EXPECT_TRUE(failsWith(t.text(), 11, "yieldMax",
                        {"less than the yield stress", "1000 MPa", "2200 MPa", "SCGL hardening"}));
  // ... or the material's line when yieldMax is missing (its default 0 is below any yield).
  EXPECT_TRUE(failsWith(scglScene().erase("yieldMax 4000").text(), 1, "yieldMax",
                        {"less than the yield stress", "SCGL hardening"}));
  EXPECT_TRUE(failsWith(scglScene("SL").erase("yieldMax 4000").text(), 1, "yieldMax", {"SL hardening"}));
  SceneText v = scglScene("SL").insertAfter("GTpG0 -2.2e-4", "  YP 0");
  EXPECT_TRUE(failsWith(v.text(), v.line("YP 0"), "YP", {"must be > 0", "SL hardening"}));
}

TEST(ParserHardening, HardeningLineNeedsOneArgument) {
  EXPECT_TRUE(failsWith(copperScene().replace("hardening \"JohnsonCook\"", "  hardening").text(), 9, "hardening",
                        {"expected one law name or number"}));
}

TEST(ParserHardening, PropertyBeforeHardeningLine) {
  SceneText t = copperScene().erase("Ajc 90").insertAfter("Cv 385", "  Ajc 90");
  EXPECT_TRUE(failsWith(t.text(), t.line("Ajc 90"), "Ajc",
                        {"hardening property before the hardening line", "hardening \"JohnsonCook\""}));
}

TEST(ParserHardening, PropertyOfAnotherLaw) {
  SceneText t = pmmaScene().insertAfter("Ep 1500", "  Ajc 90");
  EXPECT_TRUE(failsWith(t.text(), t.line("Ajc 90"), "Ajc",
                        {"is not a property of Linear hardening", "belongs to JohnsonCook"}));
  SceneText u = copperScene().insertAfter("mjc 1.09", "  Ep 1500");
  EXPECT_TRUE(failsWith(u.text(), u.line("Ep 1500"), "Ep", {"is not a property of JohnsonCook hardening"}));
}

TEST(ParserHardening, InvalidLawParameterNamesItsLine) {
  SceneText t = copperScene().replace("Ajc 90", "  Ajc 0");
  EXPECT_TRUE(failsWith(t.text(), 10, "Ajc", {"must be > 0", "JohnsonCook hardening"}));
  SceneText u = copperScene().replace("Cjc 0.025", "  Cjc -0.1");
  EXPECT_TRUE(failsWith(u.text(), 13, "Cjc", {"must be >= 0"}));
  SceneText v = pmmaScene().replace("yield 40", "  yield 0");
  EXPECT_TRUE(failsWith(v.text(), v.line("yield 0"), "yield", {"must be > 0", "Linear hardening"}));
}

TEST(ParserHardening, RepeatedHardeningLineOrProperty) {
  SceneText t = copperScene().insertAfter("mjc 1.09", "  hardening \"Linear\"");
  EXPECT_TRUE(failsWith(t.text(), 17, "hardening", {"is repeated", "already set on line 9"}));
  SceneText u = copperScene().insertAfter("mjc 1.09", "  ajc 95");
  EXPECT_TRUE(failsWith(u.text(), 17, "ajc", {"is repeated", "already set on line 10"}));
}

// ================================================================== warnings

TEST(ParserWarnings, S0IsDeprecatedAliasOfS1) {
  const mgd::Scene s = parseOk(copperScene().replace("S1 1.5", "  S0 1.5").text());
  EXPECT_DOUBLE_EQ(s.material().eos.S1, 1.5);
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].loc.file, kFile);
  EXPECT_EQ(s.warnings[0].loc.line, 3);
  EXPECT_NE(s.warnings[0].message.find("S1"), std::string::npos) << s.warnings[0].message;
  EXPECT_NE(s.warnings[0].message.find("deprecated"), std::string::npos) << s.warnings[0].message;
}

TEST(ParserWarnings, S0AndS1TogetherIsARepeat) {
  SceneText t = copperScene().insertAfter("S1 1.5", "  S0 1.5");
  EXPECT_TRUE(failsWith(t.text(), 4, "S0", {"is repeated", "already set on line 3"}));
}

TEST(ParserWarnings, ElasticConstantsAndAlphaAreIgnoredWithAWarning) {
  const SceneText t = copperScene()
                          .insertAfter("G 48000", "  E 130000")
                          .insertAfter("E 130000", "  nu 0.34")
                          .insertAfter("nu 0.34", "  alpha 16.5");
  const mgd::Scene s = parseOk(t.text());
  EXPECT_DOUBLE_EQ(s.material().G, 48e9);  // G alone sets the shear modulus
  ASSERT_EQ(s.warnings.size(), 3u);
  const int lines[] = {t.line("E 130000"), t.line("nu 0.34"), t.line("alpha 16.5")};
  const char* const keys[] = {"'E'", "'nu'", "'alpha'"};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(s.warnings[k].loc.line, lines[k]);
    EXPECT_NE(s.warnings[k].message.find(keys[k]), std::string::npos) << s.warnings[k].message;
    EXPECT_NE(s.warnings[k].message.find("ignored"), std::string::npos) << s.warnings[k].message;
  }
}

TEST(ParserWarnings, IgnoredKeywordStillNeedsANumber) {
  SceneText t = copperScene().insertAfter("G 48000", "  E stiff");
  EXPECT_TRUE(failsWith(t.text(), 7, "E", {"expected a number", "'stiff'"}));
}

// ================================================================== material errors

TEST(ParserMaterial, ErrorMessageFormat) {
  const std::string text = copperScene().replace("Cjc 0.025", "  Cjcc 0.025").text();
  try {
    (void)mgd::parseScene(text, kFile);
    FAIL() << "no InputError";
  } catch (const mgd::InputError& e) {
    EXPECT_STREQ(e.what(), "test.path:13: error: 'Cjcc': unknown material property (did you mean 'Cjc'?)");
    EXPECT_EQ(e.where().line, 13);
    EXPECT_EQ(e.keyword(), "Cjcc");
    EXPECT_EQ(e.detail(), "unknown material property (did you mean 'Cjc'?)");
  }
}

TEST(ParserMaterial, UnknownPropertySuggestsGamma0) {
  EXPECT_TRUE(failsWith(copperScene().replace("gamma0 1.99", "  gama0 1.99").text(), 4, "gama0",
                        {"unknown material property", "(did you mean 'gamma0'?)"}));
}

TEST(ParserMaterial, UnknownPropertyFarFromEverythingHasNoSuggestion) {
  const std::string text = copperScene().insertAfter("Cv 385", "  Zzyzxqwv 1").text();
  EXPECT_TRUE(failsWith(text, 8, "Zzyzxqwv", {"unknown material property"}));
  try {
    (void)mgd::parseScene(text, kFile);
  } catch (const mgd::InputError& e) {
    EXPECT_EQ(std::string(e.what()).find("did you mean"), std::string::npos) << e.what();
  }
}

TEST(ParserMaterial, UnknownMaterialTypeSuggests) {
  const std::string text = copperScene()
                               .replace("Material \"copper\",\"Copper\",\"MGEOSMaterial\"",
                                        "Material \"copper\",\"Copper\",\"MGEOSMaterail\"")
                               .text();
  EXPECT_TRUE(failsWith(text, 1, "Material",
                        {"unknown material type 'MGEOSMaterail'", "(did you mean 'MGEOSMaterial'?)"}));
}

TEST(ParserMaterial, MaterialLineNeedsThreeArguments) {
  const std::string text =
      copperScene().replace("Material \"copper\",\"Copper\",\"MGEOSMaterial\"", "Material \"copper\",\"Copper\"").text();
  EXPECT_TRUE(failsWith(text, 1, "Material", {"expected three arguments"}));
}

TEST(ParserMaterial, EmptyIdRejected) {
  const std::string text = copperScene()
                               .replace("Material \"copper\",\"Copper\",\"MGEOSMaterial\"",
                                        "Material \"\",\"Copper\",\"MGEOSMaterial\"")
                               .replace("Path \"copper\"", "Path")
                               .text();
  EXPECT_TRUE(failsWith(text, 1, "Material", {"id must not be empty"}));
}

TEST(ParserMaterial, HEMGEOSWithExtras) {
  // HEMGEOSMaterial with its extras (SPEC §2): UJOption selects the tension branch, Kmax caps K/K0.
  const std::string base = copperScene()
                               .replace("Material \"copper\",\"Copper\",\"MGEOSMaterial\"",
                                        "Material \"copper\",\"Copper\",\"HEMGEOSMaterial\"")
                               .text();
  const mgd::Scene plain = parseOk(base);
  const mgd::MaterialSpec& m0 = plain.material();
  EXPECT_EQ(m0.type, mgd::MaterialType::of<mgd::NeoHookeanBbar>());
  EXPECT_EQ(m0.eos.tensionLaw, 1);  // default: SPEC §3.1's linear branch
  EXPECT_TRUE(m0.eos.tensionEnergy);
  EXPECT_EQ(m0.eos.etaMax(), m0.eos.etaSingular());  // no cap: eta_max = 1/S1 = 2/3
  EXPECT_NEAR(m0.eos.etaMax(), 2.0 / 3.0, 1e-12);

  SceneText t = SceneText{base}.insertAfter("Cv 385", "  Kmax 4\n  UJOption 2");
  const mgd::Scene capped = parseOk(t.text());
  const mgd::MaterialSpec& m = capped.material();
  EXPECT_EQ(m.eos.tensionLaw, 2);
  EXPECT_EQ(m.Kmax, 4.0);
  EXPECT_TRUE(std::isinf(m.eos.etaMax()));                     // capped: no compression limit
  EXPECT_NEAR(m.eos.bulkModulusRatio(m.eos.etaCap), 4.0, 1e-9); // K/K0 reaches Kmax at eta_cap
  // Beyond the cap K = -J dp/dJ = Kmax K0 exactly, and p is continuous at eta_cap.
  const double Jc = 1.0 - m.eos.etaCap;
  ASSERT_GT(Jc, 0.1);
  const double Jb = Jc - 0.05;
  EXPECT_NEAR(-Jb * m.eos.dPressure_dJ(Jb) / m.eos.K0(), 4.0, 1e-12);
  EXPECT_NEAR(m.eos.coldPressure(Jc * (1 - 1e-12)), m.eos.coldPressure(Jc * (1 + 1e-12)), 1e-6 * m.eos.K0());
  // UJOption 2 in tension: p = -K0 ln(J)/J.
  EXPECT_NEAR(m.eos.coldPressure(1.1), -m.eos.K0() * std::log(1.1) / 1.1, 1e-9 * m.eos.K0());

  SceneText bad = SceneText{base}.insertAfter("Cv 385", "  UJOption 3");
  EXPECT_TRUE(failsWith(bad.text(), 8, "UJOption", {"must be 0, 1 or 2"}));
}

TEST(ParserMaterial, HEMGEOSPropertyInMGEOS) {
  SceneText t = copperScene().insertAfter("Cv 385", "  Kmax 3");
  EXPECT_TRUE(failsWith(t.text(), 8, "Kmax", {"applies to HEMGEOSMaterial only"}));
}

TEST(ParserMaterial, MissingDoneAtEndOfFile) {
  const std::string text = SceneText(kCopperBlock).erase("Done").text();
  EXPECT_TRUE(failsWith(text, 1, "Material", {"material 'copper' has no closing 'Done'"}));
}

TEST(ParserMaterial, MissingDoneBeforePath) {
  SceneText t = copperScene().erase("Done");
  EXPECT_TRUE(failsWith(t.text(), t.line("Path \"copper\""), "Path",
                        {"material 'copper' (line 1) has no 'Done' before this line"}));
}

TEST(ParserMaterial, MissingDoneBeforeAnotherMaterial) {
  const SceneText t(SceneText(kCopperBlock).erase("Done").text() + kPmmaBlock + pathBlock("pmma"));
  EXPECT_TRUE(failsWith(t.text(), 17, "Material", {"material 'copper' (line 1) has no 'Done' before this line"}));
}

TEST(ParserMaterial, DuplicateMaterialId) {
  const std::string text = std::string(kCopperBlock) + kCopperBlock + pathBlock("copper");
  EXPECT_TRUE(failsWith(text, 18, "Material", {"duplicate material id 'copper'", "first defined on line 1"}));
}

TEST(ParserMaterial, RepeatedKeywordInBlock) {
  SceneText t = copperScene().insertAfter("Cv 385", "  rho 8.9");
  EXPECT_TRUE(failsWith(t.text(), 8, "rho", {"is repeated", "already set on line 5"}));
  // Case does not make it a different keyword.
  SceneText u = copperScene().insertAfter("Cv 385", "  c0 3900");
  EXPECT_TRUE(failsWith(u.text(), 8, "c0", {"is repeated", "already set on line 2"}));
}

TEST(ParserMaterial, NonNumericValue) {
  EXPECT_TRUE(failsWith(copperScene().replace("rho 8.96", "  rho abc").text(), 5, "rho",
                        {"expected a number", "got 'abc'"}));
  EXPECT_TRUE(failsWith(copperScene().replace("rho 8.96", "  rho 8.96g").text(), 5, "rho",
                        {"expected a number", "got '8.96g'"}));
  EXPECT_TRUE(failsWith(copperScene().replace("rho 8.96", "  rho 0x10").text(), 5, "rho",
                        {"expected a number", "got '0x10'"}));
}

TEST(ParserMaterial, NanAndInfRejected) {
  EXPECT_TRUE(failsWith(copperScene().replace("G 48000", "  G nan").text(), 6, "G", {"got 'nan'"}));
  EXPECT_TRUE(failsWith(copperScene().replace("G 48000", "  G inf").text(), 6, "G", {"got 'inf'"}));
  EXPECT_TRUE(failsWith(copperScene().replace("G 48000", "  G -Infinity").text(), 6, "G", {"got '-Infinity'"}));
  EXPECT_TRUE(failsWith(copperScene().replace("G 48000", "  G 1e999").text(), 6, "G", {"is not a finite number"}));
}

TEST(ParserMaterial, MissingOrExtraValue) {
  EXPECT_TRUE(failsWith(copperScene().replace("rho 8.96", "  rho").text(), 5, "rho",
                        {"expected exactly one value, got 0"}));
  EXPECT_TRUE(failsWith(copperScene().replace("rho 8.96", "  rho 8.96 9").text(), 5, "rho",
                        {"expected exactly one value, got 2"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Ajc 90", "  Ajc").text(), 10, "Ajc",
                        {"expected exactly one value, got 0"}));
}

TEST(ParserMaterial, DensityMustBePositive) {
  EXPECT_TRUE(failsWith(copperScene().replace("rho 8.96", "  rho 0").text(), 5, "rho", {"must be > 0"}));
  EXPECT_TRUE(failsWith(copperScene().replace("rho 8.96", "  rho -8.96").text(), 5, "rho", {"must be > 0"}));
}

TEST(ParserMaterial, SoundSpeedMustBePositive) {
  EXPECT_TRUE(failsWith(copperScene().replace("C0 3933", "  C0 0").text(), 2, "C0", {"must be > 0"}));
  EXPECT_TRUE(failsWith(copperScene().replace("C0 3933", "  C0 -3933").text(), 2, "C0", {"must be > 0"}));
}

TEST(ParserMaterial, HeatCapacityMustBePositive) {
  EXPECT_TRUE(failsWith(copperScene().replace("Cv 385", "  Cv 0").text(), 7, "Cv", {"must be > 0"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Cv 385", "  Cv -1").text(), 7, "Cv", {"must be > 0"}));
}

TEST(ParserMaterial, ShearModulusMustBeNonNegative) {
  EXPECT_TRUE(failsWith(copperScene().replace("G 48000", "  G -1").text(), 6, "G", {"must be >= 0"}));
  // G = 0 is a strengthless (hydrodynamic) material.
  EXPECT_DOUBLE_EQ(parseOk(copperScene().replace("G 48000", "  G 0").text()).material().G, 0.0);
}

TEST(ParserMaterial, OtherRangeChecks) {
  EXPECT_TRUE(failsWith(copperScene().replace("kCond 401", "  kCond -1").text(), 8, "kCond", {"must be >= 0"}));
  EXPECT_TRUE(failsWith(copperScene().replace("gamma0 1.99", "  gamma0 -0.1").text(), 4, "gamma0",
                        {"must be >= 0"}));
  SceneText t = copperScene().insertAfter("Cv 385", "  TaylorQuinney 1.5");
  EXPECT_TRUE(failsWith(t.text(), 8, "TaylorQuinney", {"must be in [0, 1]"}));
  // A huge S1 leaves a tiny compression range (eta_max = 1/S1): the 0.9 ramp then exceeds it.
  EXPECT_TRUE(failsWith(copperScene().replace("S1 1.5", "  S1 5000").text(), 23, "Ramp",
                        {"beyond the compression limit eta_max = 0.0002"}));
}

TEST(ParserMaterial, MissingRequiredDensity) {
  EXPECT_TRUE(failsWith(copperScene().erase("rho 8.96").text(), 1, "rho",
                        {"missing required property in material 'copper'", "density"}));
}

TEST(ParserMaterial, MissingRequiredShearModulus) {
  EXPECT_TRUE(failsWith(copperScene().erase("G 48000").text(), 1, "G",
                        {"missing required property in material 'copper'", "shear modulus"}));
}

TEST(ParserMaterial, MissingRequiredHeatCapacity) {
  EXPECT_TRUE(failsWith(copperScene().erase("Cv 385").text(), 1, "Cv",
                        {"missing required property in material 'copper'", "heat capacity"}));
}

TEST(ParserMaterial, MeltTemperatureMustExceedPathTemperature) {
  SceneText t = copperScene().replace("Temperature 298", "  Temperature 1356");
  EXPECT_TRUE(failsWith(t.text(), 15, "Tmjc",
                        {"Tmjc = 1356 K must exceed the reference temperature 1356 K", "(Temperature, line 20)"}));
  SceneText u = copperScene().replace("Temperature 298", "  Temperature 1400");
  EXPECT_TRUE(failsWith(u.text(), 15, "Tmjc", {"must exceed the reference temperature 1400 K"}));
  // Just below the melt temperature is accepted.
  EXPECT_DOUBLE_EQ(parseOk(copperScene().replace("Temperature 298", "  Temperature 1355").text()).path.T0, 1355.0);
}

TEST(ParserMaterial, StrayBlockKeywordOutsideABlock) {
  const std::string text = "rho 8.96\n" + copperScene().text();
  EXPECT_TRUE(failsWith(text, 1, "rho", {"is only valid inside a Material or Path block"}));
  EXPECT_TRUE(failsWith("Materail \"copper\",\"Copper\",\"MGEOSMaterial\"\n", 1, "Materail",
                        {"unknown command", "(did you mean 'Material'?)"}));
}

// ================================================================== path and scene errors

TEST(ParserPath, NoPathBlock) {
  EXPECT_TRUE(failsWith(kCopperBlock, 0, "Path", {"the file has no 'Path' block"}));
}

TEST(ParserPath, NoMaterial) {
  EXPECT_TRUE(failsWith(pathBlock("copper"), 0, "Material", {"the file defines no material"}));
  EXPECT_TRUE(failsWith("# nothing here\n\n", 0, "Material", {"the file defines no material"}));
}

TEST(ParserPath, PathWithoutIdUsesTheOnlyMaterial) {
  const mgd::Scene s = parseOk(copperScene().replace("Path \"copper\"", "Path").text());
  EXPECT_EQ(s.path.materialId, "copper");
  EXPECT_EQ(&s.material(), &s.materials[0]);
}

TEST(ParserPath, PathSelectsAmongSeveralMaterials) {
  const mgd::Scene s = parseOk(std::string(kCopperBlock) + kPmmaBlock + pathBlock("pmma"));
  ASSERT_EQ(s.materials.size(), 2u);
  EXPECT_EQ(s.material().id, "pmma");
  EXPECT_EQ(mgd::hardeningName(s.material().hardening), "Linear");
}

TEST(ParserPath, SeveralMaterialsAndPathWithoutId) {
  const SceneText t(std::string(kCopperBlock) + kPmmaBlock + "Path\n  Ramp 1e-4 F11 0.9\nDone\n");
  EXPECT_TRUE(failsWith(t.text(), 30, "Path", {"several materials", "Path \"copper\""}));
}

TEST(ParserPath, PathNamesMissingMaterial) {
  EXPECT_TRUE(failsWith(copperScene().replace("Path \"copper\"", "Path \"coper\"").text(), 19, "Path",
                        {"no material with id 'coper'", "(did you mean 'copper'?)"}));
  // The nearest of several ids.
  const std::string two = std::string(kCopperBlock) + kPmmaBlock + pathBlock("pmm");
  EXPECT_TRUE(failsWith(two, 30, "Path", {"no material with id 'pmm'", "(did you mean 'pmma'?)"}));
}

TEST(ParserPath, PathLineTakesAtMostOneArgument) {
  EXPECT_TRUE(failsWith(copperScene().replace("Path \"copper\"", "Path \"copper\" \"pmma\"").text(), 19, "Path",
                        {"at most one argument"}));
}

TEST(ParserPath, SecondPathBlock) {
  const std::string text = copperScene().text() + pathBlock("copper");
  EXPECT_TRUE(failsWith(text, 25, "Path", {"holds one path"}));
}

TEST(ParserPath, MissingDoneAtEndOfFile) {
  EXPECT_TRUE(failsWith(copperScene().eraseLast("Done").text(), 19, "Path", {"the path has no closing 'Done'"}));
}

TEST(ParserPath, MissingDoneBeforeMaterial) {
  const std::string text = copperScene().eraseLast("Done").text() + kPmmaBlock;
  EXPECT_TRUE(failsWith(text, 24, "Material", {"the path (line 19) has no 'Done' before this line"}));
}

TEST(ParserPath, NoSegments) {
  EXPECT_TRUE(failsWith(copperScene().erase("Ramp 1e-4 F11 0.9").text(), 19, "Path", {"has no segments"}));
}

TEST(ParserPath, UnknownKeywordSuggests) {
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramps 1e-4 F11 0.9").text(), 23, "Ramps",
                        {"unknown path keyword", "(did you mean 'Ramp'?)"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Temperature 298", "  Temprature 298").text(), 20, "Temprature",
                        {"unknown path keyword", "(did you mean 'Temperature'?)"}));
}

TEST(ParserPath, SettingsAfterFirstSegment) {
  SceneText t = copperScene().insertAfter("Ramp 1e-4 F11 0.9", "  Temperature 300");
  EXPECT_TRUE(failsWith(t.text(), 24, "Temperature", {"must come before the first segment"}));
  SceneText u = copperScene().insertAfter("Ramp 1e-4 F11 0.9", "  Output every");
  EXPECT_TRUE(failsWith(u.text(), 24, "Output", {"must come before the first segment"}));
}

TEST(ParserPath, RepeatedSetting) {
  SceneText t = copperScene().insertAfter("Temperature 298", "  temperature 300");
  EXPECT_TRUE(failsWith(t.text(), 21, "temperature", {"is repeated in the path"}));
}

TEST(ParserPath, TemperatureMustBePositive) {
  EXPECT_TRUE(failsWith(copperScene().replace("Temperature 298", "  Temperature 0").text(), 20, "Temperature",
                        {"must be > 0 K"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Temperature 298", "  Temperature").text(), 20, "Temperature",
                        {"expected one temperature"}));
}

TEST(ParserPath, StepsMustBeAWholeNumber) {
  SceneText t = copperScene().insertAfter("Output rows 201", "  Steps 0");
  EXPECT_TRUE(failsWith(t.text(), 23, "Steps", {"whole number >= 1", "'0'"}));
  SceneText u = copperScene().insertAfter("Output rows 201", "  Steps 2.5");
  EXPECT_TRUE(failsWith(u.text(), 23, "Steps", {"whole number >= 1", "'2.5'"}));
}

TEST(ParserPath, UnknownThermalMode) {
  EXPECT_TRUE(failsWith(copperScene().replace("Thermal adiabatic", "  Thermal adiabatc").text(), 21, "Thermal",
                        {"unknown thermal mode 'adiabatc'", "(did you mean 'adiabatic'?)"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 0.9 thermal hot").text(), 23,
                        "Ramp", {"unknown thermal mode 'hot'"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 0.9 thermal").text(), 23,
                        "Ramp", {"'thermal' needs a mode"}));
}

TEST(ParserPath, SegmentThermalOverride) {
  const mgd::Scene s = parseOk(
      copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 0.9 thermal isothermal").text());
  ASSERT_TRUE(s.path.segments.at(0).thermal.has_value());
  EXPECT_EQ(s.path.segments[0].thermal->mode, mgd::ThermalMode::Isothermal);
  EXPECT_EQ(s.path.thermal.mode, mgd::ThermalMode::Adiabatic);
}

TEST(ParserPath, HoldSegments) {
  const mgd::Scene s = parseOk(copperScene().insertAfter("Ramp 1e-4 F11 0.9", "  Hold 5e-5 thermal isothermal").text());
  ASSERT_EQ(s.path.segments.size(), 2u);
  EXPECT_EQ(s.path.segments[1].kind, mgd::SegmentKind::Hold);
  EXPECT_EQ(s.path.segments[1].keyword, "Hold");
  EXPECT_DOUBLE_EQ(s.path.segments[1].duration, 5e-5);
  for (const auto& f : s.path.segments[1].Ftarget) EXPECT_FALSE(f.has_value());
  EXPECT_DOUBLE_EQ(s.path.duration(), 1.5e-4);
  SceneText t = copperScene().insertAfter("Ramp 1e-4 F11 0.9", "  Hold 5e-5 F11 0.8");
  EXPECT_TRUE(failsWith(t.text(), 24, "Hold", {"unexpected 'F11'", "expected a stress component"}));
}

TEST(ParserPath, RampWithoutDuration) {
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp").text(), 23, "Ramp",
                        {"expected a duration in seconds first"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp F11 0.9").text(), 23, "Ramp",
                        {"expected a number for the duration (s)", "got 'F11'"}));
}

TEST(ParserPath, RampDurationMustBePositive) {
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp -1e-4 F11 0.9").text(), 23, "Ramp",
                        {"the duration must be > 0 s"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 0 F11 0.9").text(), 23, "Ramp",
                        {"the duration must be > 0 s"}));
}

TEST(ParserPath, RampWithoutTargets) {
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4").text(), 23, "Ramp",
                        {"needs at least one F or stress target"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 thermal adiabatic").text(), 23,
                        "Ramp", {"needs at least one F or stress target"}));
}

TEST(ParserPath, BadFComponentName) {
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F44 0.9").text(), 23, "Ramp",
                        {"unexpected 'F44'", "F11..F33"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 G11 0.9").text(), 23, "Ramp",
                        {"unexpected 'G11'"}));
}

TEST(ParserPath, FComponentTargetProblems) {
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11").text(), 23, "Ramp",
                        {"'F11' needs a value"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 abc").text(), 23, "Ramp",
                        {"expected a number for F11", "got 'abc'"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 0.9 f11 0.8").text(), 23,
                        "Ramp", {"'f11' is given twice"}));
}

TEST(ParserPath, AllNineFComponentsMapRowMajor) {
  const mgd::Scene s = parseOk(
      copperScene()
          .replace("Ramp 1e-4 F11 0.9",
                   "  Ramp 1e-4 F11 0.91 F12 0.01 F13 0.02 F21 0.03 F22 0.95 F23 0.04 F31 0.05 F32 0.06 F33 0.97")
          .text());
  const double expected[9] = {0.91, 0.01, 0.02, 0.03, 0.95, 0.04, 0.05, 0.06, 0.97};
  const auto& tgt = s.path.segments.at(0).Ftarget;
  for (std::size_t c = 0; c < 9; ++c) {
    ASSERT_TRUE(tgt[c].has_value()) << c;
    EXPECT_DOUBLE_EQ(*tgt[c], expected[c]) << c;
  }
}

TEST(ParserPath, DetFMustStayPositive) {
  // S1 = 0.5 has no compression limit on (0, 1]: only det F stops the path.
  SceneText t = copperScene().replace("S1 1.5", "  S1 0.5").replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 -0.1");
  EXPECT_TRUE(failsWith(t.text(), 23, "Ramp", {"det F", "<= 0 along this segment"}));
  SceneText u = copperScene().replace("S1 1.5", "  S1 0.5").replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 0");
  EXPECT_TRUE(failsWith(u.text(), 23, "Ramp", {"det F", "<= 0 along this segment"}));
  // With copper a big jump past J = 0 reaches the compression limit first (J falls continuously).
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 -100").text(), 23, "Ramp",
                        {"compression limit"}));
  // det F is a cubic along a linear segment: a dip below 0 between the ends is found exactly
  // (det F < 0 only for t/T in (0.470, 0.480); det F = +1.22 at the end).
  SceneText dip = copperScene().replace("S1 1.5", "  S1 0.5").replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 -1.1277 F22 -1.0833");
  EXPECT_TRUE(failsWith(dip.text(), 23, "Ramp", {"det F", "<= 0 along this segment"}));
  // Copper's compression limit is reached before J = 0 on the way to F11 = -0.1.
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 -0.1").text(), 23, "Ramp",
                        {"compression limit"}));
  // The error names the segment at fault, not the first one.
  SceneText v = copperScene()
                    .replace("S1 1.5", "  S1 0.5")
                    .insertAfter("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F22 -0.5");
  EXPECT_TRUE(failsWith(v.text(), 24, "Ramp", {"det F"}));
}

TEST(ParserPath, CompressionLimitEtaMax) {
  // Copper S1 = 1.5: eta_max = 1/1.5 = 0.6667.  F11 0.3 -> eta 0.7.
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 0.3").text(), 23, "Ramp",
                        {"beyond the compression limit eta_max = 0.666667", "material 'copper'"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 0.33").text(), 23, "Ramp",
                        {"compression limit"}));
  // eta = 0.66 < 0.6667 is accepted.
  EXPECT_EQ(parseOk(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F11 0.34").text()).path.segments.size(),
            1u);
  // Volume-preserving shear never approaches the limit.
  EXPECT_EQ(parseOk(copperScene().replace("Ramp 1e-4 F11 0.9", "  Ramp 1e-4 F12 2").text()).path.segments.size(), 1u);
}

TEST(ParserPath, OutputBadMode) {
  EXPECT_TRUE(failsWith(copperScene().replace("Output rows 201", "  Output rowz 201").text(), 22, "Output",
                        {"unknown output mode 'rowz'", "(did you mean 'rows'?)"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Output rows 201", "  Output").text(), 22, "Output",
                        {"expected 'every', 'rows N' or 'times t1 t2 ...'"}));
}

TEST(ParserPath, OutputRowsAndEvery) {
  EXPECT_TRUE(failsWith(copperScene().replace("Output rows 201", "  Output rows 1").text(), 22, "Output",
                        {"a whole number >= 2"}));
  // One message for every count below 2 (a review: 0 asked for ">= 1", then 1 was refused).
  for (const char* n : {"0", "-3", "2.5"})
    EXPECT_TRUE(failsWith(copperScene().replace("Output rows 201", std::string("  Output rows ") + n).text(), 22, "Output",
                          {"a whole number >= 2", std::string("got '") + n + "'"}))
        << n;
  EXPECT_TRUE(failsWith(copperScene().replace("Output rows 201", "  Output rows").text(), 22, "Output",
                        {"expected 'Output rows N'"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Output rows 201", "  Output every 5").text(), 22, "Output",
                        {"'Output every' takes no value"}));
  const mgd::Scene s = parseOk(copperScene().replace("Output rows 201", "  Output every").text());
  EXPECT_EQ(s.path.output.mode, mgd::OutputControl::Mode::EveryStep);
  EXPECT_EQ(s.path.output.loc.line, 22);
}

TEST(ParserPath, OutputTimesMustIncrease) {
  EXPECT_TRUE(failsWith(copperScene().replace("Output rows 201", "  Output times 5e-5 2e-5").text(), 22, "Output",
                        {"output times must be increasing ('2e-5')"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Output rows 201", "  Output times 5e-5 5e-5").text(), 22, "Output",
                        {"output times must be increasing"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Output rows 201", "  Output times -1e-5 5e-5").text(), 22,
                        "Output", {"output times must be >= 0"}));
  EXPECT_TRUE(failsWith(copperScene().replace("Output rows 201", "  Output times").text(), 22, "Output",
                        {"expected 'Output times t1 t2 ...'"}));
}

TEST(ParserPath, OutputTimeAfterEndOfPath) {
  EXPECT_TRUE(failsWith(copperScene().replace("Output rows 201", "  Output times 5e-5 2e-4").text(), 22, "Output",
                        {"output time 0.0002 s is after the end of the path (0.0001 s)"}));
  // The end itself is a valid output time.
  const mgd::Scene s = parseOk(copperScene().replace("Output rows 201", "  Output times 0 5e-5 1e-4").text());
  EXPECT_EQ(s.path.output.times, (std::vector<double>{0.0, 5e-5, 1e-4}));
}

// ================================================================== files

TEST(ParserFile, LoadMissingFileNamesIt) {
  const std::string name = "/nonexistent-dir-mgd/no_such_file.path";
  try {
    (void)mgd::loadScene(name);
    FAIL() << "no InputError";
  } catch (const mgd::InputError& e) {
    EXPECT_EQ(e.where().file, name);
    EXPECT_EQ(e.where().line, 0);
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

TEST(ParserFile, LoadedSceneKeepsFileNameInLocations) {
  const std::string name = sourcePath("paths/pmma_uniaxial_strain_1e3.path");
  const mgd::Scene s = mgd::loadScene(name);
  EXPECT_EQ(s.file, name);
  EXPECT_EQ(s.material().loc.file, name);
  EXPECT_EQ(s.path.loc.file, name);
  EXPECT_FALSE(s.text.empty());
}
