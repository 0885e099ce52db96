// numpy <-> cv::Mat: views where the layout allows, one copy where it does not.
#include "arrays.hpp"

#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace vqgrasp::python {
namespace {

std::string shape_text(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) text += (i ? ", " : "") + std::to_string(a.shape(i));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

std::string described(const py::array& a) {
  return "shape " + shape_text(a) + " and dtype " + py::str(a.dtype()).cast<std::string>();
}

// The array's element (row, column, channel) wherever its strides put it.
template <typename T>
const T& at(const py::array& a, py::ssize_t row, py::ssize_t col, py::ssize_t channel = 0) {
  const char* base = static_cast<const char*>(a.data());
  return *reinterpret_cast<const T*>(base + row * a.strides(0) + col * a.strides(1) +
                                     (a.ndim() == 3 ? channel * a.strides(2) : 0));
}

// Rows whose start the array's first stride gives, each of `packed` bytes: OpenCV's layout.
bool rows_packed(const py::array& a, py::ssize_t pixel_bytes) {
  return a.strides(1) == pixel_bytes && (a.ndim() == 2 || a.strides(2) == a.itemsize()) &&
         a.strides(0) >= a.shape(1) * pixel_bytes && a.strides(0) % a.itemsize() == 0;
}

// Throws ValueError naming `name` unless the array is `shaped` (as `expected` says) and has pixels.
void require_image(const py::array& image, const char* name, bool shaped, const char* expected) {
  if (!shaped)
    throw std::invalid_argument(std::string(name) + ": expected " + expected + ", got " +
                                described(image));
  if (image.shape(0) == 0 || image.shape(1) == 0)
    throw std::invalid_argument(std::string(name) + ": the image is empty (" + described(image) +
                                ")");
}

}  // namespace

cv::Mat colour_image(const py::array& image, const char* name, bool bgr) {
  require_image(
      image, name,
      image.ndim() == 3 && image.shape(2) == 3 && image.dtype().is(py::dtype::of<std::uint8_t>()),
      "a uint8 array of shape (H, W, 3)");
  const int rows = static_cast<int>(image.shape(0)), cols = static_cast<int>(image.shape(1));
  if (rows_packed(image, 3)) {
    const cv::Mat view(rows, cols, CV_8UC3, const_cast<void*>(image.data()),
                       static_cast<std::size_t>(image.strides(0)));
    if (bgr) return view;
    cv::Mat out;
    py::gil_scoped_release release;
    cv::cvtColor(view, out, cv::COLOR_RGB2BGR);
    return out;
  }
  cv::Mat out(rows, cols, CV_8UC3);
  py::gil_scoped_release release;
  for (int r = 0; r < rows; ++r) {
    auto* row = out.ptr<cv::Vec3b>(r);
    for (int c = 0; c < cols; ++c)
      for (int k = 0; k < 3; ++k) row[c][bgr ? k : 2 - k] = at<std::uint8_t>(image, r, c, k);
  }
  return out;
}

cv::Mat depth_image(const py::object& depth, const char* name) {
  if (depth.is_none()) return {};
  if (!py::isinstance<py::array>(depth))
    throw std::invalid_argument(std::string(name) +
                                ": expected a float32 numpy array of shape "
                                "(H, W), got " +
                                py::str(py::type::of(depth)).cast<std::string>());
  const auto image = py::reinterpret_borrow<py::array>(depth);
  const bool shaped = image.ndim() == 2 || (image.ndim() == 3 && image.shape(2) == 1);
  require_image(image, name, shaped && image.dtype().is(py::dtype::of<float>()),
                "a float32 array of shape (H, W)");
  const int rows = static_cast<int>(image.shape(0)), cols = static_cast<int>(image.shape(1));
  if (rows_packed(image, sizeof(float)))
    return cv::Mat(rows, cols, CV_32FC1, const_cast<void*>(image.data()),
                   static_cast<std::size_t>(image.strides(0)));
  cv::Mat out(rows, cols, CV_32FC1);
  py::gil_scoped_release release;
  for (int r = 0; r < rows; ++r) {
    auto* row = out.ptr<float>(r);
    for (int c = 0; c < cols; ++c) row[c] = at<float>(image, r, c);
  }
  return out;
}

py::array to_array(const cv::Mat& mat) {
  auto* owner = new cv::Mat(mat);  // shares the pixels; freed with the array
  const py::capsule keep(owner, [](void* p) { delete static_cast<cv::Mat*>(p); });
  const auto rows = static_cast<py::ssize_t>(mat.rows), cols = static_cast<py::ssize_t>(mat.cols);
  const auto step = static_cast<py::ssize_t>(mat.step[0]);
  if (mat.type() == CV_32FC1)
    return py::array(py::dtype::of<float>(), {rows, cols},
                     {step, static_cast<py::ssize_t>(sizeof(float))}, owner->ptr<float>(), keep);
  if (mat.type() == CV_8UC3)
    return py::array(py::dtype::of<std::uint8_t>(), {rows, cols, py::ssize_t{3}},
                     {step, py::ssize_t{3}, py::ssize_t{1}}, owner->ptr<std::uint8_t>(), keep);
  throw std::logic_error("to_array: unsupported matrix type " + std::to_string(mat.type()));
}

py::array rgb_array(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return to_array(rgb);
}

}  // namespace vqgrasp::python
