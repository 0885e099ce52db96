# Helpers shared by the targets of vqgrasp: warnings and the optional -march=native flag.
#
# GCC 12 reports false -Wmaybe-uninitialized and -Warray-bounds inside Eigen's AVX-512 packet
# code; those two are off for GCC so that real warnings stay visible.
#
# -march=native goes on the exported interface of each library (not only its own compile), because
# AVX-512 changes the alignment Eigen gives to fixed-size vectorisable members: a consumer compiled
# without it would see a different object layout.

function(vqg_configure_library target)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wno-unknown-pragmas>
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-array-bounds>)
  if(VQG_NATIVE)
    target_compile_options(${target} PUBLIC
      $<$<CXX_COMPILER_ID:GNU,Clang>:-march=native>)
  endif()
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endfunction()

function(vqg_configure_executable target)
  target_compile_options(${target} PRIVATE
    $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wno-unknown-pragmas>
    $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized -Wno-array-bounds>)
endfunction()
