# OpenCV's modules as the imported targets opencv_<module>, from OpenCV's own CMake package where
# it is installed, else from the modules' headers and libraries alone. Debian ships OpenCV's
# package files only in libopencv-dev, which pulls every module (VTK, Qt, GDAL, codecs: about 190
# packages more than the four modules vqgrasp uses); the setup script installs the modules' own
# -dev packages instead.
#
#   vqg_find_opencv(core imgproc imgcodecs photo)
#
# FATAL_ERROR naming the Debian package of a module that is missing. Call it again for more
# modules (the tests' dnn).
macro(vqg_find_opencv)
  set(vqg_modules ${ARGN})
  find_package(OpenCV QUIET COMPONENTS ${ARGN})
  if(NOT OpenCV_FOUND)
    find_path(VQG_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4)
    if(NOT VQG_OPENCV_INCLUDE_DIR)
      message(FATAL_ERROR "OpenCV not found: neither its CMake package (libopencv-dev) nor "
                          "opencv2/core.hpp (libopencv-core-dev)")
    endif()
    foreach(vqg_module IN ITEMS ${ARGN})
      find_library(VQG_OPENCV_${vqg_module}_LIBRARY opencv_${vqg_module})
      if(NOT VQG_OPENCV_${vqg_module}_LIBRARY)
        message(FATAL_ERROR "OpenCV's ${vqg_module} module not found: install "
                            "libopencv-${vqg_module}-dev (or libopencv-dev)")
      endif()
      if(NOT TARGET opencv_${vqg_module})
        add_library(opencv_${vqg_module} SHARED IMPORTED)
        set_target_properties(opencv_${vqg_module} PROPERTIES
          IMPORTED_LOCATION "${VQG_OPENCV_${vqg_module}_LIBRARY}"
          INTERFACE_INCLUDE_DIRECTORIES "${VQG_OPENCV_INCLUDE_DIR}")
        if(NOT vqg_module STREQUAL "core")
          set_property(TARGET opencv_${vqg_module} PROPERTY INTERFACE_LINK_LIBRARIES opencv_core)
        endif()
      endif()
    endforeach()
    list(JOIN vqg_modules ", " vqg_module_list)
    message(STATUS "OpenCV: the modules ${vqg_module_list} from ${VQG_OPENCV_INCLUDE_DIR} (no OpenCV "
                   "CMake package)")
  endif()
endmacro()
