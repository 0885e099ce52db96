# The GoogleTest suite under ctest; tests/ mirrors src/ (one executable per area).
find_package(GTest REQUIRED)
include(GoogleTest)

set(VQG_FIXTURE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

# vqg_add_test(NAME SOURCES src... [LIBS lib...] [COST c]): one test executable, its tests listed
# in ctest. A COST makes ctest start those tests first when it has no timings of its own (a fresh
# build, as in CI), so that the slowest do not begin last.
function(vqg_add_test name)
  cmake_parse_arguments(ARG "" "COST" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_FUNCTION_LIST_DIR}")
  target_compile_definitions(${name} PRIVATE
    VQG_SHARED_DATA_DIR="${VQG_SHARED_DATA_DIR}"
    VQG_FIXTURE_DIR="${VQG_FIXTURE_DIR}"
    VQG_BINARY_DIR="${PROJECT_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/tests")
  vqg_configure_executable(${name})
  list(LENGTH ARG_SOURCES files)
  if(files GREATER 1)  # one file gains nothing from a precompiled header of its own
    set(headers <gtest/gtest.h> <nlohmann/json.hpp>)
    if(vqgrasp::vqgrasp IN_LIST ARG_LIBS)
      list(APPEND headers <Eigen/Core> <opencv2/core.hpp>)
    elseif(vqgrasp::kinematics IN_LIST ARG_LIBS)
      list(APPEND headers <Eigen/Core>)
    endif()
    vqg_precompile_headers(${name} ${headers})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "VQG_DATA_DIR=${PROJECT_SOURCE_DIR}/data"
                                  COST ${ARG_COST})
endfunction()

foreach(area IN ITEMS support kinematics core io nn optim grasp models data detect train robot label
                    tools)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt")
    add_subdirectory(${area})
  endif()
endforeach()

# The installed package, used by a tiny consumer project through find_package(vqgrasp CONFIG),
# compiled for another processor than the library.
if(VQG_NATIVE)
  set(VQG_CONSUMER_MARCH x86-64)
else()
  set(VQG_CONSUMER_MARCH native)
endif()
add_test(NAME package.find_package_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DVQG_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DVQG_CONSUMER_MARCH=${VQG_CONSUMER_MARCH}
                 -DVQG_BINARY_DIR=${PROJECT_BINARY_DIR}
                 -DVQG_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package_test
                 -DVQG_WITH_PYTHON=${VQG_WITH_PYTHON}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/package/run_package_test.cmake)
# sanitize_skip: the consumer is built without the sanitizers' runtime, so it cannot link a
# sanitized library.
set_tests_properties(package.find_package_consumer PROPERTIES TIMEOUT 900 RUN_SERIAL TRUE
                     LABELS sanitize_skip)

# docs/architecture.md's dependency table, checked against every #include of the libraries.
add_test(NAME architecture.dependencies
         COMMAND ${CMAKE_COMMAND} -DVQG_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_dependencies.cmake)
