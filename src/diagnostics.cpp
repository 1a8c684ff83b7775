#include "mgd/diagnostics.hpp"

#include <algorithm>
#include <cctype>

namespace mgd {

namespace {
std::string compose(const SourceLoc& loc, const std::string& keyword, const std::string& message) {
  std::string s = formatLoc(loc) + "error: ";
  if (!keyword.empty()) s += "'" + keyword + "': ";
  return s + message;
}

char lower(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}
}  // namespace

InputError::InputError(SourceLoc loc, std::string keyword, std::string message)
    : std::runtime_error(compose(loc, keyword, message)),
      loc_(std::move(loc)),
      keyword_(std::move(keyword)),
      detail_(std::move(message)) {}

std::string formatLoc(const SourceLoc& loc) {
  if (loc.file.empty()) return {};
  if (loc.line <= 0) return loc.file + ": ";
  return loc.file + ":" + std::to_string(loc.line) + ": ";
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() &&
         std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) { return lower(x) == lower(y); });
}

std::string nearestWord(std::string_view word, const std::vector<std::string>& candidates) {
  // Keywords are short: no suggestion for long words (the edit distance is quadratic in the length).
  constexpr std::size_t kMaxWord = 64;
  if (word.size() > kMaxWord) return {};
  // A name written without its unit suffix ('sxx' for 'sxx_MPa', 'p' for 'p_MPa'): the edit distance
  // is the suffix's length, too far for the rule below, but the intent is plain.
  // The same case first ('T' -> 'T_K', not 't_s'), then any case.
  for (const bool exactCase : {true, false})
    for (const auto& c : candidates)
      if (!word.empty() && c.size() > word.size() + 1 && c[word.size()] == '_' &&
          (exactCase ? std::string_view(c).substr(0, word.size()) == word
                     : iequals(std::string_view(c).substr(0, word.size()), word)))
        return c;
  std::string best;
  std::size_t bestD = std::string::npos;
  const std::size_t limit0 = std::max<std::size_t>(2, word.size() / 3);
  for (const auto& c : candidates) {
    if (c.size() > word.size() + limit0 || word.size() > c.size() + limit0) continue;
    const std::size_t d = editDistance(word, c);
    if (d < bestD) bestD = d, best = c;
  }
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  return bestD <= limit && bestD < word.size() ? best : std::string{};
}

std::string suggestion(std::string_view word, const std::vector<std::string>& candidates) {
  const std::string near = nearestWord(word, candidates);
  // The word itself among the candidates (a keyword of another hardening law): no other word to offer.
  if (near.empty() || near == word) return {};
  return " (did you mean '" + near + "'?)";
}

}  // namespace mgd
