#include <iostream>
#include <string>
#include <vector>

#include "bench/cli/cli.h"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return deltabench::bench::RunCli(args, std::cout, std::cerr);
}
