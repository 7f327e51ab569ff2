#pragma once

#include <cstdint>
#include <string>

/// Numbers as text, one way for every module: the shortest form that reads back to the
/// same bits (for files, manifests and keys) and a short form for messages; strict parsing
/// of whole strings.
namespace deltabench {

/// Shortest decimal form of `value` that parses back to the same bits ("0.1", "1e-05",
/// "0.30000000000000004"); what every output file and every `key = value` dump uses.
std::string FormatDouble(double value);

/// `value` to 6 significant digits (printf's %.6g: "0.3", "1100", "1e-05"), for messages
/// and reasons a person reads.
std::string FormatShort(double value);

/// Strict parse of a finite number: the whole text (an optional leading '+' allowed).
/// Throws std::invalid_argument("not a number") otherwise.
double ParseNumber(const std::string& text);

/// Whole-string integer parses; false for anything else (empty, a sign for unsigned, junk,
/// out of range).
bool ParseInt64(const std::string& text, std::int64_t* out);
bool ParseUint64(const std::string& text, std::uint64_t* out);

}  // namespace deltabench
