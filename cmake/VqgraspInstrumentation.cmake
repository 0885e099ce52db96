# Instrumented builds: sanitizers (VQG_SANITIZE, e.g. "address,undefined" or "thread") and the
# libFuzzer targets (VQG_FUZZ, clang only; they build with ASan + UBSan unless VQG_SANITIZE says
# otherwise). vqg_instrument(target) gives a target the compile flags and, for the build tree
# only, the link flags: the installed package never asks its users for a sanitizer runtime.
#
# With "undefined", float-cast-overflow is added (neither GCC nor clang has it in "undefined"):
# a NaN or huge coordinate cast to a pixel index is exactly what a corrupt input file steers.
# -fno-sanitize-recover=all makes every finding fatal, so a test cannot pass over one.

set(VQG_SANITIZE "" CACHE STRING
    "Sanitizers for the libraries, tools and tests: address,undefined or thread (empty: none)")
option(VQG_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)

if(VQG_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "VQG_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++-14)")
endif()
if(VQG_FUZZ AND VQG_SANITIZE STREQUAL "")
  set(VQG_SANITIZE "address,undefined" CACHE STRING "" FORCE)
endif()

set(VQG_INSTRUMENT_COMPILE "")
set(VQG_INSTRUMENT_LINK "")
set(VQG_SANITIZED OFF)  # for config.hpp
if(NOT VQG_SANITIZE STREQUAL "")
  set(VQG_SANITIZED ON)
  set(VQG_INSTRUMENT_COMPILE -fsanitize=${VQG_SANITIZE} -fno-sanitize-recover=all
                             -fno-omit-frame-pointer -g1)
  set(VQG_INSTRUMENT_LINK -fsanitize=${VQG_SANITIZE})
  if(VQG_SANITIZE MATCHES "undefined")
    list(APPEND VQG_INSTRUMENT_COMPILE -fsanitize=float-cast-overflow)
    list(APPEND VQG_INSTRUMENT_LINK -fsanitize=float-cast-overflow)
  endif()
endif()
if(VQG_FUZZ)
  list(APPEND VQG_INSTRUMENT_COMPILE -fsanitize=fuzzer-no-link)
endif()

# Libraries pass their link flags on to whatever links them inside this build.
function(vqg_instrument target)
  get_target_property(type ${target} TYPE)
  target_compile_options(${target} PRIVATE ${VQG_INSTRUMENT_COMPILE})
  if(type STREQUAL "EXECUTABLE")
    target_link_options(${target} PRIVATE ${VQG_INSTRUMENT_LINK})
  else()
    target_link_options(${target} INTERFACE $<BUILD_INTERFACE:${VQG_INSTRUMENT_LINK}>)
  endif()
endfunction()
