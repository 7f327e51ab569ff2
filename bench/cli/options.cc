#include "bench/cli/options.h"

#include <algorithm>
#include <cmath>
#include <ostream>
#include <typeinfo>

#include "bench/io/errors.h"
#include "bench/scenario/ini.h"
#include "common/number_text.h"
#include "common/utf8.h"

namespace deltabench::bench {

CommandLine::CommandLine(std::string name) : name_(std::move(name)) {
  options_.add_options()("help,h", "this text");
}

bool CommandLine::Parse(const std::vector<std::string>& args, std::ostream& out,
                        const std::string& usage, const std::string& summary) {
  try {
    // no abbreviations: "--controller" must not be read as "--controller-plugin"
    po::store(po::command_line_parser(args)
                  .options(options_)
                  .positional(positional_)
                  .style(po::command_line_style::default_style &
                         ~po::command_line_style::allow_guessing)
                  .run(),
              values_);
    po::notify(values_);
  } catch (const po::error& e) {
    Fail(e.what());
  }
  CheckValues();
  if (!Given("help")) return true;
  out << "usage: deltabench " << usage << "\n\n" << summary << "\n\n" << options_ << "\n";
  return false;
}

// Every value of the command line as it came in, whatever the option: text is UTF-8 (it is
// recorded in manifests, which are JSON), and a number Boost.Program_options read is finite
// (it reads "nan" and "inf" as numbers). Defaults are the command's own and not checked.
void CommandLine::CheckValues() const {
  const auto flag = [this](const std::string& name) {
    const unsigned positions = std::min(positional_.max_total_count(), 16u);
    for (unsigned i = 0; i < positions; ++i) {
      if (positional_.name_for_position(i) == name) return name;  // CONFIG, DIR_1 ...
    }
    return "--" + name;
  };
  const auto text = [&](const std::string& name, const std::string& value) {
    if (IsValidUtf8(value)) return;
    // a key=value: named as a key and a value (the message of --set's parser)
    if (value.find('=') != std::string::npos) (void)ParseOverride(value, flag(name));
    Fail(flag(name) + " '" + EscapeInvalidUtf8(value) + "': expected UTF-8 text (" +
         Utf8Problem(value) + ")");
  };
  const auto number = [&](const std::string& name, double value) {
    if (std::isfinite(value)) return;
    Fail(flag(name) + " '" + FormatShort(value) + "': expected a finite number");
  };
  for (const auto& [name, v] : values_) {
    if (v.defaulted() || v.empty()) continue;
    const std::type_info& type = v.value().type();
    if (type == typeid(std::string)) {
      text(name, v.as<std::string>());
    } else if (type == typeid(std::vector<std::string>)) {
      for (const std::string& s : v.as<std::vector<std::string>>()) text(name, s);
    } else if (type == typeid(double)) {
      number(name, v.as<double>());
    } else if (type == typeid(float)) {
      number(name, static_cast<double>(v.as<float>()));
    } else if (type == typeid(std::vector<double>)) {
      for (const double d : v.as<std::vector<double>>()) number(name, d);
    }
  }
}

void CommandLine::Fail(const std::string& what) const {
  throw InputError("deltabench " + name_ + ": " + what + " (see deltabench " + name_ + " --help)");
}

}  // namespace deltabench::bench
