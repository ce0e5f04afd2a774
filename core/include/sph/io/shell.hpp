#pragma once
// Words for a POSIX shell command line: what the CLI prints for the user to run (the continue
// command of an interrupted run) and what it runs itself (ffmpeg, the validation report script).
#include <algorithm>
#include <cctype>
#include <cstring>
#include <string>

namespace sph {

/// `s` as one shell word: unchanged when it holds only letters, digits and _./=:,+-@%, else in
/// single quotes (a ' inside as '\'').
inline std::string shellQuote(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return std::isalnum(c) || std::strchr("_./=:,+-@%", c) != nullptr;
  });
  if (plain) return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace sph
