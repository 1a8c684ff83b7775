#include "mgd/io/csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "mgd/io/diagnostics.hpp"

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

std::string renderCsv(const std::vector<OutputRow>& rows, bool shockColumns, const std::vector<std::string>& columns) {
  const auto all = csvColumns(shockColumns);
  std::vector<bool> keep(all.size(), columns.empty());
  for (std::size_t c = 0; c < all.size(); ++c)
    for (const auto& w : columns)
      if (w == all[c]) keep[c] = true;
  std::string out;
  bool first = true;
  for (std::size_t c = 0; c < all.size(); ++c)
    if (keep[c]) {
      out += (first ? "" : ",") + all[c];
      first = false;
    }
  out += '\n';
  char buf[32];
  for (const auto& r : rows) {
    auto v = csvValues(r);
    const std::size_t nBase = v.size();
    first = true;
    for (std::size_t c = 0; c < all.size(); ++c) {
      if (!keep[c]) continue;
      if (!first) out += ',';
      first = false;
      if (c >= nBase) {  // Us_m_s, up_m_s: set on shock rows only
        if (!r.shock) continue;
        std::snprintf(buf, sizeof buf, "%.17g", c == nBase ? r.Us : r.up);
      } else {
        const double x = v[c] == 0.0 ? 0.0 : v[c];  // no "-0"
        std::snprintf(buf, sizeof buf, "%.17g", x);
      }
      out += buf;
    }
    out += '\n';
  }
  return out;
}

void writeFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp-" + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error("cannot write '" + tmp + "': " + std::strerror(errno));
    f << text;
    f.flush();
    if (!f) {
      std::remove(tmp.c_str());
      throw std::runtime_error("error writing '" + tmp + "'");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + why);
  }
}

int CsvTable::columnIndex(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return static_cast<int>(i);
  return -1;
}

CsvTable parseCsv(const std::string& text, const std::string& fileName, bool textCellsAsMissing) {
  CsvTable t;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  auto split = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream ls(l);
    while (std::getline(ls, cell, ',')) {
      const auto b = cell.find_first_not_of(" \t\r");
      const auto e = cell.find_last_not_of(" \t\r");
      cells.push_back(b == std::string::npos ? std::string{} : cell.substr(b, e - b + 1));
    }
    if (!l.empty() && l.back() == ',') cells.emplace_back();
    return cells;
  };
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    auto cells = split(line);
    if (t.columns.empty()) {
      for (const auto& c : cells)
        if (c.empty()) throw InputError({fileName, lineNo}, "", "empty column name in the header row");
      t.columns = cells;
      continue;
    }
    if (cells.size() != t.columns.size())
      throw InputError({fileName, lineNo}, "",
                       "expected " + std::to_string(t.columns.size()) + " cells, got " + std::to_string(cells.size()));
    std::vector<double> row;
    row.reserve(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const char* b = cells[c].c_str();
      char* e = nullptr;
      const double v = std::strtod(b, &e);
      if (cells[c].empty()) {
        row.push_back(std::nan(""));
        continue;
      }
      if (*e != '\0' && textCellsAsMissing) {
        row.push_back(std::nan(""));
        continue;
      }
      if (*e != '\0')
        throw InputError({fileName, lineNo}, t.columns[c], "expected a number, got '" + cells[c] + "'");
      row.push_back(v);
    }
    t.rows.push_back(std::move(row));
  }
  if (t.columns.empty()) throw InputError({fileName, 0}, "", "no header row");
  return t;
}

}  // namespace mgd
