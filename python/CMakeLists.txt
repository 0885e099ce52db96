# The Python module vqgrasp (VQG_WITH_PYTHON): the pybind11 extension vqgrasp._vqgrasp over the
# public headers, the package (vqgrasp/ with its .pyi stub), its examples, benchmark and pytest
# suite. Built for one interpreter, Python3_EXECUTABLE (Debian's /usr/bin/python3 by default,
# which Debian's pybind11 and numpy serve); in the build tree PYTHONPATH=<build>/python imports
# it; `cmake --install` puts it into that interpreter's site-packages under CMAKE_INSTALL_PREFIX.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter the module is built for")
endif()
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(VQG_PYTHON_PACKAGE_DIR "${CMAKE_CURRENT_BINARY_DIR}/vqgrasp")
pybind11_add_module(vqgrasp_python MODULE src/module.cpp src/arrays.cpp src/model.cpp
                    src/errors.cpp src/detection.cpp src/datasets.cpp src/training.cpp
                    src/robot.cpp)
target_link_libraries(vqgrasp_python PRIVATE vqgrasp::vqgrasp opencv_imgcodecs)
set_target_properties(vqgrasp_python PROPERTIES OUTPUT_NAME _vqgrasp
                      LIBRARY_OUTPUT_DIRECTORY "${VQG_PYTHON_PACKAGE_DIR}")
vqg_configure_executable(vqgrasp_python)

# The package's Python files beside the extension, so the build tree imports as installed.
set(VQG_PYTHON_FILES __init__.py __init__.pyi py.typed)
foreach(file IN LISTS VQG_PYTHON_FILES)
  configure_file(vqgrasp/${file} "${VQG_PYTHON_PACKAGE_DIR}/${file}" COPYONLY)
endforeach()

# site-packages of the interpreter, relative to its prefix (Debian: lib/python3.11/dist-packages
# under /usr/local), under CMAKE_INSTALL_PREFIX.
execute_process(
  COMMAND "${Python3_EXECUTABLE}" -c
          "import os, sysconfig; print(os.path.relpath(sysconfig.get_path('platlib'), sysconfig.get_path('data')))"
  OUTPUT_VARIABLE VQG_PYTHON_SITE OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
set(VQG_PYTHON_INSTALL_DIR "${VQG_PYTHON_SITE}" CACHE STRING
    "Where the package is installed, relative to CMAKE_INSTALL_PREFIX")
install(TARGETS vqgrasp_python LIBRARY DESTINATION "${VQG_PYTHON_INSTALL_DIR}/vqgrasp" COMPONENT python)
list(TRANSFORM VQG_PYTHON_FILES PREPEND vqgrasp/)
install(FILES ${VQG_PYTHON_FILES} DESTINATION "${VQG_PYTHON_INSTALL_DIR}/vqgrasp" COMPONENT python)

# The C++ side of docs/python.md's benchmark: GraspDetector::detect on one image, timed.
add_executable(bench_detect_cpp benchmarks/bench_detect_cpp.cpp)
target_link_libraries(bench_detect_cpp PRIVATE vqgrasp::vqgrasp opencv_imgcodecs)
set_target_properties(bench_detect_cpp PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      "${CMAKE_CURRENT_BINARY_DIR}")
vqg_configure_executable(bench_detect_cpp)

if(VQG_BUILD_TESTS)
  # The pytest suite, one ctest test per file (python.test_detect, ...), after python.fixtures
  # has made the inputs they share with the tools (tests/fixtures.py); the tools' results are
  # what the tests compare with, so the tools are built first.
  add_custom_target(vqgrasp_python_test_deps ALL)
  add_dependencies(vqgrasp_python_test_deps vqgrasp_python predict_grasp evaluate_iou plan_grasp
                   train_rggcnn2 make_synthetic_cornell calibrate_mapping baxter_kinematics
                   import_checkpoint export_onnx)
  set(VQG_PYTHON_TEST_ENVIRONMENT
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
      "VQG_DATA_DIR=${PROJECT_SOURCE_DIR}/data"
      "VQG_BINARY_DIR=${PROJECT_BINARY_DIR}"
      "VQG_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      "VQG_SHARED_DATA_DIR=${VQG_SHARED_DATA_DIR}"
      "VQG_PYTHON_FIXTURES=${CMAKE_CURRENT_BINARY_DIR}/test_fixtures"
      "VQG_THREADS=1"
      "PYTHONDONTWRITEBYTECODE=1")
  add_test(NAME python.fixtures
           COMMAND ${CMAKE_COMMAND} -E env ${VQG_PYTHON_TEST_ENVIRONMENT}
                   "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/tests/fixtures.py"
                   "${CMAKE_CURRENT_BINARY_DIR}/test_fixtures")
  set_tests_properties(python.fixtures PROPERTIES FIXTURES_SETUP vqgrasp_python TIMEOUT 300)
  file(GLOB VQG_PYTHON_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py")
  foreach(file IN LISTS VQG_PYTHON_TESTS)
    get_filename_component(name "${file}" NAME_WE)
    add_test(NAME python.${name}
             COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${file}"
             WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/tests")
    set_tests_properties(python.${name} PROPERTIES FIXTURES_REQUIRED vqgrasp_python TIMEOUT 300
                         ENVIRONMENT "${VQG_PYTHON_TEST_ENVIRONMENT}")
  endforeach()
endif()
