// Optional plotting through gnuplot: columns of CSV files (a run over its reference) drawn into an
// SVG or PNG.  The library only writes a gnuplot script and runs the `gnuplot` executable if it is
// on PATH (Debian: gnuplot-nox); gnuplot is not a build dependency.
#pragma once

#include <string>
#include <vector>

namespace mgd {

/// One curve: y against x, both read from `file` by column name.  The plotted values are
/// offset + scale * column, e.g. xOffset 1, xScale -1 on F11 plots the compressive strain 1 - F11,
/// xScale 1000 turns km/s into m/s.  Empty cells are missing values: the point is skipped.
struct PlotSeries {
  std::string file;
  std::string xColumn, yColumn;
  double xScale = 1, yScale = 1;
  double xOffset = 0, yOffset = 0;
  std::string title;  ///< legend entry; empty: the file's name without folder and extension
  enum class Style { Line, Points, LinesPoints } style = Style::Line;
};

struct PlotSpec {
  std::string output;  ///< ".svg" (svg terminal) or ".png" (pngcairo terminal)
  std::string title, xLabel, yLabel;
  std::vector<PlotSeries> series;  ///< drawn in order: later series on top
  bool logX = false, logY = false;
  std::string key = "below";  ///< legend position, gnuplot words ("top left", "bottom right", "off", ...)
};

/// The gnuplot script (pure).  It reads the CSV files itself (separator ',', columns by header
/// name, empty cells missing) and writes spec.output, or the file named by the gnuplot variable
/// mgd_output if that is defined (`gnuplot -e "mgd_output='x.svg'" script.gp`).
/// Throws std::invalid_argument on an unsupported output extension, no series, an empty file or
/// column name, control characters in a string, or a bad key position.
std::string gnuplotScript(const PlotSpec& spec);

/// True if an executable `gnuplot` is on PATH.
bool gnuplotAvailable();

/// Writes the script next to the output (out.svg -> out.gp, kept so the plot can be edited and
/// redrawn with `gnuplot out.gp`), checks that every series' file has its columns, runs gnuplot
/// on a temporary output name and renames the result onto spec.output (an existing output is
/// replaced only by a complete new one).  Returns gnuplot's warnings (its stderr; usually empty).
/// Throws std::invalid_argument as gnuplotScript and if a CSV file is missing, a folder or empty or a
/// column is missing (bad input), std::runtime_error if gnuplot is not installed (the message says to install gnuplot-nox) or if it fails
/// (the message includes its stderr).
std::string renderPlot(const PlotSpec& spec);

/// The preset names: "stress-strain", "p-J", "T-t", "Us-up".
const std::vector<std::string>& plotPresetNames();

/// A preset plot of a run CSV over an optional reference CSV (empty string: none):
///   stress-strain  x = 1 - F11, y = -sxx_MPa (compression positive)
///   p-J            x = J, y = p_MPa (a reference without J but with F11 uses J = F11, uniaxial strain)
///   T-t            x = t_s, y = T_K
///   Us-up          x = up_m_s, y = Us_m_s, points (a reference with Up_km_s, Us_km_s, as the
///                  Marsh (1980) copper data, is scaled to m/s)
/// The reference's header is read to choose its columns.  Throws std::invalid_argument for an
/// unknown preset (the message lists the valid ones) or a reference without the needed columns,
/// std::invalid_argument too if the reference cannot be read.
PlotSpec presetPlot(const std::string& preset, const std::string& runCsv,
                    const std::string& referenceCsv, const std::string& output);

/// `plot DIR` on a sweep's --each folder: every member listed in DIR/members*.csv (written by
/// `sweep --each`) drawn as the last series of `single` is (its columns, scales and style), titled by
/// the member's swept values ("S1=1.4, Ajc=90"); the series of `single` before its last (a reference)
/// stay first.  Members that failed are drawn from their partial CSV, marked "(failed)"; a member
/// with no file is left out.  Throws std::invalid_argument if DIR has no members.csv or it is malformed.
PlotSpec sweepOverlayPlot(const std::string& dir, const PlotSpec& single);

/// The first member file listed in DIR/members*.csv (a template for sweepOverlayPlot); throws
/// std::invalid_argument as sweepOverlayPlot.
std::string firstSweepMemberFile(const std::string& dir);

}  // namespace mgd
