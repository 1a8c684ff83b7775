// Plotting through gnuplot: the script text, the presets, and a real render into SVG when gnuplot
// is installed (otherwise the clear "install gnuplot-nox" error); a PATH without gnuplot always
// gives that error.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "mgd/io/plot.hpp"

namespace {

namespace fs = std::filesystem;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::string readFile(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
}

/// A fresh folder under the temporary directory, removed at the end of the test.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("mgd_plot_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

/// Sets PATH for the scope of the object.
class PathOverride {
 public:
  explicit PathOverride(const std::string& value) {
    const char* old = std::getenv("PATH");
    had_ = old != nullptr;
    if (had_) old_ = old;
    ::setenv("PATH", value.c_str(), 1);
  }
  ~PathOverride() {
    if (had_) ::setenv("PATH", old_.c_str(), 1);
    else ::unsetenv("PATH");
  }

 private:
  bool had_ = false;
  std::string old_;
};

// A run CSV as mgdriver writes it for a shock path (shortened): Us_m_s, up_m_s empty off shocks.
const char* const kRunCsv =
    "t_s,F11,J,sxx_MPa,p_MPa,T_K,Us_m_s,up_m_s\n"
    "0,1,1,0,0,298,,\n"
    "1e-8,0.95,0.95,-8000,7900,310,4200,200\n"
    "2e-8,0.96,0.96,-6000,5900,309,,\n"
    "3e-8,0.89,0.89,-20000,19800,360,4700,500\n";

// The header of the Marsh (1980) file, and one row of it.
const char* const kMarshCsv =
    "rho0_g_cc,Us_km_s,Up_km_s,P_GPa,V_cc_g,rho_g_cc,V_V0,Exp\n"
    "8.920,4.314,0.210,8.081,0.1067,9.376,0.951,im1\n";

mgd::PlotSpec twoSeriesSpec(const std::string& output) {
  mgd::PlotSpec spec;
  spec.output = output;
  spec.title = "Us-up";
  spec.xLabel = "up (m/s)";
  spec.yLabel = "Us (m/s)";
  mgd::PlotSeries ref;
  ref.file = "marsh.csv";
  ref.xColumn = "Up_km_s";
  ref.yColumn = "Us_km_s";
  ref.xScale = 1000;
  ref.yScale = 1000;
  ref.style = mgd::PlotSeries::Style::Points;
  ref.title = "Marsh (1980)";
  mgd::PlotSeries run;
  run.file = "run.csv";
  run.xColumn = "up_m_s";
  run.yColumn = "Us_m_s";
  spec.series = {ref, run};
  return spec;
}

}  // namespace

TEST(PlotScript, SvgTerminalOutputSeriesAndMissingValues) {
  const std::string s = mgd::gnuplotScript(twoSeriesSpec("out/hugoniot.svg"));
  EXPECT_TRUE(contains(s, "set terminal svg")) << s;
  EXPECT_TRUE(contains(s, "'out/hugoniot.svg'")) << s;
  EXPECT_TRUE(contains(s, "set output mgd_output")) << s;
  EXPECT_TRUE(contains(s, "set datafile separator ','")) << s;
  EXPECT_TRUE(contains(s, "set datafile missing ''")) << s;
  EXPECT_TRUE(contains(s, "'marsh.csv' using (1000*column('Up_km_s')):(1000*column('Us_km_s')) with points")) << s;
  EXPECT_TRUE(contains(s, "'run.csv' using (column('up_m_s')):(column('Us_m_s')) with lines")) << s;
  EXPECT_TRUE(contains(s, "title 'Marsh (1980)'")) << s;
  EXPECT_TRUE(contains(s, "set key below")) << s;
  EXPECT_TRUE(contains(s, "title 'run'")) << s;  // default title: the file's stem
  EXPECT_TRUE(contains(s, "set xlabel 'up (m/s)'")) << s;
  EXPECT_TRUE(contains(s, "noenhanced")) << s;  // underscores in names stay underscores
  EXPECT_FALSE(contains(s, "logscale")) << s;
  EXPECT_FALSE(contains(s, "pngcairo")) << s;
}

TEST(PlotScript, LogScalesPngAndOffsets) {
  mgd::PlotSpec spec = twoSeriesSpec("a.PNG");
  spec.logX = true;
  spec.logY = true;
  spec.series[1].xOffset = 1;
  spec.series[1].xScale = -1;
  spec.series[1].yScale = -0.5;
  const std::string s = mgd::gnuplotScript(spec);
  EXPECT_TRUE(contains(s, "set terminal pngcairo")) << s;
  EXPECT_TRUE(contains(s, "set logscale x")) << s;
  EXPECT_TRUE(contains(s, "set logscale y")) << s;
  EXPECT_TRUE(contains(s, "using (1 - column('up_m_s')):(-0.5*column('Us_m_s'))")) << s;
}

TEST(PlotScript, QuotesAndSpecialFileNamesAreEscaped) {
  mgd::PlotSpec spec = twoSeriesSpec("it's.svg");
  spec.series[0].file = "<rm -rf x";  // gnuplot would run this as an input pipe
  spec.series[1].file = "don't.csv";
  spec.series[1].yColumn = "a'b";
  spec.title = "Joe's plot";
  const std::string s = mgd::gnuplotScript(spec);
  EXPECT_TRUE(contains(s, "'it''s.svg'")) << s;
  EXPECT_TRUE(contains(s, "'./<rm -rf x' using")) << s;
  EXPECT_TRUE(contains(s, "'don''t.csv' using")) << s;
  EXPECT_TRUE(contains(s, "column('a''b')")) << s;
  EXPECT_TRUE(contains(s, "set title 'Joe''s plot'")) << s;
}

TEST(PlotScript, RejectsBadSpecs) {
  EXPECT_THROW(mgd::gnuplotScript(twoSeriesSpec("out.pdf")), std::invalid_argument);
  EXPECT_THROW(mgd::gnuplotScript(twoSeriesSpec("")), std::invalid_argument);
  mgd::PlotSpec none = twoSeriesSpec("a.svg");
  none.series.clear();
  EXPECT_THROW(mgd::gnuplotScript(none), std::invalid_argument);
  mgd::PlotSpec newline = twoSeriesSpec("a.svg");
  newline.series[0].file = "a\nsystem('x')";
  EXPECT_THROW(mgd::gnuplotScript(newline), std::invalid_argument);
  mgd::PlotSpec noColumn = twoSeriesSpec("a.svg");
  noColumn.series[1].xColumn.clear();
  EXPECT_THROW(mgd::gnuplotScript(noColumn), std::invalid_argument);
  mgd::PlotSpec badKey = twoSeriesSpec("a.svg");
  badKey.key = "top; system('x')";
  EXPECT_THROW(mgd::gnuplotScript(badKey), std::invalid_argument);
}

TEST(PlotPreset, MapsPresetsToColumns) {
  const auto ss = mgd::presetPlot("stress-strain", "run.csv", "", "ss.svg");
  ASSERT_EQ(ss.series.size(), 1u);
  EXPECT_EQ(ss.output, "ss.svg");
  EXPECT_EQ(ss.series[0].file, "run.csv");
  EXPECT_EQ(ss.series[0].xColumn, "F11");
  EXPECT_EQ(ss.series[0].xScale, -1.0);
  EXPECT_EQ(ss.series[0].xOffset, 1.0);
  EXPECT_EQ(ss.series[0].yColumn, "sxx_MPa");
  EXPECT_EQ(ss.series[0].yScale, -1.0);

  const auto pj = mgd::presetPlot("p-J", "run.csv", "", "pj.svg");
  EXPECT_EQ(pj.series.at(0).xColumn, "J");
  EXPECT_EQ(pj.series.at(0).yColumn, "p_MPa");

  const auto tt = mgd::presetPlot("T-t", "run.csv", "", "tt.svg");
  EXPECT_EQ(tt.series.at(0).xColumn, "t_s");
  EXPECT_EQ(tt.series.at(0).yColumn, "T_K");

  const auto us = mgd::presetPlot("Us-up", "run.csv", "", "us.svg");
  EXPECT_EQ(us.series.at(0).xColumn, "up_m_s");
  EXPECT_EQ(us.series.at(0).yColumn, "Us_m_s");
  EXPECT_EQ(us.series.at(0).style, mgd::PlotSeries::Style::Points);

  EXPECT_EQ(mgd::plotPresetNames().size(), 4u);
}

TEST(PlotPreset, ReferenceColumnsAreChosenFromItsHeader) {
  TempDir dir("preset");
  const fs::path marsh = dir.path() / "marsh.csv";
  writeFile(marsh, kMarshCsv);
  const auto us = mgd::presetPlot("Us-up", "run.csv", marsh.string(), "us.svg");
  ASSERT_EQ(us.series.size(), 2u);
  EXPECT_EQ(us.series[0].file, marsh.string());  // the reference is drawn first, the run on top
  EXPECT_EQ(us.series[0].xColumn, "Up_km_s");
  EXPECT_EQ(us.series[0].xScale, 1000.0);
  EXPECT_EQ(us.series[0].yColumn, "Us_km_s");
  EXPECT_EQ(us.series[0].yScale, 1000.0);
  EXPECT_EQ(us.series[1].file, "run.csv");

  // The real Marsh file has those columns too.
  const std::string real = std::string(MGD_SOURCE_DIR) + "/reference/hugoniot/copper_marsh1980.csv";
  EXPECT_EQ(mgd::presetPlot("Us-up", "run.csv", real, "us.svg").series.at(0).xColumn, "Up_km_s");

  // A NairnMPM reference has F11 but no J: uniaxial strain, J = F11.
  const fs::path nairn = dir.path() / "nairn.csv";
  writeFile(nairn, "step,t_s,F11,sxx_MPa,p_MPa,T_K\n0,0,1,0,0,298\n");
  const auto pj = mgd::presetPlot("p-J", "run.csv", nairn.string(), "pj.svg");
  EXPECT_EQ(pj.series.at(0).xColumn, "F11");
  EXPECT_EQ(pj.series.at(1).xColumn, "J");
  EXPECT_THROW(mgd::presetPlot("Us-up", "run.csv", nairn.string(), "us.svg"), std::invalid_argument);
  // A missing reference is bad input (invalid_argument: `plot` exits 2), not a failed drawing.
  EXPECT_THROW(mgd::presetPlot("T-t", "run.csv", (dir.path() / "absent.csv").string(), "t.svg"),
               std::invalid_argument);
}

TEST(PlotPreset, UnknownPresetListsTheValidOnes) {
  try {
    mgd::presetPlot("stress-time", "run.csv", "", "x.svg");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_TRUE(contains(m, "stress-time")) << m;
    for (const auto& name : {"stress-strain", "p-J", "T-t", "Us-up"}) EXPECT_TRUE(contains(m, name)) << m;
  }
}

TEST(PlotRender, DrawsSvgOrSaysToInstallGnuplot) {
  TempDir dir("render");
  writeFile(dir.path() / "run.csv", kRunCsv);
  writeFile(dir.path() / "marsh.csv", kMarshCsv);
  mgd::PlotSpec spec = twoSeriesSpec((dir.path() / "hugoniot.svg").string());
  spec.series[0].file = (dir.path() / "marsh.csv").string();
  spec.series[1].file = (dir.path() / "run.csv").string();
  spec.series[1].style = mgd::PlotSeries::Style::LinesPoints;

  if (mgd::gnuplotAvailable()) {
    mgd::renderPlot(spec);
    const std::string svg = readFile(spec.output);
    EXPECT_TRUE(contains(svg, "<svg")) << svg.substr(0, 400);
    EXPECT_TRUE(contains(svg, "<path")) << svg.substr(0, 400);
    EXPECT_TRUE(contains(svg, "Marsh (1980)"));  // the legend
    if (contains(svg, "GNUPLOT 5.4")) {
      // The run's point type 7 is the svg symbol gpPt6 in gnuplot 5.4: its 2 shock rows and the
      // legend sample.  The 2 rows with empty Us_m_s, up_m_s are skipped, not drawn.
      std::size_t uses = 0;
      for (auto at = svg.find("href='#gpPt6'"); at != std::string::npos; at = svg.find("href='#gpPt6'", at + 1)) ++uses;
      EXPECT_EQ(uses, 3u);
    }
    EXPECT_TRUE(fs::exists(dir.path() / "hugoniot.gp"));
    // Redrawing replaces the plot; only the inputs, the plot and its script remain.
    mgd::renderPlot(spec);
    for (const auto& entry : fs::directory_iterator(dir.path())) {
      const std::string name = entry.path().filename().string();
      EXPECT_TRUE(name == "run.csv" || name == "marsh.csv" || name == "hugoniot.svg" || name == "hugoniot.gp")
          << "left behind: " << name;
    }
  } else {
    try {
      mgd::renderPlot(spec);
      FAIL() << "renderPlot without gnuplot did not throw";
    } catch (const std::runtime_error& e) {
      EXPECT_TRUE(contains(e.what(), "gnuplot-nox")) << e.what();
    }
  }
}

TEST(PlotRender, WithoutGnuplotOnPathSaysToInstallIt) {
  TempDir dir("nognuplot");
  writeFile(dir.path() / "run.csv", kRunCsv);
  mgd::PlotSpec spec = mgd::presetPlot("T-t", (dir.path() / "run.csv").string(), "",
                                       (dir.path() / "t.svg").string());
  PathOverride path((dir.path() / "no-such-folder").string());
  EXPECT_FALSE(mgd::gnuplotAvailable());
  try {
    mgd::renderPlot(spec);
    FAIL() << "renderPlot without gnuplot did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), "gnuplot-nox")) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path() / "t.svg"));
  EXPECT_TRUE(fs::exists(dir.path() / "t.gp"));  // the script is written anyway
}

TEST(PlotRender, MissingColumnIsReportedBeforeRunningGnuplot) {
  TempDir dir("column");
  writeFile(dir.path() / "run.csv", "t_s,F11,sxx_MPa\n0,1,0\n");
  const auto spec = mgd::presetPlot("Us-up", (dir.path() / "run.csv").string(), "", (dir.path() / "u.svg").string());
  try {
    mgd::renderPlot(spec);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "up_m_s")) << e.what();
  }
}

TEST(PlotRender, GnuplotFailureCarriesItsMessage) {
  if (!mgd::gnuplotAvailable()) {
    // Without gnuplot the failure is the missing program, checked by the tests above.
    TempDir dir("fail0");
    writeFile(dir.path() / "run.csv", kRunCsv);
    EXPECT_THROW(mgd::renderPlot(mgd::presetPlot("T-t", (dir.path() / "run.csv").string(), "",
                                                 (dir.path() / "t.svg").string())),
                 std::runtime_error);
    return;
  }
  TempDir dir("fail");
  // The columns exist but hold no number: gnuplot has nothing to draw and fails.
  writeFile(dir.path() / "run.csv", "t_s,T_K\n,\n,\n");
  const auto spec = mgd::presetPlot("T-t", (dir.path() / "run.csv").string(), "", (dir.path() / "t.svg").string());
  try {
    mgd::renderPlot(spec);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(contains(e.what(), "gnuplot failed")) << e.what();
    EXPECT_TRUE(contains(e.what(), "line")) << e.what();  // gnuplot's own message names the script line
  }
  for (const auto& entry : fs::directory_iterator(dir.path())) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "run.csv" || name == "t.gp") << "left behind: " << name;
  }
}
