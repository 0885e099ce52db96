// Build configuration report.
#include "vqgrasp/support/build_info.hpp"

#include <Eigen/Core>
#include <atomic>
#include <ostream>
#include <sstream>

#include "vqgrasp/support/config.hpp"
#include "vqgrasp/support/threads.hpp"
#include "vqgrasp/support/version.hpp"

namespace vqgrasp {

BuildInfo build_info() {
  BuildInfo info;
  info.version = kVersion;
  info.build_type = VQG_BUILD_TYPE;
  info.simd = Eigen::SimdInstructionSetsInUse();
  info.float_packet_size = Eigen::internal::packet_traits<float>::size;
  info.threads = num_threads();
#ifdef NDEBUG
  info.optimised = true;
#else
  info.optimised = false;
#endif
#if VQG_WITH_SPQR
  info.with_spqr = true;
#else
  info.with_spqr = false;
#endif
#if VQG_WITH_MPI
  info.with_mpi = true;
#else
  info.with_mpi = false;
#endif
#if defined(__clang__)
  info.compiler = "clang " __clang_version__;
#elif defined(__GNUC__)
  info.compiler = "gcc " __VERSION__;
#else
  info.compiler = "unknown";
#endif
  info.commit = source_commit();
  return info;
}

std::string describe_build() {
  const BuildInfo info = build_info();
  std::ostringstream s;
  s << "vqgrasp " << info.version << "\n"
    << "commit: " << info.commit << "\n"
    << "build type: " << info.build_type << (info.optimised ? "" : " (assertions on)") << "\n"
    << "simd: " << info.simd << " (" << info.float_packet_size << " floats per packet)\n"
    << "threads: " << info.threads << "\n"
    << "suitesparseqr: " << (info.with_spqr ? "yes (this build is covered by the GPL)" : "no")
    << "\n"
    << "mpi: " << (info.with_mpi ? "yes (mpirun -np N runs data-parallel)" : "no") << "\n"
    << "compiler: " << info.compiler << "\n";
  if (!info.optimised) s << "warning: this is a Debug build; kernels run many times slower\n";
  return s.str();
}

void warn_if_debug_build(std::ostream& out) {
#if !defined(NDEBUG) && !VQG_SANITIZED  // a sanitized build checks on purpose, and says so
  static std::atomic<bool> warned{false};
  if (!warned.exchange(true))
    out << "vqgrasp: warning: Debug build (no NDEBUG); expect kernels many times slower\n";
#else
  (void)out;
#endif
}

}  // namespace vqgrasp
