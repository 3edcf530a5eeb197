#pragma once
// Editing a scenario INI's text in tests: replace the first match of a key line, never a comment
// that quotes one (an INI comment may quote a key line, and editing it would leave the key as it was).
#include <cstddef>
#include <stdexcept>
#include <string>

namespace rcap::testing {

/// True when the text at `at` (after any newlines that begin a match there) lies on a comment line
/// (its first non-blank character is '#' or ';').
inline bool OnIniCommentLine(const std::string& text, std::size_t at) {
  while (at < text.size() && text[at] == '\n') ++at;
  const std::size_t line = at == 0 ? 0 : text.rfind('\n', at - 1) + 1;  // npos + 1 == 0
  const std::size_t first = text.find_first_not_of(" \t", line);
  return first != std::string::npos && first <= at && (text[first] == '#' || text[first] == ';');
}

/// Replaces the first occurrence of `from` in `text` that is not on a comment line by `to`. Throws
/// std::runtime_error naming `from` and `where` (the file the text came from) if there is none.
inline void ReplaceFirstInIni(std::string& text, const std::string& from, const std::string& to,
                              const std::string& where) {
  std::size_t at = text.find(from);
  while (at != std::string::npos && OnIniCommentLine(text, at)) at = text.find(from, at + 1);
  if (at == std::string::npos) throw std::runtime_error("'" + from + "' not in " + where + " outside its comments");
  text.replace(at, from.size(), to);
}

}  // namespace rcap::testing
