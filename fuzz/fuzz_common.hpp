// Shared pieces of the libFuzzer targets: what counts as a bug, and the checks every InputError
// must pass.  A target returns normally for valid input and for an mgd::InputError (the documented
// reaction to bad input); anything else -- another exception type, a broken post-condition -- is
// reported on stderr and aborts, which libFuzzer records as a crash with its reproducer.
#pragma once

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <new>
#include <string>
#include <vector>

#include "mgd/diagnostics.hpp"

namespace mgd_fuzz {

[[noreturn]] inline void bug(const char* target, const std::string& what) {
  std::fprintf(stderr, "\n%s: BUG: %s\n", target, what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// Number of lines of text as the lexer and the CSV reader count them (a last line without '\n'
/// counts).
inline int lineCount(const std::string& text) {
  int n = 0;
  for (const char c : text)
    if (c == '\n') ++n;
  if (!text.empty() && text.back() != '\n') ++n;
  return n;
}

/// A text the target handed to the library, under the name it gave.
struct Source {
  std::string file;
  int lines = 0;
};

/// An InputError must name one of the files the target gave (or no file, for errors not tied to
/// one), carry a line inside that file's text (0 = the whole file), and have a message.
inline void checkInputError(const char* target, const mgd::InputError& e, const std::vector<Source>& sources) {
  const mgd::SourceLoc& loc = e.where();
  if (e.detail().empty()) bug(target, std::string("InputError without a message: ") + e.what());
  if (loc.file.empty()) return;
  for (const Source& s : sources) {
    if (s.file != loc.file) continue;
    if (loc.line < 0 || loc.line > s.lines)
      bug(target, "InputError line " + std::to_string(loc.line) + " outside the text of " + s.file + " (" +
                      std::to_string(s.lines) + " lines): " + e.what());
    return;
  }
  bug(target, "InputError names a file the target did not give ('" + loc.file + "'): " + e.what());
}

/// Run body: an InputError escaping it is the expected reaction to bad input (and is checked),
/// anything else is a bug.
template <class Body>
void guarded(const char* target, const std::vector<Source>& sources, Body&& body) {
  try {
    body();
  } catch (const mgd::InputError& e) {
    checkInputError(target, e, sources);
  } catch (const std::bad_alloc&) {
    bug(target, "std::bad_alloc escaped (the input drove an allocation beyond memory)");
  } catch (const std::exception& e) {
    bug(target, std::string("unexpected exception escaped: ") + e.what());
  } catch (...) {
    bug(target, "unexpected non-std exception escaped");
  }
}

}  // namespace mgd_fuzz
