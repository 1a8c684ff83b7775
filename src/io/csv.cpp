#include "mgd/io/csv.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <stdexcept>
#include <unistd.h>

#include "mgd/diagnostics.hpp"

namespace mgd {

std::vector<std::string> csvColumns(bool shockColumns) {
  std::vector<std::string> cols = {
      "t_s",     "F11",     "F12",     "F13",     "F21",     "F22",    "F23",    "F31",
      "F32",     "F33",     "J",       "sxx_MPa", "syy_MPa", "szz_MPa", "syz_MPa", "sxz_MPa",
      "sxy_MPa", "p_MPa",   "seq_MPa", "U_J_kg",  "T_K",     "alpha",  "phi_J_kg", "eta",
      "q_J_kg",  "segment"};
  if (shockColumns) {
    cols.emplace_back("Us_m_s");
    cols.emplace_back("up_m_s");
  }
  return cols;
}

std::vector<double> csvValues(const OutputRow& row) {
  const PointState& s = row.state;
  const Mat3 sig = s.sigma();
  const double J = s.J();
  constexpr double toMPa = 1e-6;
  return {s.t,
          s.F(0, 0), s.F(0, 1), s.F(0, 2), s.F(1, 0), s.F(1, 1), s.F(1, 2), s.F(2, 0), s.F(2, 1), s.F(2, 2),
          J,
          sig(0, 0) * toMPa, sig(1, 1) * toMPa, sig(2, 2) * toMPa, sig(1, 2) * toMPa, sig(0, 2) * toMPa,
          sig(0, 1) * toMPa,
          s.p * toMPa, vonMises(s.s) * toMPa, s.U, s.T, s.alpha, s.phi, 1.0 - J, s.q,
          static_cast<double>(row.segment + 1)};
}

std::vector<double> csvDerivatives(const OutputRow& row, const PointState& d) {
  const PointState& s = row.state;
  const Mat3 dsig = d.s - d.p * Mat3::Identity();
  const double J = s.J();
  const double dJ = J * (s.F.inverse() * d.F).trace();  // Jacobi's formula
  const double seq = vonMises(s.s);
  const double dseq = seq > 0.0 ? 1.5 * ddot(s.s, d.s) / seq : 0.0;
  constexpr double toMPa = 1e-6;
  return {0.0,
          d.F(0, 0), d.F(0, 1), d.F(0, 2), d.F(1, 0), d.F(1, 1), d.F(1, 2), d.F(2, 0), d.F(2, 1), d.F(2, 2),
          dJ,
          dsig(0, 0) * toMPa, dsig(1, 1) * toMPa, dsig(2, 2) * toMPa, dsig(1, 2) * toMPa, dsig(0, 2) * toMPa,
          dsig(0, 1) * toMPa,
          d.p * toMPa, dseq * toMPa, d.U, d.T, d.alpha, d.phi, -dJ, d.q,
          0.0};
}

namespace {

/// Which of csvColumns(shockColumns) are written: all, or those named in columns.
std::vector<bool> keptColumns(const std::vector<std::string>& all, const std::vector<std::string>& columns) {
  std::vector<bool> keep(all.size(), columns.empty());
  for (std::size_t c = 0; c < all.size(); ++c)
    for (const auto& w : columns)
      if (w == all[c]) keep[c] = true;
  return keep;
}

/// Whether column c of csvColumns() has a sensitivity column: every kept one but t_s and segment.
bool hasDerivative(const std::vector<std::string>& all, const std::vector<bool>& keep, std::size_t c) {
  return keep[c] && all[c] != "t_s" && all[c] != "segment";
}

void appendHeader(std::string& out, const std::vector<std::string>& all, const std::vector<bool>& keep,
                  const std::vector<std::string>& params) {
  bool first = true;
  for (std::size_t c = 0; c < all.size(); ++c)
    if (keep[c]) {
      out += (first ? "" : ",") + all[c];
      first = false;
    }
  for (const std::string& p : params)
    for (std::size_t c = 0; c < all.size(); ++c)
      if (hasDerivative(all, keep, c)) {
        out += ',';
        out += sensitivityColumn(all[c], p);
      }
  out += '\n';
}

/// The end of a file written aside: the temporary renamed onto path, or removed when writing failed
/// (ok false) or the rename does.  Throws std::runtime_error naming the files.
void finishAside(const std::string& tmp, const std::string& path, bool ok) {
  if (!ok) {
    std::remove(tmp.c_str());
    throw std::runtime_error("error writing '" + tmp + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + why);
  }
}

/// %.17g (to_chars' general format at precision 17 is printf's, and several times faster).
void appendNumber(std::string& out, double x) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::general, 17);
  out.append(buf, res.ptr);
}

void appendRow(std::string& out, const OutputRow& r, const std::vector<std::string>& all, const std::vector<bool>& keep,
               std::size_t nParams) {
  const auto v = csvValues(r);
  const std::size_t nBase = v.size();
  bool first = true;
  for (std::size_t c = 0; c < keep.size(); ++c) {
    if (!keep[c]) continue;
    if (!first) out += ',';
    first = false;
    if (c >= nBase) {  // Us_m_s, up_m_s: set on shock rows only
      if (r.shock) appendNumber(out, c == nBase ? r.Us : r.up);
    } else {
      appendNumber(out, v[c] == 0.0 ? 0.0 : v[c]);  // no "-0"
    }
  }
  for (std::size_t k = 0; k < nParams; ++k)
    for (std::size_t c = 0; c < keep.size(); ++c) {
      if (!hasDerivative(all, keep, c)) continue;
      out += ',';
      if (c >= nBase) {  // dUs, dup: shock rows only
        const auto& d = c == nBase ? r.dUs : r.dup;
        if (r.shock && k < d.size()) appendNumber(out, d[k]);
      } else if (k < r.sensitivities.size()) {
        const double x = r.sensitivities[k][c];
        appendNumber(out, x == 0.0 ? 0.0 : x);
      }
    }
  out += '\n';
}

}  // namespace

std::string sensitivityColumn(const std::string& column, const std::string& param) {
  std::string name = "d";
  name += column;
  name += "/d";
  name += param;
  return name;
}

std::string renderCsv(const std::vector<OutputRow>& rows, bool shockColumns, const std::vector<std::string>& columns,
                      const std::vector<std::string>& sensitivityParams) {
  const auto all = csvColumns(shockColumns);
  const auto keep = keptColumns(all, columns);
  std::string out;
  appendHeader(out, all, keep, sensitivityParams);
  for (const auto& r : rows) appendRow(out, r, all, keep, sensitivityParams.size());
  return out;
}

std::size_t writeCsvAtomically(const std::string& path, const std::vector<OutputRow>& rows, bool shockColumns,
                               const std::vector<std::string>& columns,
                               const std::vector<std::string>& sensitivityParams) {
  const auto all = csvColumns(shockColumns);
  const auto keep = keptColumns(all, columns);
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write '" + tmp + "': " + std::strerror(errno));
  std::string chunk;
  constexpr std::size_t kChunk = 1 << 20;
  chunk.reserve(kChunk + 4096);
  std::size_t written = 0;
  bool ok = true;
  auto flush = [&] {
    ok = ok && std::fwrite(chunk.data(), 1, chunk.size(), f) == chunk.size();
    written += chunk.size();
    chunk.clear();
  };
  appendHeader(chunk, all, keep, sensitivityParams);
  for (const auto& r : rows) {
    appendRow(chunk, r, all, keep, sensitivityParams.size());
    if (chunk.size() >= kChunk) flush();
  }
  flush();
  ok = std::fclose(f) == 0 && ok;
  finishAside(tmp, path, ok);
  return written;
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  bool ok = false;
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write '" + tmp + "': " + std::strerror(errno));
    f << text;
    f.flush();
    ok = static_cast<bool>(f);
  }
  finishAside(tmp, path, ok);
}

namespace {

int indexOf(const std::vector<std::string>& columns, const std::string& name) {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

std::string_view trimmedCell(std::string_view c) {
  const auto b = c.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  return c.substr(b, c.find_last_not_of(" \t\r") - b + 1);
}

/// The cells of one line, split at commas (a trailing comma makes a last empty cell), trimmed.
void splitCells(std::string_view line, std::vector<std::string_view>& cells) {
  cells.clear();
  std::size_t from = 0;
  for (;;) {
    const auto comma = line.find(',', from);
    cells.push_back(trimmedCell(line.substr(from, comma == std::string_view::npos ? std::string_view::npos : comma - from)));
    if (comma == std::string_view::npos) break;
    from = comma + 1;
  }
}

/// What one line is: blank (skipped), the header (when columns is still empty) or a data row.
/// Returns true for a data row, parsed into row.
bool parseLine(std::string_view line, const std::string& fileName, int lineNo, bool textCellsAsMissing,
               std::vector<std::string>& columns, std::vector<std::string_view>& cells, std::vector<double>& row) {
  if (lineNo == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);  // UTF-8 byte-order mark
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  if (line.find_first_not_of(" \t") == std::string_view::npos) return false;
  splitCells(line, cells);
  if (columns.empty()) {
    for (const auto& c : cells)
      if (c.empty()) throw InputError({fileName, lineNo}, "", "empty column name in the header row");
    for (const auto& c : cells) {
      // A repeated name would make every lookup by name see only its first column (compare, verify, fit).
      const auto seen = std::find(columns.begin(), columns.end(), c);
      if (seen != columns.end())
        throw InputError({fileName, lineNo}, std::string(c),
                         "column name given twice in the header row (columns " +
                             std::to_string(seen - columns.begin() + 1) + " and " + std::to_string(columns.size() + 1) + ")");
      columns.emplace_back(c);
    }
    return false;
  }
  if (cells.size() != columns.size())
    throw InputError({fileName, lineNo}, "",
                     "expected " + std::to_string(columns.size()) + " cells, got " + std::to_string(cells.size()));
  row.resize(cells.size());
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const std::string_view cell = cells[c];
    if (cell.empty()) {
      row[c] = std::nan("");
      continue;
    }
    const auto res = std::from_chars(cell.data(), cell.data() + cell.size(), row[c]);
    if (res.ec == std::errc{} && res.ptr == cell.data() + cell.size()) continue;
    // What from_chars leaves to strtod: a leading '+', hexadecimal, out-of-range magnitudes.
    const std::string s(cell);
    char* e = nullptr;
    row[c] = std::strtod(s.c_str(), &e);
    if (e == s.c_str() + s.size()) continue;
    if (!textCellsAsMissing)
      throw InputError({fileName, lineNo}, columns[c], "expected a number, got '" + s + "'");
    row[c] = std::nan("");
  }
  return true;
}

}  // namespace

int CsvTable::columnIndex(const std::string& name) const { return indexOf(columns, name); }

CsvTable parseCsv(const std::string& text, const std::string& fileName, bool textCellsAsMissing) {
  CsvTable t;
  std::vector<std::string_view> cells;
  std::vector<double> row;
  const std::string_view all(text);
  int lineNo = 0;
  for (std::size_t from = 0; from < all.size();) {
    const auto nl = all.find('\n', from);
    const std::size_t end = nl == std::string_view::npos ? all.size() : nl;
    if (parseLine(all.substr(from, end - from), fileName, ++lineNo, textCellsAsMissing, t.columns, cells, row))
      t.rows.push_back(row);
    from = end + 1;
  }
  if (t.columns.empty()) throw InputError({fileName, 0}, "", "no header row");
  return t;
}

CsvReader::CsvReader(const std::string& path, bool textCellsAsMissing)
    : path_(path), textCellsAsMissing_(textCellsAsMissing) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError({path, 0}, "", "is a folder; expected a CSV file");
  file_ = std::fopen(path.c_str(), "rb");
  if (!file_) throw InputError({path, 0}, "", std::string("cannot open file for reading: ") + std::strerror(errno));
  std::vector<double> row;
  while (columns_.empty() && nextLine(line_text_))
    (void)parseLine(line_text_, path_, line_, textCellsAsMissing_, columns_, cells_, row);  // the header
  if (columns_.empty()) throw InputError({path, 0}, "", "no header row");
}

CsvReader::~CsvReader() {
  if (file_) std::fclose(file_);
}

int CsvReader::columnIndex(const std::string& name) const { return indexOf(columns_, name); }

bool CsvReader::nextLine(std::string& line) {
  for (;;) {
    const auto nl = buf_.find('\n', pos_);
    if (nl != std::string::npos) {
      line.assign(buf_, pos_, nl - pos_);
      pos_ = nl + 1;
      ++line_;
      return true;
    }
    if (eof_) {
      if (pos_ >= buf_.size()) return false;
      line.assign(buf_, pos_, std::string::npos);
      pos_ = buf_.size();
      ++line_;
      return true;
    }
    buf_.erase(0, pos_);
    pos_ = 0;
    const std::size_t have = buf_.size();
    constexpr std::size_t kChunk = 1 << 20;
    buf_.resize(have + kChunk);
    const std::size_t got = std::fread(&buf_[have], 1, kChunk, file_);
    buf_.resize(have + got);
    if (got < kChunk) {
      if (std::ferror(file_)) throw InputError({path_, line_ + 1}, "", "error while reading file");
      eof_ = true;
    }
  }
}

bool CsvReader::next(std::vector<double>& row) {
  while (nextLine(line_text_))
    if (parseLine(line_text_, path_, line_, textCellsAsMissing_, columns_, cells_, row)) return true;
  return false;
}

}  // namespace mgd
