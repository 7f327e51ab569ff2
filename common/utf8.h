#pragma once

// UTF-8 checks of text a user gives (keys, values, events, names, paths), so that text the
// bench cannot write as JSON is refused where it comes in, naming it, instead of failing
// the writer of a manifest half-way through a command's outputs.
//
// Valid is what RFC 3629 allows (and what nlohmann::json writes): no overlong forms, no
// UTF-16 surrogates (U+D800..U+DFFF), nothing above U+10FFFF, no stray continuation byte,
// no sequence cut short.

#include <cstddef>
#include <string>
#include <string_view>

namespace deltabench {

/// The length (1 to 4) of the valid UTF-8 character that starts at `s[i]`, or 0 when the
/// bytes there do not start one.
inline std::size_t Utf8CharLength(std::string_view s, std::size_t i) {
  const auto byte = [&s](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(i);
  if (b0 < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80;  // the accepted range of the second byte
  unsigned char hi = 0xBF;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    if (b0 == 0xE0) lo = 0xA0;  // overlong below U+0800
    if (b0 == 0xED) hi = 0x9F;  // surrogates
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    if (b0 == 0xF0) lo = 0x90;  // overlong below U+10000
    if (b0 == 0xF4) hi = 0x8F;  // above U+10FFFF
  } else {
    return 0;  // a continuation byte, an overlong lead (C0, C1) or F5..FF
  }
  if (i + n > s.size()) return 0;
  if (byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

/// The offset of the first byte of `s` that is not part of a valid UTF-8 character;
/// npos when `s` is valid UTF-8.
inline std::size_t InvalidUtf8At(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = Utf8CharLength(s, i);
    if (n == 0) return i;
    i += n;
  }
  return std::string_view::npos;
}

inline bool IsValidUtf8(std::string_view s) { return InvalidUtf8At(s) == std::string_view::npos; }

/// "\xe9": one byte as a C escape.
inline std::string EscapedByte(unsigned char b) {
  static const char* const digits = "0123456789abcdef";
  return std::string("\\x") + digits[b >> 4] + digits[b & 0xF];
}

/// `s` with every byte that is not part of a valid UTF-8 character written as "\xhh" (the
/// rest as it is), so that a message naming bad text is itself valid UTF-8 and shows the
/// bytes: "caf\xe9".
inline std::string EscapeInvalidUtf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = Utf8CharLength(s, i);
    if (n == 0) {
      out += EscapedByte(static_cast<unsigned char>(s[i]));
      ++i;
    } else {
      out.append(s.substr(i, n));
      i += n;
    }
  }
  return out;
}

/// What is wrong with `s` ("the byte \xe9 at offset 3 is not part of a UTF-8 character"),
/// or "" when it is valid UTF-8.
inline std::string Utf8Problem(std::string_view s) {
  const std::size_t at = InvalidUtf8At(s);
  if (at == std::string_view::npos) return "";
  return "the byte " + EscapedByte(static_cast<unsigned char>(s[at])) + " at offset " +
         std::to_string(at) + " is not part of a UTF-8 character";
}

}  // namespace deltabench
