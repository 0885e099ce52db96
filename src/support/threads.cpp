// Thread-count policy on top of OpenMP.
#include "vqgrasp/support/threads.hpp"

#include <omp.h>

#include <cstdlib>
#include <string>

#include "vqgrasp/support/error.hpp"

namespace vqgrasp {
namespace {
int default_threads() {
  if (const char* env = std::getenv("VQG_THREADS"); env != nullptr && *env != '\0') {
    char* end = nullptr;
    long n = std::strtol(env, &end, 10);
    if (*end != '\0' || n < 1 || n > 4096)
      throw ValueError("VQG_THREADS='" + std::string(env) + "' is not a thread count (1..4096)");
    return static_cast<int>(n);
  }
  return omp_get_num_procs();
}

int& current() {
  static int threads = [] {
    int n = default_threads();
    omp_set_num_threads(n);
    return n;
  }();
  return threads;
}
}  // namespace

int num_threads() {
  return current();
}

void set_num_threads(int n) {
  current() = n > 0 ? n : default_threads();
  omp_set_num_threads(current());
}

}  // namespace vqgrasp
