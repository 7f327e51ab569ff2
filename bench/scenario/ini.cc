#include "bench/scenario/ini.h"

#include <boost/program_options/options_description.hpp>
#include <boost/program_options/parsers.hpp>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "bench/io/atomic_file.h"
#include "bench/io/data_dir.h"
#include "bench/io/errors.h"
#include "common/param_spec.h"
#include "common/utf8.h"

namespace deltabench::bench {
namespace {

namespace po = boost::program_options;
namespace fs = std::filesystem;

constexpr std::size_t kMaxIncludeDepth = 64;  // files in one include chain, the top one included

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

// Where each key sits in the file. Boost.Program_options parses the syntax but does not
// report line numbers, so the keys are located with a scan of the same grammar.
struct Located {
  std::string key;
  int line;
};

std::vector<Located> ScanKeys(const std::string& text, const std::string& path) {
  std::vector<Located> keys;
  std::istringstream in(text);
  std::string raw;
  std::string section;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    std::string s = raw;
    if (const auto hash = s.find('#'); hash != std::string::npos) s.erase(hash);
    s = Trim(s);
    if (s.empty()) continue;
    if (s.front() == '[') {
      if (s.back() != ']' || s.size() < 3) {
        throw InputError(path + ":" + std::to_string(line) + ": malformed section header '" +
                         Trim(raw) + "' (expected [name])");
      }
      section = Trim(s.substr(1, s.size() - 2));
      continue;
    }
    const auto eq = s.find('=');
    if (eq == std::string::npos || Trim(s.substr(0, eq)).empty()) {
      throw InputError(path + ":" + std::to_string(line) + ": expected 'key = value', got '" +
                       Trim(raw) + "'");
    }
    const std::string name = Trim(s.substr(0, eq));
    keys.push_back({section.empty() ? name : section + "." + name, line});
  }
  return keys;
}

// Every key and value is UTF-8 text: they are recorded in the manifest (JSON) and in
// messages, so text that is not is refused here, where every entry of a file or of an
// option enters, naming where it came from and showing the bad bytes escaped.
void CheckUtf8(const IniEntry& e) {
  const std::string& bad = IsValidUtf8(e.key) ? e.value : e.key;
  if (IsValidUtf8(bad)) return;
  const std::string expected = "UTF-8 text (every key and value is)";
  throw InputError(EscapeInvalidUtf8(e.origin) + ": " +
                       params::Problem(e.key, e.value, expected, "", Utf8Problem(bad)),
                   EscapeInvalidUtf8(e.key), EscapeInvalidUtf8(e.value), expected);
}

void ReadInto(const fs::path& path, std::set<fs::path>* stack, std::vector<IniEntry>* out) {
  const std::string shown = path.lexically_normal().string();
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    throw InputError(shown + ": is a directory, not a config file");
  }
  if (!fs::exists(path, ec)) throw InputError(shown + ": cannot open config file");
  if (const std::string p = NotRegularFileProblem(path.string()); !p.empty()) {
    throw InputError(EscapeInvalidUtf8(p) + ", not a config file");
  }
  std::string text;
  try {
    text = ReadFileText(path.string(), kMaxInputFileBytes);
  } catch (const std::runtime_error& e) {
    throw InputError(shown + ": cannot open config file (" + e.what() + ")");
  }

  const std::vector<Located> located = ScanKeys(text, shown);
  std::istringstream stream(text);
  po::options_description none;
  po::parsed_options parsed(&none);
  try {
    parsed = po::parse_config_file(stream, none, /*allow_unregistered=*/true);
  } catch (const po::error& e) {
    throw InputError(shown + ": " + e.what());
  }
  if (parsed.options.size() != located.size()) {
    throw InputError(shown + ": could not parse the file (" + std::to_string(located.size()) +
                     " keys found, " + std::to_string(parsed.options.size()) + " parsed)");
  }

  std::map<std::string, int> seen;
  std::vector<IniEntry> own;
  for (std::size_t i = 0; i < located.size(); ++i) {
    const po::option& opt = parsed.options[i];
    const std::string value = opt.value.empty() ? "" : Trim(opt.value.front());
    const std::string origin = shown + ":" + std::to_string(located[i].line);
    if (opt.string_key != located[i].key) {
      throw InputError(origin + ": could not parse key '" + located[i].key + "'");
    }
    if (auto [it, fresh] = seen.emplace(opt.string_key, located[i].line); !fresh) {
      throw InputError(origin + ": key '" + opt.string_key + "' already set on line " +
                       std::to_string(it->second));
    }
    if (opt.string_key == "include") {
      const fs::path inc = path.parent_path() / value;
      const fs::path canon = fs::weakly_canonical(inc);
      if (stack->count(canon)) throw InputError(origin + ": include cycle through '" + value + "'");
      if (!fs::exists(inc)) throw InputError(origin + ": included file '" + value + "' not found");
      if (fs::is_directory(inc)) {
        throw InputError(origin + ": included '" + value + "' is a directory, not a config file");
      }
      if (const std::string p = NotRegularFileProblem(inc.string()); !p.empty()) {
        throw InputError(origin + ": include " + EscapeInvalidUtf8(p) + ", not a config file");
      }
      if (stack->size() >= kMaxIncludeDepth) {
        throw InputError(origin + ": include '" + value + "' nests deeper than " +
                         std::to_string(kMaxIncludeDepth) +
                         " files (an include chain that long "
                         "is a mistake; flatten it)");
      }
      stack->insert(canon);
      ReadInto(inc, stack, out);
      stack->erase(canon);
      continue;
    }
    CheckUtf8({opt.string_key, value, origin});
    own.push_back({opt.string_key, value, origin});
  }
  out->insert(out->end(), own.begin(), own.end());
}

}  // namespace

std::vector<IniEntry> ReadIni(const std::string& given) {
  const std::string path = FindConfig(given);  // a shipped config where `given` is not here
  std::vector<IniEntry> entries;
  std::set<fs::path> stack;
  if (fs::exists(path)) stack.insert(fs::weakly_canonical(path));
  ReadInto(path, &stack, &entries);
  return entries;
}

IniEntry ParseOverride(const std::string& text, const std::string& option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || Trim(text.substr(0, eq)).empty()) {
    throw InputError(option + " '" + EscapeInvalidUtf8(text) + "': expected key=value");
  }
  IniEntry entry{Trim(text.substr(0, eq)), Trim(text.substr(eq + 1)), option + " " + text};
  CheckUtf8(entry);
  return entry;
}

}  // namespace deltabench::bench
