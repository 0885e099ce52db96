// vqgrasp.load and the model it returns (predict, detect), the grasps it finds (Grasp, Detection:
// objects with as_dict() and a numpy structured array), image files, overlays, and checkpoint
// import and export: each a call of the library with the GIL released.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <opencv2/imgcodecs.hpp>

#include "arrays.hpp"
#include "bindings.hpp"
#include "model.hpp"
#include "vqgrasp/data/depth.hpp"
#include "vqgrasp/data/inputs.hpp"
#include "vqgrasp/detect/checkpoint_conversion.hpp"
#include "vqgrasp/detect/detection_window.hpp"
#include "vqgrasp/grasp/grasp_report.hpp"
#include "vqgrasp/grasp/overlay.hpp"
#include "vqgrasp/io/png_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::python {
namespace {
namespace fs = std::filesystem;

using Window = std::optional<std::vector<double>>;

detect::Detection run_detection(const Model& model, const py::array& rgb, const py::object& depth,
                                const Window& roi, const Window& center, bool bgr) {
  const cv::Mat image = colour_image(rgb, "rgb", bgr);
  const cv::Mat d = depth_image(depth, "depth");
  const detect::DetectionWindow window = window_of(roi, center);
  py::gil_scoped_release release;
  return detect::detect_in_window(*model.detector, image, d, window);
}

py::dict maps_of(const grasp::DetectionMaps& maps) {
  py::dict out;
  out["quality"] = to_array(maps.quality);
  out["angle"] = to_array(maps.angle);
  out["width"] = to_array(maps.width);
  return out;
}

py::object parsed_json(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

py::array corners_of(const grasp::DetectedGrasp& g) {
  py::array_t<double> corners({4, 2});
  auto c = corners.mutable_unchecked<2>();
  const grasp::GraspRectangle r = g.grasp.as_rectangle();
  for (int i = 0; i < 4; ++i) c(i, 0) = r.corner(i).x, c(i, 1) = r.corner(i).y;
  return corners;
}

// The grasps as one numpy structured array, a row per grasp.
py::array grasp_array(const std::vector<grasp::DetectedGrasp>& grasps) {
  const py::module_ np = py::module_::import("numpy");
  py::list fields;
  for (const char* name : {"center_x", "center_y", "angle", "opening", "jaw", "quality"})
    fields.append(py::make_tuple(name, "f8"));
  fields.append(py::make_tuple("corners", "f8", py::make_tuple(4, 2)));
  const py::object dtype = np.attr("dtype")(fields);
  py::array out = np.attr("zeros")(grasps.size(), dtype);
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    const grasp::DetectedGrasp& g = grasps[i];
    out[py::int_(i)] = py::make_tuple(g.grasp.centre.x, g.grasp.centre.y, g.grasp.angle,
                                      g.grasp.opening, g.grasp.jaw, g.quality, corners_of(g));
  }
  return out;
}

struct PyDetection {
  detect::Detection detection;
};

}  // namespace

void bind_detection(py::module_& m) {
  py::class_<grasp::DetectedGrasp>(m, "Grasp", R"(A detected grasp in image coordinates.

Attributes follow the library (and predict_grasp's JSON): ``center`` (x = column, y = row),
``angle`` (radians, counter-clockwise on screen, in [-pi/2, pi/2)), ``opening`` (the gripper
opening in pixels: GGCNN's *length*, the width map's value), ``jaw`` (the finger size: GGCNN's
*width*) and ``quality`` (the Q map at the centre).)")
      .def_property_readonly(
          "center",
          [](const grasp::DetectedGrasp& g) {
            return py::make_tuple(g.grasp.centre.x, g.grasp.centre.y);
          },
          "(x, y): the grasp centre in image pixels.")
      .def_property_readonly(
          "angle", [](const grasp::DetectedGrasp& g) { return g.grasp.angle; },
          "The closing direction's angle in radians, counter-clockwise on screen.")
      .def_property_readonly(
          "opening", [](const grasp::DetectedGrasp& g) { return g.grasp.opening; },
          "The gripper opening in pixels (GGCNN's length).")
      .def_property_readonly(
          "jaw", [](const grasp::DetectedGrasp& g) { return g.grasp.jaw; },
          "The jaw (finger) size in pixels (GGCNN's width).")
      .def_property_readonly(
          "length", [](const grasp::DetectedGrasp& g) { return g.grasp.opening; },
          "GGCNN's name for the opening.")
      .def_property_readonly(
          "width", [](const grasp::DetectedGrasp& g) { return g.grasp.jaw; },
          "GGCNN's name for the jaw size.")
      .def_readonly("quality", &grasp::DetectedGrasp::quality, "The Q value at the centre.")
      .def_property_readonly("corners", &corners_of,
                             "The rectangle's corners as a (4, 2) array of (x, y), GGCNN's order.")
      .def(
          "as_dict",
          [](const grasp::DetectedGrasp& g) {
            const py::list one = parsed_json(grasp::grasps_json({g}));
            return py::object(one[0]);
          },
          "The grasp as predict_grasp --json writes it: center, angle, angle_deg, opening, jaw, "
          "quality, corners.")
      .def("__repr__", [](const grasp::DetectedGrasp& g) {
        std::string text = grasp::grasps_text({g});
        if (!text.empty() && text.back() == '\n') text.pop_back();
        return "<vqgrasp.Grasp " + text.substr(text.find(": ") + 2) + ">";
      });

  py::class_<PyDetection>(m, "Detection", R"(The grasps a model found in one image, best first.

A sequence of Grasp objects (``len``, indexing, iteration) with the post-processed maps they were
read from (``quality``, ``angle``, ``width``: float32 arrays of the network's input size) and
``image_to_maps``, the 2 x 3 affine map from image pixels to map pixels.)")
      .def("__len__", [](const PyDetection& d) { return d.detection.grasps.size(); })
      .def(
          "__getitem__",
          [](const PyDetection& d, py::ssize_t i) {
            const auto n = static_cast<py::ssize_t>(d.detection.grasps.size());
            if (i < 0) i += n;
            if (i < 0 || i >= n) throw py::index_error("grasp index out of range");
            return d.detection.grasps[static_cast<std::size_t>(i)];
          },
          py::arg("index"))
      .def("__iter__", [](const PyDetection& d) { return py::iter(py::cast(d.detection.grasps)); })
      .def_property_readonly(
          "grasps", [](const PyDetection& d) { return d.detection.grasps; },
          "The grasps as a list, best first.")
      .def_property_readonly(
          "best",
          [](const PyDetection& d) -> py::object {
            if (d.detection.grasps.empty()) return py::none();
            return py::cast(d.detection.grasps.front());
          },
          "The best grasp, or None when no peak of Q exceeds the threshold.")
      .def_property_readonly(
          "quality", [](const PyDetection& d) { return to_array(d.detection.maps.quality); },
          "The post-processed Q map (float32, no copy).")
      .def_property_readonly(
          "angle", [](const PyDetection& d) { return to_array(d.detection.maps.angle); },
          "The post-processed angle map in radians (float32, no copy).")
      .def_property_readonly(
          "width", [](const PyDetection& d) { return to_array(d.detection.maps.width); },
          "The post-processed width (opening) map in pixels (float32, no copy).")
      .def_property_readonly(
          "image_to_maps",
          [](const PyDetection& d) {
            py::array_t<double> a({2, 3});
            auto v = a.mutable_unchecked<2>();
            for (int r = 0; r < 2; ++r)
              for (int c = 0; c < 3; ++c) v(r, c) = d.detection.image_to_maps(r, c);
            return a;
          },
          "The 2 x 3 affine map from image pixels to map pixels (the crop).")
      .def(
          "to_array", [](const PyDetection& d) { return grasp_array(d.detection.grasps); },
          "The grasps as a numpy structured array with fields center_x, center_y, angle, "
          "opening, jaw, quality and corners (4 x 2).")
      .def(
          "as_dicts",
          [](const PyDetection& d) { return parsed_json(grasp::grasps_json(d.detection.grasps)); },
          "The grasps as predict_grasp --json lists them.")
      .def(
          "overlay",
          [](const PyDetection& d, const py::array& rgb, bool bgr) {
            const cv::Mat image = colour_image(rgb, "rgb", bgr);
            cv::Mat panel;
            {
              py::gil_scoped_release release;
              panel = grasp::overlay_panel(image, {}, grasp::rectangles_of(d.detection.grasps),
                                           d.detection.maps);
            }
            return rgb_array(panel);
          },
          py::arg("rgb"), py::kw_only(), py::arg("bgr") = false,
          "The image with the grasps drawn (best thickest) and the Q, angle and width maps "
          "beside it, as predict_grasp --overlay draws it: an RGB uint8 array.")
      .def("__repr__", [](const PyDetection& d) {
        return "<vqgrasp.Detection of " + std::to_string(d.detection.grasps.size()) + " grasps>";
      });

  py::class_<Model>(m, "Model", R"(A grasp network with the preprocessing it was trained with.

Made by vqgrasp.load(). Images are numpy arrays: ``rgb`` uint8 (H, W, 3) in R, G, B order (B,
G, R with ``bgr=True``, as cv2.imread gives), ``depth`` float32 (H, W) in metres (needed by
depth and RGB-D models). Any strides and C or Fortran order are taken. The window the network
sees is the crop about the image centre, or ``roi=(x, y, w, h)`` (the square about it) or
``center=(x, y)``. A model can be used from several threads at once: the GIL is released
while it computes.)")
      .def_property_readonly(
          "name", [](const Model& model) { return model.detector->info().model; },
          "The model's factory name: ggcnn, ggcnn2, grconvnet3, rggcnn or rggcnn2.")
      .def_property_readonly(
          "path", [](const Model& model) { return model.path; }, "The checkpoint file.")
      .def_property_readonly(
          "input", [](const Model& model) { return data::to_string(model.detector->input()); },
          "The input it takes: 'rgb', 'depth' or 'rgbd'.")
      .def_property_readonly(
          "crop_size", [](const Model& model) { return model.detector->options().crop_size; },
          "The side of the square window taken from an image.")
      .def_property_readonly(
          "input_size", [](const Model& model) { return model.detector->options().input_size; },
          "The network input side the window is resized to (the maps' side).")
      .def_property_readonly(
          "width_scale",
          [](const Model& model) { return model.detector->options().post_process.width_scale; },
          "The width map's scale in pixels.")
      .def_property_readonly(
          "width_calibration",
          [](const Model& model) { return model.detector->options().width_calibration; },
          "The factor detection multiplies the width scale by.")
      .def_property_readonly(
          "held_out", [](const Model& model) { return model.detector->info().held_out; },
          "The ids of the images its training run held out (empty for others).")
      .def_property_readonly(
          "metadata",
          [](const Model& model) {
            const models::CheckpointInfo& info = model.detector->info();
            py::dict d;
            d["model"] = info.model;
            d["options"] = parsed_json(info.options);
            d["phase"] = info.phase;
            d["epoch"] = info.epoch;
            d["labelled_ratio"] = info.labelled_ratio;
            d["split"] = parsed_json(info.split);
            d["held_out"] = info.held_out;
            d["library_version"] = info.library_version;
            for (const auto& [key, value] : info.extra) d[py::str(key)] = value;
            return d;
          },
          "The checkpoint's metadata as a dict (JSON values parsed, other entries as text).")
      .def(
          "predict",
          [](const Model& model, const py::array& rgb, const py::object& depth, const Window& roi,
             const Window& center,
             bool bgr) { return maps_of(run_detection(model, rgb, depth, roi, center, bgr).maps); },
          py::arg("rgb"), py::arg("depth") = py::none(), py::kw_only(), py::arg("roi") = py::none(),
          py::arg("center") = py::none(), py::arg("bgr") = false,
          R"(The post-processed Q, angle and width maps of the window.

Returns a dict of float32 arrays ``quality``, ``angle`` (radians) and ``width`` (opening in
pixels), each input_size x input_size, sharing the library's memory (no copy).)")
      .def(
          "detect",
          [](const Model& model, const py::array& rgb, const py::object& depth, int top_k,
             const Window& roi, const Window& center, bool bgr) {
            if (top_k < 0)
              throw ValueError("top_k: expected 0 (all) or more, not " + std::to_string(top_k));
            PyDetection out{run_detection(model, rgb, depth, roi, center, bgr)};
            const grasp::PeakOptions& used = model.detector->options().peaks;
            if (top_k != used.max_peaks) {
              grasp::PeakOptions peaks = used;
              peaks.max_peaks = top_k;
              py::gil_scoped_release release;
              out.detection.grasps =
                  grasp::detect_grasps(out.detection.maps, peaks, out.detection.image_to_maps);
            }
            return out;
          },
          py::arg("rgb"), py::arg("depth") = py::none(), py::arg("top_k") = 1, py::kw_only(),
          py::arg("roi") = py::none(), py::arg("center") = py::none(), py::arg("bgr") = false,
          R"(The best ``top_k`` grasps (0: every peak) in image coordinates, as a Detection.

The same grasps predict_grasp --grasps top_k finds in the same image and window.)")
      .def("__repr__", [](const Model& model) {
        return "<vqgrasp.Model " + model.detector->info().model + " (" +
               data::to_string(model.detector->input()) + ", " +
               std::to_string(model.detector->options().crop_size) + " -> " +
               std::to_string(model.detector->options().input_size) + ") from " +
               model.path.string() + ">";
      });

  m.def(
      "load",
      [](const fs::path& path, int crop_size, int input_size, double width_calibration) {
        detect::DetectorOptions options;
        options.crop_size = crop_size;
        options.input_size = input_size;
        options.width_calibration = width_calibration;
        return load_model(path, options);
      },
      py::arg("path"), py::kw_only(), py::arg("crop_size") = 0, py::arg("input_size") = 0,
      py::arg("width_calibration") = 0.0,
      R"(Loads a grasp model checkpoint (.safetensors: trained, or imported by import_checkpoint).

The preprocessing it was trained with (input kind, crop and input size, width scale and
calibration) comes from the file; ``crop_size``, ``input_size`` and ``width_calibration`` (0:
the checkpoint's) override it where the checkpoint has none, and a size that differs from the
trained one raises ValueError. OSError naming the file when it cannot be read.)");

  m.def(
      "read_image",
      [](const fs::path& path) {
        cv::Mat image;
        {
          py::gil_scoped_release release;
          image = cv::imread(path.string(), cv::IMREAD_COLOR);
        }
        if (image.empty()) throw FileError(path.string(), "not a readable image");
        return rgb_array(image);
      },
      py::arg("path"),
      "A colour image file as an RGB uint8 (H, W, 3) array (OSError if unreadable).");
  m.def(
      "read_depth",
      [](const fs::path& path) {
        cv::Mat depth;
        {
          py::gil_scoped_release release;
          depth = data::read_depth_tiff(path);
        }
        return to_array(depth);
      },
      py::arg("path"), "A float32 depth TIFF (metres) as an (H, W) float32 array.");
  m.def(
      "write_png",
      [](const fs::path& path, const py::array& image, bool bgr) {
        const cv::Mat mat = colour_image(image, "image", bgr);
        py::gil_scoped_release release;
        io::write_png(path, mat);
      },
      py::arg("path"), py::arg("image"), py::kw_only(), py::arg("bgr") = false,
      "Writes an RGB uint8 (H, W, 3) image as a PNG, atomically (OSError if it cannot).");

  m.def(
      "import_checkpoint",
      [](const fs::path& torch_file, const fs::path& output, const std::string& model,
         std::array<std::int64_t, 2> dilations) {
        {
          py::gil_scoped_release release;
          detect::import_checkpoint(torch_file, output, {model, dilations});
        }
        return load_model(output, {});
      },
      py::arg("torch_file"), py::arg("output"), py::kw_only(), py::arg("model") = "ggcnn2",
      py::arg("dilations") = std::array<std::int64_t, 2>{2, 4},
      R"(Imports a PyTorch checkpoint as import_checkpoint does and loads the result.

``model`` is 'ggcnn', 'ggcnn2' (dougsm/ggcnn's state dicts) or 'grconvnet3' (skumra's pickled
module); read without PyTorch and without running the file's code. Writes ``output`` with the
preprocessing the authors trained with and returns it as a Model.)");
  m.def(
      "export_onnx",
      [](const fs::path& checkpoint, const fs::path& output, int size) {
        detect::OnnxExport exported;
        {
          py::gil_scoped_release release;
          exported = detect::export_onnx_file(checkpoint, output, size);
        }
        py::dict d;
        d["model"] = exported.model;
        d["input_shape"] = py::tuple(py::cast(exported.input_shape));
        return d;
      },
      py::arg("checkpoint"), py::arg("output"), py::kw_only(), py::arg("size") = 0,
      R"(Writes a checkpoint's model as an ONNX file for ``size`` x ``size`` inputs (0: its input
size), as export_onnx does. Returns {'model': name, 'input_shape': (1, C, size, size)}.)");
}

}  // namespace vqgrasp::python
