// Line-oriented command lexer shared by material blocks and path files (SPEC §2, §4): one command per
// line, '#' starts a comment outside quotes, arguments separated by blanks or commas, quoted strings.
#pragma once

#include <string>
#include <vector>

#include "mgd/diagnostics.hpp"

namespace mgd {

struct Token {
  std::string text;
  bool quoted = false;
};

struct Command {
  SourceLoc loc;
  std::string keyword;          ///< as written (compare with iequals)
  std::vector<Token> args;
};

/// Split text into commands; blank and comment-only lines are dropped.
std::vector<Command> lexCommands(const std::string& text, const std::string& fileName);

/// Read a whole file; throws InputError (line 0) if it cannot be read.
std::string readTextFile(const std::string& path);

/// Parse a finite number written like 1e5, .31, -2.2e-4; throws InputError naming the keyword.
double parseNumber(const Token& tok, const Command& cmd, const std::string& what);

/// Parse a positive integer argument.
long parseCount(const Token& tok, const Command& cmd, const std::string& what);

}  // namespace mgd
