#include "bench/cli/options.h"

#include <ostream>

#include "bench/io/errors.h"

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
  if (!Given("help")) return true;
  out << "usage: deltabench " << usage << "\n\n" << summary << "\n\n" << options_ << "\n";
  return false;
}

void CommandLine::Fail(const std::string& what) const {
  throw InputError("deltabench " + name_ + ": " + what + " (see deltabench " + name_ + " --help)");
}

}  // namespace deltabench::bench
