#include "bench/cli/options.h"

#include <ostream>

#include "bench/io/errors.h"

namespace deltabench::bench {

po::variables_map ParseArgs(const std::string& command, const std::vector<std::string>& args,
                            const po::options_description& desc,
                            const po::positional_options_description& positional) {
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(desc).positional(positional).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw InputError("deltabench " + command + ": " + e.what() + " (see deltabench " + command +
                     " --help)");
  }
  return vm;
}

void PrintHelp(std::ostream& out, const std::string& usage, const std::string& summary,
               const po::options_description& desc) {
  out << "usage: deltabench " << usage << "\n\n" << summary << "\n\n" << desc << "\n";
}

}  // namespace deltabench::bench
