#include "bench/scenario/params.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "bench/io/errors.h"
#include "bench/scenario/scenario_params.h"

namespace deltabench::bench {
namespace {

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

const ParamTable& ParamTable::Scenario() {
  static const ParamTable table = [] {
    ParamTable t;
    RegisterScenarioParams(&t);
    return t;
  }();
  return table;
}

void ParamTable::Add(Param param) { params_.push_back(std::move(param)); }

void ParamTable::AddAlias(std::string alias, std::string key) {
  aliases_.emplace_back(std::move(alias), std::move(key));
}

std::string ParamTable::ResolveAlias(const std::string& name) const {
  for (const auto& [alias, key] : aliases_) {
    if (alias == name) return key;
  }
  return name;
}

std::string ParamTable::ShortName(const std::string& key) const {
  for (const auto& [alias, k] : aliases_) {
    if (k == key) return alias;
  }
  return key;
}

const Param* ParamTable::Find(const std::string& key) const {
  for (const Param& p : params_) {
    if (p.key == key) return &p;
  }
  return nullptr;
}

void ParamTable::Apply(ScenarioConfig& config, const IniEntry& entry) const {
  const Param* p = Find(entry.key);
  if (p == nullptr) {
    std::vector<std::pair<std::size_t, std::string>> near;
    for (const Param& q : params_) {
      const std::size_t d = EditDistance(entry.key, q.key);
      const auto dot = q.key.find('.');
      const bool same_name = dot != std::string::npos && entry.key.size() > 0 &&
                             q.key.substr(dot + 1) == entry.key.substr(entry.key.find('.') + 1);
      if (d <= 2 || same_name) near.emplace_back(same_name ? 0 : d, q.key);
    }
    std::sort(near.begin(), near.end());
    std::string msg = entry.origin + ": unknown key '" + entry.key + "'";
    if (!near.empty()) {
      msg += " (did you mean";
      for (std::size_t i = 0; i < std::min<std::size_t>(near.size(), 3); ++i) {
        msg += (i == 0 ? " '" : ", '") + near[i].second + "'";
      }
      msg += "?)";
    }
    msg += "; `deltabench keys` lists every key";
    throw InputError(msg, entry.key, entry.value, "a key of `deltabench keys`");
  }
  try {
    p->parse(config, entry.value);
  } catch (const std::invalid_argument& e) {
    throw InputError(
        entry.origin + ": " + params::Problem(entry.key, entry.value, p->expected, p->unit, e.what()),
        entry.key, entry.value, p->expected);
  }
}

std::vector<std::pair<std::string, std::string>> ParamTable::Dump(
    const ScenarioConfig& config) const {
  std::vector<std::pair<std::string, std::string>> out;
  out.reserve(params_.size());
  for (const Param& p : params_) out.emplace_back(p.key, p.format(config));
  return out;
}

}  // namespace deltabench::bench
