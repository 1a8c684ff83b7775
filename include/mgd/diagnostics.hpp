// Input diagnostics: where a thing was written (file, line), the error a bad input raises
// (exit code 2, SPEC §7), and the warnings that do not stop a run.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mgd {

struct SourceLoc {
  std::string file;
  int line = 0;  ///< 1-based; 0 = not from a file (command line, defaults)
};

/// A bad input: file, line, the keyword involved and what was expected.
class InputError : public std::runtime_error {
 public:
  InputError(SourceLoc loc, std::string keyword, std::string message);
  const SourceLoc& where() const { return loc_; }
  const std::string& keyword() const { return keyword_; }
  const std::string& detail() const { return detail_; }

 private:
  SourceLoc loc_;
  std::string keyword_;
  std::string detail_;
};

struct Warning {
  SourceLoc loc;
  std::string message;
};

/// "file:line: " (or "file: " when no line).
std::string formatLoc(const SourceLoc& loc);

/// Case-insensitive equality of ASCII words.
bool iequals(std::string_view a, std::string_view b);

/// The candidate nearest to word (case-insensitive edit distance), or "" if none is close.
std::string nearestWord(std::string_view word, const std::vector<std::string>& candidates);

/// " (did you mean 'X'?)" or "".
std::string suggestion(std::string_view word, const std::vector<std::string>& candidates);

}  // namespace mgd
