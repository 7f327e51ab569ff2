#pragma once

#include <boost/program_options.hpp>
#include <string>
#include <vector>

namespace deltabench::bench {

namespace po = boost::program_options;

/// Parses a subcommand's arguments with Boost.Program_options; turns every parse error
/// (unknown option, missing value, bad type) into an InputError naming `command`.
/// `--help` is added to `desc` by the caller. `positional` names the positional args.
po::variables_map ParseArgs(const std::string& command, const std::vector<std::string>& args,
                            const po::options_description& desc,
                            const po::positional_options_description& positional);

/// Prints "usage: deltabench USAGE\n\nSUMMARY\n\n" + the options.
void PrintHelp(std::ostream& out, const std::string& usage, const std::string& summary,
               const po::options_description& desc);

}  // namespace deltabench::bench
