# Installs the built tree into a fresh prefix, then configures, builds and runs the consumer
# project in tests/package/consumer against it with find_package(vqgrasp CONFIG REQUIRED). The
# consumer is compiled with another -march than the library (VQG_CONSUMER_MARCH: x86-64 when the
# library is built for the native processor, native otherwise), and the package must add no
# -march of its own. In a build with the Python module (VQG_WITH_PYTHON), the installed module is
# imported from the prefix by the interpreter it was built for, from outside the source and build
# trees.
file(REMOVE_RECURSE "${VQG_WORK_DIR}")
set(prefix "${VQG_WORK_DIR}/prefix")

function(run_step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "step failed (${result}): ${ARGN}\n${out}\n${err}")
  endif()
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

run_step(${CMAKE_COMMAND} --install "${VQG_BINARY_DIR}" --prefix "${prefix}")
file(GLOB_RECURSE exported "${prefix}/*vqgraspTargets*.cmake" "${prefix}/*vqgrasp.pc")
foreach(file IN LISTS exported)
  file(READ "${file}" text)
  if(text MATCHES "-march")
    message(FATAL_ERROR "${file} exports a -march flag to the package's users")
  endif()
endforeach()
run_step(${CMAKE_COMMAND} -S "${VQG_SOURCE_DIR}/tests/package/consumer" -B "${VQG_WORK_DIR}/build"
         -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
         "-DCMAKE_CXX_FLAGS=-march=${VQG_CONSUMER_MARCH}" -DCMAKE_EXPORT_COMPILE_COMMANDS=ON)
run_step(${CMAKE_COMMAND} --build "${VQG_WORK_DIR}/build" -j 2)
file(READ "${VQG_WORK_DIR}/build/compile_commands.json" commands)
if(NOT commands MATCHES "-march=${VQG_CONSUMER_MARCH}")
  message(FATAL_ERROR "the consumer was not compiled with -march=${VQG_CONSUMER_MARCH}: ${commands}")
endif()
message(STATUS "consumer compiled with -march=${VQG_CONSUMER_MARCH}")
run_step("${VQG_WORK_DIR}/build/consumer")
message(STATUS "consumer printed:\n${step_output}")
if(NOT step_output MATCHES "consumer ok")
  message(FATAL_ERROR "the consumer did not report success: ${step_output}")
endif()
if(NOT EXISTS "${prefix}/lib/pkgconfig/vqgrasp.pc")
  message(FATAL_ERROR "no pkg-config file installed")
endif()
if(VQG_WITH_PYTHON)
  load_cache("${VQG_BINARY_DIR}" READ_WITH_PREFIX build_ Python3_EXECUTABLE VQG_PYTHON_INSTALL_DIR)
  set(site "${prefix}/${build_VQG_PYTHON_INSTALL_DIR}")
  if(NOT EXISTS "${site}/vqgrasp/__init__.py")
    message(FATAL_ERROR "the Python package was not installed into ${site}")
  endif()
  run_step(${CMAKE_COMMAND} -E chdir "${VQG_WORK_DIR}" ${CMAKE_COMMAND} -E env
           "PYTHONPATH=${site}" --unset=VQG_DATA_DIR "${build_Python3_EXECUTABLE}" -c
           "import os, vqgrasp\nassert vqgrasp.__file__.startswith(os.environ['PYTHONPATH']), vqgrasp.__file__\nprint('python ok', vqgrasp.__version__)")
  message(STATUS "installed Python module: ${step_output}")
  if(NOT step_output MATCHES "python ok")
    message(FATAL_ERROR "the installed Python module did not import: ${step_output}")
  endif()
endif()
