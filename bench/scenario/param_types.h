#pragma once

// Typed builders for Param entries. Each takes a generic accessor lambda
// `[](auto& c) -> auto& { return c.some.field; }` that works on const and non-const
// ScenarioConfig alike.

#include <Eigen/Core>
#include <charconv>
#include <initializer_list>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "bench/scenario/params.h"

namespace deltabench::bench {

inline std::string RangeText(double lo, double hi) { return Range{lo, hi}.Text(); }

template <typename F>
Param DoubleParam(std::string key, F acc, Range range, std::string unit, std::string help) {
  Param p;
  p.key = std::move(key);
  p.unit = std::move(unit);
  p.help = std::move(help);
  p.expected = "a number in " + range.Text();
  p.range = range;
  p.parse = [acc, range](ScenarioConfig& c, const std::string& s) {
    const double v = ParseNumber(s);
    if (!range.Contains(v)) throw std::invalid_argument("out of range");
    acc(c) = v;
  };
  p.format = [acc](const ScenarioConfig& c) { return FormatDouble(acc(c)); };
  p.scalar = [acc](ScenarioConfig& c) -> double* { return &acc(c); };
  return p;
}

/// A number in the closed range [lo, hi].
template <typename F>
Param DoubleParam(std::string key, F acc, double lo, double hi, std::string unit,
                  std::string help) {
  return DoubleParam(std::move(key), acc, Range{lo, hi}, std::move(unit), std::move(help));
}

/// A number in `range`, or the word `word` stored as NaN: the module that reads the field
/// then takes the value from elsewhere ("truth": the true value; "sensors": the sensor
/// model's).
template <typename F>
Param NumberOrWordParam(std::string key, F acc, Range range, std::string word, std::string unit,
                        std::string help) {
  Param p = DoubleParam(std::move(key), acc, range, std::move(unit), std::move(help));
  p.expected = "'" + word + "' or a number in " + range.Text();
  auto number = p.parse;
  p.parse = [acc, number, word](ScenarioConfig& c, const std::string& s) {
    if (s == word) {
      acc(c) = std::nan("");
      return;
    }
    number(c, s);
  };
  p.format = [acc, word](const ScenarioConfig& c) {
    return std::isnan(acc(c)) ? word : FormatDouble(acc(c));
  };
  return p;
}

template <typename F>
Param IntParam(std::string key, F acc, long lo, long hi, std::string unit, std::string help) {
  Param p;
  p.key = std::move(key);
  p.unit = std::move(unit);
  p.help = std::move(help);
  p.expected = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  p.parse = [acc, lo, hi](ScenarioConfig& c, const std::string& s) {
    long v = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
      throw std::invalid_argument("not an integer");
    }
    if (v < lo || v > hi) throw std::invalid_argument("out of range");
    acc(c) = static_cast<std::remove_reference_t<decltype(acc(c))>>(v);
  };
  p.format = [acc](const ScenarioConfig& c) { return std::to_string(acc(c)); };
  return p;
}

template <typename F>
Param Uint64Param(std::string key, F acc, std::string help) {
  Param p;
  p.key = std::move(key);
  p.help = std::move(help);
  p.expected = "a non-negative integer below 2^64";
  p.parse = [acc](ScenarioConfig& c, const std::string& s) {
    std::uint64_t v = 0;
    const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || res.ec != std::errc() || res.ptr != s.data() + s.size()) {
      throw std::invalid_argument("not a non-negative integer");
    }
    acc(c) = v;
  };
  p.format = [acc](const ScenarioConfig& c) { return std::to_string(acc(c)); };
  return p;
}

inline bool ParseBool(const std::string& s) {
  if (s == "true" || s == "1" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "0" || s == "no" || s == "off") return false;
  throw std::invalid_argument("not a boolean");
}

template <typename F>
Param BoolParam(std::string key, F acc, std::string help) {
  Param p;
  p.key = std::move(key);
  p.help = std::move(help);
  p.expected = "true or false";
  p.parse = [acc](ScenarioConfig& c, const std::string& s) { acc(c) = ParseBool(s); };
  p.format = [acc](const ScenarioConfig& c) { return std::string(acc(c) ? "true" : "false"); };
  return p;
}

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

template <typename F>
Param Vec3Param(std::string key, F acc, Range range, std::string unit, std::string help) {
  Param p;
  p.key = std::move(key);
  p.unit = std::move(unit);
  p.help = std::move(help);
  p.expected = "three comma-separated numbers x,y,z, each in " + range.Text();
  p.range = range;
  p.parse = [acc, range](ScenarioConfig& c, const std::string& s) {
    const Eigen::Vector3d v = ParseVec3(s);
    for (int k = 0; k < 3; ++k) {
      if (!range.Contains(v(k))) throw std::invalid_argument("out of range");
    }
    acc(c) = v;
  };
  p.format = [acc](const ScenarioConfig& c) { return FormatVec3(acc(c)); };
  return p;
}

/// Three numbers, each in the closed range [lo, hi].
template <typename F>
Param Vec3Param(std::string key, F acc, double lo, double hi, std::string unit,
                std::string help) {
  return Vec3Param(std::move(key), acc, Range{lo, hi}, std::move(unit), std::move(help));
}

/// A text choice mapped to a value of any type (enum, string).
template <typename T, typename F>
Param ChoiceParam(std::string key, F acc, std::vector<std::pair<std::string, T>> choices,
                  std::string help) {
  Param p;
  p.key = std::move(key);
  p.help = std::move(help);
  p.expected = "one of:";
  for (std::size_t i = 0; i < choices.size(); ++i) {
    p.expected += (i == 0 ? " " : ", ") + choices[i].first;
  }
  p.parse = [acc, choices](ScenarioConfig& c, const std::string& s) {
    for (const auto& [name, value] : choices) {
      if (name == s) {
        acc(c) = value;
        return;
      }
    }
    throw std::invalid_argument("unknown choice");
  };
  p.format = [acc, choices](const ScenarioConfig& c) {
    for (const auto& [name, value] : choices) {
      if (value == acc(c)) return name;
    }
    return std::string("?");
  };
  return p;
}

/// A choice among enum values named by the module that defines them (`name(value)`), so
/// that the names are written once.
template <typename T, typename F, typename N>
Param EnumParam(std::string key, F acc, std::initializer_list<T> values, N name,
                std::string help) {
  std::vector<std::pair<std::string, T>> choices;
  for (const T& v : values) choices.emplace_back(name(v), v);
  return ChoiceParam<T>(std::move(key), acc, std::move(choices), std::move(help));
}

/// Free text (names, paths); `allow_empty` false rejects "".
template <typename F>
Param TextParam(std::string key, F acc, std::string help, bool allow_empty = false) {
  Param p;
  p.key = std::move(key);
  p.help = std::move(help);
  p.expected = allow_empty ? "text" : "non-empty text";
  p.parse = [acc, allow_empty](ScenarioConfig& c, const std::string& s) {
    if (!allow_empty && s.empty()) throw std::invalid_argument("empty");
    acc(c) = s;
  };
  p.format = [acc](const ScenarioConfig& c) { return acc(c); };
  return p;
}

}  // namespace deltabench::bench

namespace deltabench::bench {

/// A list of points "x,y,z; x,y,z; ..." (at least `min_points`).
template <typename F>
Param Vec3ListParam(std::string key, F acc, std::size_t min_points, double lo, double hi,
                    std::string unit, std::string help) {
  Param p;
  p.key = std::move(key);
  p.unit = std::move(unit);
  p.help = std::move(help);
  p.expected = "points 'x,y,z; x,y,z; ...'" +
               (min_points > 0 ? " (at least " + std::to_string(min_points) + ")" : std::string()) +
               ", each coordinate in " + RangeText(lo, hi);
  p.parse = [acc, min_points, lo, hi](ScenarioConfig& c, const std::string& s) {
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
    acc(c) = points;
  };
  p.format = [acc](const ScenarioConfig& c) {
    std::string out;
    for (const Eigen::Vector3d& v : acc(c)) out += (out.empty() ? "" : "; ") + FormatVec3(v);
    return out;
  };
  return p;
}

}  // namespace deltabench::bench
