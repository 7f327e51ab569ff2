#pragma once

#include <boost/program_options.hpp>
#include <iosfwd>
#include <string>
#include <vector>

namespace deltabench::bench {

namespace po = boost::program_options;

/// One command's command line, parsed with Boost.Program_options: its options (--help
/// included), its positional arguments and, for --help, its usage line and summary. Every
/// parse error (unknown option, missing value, bad type) becomes an InputError naming the
/// command.
class CommandLine {
 public:
  /// `name`: the command ("run").
  explicit CommandLine(std::string name);

  /// The command's options (add with .add_options()).
  po::options_description& options() { return options_; }
  /// The positional arguments: .add("config", 1) makes the first one --config.
  po::positional_options_description& positional() { return positional_; }

  /// Parses `args` (after the command's name). With --help, prints "usage: deltabench
  /// USAGE", the summary and the options to `out` and returns false; otherwise returns
  /// true. Throws InputError for a parse error, text that is not UTF-8 (any option or
  /// argument) or a number option that is not finite ("nan", "inf").
  bool Parse(const std::vector<std::string>& args, std::ostream& out, const std::string& usage,
             const std::string& summary);

  /// Whether option `name` was given (after Parse).
  [[nodiscard]] bool Given(const std::string& name) const { return values_.count(name) > 0; }

  /// Throws InputError "deltabench NAME: WHAT (see deltabench NAME --help)".
  [[noreturn]] void Fail(const std::string& what) const;

 private:
  void CheckValues() const;
  std::string name_;
  po::options_description options_{"options"};
  po::positional_options_description positional_;
  po::variables_map values_;
};

}  // namespace deltabench::bench
