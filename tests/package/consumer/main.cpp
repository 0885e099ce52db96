// Uses the installed package: the build report and a shipped data file.
#include <iostream>

#include "vqgrasp/support/build_info.hpp"
#include "vqgrasp/support/data_paths.hpp"

int main() {
  std::cout << vqgrasp::describe_build();
  std::cout << "data: " << vqgrasp::data_dir() << "\n";
  std::cout << "consumer ok\n";
  return 0;
}
