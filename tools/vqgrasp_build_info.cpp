// vqgrasp_build_info: prints the library's build configuration (version, build type, SIMD,
// threads).
#include <iostream>

#include "tool_app.hpp"
#include "vqgrasp/support/build_info.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Print the build configuration of vqgrasp", "vqgrasp_build_info"};
  return vqgrasp::tools::run_tool(app, argc, argv, [] {
    std::cout << vqgrasp::describe_build();
    return 0;
  });
}
