#pragma once
// UTF-8 checks for text that goes into HDF5 attributes (docs/FORMATS.md: every text attribute is
// UTF-8): scenario INI files, --config files, command lines.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace rcap {

/// The byte offset of the first byte that does not start or continue a valid UTF-8 sequence (overlong
/// forms, surrogates and code points above U+10FFFF included), or std::string::npos if `text` is valid.
inline std::size_t FirstInvalidUtf8(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;  // overlong
      if (c == 0xED) hi = 0x9F;  // surrogates
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;  // overlong
      if (c == 0xF4) hi = 0x8F;  // above U+10FFFF
    } else {
      return i;
    }
    if (i + len > n || s[i + 1] < lo || s[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k) {
      if (s[i + k] < 0x80 || s[i + k] > 0xBF) return i;
    }
    i += len;
  }
  return std::string::npos;
}

/// Throws std::runtime_error("<what>:<line>: not valid UTF-8 ...") unless `text` is valid UTF-8.
inline void RequireUtf8(const std::string& text, const std::string& what) {
  const std::size_t bad = FirstInvalidUtf8(text);
  if (bad == std::string::npos) return;
  std::size_t line = 1;
  for (std::size_t i = 0; i < bad; ++i) line += text[i] == '\n';
  throw std::runtime_error(what + ":" + std::to_string(line) +
                           ": not valid UTF-8 (rcap files store this text as UTF-8; save it as UTF-8, e.g. "
                           "iconv -f latin1 -t utf-8)");
}

/// `text` with every byte that is not valid UTF-8 replaced by '?' (for command lines kept as provenance).
inline std::string SanitizeUtf8(std::string text) {
  for (std::size_t bad = FirstInvalidUtf8(text); bad != std::string::npos; bad = FirstInvalidUtf8(text)) {
    text[bad] = '?';
  }
  return text;
}

}  // namespace rcap
