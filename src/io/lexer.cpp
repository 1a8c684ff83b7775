#include "mgd/io/lexer.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace mgd {

std::vector<Command> lexCommands(const std::string& text, const std::string& fileName) {
  std::vector<Command> out;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<Token> toks;
    std::size_t i = 0;
    const SourceLoc loc{fileName, lineNo};
    while (i < line.size()) {
      const char c = line[i];
      if (c == '#') break;
      if (c == ' ' || c == '\t' || c == ',' || c == '\f' || c == '\v') {
        ++i;
        continue;
      }
      if (c == '"') {
        const std::size_t close = line.find('"', i + 1);
        if (close == std::string::npos)
          throw InputError(loc, toks.empty() ? std::string{} : toks.front().text,
                           "unterminated quoted string (expected a closing \")");
        toks.push_back({line.substr(i + 1, close - i - 1), true});
        i = close + 1;
        continue;
      }
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != ',' && line[j] != '#' &&
             line[j] != '"' && line[j] != '\f' && line[j] != '\v')
        ++j;
      toks.push_back({line.substr(i, j - i), false});
      i = j;
    }
    if (toks.empty()) continue;
    Command cmd;
    cmd.loc = loc;
    cmd.keyword = toks.front().text;
    cmd.args.assign(toks.begin() + 1, toks.end());
    out.push_back(std::move(cmd));
  }
  return out;
}

std::string readTextFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError({path, 0}, "", "is a folder; expected a file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError({path, 0}, "", "cannot open file for reading");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw InputError({path, 0}, "", "error while reading file");
  return ss.str();
}

double parseNumber(const Token& tok, const Command& cmd, const std::string& what) {
  const std::string& s = tok.text;
  const char* begin = s.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  const bool consumed = end != begin && *end == '\0';
  // strtod accepts "nan", "inf", hex floats: only plain decimal numbers are valid input.
  const bool plain = s.find_first_not_of("0123456789+-.eE") == std::string::npos;
  if (!consumed || !plain || s.empty())
    throw InputError(cmd.loc, cmd.keyword, "expected a number for " + what + ", got '" + s + "'");
  // ERANGE on underflow (e.g. 1e-310) still gives a finite, usable value; overflow gives inf.
  if (!std::isfinite(v) || (errno == ERANGE && std::abs(v) > 1.0))
    throw InputError(cmd.loc, cmd.keyword, what + " = '" + s + "' is not a finite number");
  return v;
}

long parseCount(const Token& tok, const Command& cmd, const std::string& what) {
  const double v = parseNumber(tok, cmd, what);
  if (v < 1 || v != std::floor(v) || v > 1e9)
    throw InputError(cmd.loc, cmd.keyword, "expected a whole number >= 1 for " + what + ", got '" +
                                               tok.text + "'");
  return static_cast<long>(v);
}

}  // namespace mgd
