#pragma once

// Parameters declared once, by the module that owns the struct they fill.
//
// A module lists its configuration struct's parameters as Spec<C> entries beside the struct:
// each with its key (the name a scenario file gives it), unit, help, the values it accepts
// (a range, a choice, a word) and the field it fills. From that one list:
//  - the module checks a struct it is handed (Check: every field a value its key accepts,
//    with one message shape), and then only what no single key can say (checks across
//    fields);
//  - the bench's key table is assembled (Mount: the same entries reached from the scenario's
//    configuration), so `deltabench keys`, the parsing of files and `--set`, the randomised
//    draws and every message read the same range.
// Builders take the field as a member pointer (`&Config::mass`) or an accessor that works on
// const and non-const structs alike (`[](auto& c) -> auto& { return c.geometry.radius; }`).

#include <Eigen/Core>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "common/number_text.h"
#include "common/utf8.h"

namespace deltabench::params {

/// The values a numeric key accepts: [lo, hi], with either end open, "(0, 1]".
struct Range {
  double lo{0.0};
  double hi{0.0};
  bool lo_open{false};
  bool hi_open{false};
  [[nodiscard]] bool Contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// "[0, 10]", "(0, 30]"
  [[nodiscard]] std::string Text() const {
    return (lo_open ? "(" : "[") + FormatDouble(lo) + ", " + FormatDouble(hi) +
           (hi_open ? ")" : "]");
  }
};

/// (lo, hi]: above lo, up to hi.
inline Range Above(double lo, double hi) { return {lo, hi, true, false}; }
/// (lo, hi): strictly between.
inline Range Between(double lo, double hi) { return {lo, hi, true, true}; }

/// One parameter of the struct C: its key, unit, help and accepted values, and how it reads
/// and writes its field.
template <typename C>
struct Spec {
  std::string key;
  std::string unit;      ///< "kg", "m", "rad/s", "" for dimensionless / text
  std::string help;
  std::string expected;  ///< "a number in [0.01, 100]", "one of: sphere, box"
  /// The accepted values of a number, or of each component of a vector (unset for text,
  /// choices and integers): the one place a key's range is written.
  std::optional<Range> range;
  /// Parses `value` into `config`; throws std::invalid_argument when the value is not
  /// acceptable (the detail: "out of range", "not a number", ...).
  std::function<void(C&, const std::string&)> parse;
  /// The value in `config`, formatted so that `parse` reads back the same bits.
  std::function<std::string(const C&)> format;
  /// For scalar numeric parameters (sweeps, randomisation): a direct reference.
  std::function<double*(C&)> scalar;
  /// Byte offset of the field in C (what KeyOf finds a field's key by); -1 for a key that
  /// fills more than one field.
  std::ptrdiff_t offset{-1};
};

template <typename C>
using SpecList = std::vector<Spec<C>>;

/// "key 'K' value 'V': expected E [U] (detail)": the one shape of a bad value's message,
/// for the key table's parsing and every module's check. Bytes of the key or the value that
/// are not UTF-8 are shown escaped ("caf\xE9"), so that the message itself is UTF-8.
inline std::string Problem(const std::string& key, const std::string& value,
                           const std::string& expected, const std::string& unit,
                           const std::string& detail) {
  std::string msg = "key '" + EscapeInvalidUtf8(key) + "' value '" + EscapeInvalidUtf8(value) +
                    "': expected " + expected;
  if (!unit.empty()) msg += " [" + unit + "]";
  if (!detail.empty() && detail != expected) msg += " (" + detail + ")";
  return msg;
}

/// A field whose value its key does not accept (what Check throws): the message is Problem's,
/// and the key, the value as text and what is expected travel with it.
class BadValue : public std::invalid_argument {
 public:
  BadValue(const std::string& message, std::string key, std::string value, std::string expected)
      : std::invalid_argument(message),
        key_(std::move(key)),
        value_(std::move(value)),
        expected_(std::move(expected)) {}
  [[nodiscard]] const std::string& key() const { return key_; }
  [[nodiscard]] const std::string& value() const { return value_; }
  [[nodiscard]] const std::string& expected() const { return expected_; }

 private:
  std::string key_;
  std::string value_;
  std::string expected_;
};

/// Checks that every field of `config` holds a value its key accepts (the value, written as
/// text, parses back); throws std::invalid_argument with Problem's message for the first
/// one that does not (BadValue; a number out of its range, a non-finite number, an enum value without
/// a name, empty text where text is required).
template <typename C>
void Check(const C& config, const SpecList<C>& specs) {
  C copy = config;  // each parse writes back the value it read: the copy stays the config
  for (const Spec<C>& s : specs) {
    const std::string value = s.format(config);
    try {
      s.parse(copy, value);
    } catch (const std::invalid_argument& e) {
      throw BadValue(Problem(s.key, value, s.expected, s.unit, e.what()), s.key, value,
                     s.expected);
    }
  }
}

// --- fields: a member pointer or an accessor, and where they lie --------------------------

/// The field `f` of `c`: `c.*f` for a member pointer, `f(c)` for an accessor.
template <typename F, typename C>
decltype(auto) Field(const F& f, C& c) {
  if constexpr (std::is_member_object_pointer_v<F>) {
    return (c.*f);
  } else {
    return f(c);
  }
}

/// A default C to measure field offsets on.
template <typename C>
const C& Probe() {
  static const C probe{};
  return probe;
}

template <typename C, typename F>
std::ptrdiff_t OffsetOf(const F& f) {
  const C& probe = Probe<C>();
  return reinterpret_cast<const char*>(&Field(f, probe)) -
         reinterpret_cast<const char*>(&probe);
}

/// The key of the field `f` of C in `specs` (for messages of checks across fields, so that a
/// module writes each key once). Throws std::logic_error when no entry fills that field.
template <typename C, typename F>
std::string KeyOf(const SpecList<C>& specs, const F& f) {
  const std::ptrdiff_t offset = OffsetOf<C>(f);
  for (const Spec<C>& s : specs) {
    if (s.offset == offset) return s.key;
  }
  throw std::logic_error("a field without a key");
}

/// The entry `spec` of an inner struct reached from an outer one through `get` (a member
/// pointer or an accessor).
template <typename Outer, typename Inner, typename G>
Spec<Outer> Mount(const Spec<Inner>& spec, G get) {
  Spec<Outer> p;
  p.key = spec.key;
  p.unit = spec.unit;
  p.help = spec.help;
  p.expected = spec.expected;
  p.range = spec.range;
  p.parse = [get, parse = spec.parse](Outer& c, const std::string& s) { parse(Field(get, c), s); };
  p.format = [get, format = spec.format](const Outer& c) { return format(Field(get, c)); };
  if (spec.scalar) {
    p.scalar = [get, scalar = spec.scalar](Outer& c) { return scalar(Field(get, c)); };
  }
  p.offset = spec.offset < 0 ? -1 : OffsetOf<Outer>(get) + spec.offset;
  return p;
}

/// Every entry of `specs`, mounted (appended to `out`).
template <typename Outer, typename Inner, typename G>
void MountAll(SpecList<Outer>* out, const SpecList<Inner>& specs, G get) {
  for (const Spec<Inner>& s : specs) out->push_back(Mount<Outer>(s, get));
}

// --- text ----------------------------------------------------------------------------------

/// Splits "a,b,c" at commas (spaces allowed around items).
inline std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::string item;
  for (char ch : s + ",") {
    if (ch == ',') {
      const auto b = item.find_first_not_of(" \t");
      const auto e = item.find_last_not_of(" \t");
      out.push_back(b == std::string::npos ? "" : item.substr(b, e - b + 1));
      item.clear();
    } else {
      item += ch;
    }
  }
  return out;
}

inline Eigen::Vector3d ParseVec3(const std::string& s) {
  const std::vector<std::string> parts = SplitList(s);
  if (parts.size() != 3) throw std::invalid_argument("need three comma-separated numbers");
  return {ParseNumber(parts[0]), ParseNumber(parts[1]), ParseNumber(parts[2])};
}

inline std::string FormatVec3(const Eigen::Vector3d& v) {
  return FormatDouble(v.x()) + "," + FormatDouble(v.y()) + "," + FormatDouble(v.z());
}

inline bool ParseBool(const std::string& s) {
  if (s == "true" || s == "1" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "0" || s == "no" || s == "off") return false;
  throw std::invalid_argument("not a boolean");
}

// --- builders ------------------------------------------------------------------------------

namespace detail {
template <typename C, typename F>
Spec<C> Base(std::string key, const F& field, std::string unit, std::string help,
             std::string expected) {
  Spec<C> p;
  p.key = std::move(key);
  p.unit = std::move(unit);
  p.help = std::move(help);
  p.expected = std::move(expected);
  p.offset = OffsetOf<C>(field);
  return p;
}

// a value read from text and checked against `range` (`read(text, range)` throws when it is
// not acceptable), written back by `write`
template <typename C, typename F, typename Read, typename Write>
Spec<C> Ranged(std::string key, F field, Range range, std::string unit, std::string help,
               const std::string& what, Read read, Write write) {
  Spec<C> p = Base<C>(std::move(key), field, std::move(unit), std::move(help),
                      what + " " + range.Text());
  p.range = range;
  p.parse = [field, range, read](C& c, const std::string& s) { Field(field, c) = read(s, range); };
  p.format = [field, write](const C& c) { return write(Field(field, c)); };
  return p;
}
}  // namespace detail

/// A number in `range`.
template <typename C, typename F>
Spec<C> Number(std::string key, F field, Range range, std::string unit, std::string help) {
  Spec<C> p = detail::Ranged<C>(
      std::move(key), field, range, std::move(unit), std::move(help), "a number in",
      [](const std::string& s, const Range& r) {
        const double v = ParseNumber(s);
        if (!r.Contains(v)) throw std::invalid_argument("out of range");
        return v;
      },
      [](double v) { return FormatDouble(v); });
  p.scalar = [field](C& c) -> double* { return &Field(field, c); };
  return p;
}

/// A number in the closed range [lo, hi].
template <typename C, typename F>
Spec<C> Number(std::string key, F field, double lo, double hi, std::string unit,
               std::string help) {
  return Number<C>(std::move(key), field, Range{lo, hi}, std::move(unit), std::move(help));
}

/// `spec` (a number) that also takes the word `word`, stored as NaN: whoever reads the field
/// then takes the value from elsewhere ("truth": the true value; "sensors": the sensor
/// model's). The range stays the number's.
template <typename C>
Spec<C> OrWord(Spec<C> spec, const std::string& word) {
  spec.expected = "'" + word + "' or a number in " + spec.range->Text();
  auto number = spec.parse;
  auto scalar = spec.scalar;
  spec.parse = [number, scalar, word](C& c, const std::string& s) {
    if (s == word) {
      *scalar(c) = std::nan("");
      return;
    }
    number(c, s);
  };
  auto format = spec.format;
  spec.format = [format, word](const C& c) {
    const std::string v = format(c);  // a NaN formats as "nan"
    return v == "nan" || v == "-nan" ? word : v;
  };
  return spec;
}

/// One number key of a table written as data (a run of number keys of one struct).
template <typename C>
struct NumberRow {
  const char* key;
  double C::*field;
  Range range;
  const char* unit;
  const char* help;
};

/// The rows as Number entries, appended to `specs`: the key is `prefix` + the row's, the
/// help `scope(row's key)` + the row's.
template <typename C, std::size_t N, typename Scope>
void AddNumbers(SpecList<C>* specs, const std::string& prefix, const NumberRow<C> (&rows)[N],
                Scope scope) {
  for (const NumberRow<C>& row : rows) {
    specs->push_back(Number<C>(prefix + row.key, row.field, row.range, row.unit,
                               scope(std::string(row.key)) + row.help));
  }
}

/// The rows as Number entries, keys and help as written.
template <typename C, std::size_t N>
void AddNumbers(SpecList<C>* specs, const NumberRow<C> (&rows)[N]) {
  AddNumbers(specs, "", rows, [](const std::string&) { return std::string(); });
}

/// The rows as a list of their own.
template <typename C, std::size_t N>
SpecList<C> Numbers(const NumberRow<C> (&rows)[N]) {
  SpecList<C> specs;
  AddNumbers(&specs, rows);
  return specs;
}

/// An integer in [lo, hi], into a field of any integer type.
template <typename C, typename F>
Spec<C> Integer(std::string key, F field, long lo, long hi, std::string unit, std::string help) {
  Spec<C> p = detail::Base<C>(
      std::move(key), field, std::move(unit), std::move(help),
      "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  p.parse = [field, lo, hi](C& c, const std::string& s) {
    long v = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
      throw std::invalid_argument("not an integer");
    }
    if (v < lo || v > hi) throw std::invalid_argument("out of range");
    auto& out = Field(field, c);
    out = static_cast<std::remove_reference_t<decltype(out)>>(v);
  };
  p.format = [field](const C& c) { return std::to_string(Field(field, c)); };
  return p;
}

/// A non-negative integer below 2^64.
template <typename C, typename F>
Spec<C> Uint64(std::string key, F field, std::string help) {
  Spec<C> p = detail::Base<C>(std::move(key), field, "", std::move(help),
                              "a non-negative integer below 2^64");
  p.parse = [field](C& c, const std::string& s) {
    std::uint64_t v = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
      throw std::invalid_argument("not a non-negative integer");
    }
    Field(field, c) = v;
  };
  p.format = [field](const C& c) { return std::to_string(Field(field, c)); };
  return p;
}

template <typename C, typename F>
Spec<C> Boolean(std::string key, F field, std::string help) {
  Spec<C> p = detail::Base<C>(std::move(key), field, "", std::move(help), "true or false");
  p.parse = [field](C& c, const std::string& s) { Field(field, c) = ParseBool(s); };
  p.format = [field](const C& c) { return std::string(Field(field, c) ? "true" : "false"); };
  return p;
}

/// Three numbers x,y,z, each in `range`.
template <typename C, typename F>
Spec<C> Vector3(std::string key, F field, Range range, std::string unit, std::string help) {
  return detail::Ranged<C>(
      std::move(key), field, range, std::move(unit), std::move(help),
      "three comma-separated numbers x,y,z, each in",
      [](const std::string& s, const Range& r) {
        const Eigen::Vector3d v = ParseVec3(s);
        for (int k = 0; k < 3; ++k) {
          if (!r.Contains(v(k))) throw std::invalid_argument("out of range");
        }
        return v;
      },
      [](const Eigen::Vector3d& v) { return FormatVec3(v); });
}

/// Three numbers, each in the closed range [lo, hi].
template <typename C, typename F>
Spec<C> Vector3(std::string key, F field, double lo, double hi, std::string unit,
                std::string help) {
  return Vector3<C>(std::move(key), field, Range{lo, hi}, std::move(unit), std::move(help));
}

/// A list of points "x,y,z; x,y,z; ..." (at least `min_points`), each coordinate in [lo, hi].
template <typename C, typename F>
Spec<C> PointList(std::string key, F field, std::size_t min_points, double lo, double hi,
                  std::string unit, std::string help) {
  Spec<C> p = detail::Base<C>(
      std::move(key), field, std::move(unit), std::move(help),
      "points 'x,y,z; x,y,z; ...'" +
          (min_points > 0 ? " (at least " + std::to_string(min_points) + ")" : std::string()) +
          ", each coordinate in " + Range{lo, hi}.Text());
  p.parse = [field, min_points, lo, hi](C& c, const std::string& s) {
    std::vector<Eigen::Vector3d> points;
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = std::min(s.find(';', start), s.size());
      const std::string item = s.substr(start, end - start);
      if (item.find_first_not_of(" \t") != std::string::npos) {
        const Eigen::Vector3d v = ParseVec3(item);
        if (v.minCoeff() < lo || v.maxCoeff() > hi) throw std::invalid_argument("out of range");
        points.push_back(v);
      }
      start = end + 1;
    }
    if (points.size() < min_points) throw std::invalid_argument("too few points");
    Field(field, c) = points;
  };
  p.format = [field](const C& c) {
    std::string out;
    for (const Eigen::Vector3d& v : Field(field, c)) {
      out += (out.empty() ? "" : "; ") + FormatVec3(v);
    }
    return out;
  };
  return p;
}

/// A text choice mapped to a value of any type (enum, string).
template <typename C, typename T, typename F>
Spec<C> Choice(std::string key, F field, std::vector<std::pair<std::string, T>> choices,
               std::string help) {
  std::string expected = "one of:";
  for (std::size_t i = 0; i < choices.size(); ++i) {
    expected += (i == 0 ? " " : ", ") + choices[i].first;
  }
  Spec<C> p = detail::Base<C>(std::move(key), field, "", std::move(help), std::move(expected));
  p.parse = [field, choices](C& c, const std::string& s) {
    for (const auto& [name, value] : choices) {
      if (name == s) {
        Field(field, c) = value;
        return;
      }
    }
    throw std::invalid_argument("unknown choice");
  };
  p.format = [field, choices](const C& c) {
    for (const auto& [name, value] : choices) {
      if (value == Field(field, c)) return name;
    }
    return std::string("?");
  };
  return p;
}

/// A choice among names that are also the values (a string field).
template <typename C, typename F>
Spec<C> Names(std::string key, F field, const std::vector<std::string>& names, std::string help) {
  std::vector<std::pair<std::string, std::string>> choices;
  for (const std::string& n : names) choices.emplace_back(n, n);
  return Choice<C, std::string>(std::move(key), field, std::move(choices), std::move(help));
}

/// A choice among enum values named by the module that defines them (`name(value)`), so
/// that the names are written once.
template <typename C, typename T, typename F, typename N>
Spec<C> Enum(std::string key, F field, std::initializer_list<T> values, N name,
             std::string help) {
  std::vector<std::pair<std::string, T>> choices;
  for (const T& v : values) choices.emplace_back(name(v), v);
  return Choice<C, T>(std::move(key), field, std::move(choices), std::move(help));
}

/// Free text (names, paths), UTF-8 (every output that records it is JSON or UTF-8 text);
/// `allow_empty` false rejects "".
template <typename C, typename F>
Spec<C> Text(std::string key, F field, std::string help, bool allow_empty = false) {
  Spec<C> p = detail::Base<C>(std::move(key), field, "", std::move(help),
                              allow_empty ? "UTF-8 text" : "non-empty UTF-8 text");
  p.parse = [field, allow_empty](C& c, const std::string& s) {
    if (!allow_empty && s.empty()) throw std::invalid_argument("empty");
    if (!IsValidUtf8(s)) throw std::invalid_argument(Utf8Problem(s));
    Field(field, c) = s;
  };
  p.format = [field](const C& c) { return Field(field, c); };
  return p;
}

}  // namespace deltabench::params
