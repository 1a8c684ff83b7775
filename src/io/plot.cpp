#include "mgd/io/plot.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "mgd/io/csv.hpp"
#include "mgd/diagnostics.hpp"

namespace mgd {

namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------- quoting and validation

void rejectControlChars(const std::string& s, const std::string& what) {
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      throw std::invalid_argument("plot: " + what + " contains a control character (newline, tab, ...)");
  }
}

/// A gnuplot single-quoted string: no escapes are processed inside, a quote is written twice.
std::string gpQuote(const std::string& s) {
  std::string o = "'";
  for (char c : s) {
    if (c == '\'') o += "''";
    else o += c;
  }
  return o + "'";
}

/// A file name as gnuplot reads it literally.  gnuplot gives a leading '<' (input pipe), '|'
/// (output pipe), '~' (home) and the names '-', '+', '++' special meanings: those get "./".
std::string gpFileName(const std::string& path, const std::string& what) {
  if (path.empty()) throw std::invalid_argument("plot: " + what + " is empty");
  rejectControlChars(path, what + " '" + path + "'");
  const bool special = path[0] == '<' || path[0] == '|' || path[0] == '~' || path == "-" ||
                       path == "+" || path == "++";
  return gpQuote(special ? "./" + path : path);
}

/// A POSIX shell single-quoted word.
std::string shQuote(const std::string& s) {
  std::string o = "'";
  for (char c : s) {
    if (c == '\'') o += "'\\''";
    else o += c;
  }
  return o + "'";
}

std::string lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

enum class Terminal { Svg, Png };

Terminal terminalFor(const std::string& output) {
  if (output.empty()) throw std::invalid_argument("plot: no output file given (.svg or .png)");
  const std::string ext = lower(fs::path(output).extension().string());
  if (ext == ".svg") return Terminal::Svg;
  if (ext == ".png") return Terminal::Png;
  throw std::invalid_argument("plot: output '" + output +
                              "' must end in .svg or .png (the format is chosen by the extension)");
}

/// Shortest round-trip text of a finite number, e.g. 1000, -1, 0.001, 1e-06.
std::string number(double v, const std::string& what) {
  if (!std::isfinite(v)) throw std::invalid_argument("plot: " + what + " is not a finite number");
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

/// offset + scale * column('name') as a gnuplot using-expression, written without the identities.
std::string axisExpression(const std::string& column, double scale, double offset,
                           const std::string& what) {
  if (column.empty()) throw std::invalid_argument("plot: " + what + " column is empty");
  rejectControlChars(column, what + " column");
  const std::string c = "column(" + gpQuote(column) + ")";
  std::string term = scale == 1.0    ? c
                     : scale == -1.0 ? "-" + c
                                     : number(scale, what + " scale") + "*" + c;
  if (offset != 0.0) {
    const std::string o = number(offset, what + " offset");
    term = term[0] == '-' ? o + " - " + term.substr(1) : o + " + " + term;
  }
  return "(" + term + ")";
}

/// Point types: open circle, filled circle, open square, filled square, triangles, diamonds.
int pointType(std::size_t i) {
  static const int kTypes[] = {6, 7, 4, 5, 8, 9, 12, 13};
  return kTypes[i % (sizeof kTypes / sizeof kTypes[0])];
}

std::string styleClause(PlotSeries::Style style, std::size_t i) {
  const int type = pointType(i);
  const std::string pt = "pt " + std::to_string(type) + (type % 2 == 1 ? " ps 1.1" : " ps 0.8");  // filled: larger
  switch (style) {
    case PlotSeries::Style::Points: return "with points " + pt;
    case PlotSeries::Style::LinesPoints: return "with linespoints lw 2 " + pt;
    case PlotSeries::Style::Line: break;
  }
  return "with lines lw 2";
}

std::string defaultTitle(const std::string& file) { return fs::path(file).stem().string(); }

// ---------------------------------------------------------------- CSV headers

std::vector<std::string> splitHeader(std::string line) {
  if (line.size() >= 3 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // UTF-8 BOM
  std::vector<std::string> cells;
  std::istringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    cells.push_back(b == std::string::npos ? std::string{} : cell.substr(b, e - b + 1));
  }
  return cells;
}

std::vector<std::string> readHeader(const std::string& file) {
  std::ifstream f(file);
  // A file that is missing, a folder or empty is bad input (exit 2), not a failed drawing.
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw std::invalid_argument("plot: '" + file + "' is a folder; expected a CSV file");
  if (!f) throw std::invalid_argument("plot: cannot read '" + file + "': " + std::strerror(errno));
  std::string line;
  if (!std::getline(f, line)) throw std::invalid_argument("plot: '" + file + "' is empty (no header row)");
  return splitHeader(line);
}

bool hasColumn(const std::vector<std::string>& header, const std::string& name) {
  for (const auto& h : header)
    if (h == name) return true;
  return false;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

void requireColumn(const std::vector<std::string>& header, const std::string& file,
                   const std::string& name) {
  if (!hasColumn(header, name))
    throw std::invalid_argument("plot: '" + file + "' has no column '" + name + "' (its columns: " +
                                joined(header) + ")");
}

// ---------------------------------------------------------------- running gnuplot

std::string findOnPath(const std::string& program) {
  const char* env = std::getenv("PATH");
  const std::string path = env ? env : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= path.size()) {
    std::size_t end = path.find(':', start);
    if (end == std::string::npos) end = path.size();
    const std::string dir = end > start ? path.substr(start, end - start) : ".";
    const std::string candidate = dir + "/" + program;
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return {};
}

std::string readWhole(const std::string& file) {
  std::ifstream f(file, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string scriptPathFor(const std::string& output) {
  fs::path p(output);
  p.replace_extension(".gp");
  return p.string();
}

struct PresetAxes {
  std::string title, xLabel, yLabel;
  PlotSeries::Style runStyle, referenceStyle;
  // Candidate columns for a reference file, first present wins: name, scale, offset, note.
  struct Candidate {
    std::string column;
    double scale, offset;
    std::string note;
  };
  std::vector<Candidate> x, y;
};

}  // namespace

// ---------------------------------------------------------------- public

std::string gnuplotScript(const PlotSpec& spec) {
  const Terminal term = terminalFor(spec.output);
  if (spec.series.empty()) throw std::invalid_argument("plot: nothing to draw (no series)");
  rejectControlChars(spec.title, "plot title");
  rejectControlChars(spec.xLabel, "x label");
  rejectControlChars(spec.yLabel, "y label");
  if (spec.key.empty() || spec.key.find_first_not_of("abcdefghijklmnopqrstuvwxyz ") != std::string::npos)
    throw std::invalid_argument("plot: key position '" + spec.key +
                                "' must be gnuplot words such as 'top left' or 'off'");

  std::ostringstream s;
  s << "# Written by mgdriver: " << (spec.title.empty() ? spec.output : spec.title) << "\n"
    << "# Redraw with `gnuplot " << scriptPathFor(spec.output)
    << "` from the same working directory (file names are relative to it).\n"
    << "set encoding utf8\n";
  if (term == Terminal::Svg)
    s << "set terminal svg size 900,600 dynamic noenhanced font 'sans,12' background '#ffffff'\n";
  else
    s << "set terminal pngcairo size 900,600 noenhanced font 'sans,12' background '#ffffff'\n";
  s << "if (!exists(\"mgd_output\")) { mgd_output = " << gpFileName(spec.output, "output") << " }\n"
    << "set output mgd_output\n"
    << "set datafile separator ','\n"
    << "# An empty cell (e.g. Us_m_s on a row that is not a shock) is a missing value: the point is skipped.\n"
    << "set datafile missing ''\n";
  if (!spec.title.empty()) s << "set title " << gpQuote(spec.title) << "\n";
  if (!spec.xLabel.empty()) s << "set xlabel " << gpQuote(spec.xLabel) << "\n";
  if (!spec.yLabel.empty()) s << "set ylabel " << gpQuote(spec.yLabel) << "\n";
  s << "set grid\n"
    << "set key nobox Left reverse height 1.5\n"
    << "set key " << spec.key << "\n";
  if (spec.logX) s << "set logscale x\n";
  if (spec.logY) s << "set logscale y\n";

  s << "plot ";
  for (std::size_t i = 0; i < spec.series.size(); ++i) {
    const PlotSeries& ps = spec.series[i];
    const std::string what = "series " + std::to_string(i + 1);
    const std::string title = ps.title.empty() ? defaultTitle(ps.file) : ps.title;
    rejectControlChars(title, what + " title");
    if (i > 0) s << ", \\\n     ";
    s << gpFileName(ps.file, what + " file") << " using "
      << axisExpression(ps.xColumn, ps.xScale, ps.xOffset, what + " x") << ":"
      << axisExpression(ps.yColumn, ps.yScale, ps.yOffset, what + " y") << " "
      << styleClause(ps.style, i) << " title " << gpQuote(title);
  }
  s << "\nunset output\n";
  return s.str();
}

bool gnuplotAvailable() { return !findOnPath("gnuplot").empty(); }

std::string renderPlot(const PlotSpec& spec) {
  const std::string script = gnuplotScript(spec);
  for (const PlotSeries& ps : spec.series) {
    const auto header = readHeader(ps.file);
    requireColumn(header, ps.file, ps.xColumn);
    requireColumn(header, ps.file, ps.yColumn);
  }
  const std::string scriptPath = scriptPathFor(spec.output);
  writeFileAtomically(scriptPath, script);

  const std::string gnuplot = findOnPath("gnuplot");
  if (gnuplot.empty())
    throw std::runtime_error("plot: gnuplot is not installed (not found on PATH); install it to draw '" +
                             spec.output + "' (Debian/Ubuntu: apt-get install gnuplot-nox). The script '" +
                             scriptPath + "' was written.");

  const std::string tmp = spec.output + ".tmp-" + std::to_string(::getpid());
  std::string errPath = (fs::temp_directory_path() / "mgd-gnuplot-XXXXXX").string();
  const int fd = ::mkstemp(errPath.data());
  if (fd < 0) throw std::runtime_error(std::string("plot: cannot create a temporary file: ") + std::strerror(errno));
  ::close(fd);

  const std::string command = shQuote(gnuplot) + " -e " + shQuote("mgd_output=" + gpFileName(tmp, "output")) +
                              " " + shQuote(scriptPath) + " </dev/null >/dev/null 2>" + shQuote(errPath);
  const int status = std::system(command.c_str());
  const std::string err = trimmed(readWhole(errPath));
  std::remove(errPath.c_str());

  std::error_code ec;
  const bool ran = status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!ran || !fs::is_regular_file(tmp, ec) || fs::file_size(tmp, ec) == 0) {
    std::remove(tmp.c_str());
    std::string why = err.empty() ? "no message" : err;
    if (status != -1 && WIFEXITED(status) && WEXITSTATUS(status) == 127) why += " (the shell could not run gnuplot)";
    if (terminalFor(spec.output) == Terminal::Png && err.find("unknown or ambiguous terminal") != std::string::npos)
      why += " (this gnuplot has no pngcairo terminal; write an .svg instead)";
    throw std::runtime_error("plot: gnuplot failed to draw '" + spec.output + "' with '" + scriptPath + "': " + why);
  }
  if (std::rename(tmp.c_str(), spec.output.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("plot: cannot rename '" + tmp + "' to '" + spec.output + "': " + why);
  }
  return err;
}

const std::vector<std::string>& plotPresetNames() {
  static const std::vector<std::string> kNames = {"stress-strain", "p-J", "T-t", "Us-up"};
  return kNames;
}

PlotSpec presetPlot(const std::string& preset, const std::string& runCsv, const std::string& referenceCsv,
                    const std::string& output) {
  using Style = PlotSeries::Style;
  PresetAxes a;
  if (iequals(preset, "stress-strain")) {
    a = {"stress-strain", "compressive strain 1 - F11", "compressive stress -sxx (MPa)", Style::Line,
         Style::Points, {{"F11", -1, 1, ""}}, {{"sxx_MPa", -1, 0, ""}}};
  } else if (iequals(preset, "p-J")) {
    a = {"pressure - volume ratio", "J = V/V0", "p (MPa)", Style::Line, Style::Points,
         {{"J", 1, 0, ""}, {"F11", 1, 0, " (J = F11)"}}, {{"p_MPa", 1, 0, ""}}};
  } else if (iequals(preset, "T-t")) {
    a = {"temperature - time", "t (s)", "T (K)", Style::Line, Style::Points,
         {{"t_s", 1, 0, ""}}, {{"T_K", 1, 0, ""}}};
  } else if (iequals(preset, "Us-up")) {
    a = {"shock velocity - particle velocity", "up (m/s)", "Us (m/s)", Style::Points, Style::Points,
         {{"up_m_s", 1, 0, ""}, {"Up_km_s", 1000, 0, ""}, {"up_km_s", 1000, 0, ""}},
         {{"Us_m_s", 1, 0, ""}, {"Us_km_s", 1000, 0, ""}}};
  } else {
    throw std::invalid_argument("plot: unknown preset '" + preset + "' (valid: " + joined(plotPresetNames()) + ")");
  }

  PlotSpec spec;
  spec.output = output;
  spec.title = a.title + ": " + defaultTitle(runCsv);
  spec.xLabel = a.xLabel;
  spec.yLabel = a.yLabel;

  if (!referenceCsv.empty()) {
    const auto header = readHeader(referenceCsv);
    auto pick = [&](const std::vector<PresetAxes::Candidate>& candidates, const char* axis) {
      for (const auto& c : candidates)
        if (hasColumn(header, c.column)) return c;
      std::vector<std::string> names;
      for (const auto& c : candidates) names.push_back(c.column);
      throw std::invalid_argument("plot: reference '" + referenceCsv + "' has none of the " + axis +
                                  " columns of preset '" + preset + "' (" + joined(names) +
                                  "); its columns: " + joined(header));
    };
    const auto x = pick(a.x, "x");
    const auto y = pick(a.y, "y");
    PlotSeries ref;
    ref.file = referenceCsv;
    ref.xColumn = x.column;
    ref.xScale = x.scale;
    ref.xOffset = x.offset;
    ref.yColumn = y.column;
    ref.yScale = y.scale;
    ref.yOffset = y.offset;
    ref.title = "reference: " + defaultTitle(referenceCsv) + x.note + y.note;
    ref.style = a.referenceStyle;
    spec.series.push_back(ref);
  }

  PlotSeries run;
  run.file = runCsv;
  run.xColumn = a.x.front().column;
  run.xScale = a.x.front().scale;
  run.xOffset = a.x.front().offset;
  run.yColumn = a.y.front().column;
  run.yScale = a.y.front().scale;
  run.yOffset = a.y.front().offset;
  run.style = a.runStyle;
  spec.series.push_back(run);  // drawn last: on top of the reference
  return spec;
}

namespace {

struct SweepMemberEntry {
  std::string file, title;
  bool ok = true;
};

/// Every member of DIR/members*.csv, in member order.
std::vector<SweepMemberEntry> sweepMemberEntries(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw std::invalid_argument("plot: '" + dir + "' is not a folder");
  std::vector<std::string> indexFiles;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("members", 0) == 0 && e.path().extension() == ".csv") indexFiles.push_back(e.path().string());
  }
  if (indexFiles.empty())
    throw std::invalid_argument("plot: '" + dir + "' holds no members.csv (a folder written by `mgdriver sweep --each " +
                                dir + "` has one)");
  std::vector<std::pair<long, SweepMemberEntry>> all;
  for (const auto& idx : indexFiles) {
    std::ifstream f(idx);
    std::string line;
    if (!std::getline(f, line)) throw std::invalid_argument("plot: '" + idx + "' is empty");
    const auto header = splitHeader(line);
    if (header.size() < 3 || header[0] != "member" || header[1] != "file" || header[2] != "status")
      throw std::invalid_argument("plot: " + idx + ":1: expected the header member,file,status,PARAM...");
    int lineNo = 1;
    while (std::getline(f, line)) {
      ++lineNo;
      if (trimmed(line).empty()) continue;
      const auto cells = splitHeader(line);
      if (cells.size() != header.size())
        throw std::invalid_argument("plot: " + idx + ":" + std::to_string(lineNo) + ": expected " +
                                    std::to_string(header.size()) + " cells, got " + std::to_string(cells.size()));
      if (cells[1].empty()) continue;  // failed before any row: nothing to draw
      SweepMemberEntry m;
      m.file = (fs::path(dir) / cells[1]).string();
      m.ok = cells[2] == "ok";
      for (std::size_t k = 3; k < cells.size(); ++k) m.title += (k > 3 ? ", " : "") + header[k] + "=" + cells[k];
      if (m.title.empty()) m.title = "member " + cells[0];
      if (!m.ok) m.title += " (failed)";
      all.emplace_back(std::strtol(cells[0].c_str(), nullptr, 10), m);
    }
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<SweepMemberEntry> out;
  for (auto& [i, m] : all) out.push_back(std::move(m));
  if (out.empty()) throw std::invalid_argument("plot: the sweep in '" + dir + "' has no member with a CSV");
  return out;
}

}  // namespace

std::string firstSweepMemberFile(const std::string& dir) { return sweepMemberEntries(dir).front().file; }

PlotSpec sweepOverlayPlot(const std::string& dir, const PlotSpec& single) {
  if (single.series.empty()) throw std::invalid_argument("plot: nothing to draw (no series)");
  PlotSpec spec = single;
  const PlotSeries templ = spec.series.back();
  spec.series.pop_back();
  for (const auto& m : sweepMemberEntries(dir)) {
    PlotSeries s = templ;
    s.file = m.file;
    s.title = m.title;
    spec.series.push_back(s);
  }
  const auto colon = single.title.find(": ");  // "stress-strain: member_000000" -> "stress-strain: sweep DIR"
  spec.title = (colon == std::string::npos ? single.title : single.title.substr(0, colon)) + ": sweep " + dir;
  return spec;
}

}  // namespace mgd
