#include <iostream>

#include "bench/version.h"

int main() {
  std::cout << "deltabench " << deltabench::bench::Version() << "\n";
  return 0;
}
