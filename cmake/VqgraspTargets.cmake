# Helpers shared by the targets of vqgrasp: warnings, the optional -march=native flag, and
# precompiled third-party headers.
#
# GCC 12 reports false -Wmaybe-uninitialized and -Warray-bounds inside Eigen's AVX-512 packet
# code; those two are off for GCC so that real warnings stay visible.
#
# -march=native is PRIVATE: it is how vqgrasp's own targets are compiled (the libraries, and the
# tools, tests and benchmarks, so that Eigen code inlined into them matches the library's), and
# nothing a user of the package inherits: their -march stays theirs. The public headers do not
# depend on the instruction set:
# - EIGEN_MAX_ALIGN_BYTES=64 is PUBLIC, so every user allocates Eigen's dynamic-size storage with
#   the alignment the library's vectorised code may assume (Eigen otherwise takes it from -march:
#   16 bytes with SSE2, 32 with AVX, 64 with AVX-512, and a library built for more than its user
#   would read a user's matrix with aligned loads it does not satisfy);
# - no public type holds an over-aligned fixed-size Eigen member (src/kinematics/public_layout.cpp
#   checks it at compile time), so object layouts agree too.
# The package test builds its consumer with another -march than the library's.

include(VqgraspInstrumentation)

function(vqg_configure_library target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wno-unknown-pragmas>
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-array-bounds>)
  if(VQG_NATIVE)
    target_compile_options(${target} PRIVATE
      $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)
  endif()
  vqg_instrument(${target})
  target_compile_definitions(${target} PUBLIC EIGEN_MAX_ALIGN_BYTES=64)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endfunction()

function(vqg_configure_executable target)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wno-unknown-pragmas>
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-array-bounds>)
  if(VQG_NATIVE)
    target_compile_options(${target} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)
  endif()
  vqg_instrument(${target})
endfunction()

# vqg_precompile_headers(target header...): with VQG_PRECOMPILED_HEADERS, the target's files are
# compiled with these headers precompiled (each target of several files makes its own). Parsing
# Eigen, OpenCV, nlohmann/json and GoogleTest is about a third of a test file's compile time.
# No file of vqgrasp defines a macro before its includes, so pre-including them changes nothing.
function(vqg_precompile_headers target)
  if(VQG_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} PRIVATE <filesystem> <memory> <string> <vector> ${ARGN})
  endif()
endfunction()
