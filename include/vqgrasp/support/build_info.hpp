// What this build of vqgrasp is: version, commit, build type, the SIMD Eigen uses, threads.
// Printed by every tool's --build-info, and a warning when a Debug build runs (it is many times
// slower).
#pragma once

#include <iosfwd>
#include <string>

namespace vqgrasp {

struct BuildInfo {
  std::string version;
  std::string build_type;  ///< CMake configuration, e.g. "Release".
  std::string simd;        ///< Eigen::SimdInstructionSetsInUse().
  int float_packet_size;   ///< floats per Eigen packet (16 with AVX-512).
  int threads;             ///< vqgrasp::num_threads().
  bool optimised;          ///< false in a build without NDEBUG.
  bool with_spqr;          ///< SuiteSparseQR linked (GPL-2+).
  bool with_mpi;           ///< the communicator spans mpirun's ranks (VQG_WITH_MPI).
  std::string compiler;
  /// The source tree's git commit it was built from (12 hex digits, "-dirty" when tracked files
  /// differed from it), "unknown" outside a git checkout.
  std::string commit;
};

/// The commit of BuildInfo (generated at build time by cmake/WriteSourceCommit.cmake).
const char* source_commit();

BuildInfo build_info();

/// Several lines "key: value", ending with a warning line when the build is not optimised.
std::string describe_build();

/// Writes a one-line warning to `out` when this is a build without NDEBUG (but for a sanitized
/// build, whose assertions are meant); once per process.
void warn_if_debug_build(std::ostream& out);

}  // namespace vqgrasp
