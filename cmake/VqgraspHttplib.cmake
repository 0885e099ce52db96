# cpp-httplib (Debian's libcpp-httplib-dev, 0.11 or later) as the INTERFACE target
# vqgrasp_httplib: the labelling tool's server. Debian splits it into a header of declarations
# and libcpp-httplib.so, built with TLS and compression on; pkg-config gives the matching
# definitions (CPPHTTPLIB_OPENSSL_SUPPORT, ...) and the library.
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(VQG_HTTPLIB IMPORTED_TARGET cpp-httplib>=0.11)
if(NOT VQG_HTTPLIB_FOUND)
  message(FATAL_ERROR "cpp-httplib 0.11 or later not found by pkg-config: install "
                      "libcpp-httplib-dev (scripts/setup_debian.sh) or configure with "
                      "-DVQG_WITH_LABEL=OFF")
endif()
add_library(vqgrasp_httplib INTERFACE)
target_link_libraries(vqgrasp_httplib INTERFACE PkgConfig::VQG_HTTPLIB Threads::Threads)
