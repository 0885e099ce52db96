// numpy arrays in and out of the library: images in as cv::Mat views of the caller's memory where
// its layout allows (a copy otherwise), maps out as numpy arrays over the library's own memory
// (no copy: the array keeps the cv::Mat alive), and the shape and dtype checks with their
// messages.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <opencv2/core.hpp>
#include <string>

namespace vqgrasp::python {

namespace py = pybind11;

/// A colour image as the library takes it (CV_8UC3, B, G, R): `image` is uint8 H x W x 3 in R, G,
/// B order (B, G, R with `bgr`), any strides. A BGR array whose pixels are packed is viewed, not
/// copied; an RGB one (or one with other strides) is copied once, channels swapped, without the
/// GIL. ValueError naming `name`, the shape and the dtype when it is not such an array.
cv::Mat colour_image(const py::array& image, const char* name, bool bgr);

/// A depth image as the library takes it (CV_32FC1, metres): float32 H x W (or H x W x 1), any
/// strides; viewed when its columns are packed, else copied. None gives an empty matrix.
/// ValueError naming `name` otherwise.
cv::Mat depth_image(const py::object& depth, const char* name);

/// A 2-D CV_32FC1 (or H x W x 3 CV_8UC3) matrix as a numpy array sharing its memory.
py::array to_array(const cv::Mat& mat);

/// A CV_8UC3 B, G, R image as an H x W x 3 uint8 numpy array in R, G, B order (a copy).
py::array rgb_array(const cv::Mat& bgr);

}  // namespace vqgrasp::python
