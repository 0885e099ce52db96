// Datasets as numpy (vqgrasp.Dataset and its samples: images, depth and rectangles), the built-in
// synthetic data, and vqgrasp.evaluate: evaluate_iou's per-image results for a model.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "arrays.hpp"
#include "bindings.hpp"
#include "model.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/split_spec.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/detect/evaluation.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::python {
namespace {
namespace fs = std::filesystem;

using Dataset = std::shared_ptr<data::GraspDataset>;

// Rectangles as an (N, 4, 2) float64 array of corners (x, y).
py::array rectangles_array(const std::vector<grasp::GraspRectangle>& rectangles) {
  py::array_t<double> out(
      {static_cast<py::ssize_t>(rectangles.size()), py::ssize_t{4}, py::ssize_t{2}});
  auto v = out.mutable_unchecked<3>();
  for (std::size_t i = 0; i < rectangles.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      v(static_cast<py::ssize_t>(i), k, 0) = rectangles[i].corner(k).x;
      v(static_cast<py::ssize_t>(i), k, 1) = rectangles[i].corner(k).y;
    }
  return out;
}

py::object parsed_json(const std::string& text) {
  return py::module_::import("json").attr("loads")(text);
}

std::vector<std::size_t> images_of(const data::GraspDataset& dataset, const std::string& split,
                                   const Model* model) {
  if (split != "held_out") return data::select_images(dataset, split);
  if (!model || model->detector->info().held_out.empty())
    throw ValueError("split 'held_out': the model lists no held-out images");
  return data::select_ids(dataset, model->detector->info().held_out);
}

}  // namespace

void bind_datasets(py::module_& m) {
  py::class_<data::Sample>(m, "Sample", R"(One image of a dataset: its files and rectangles.

``positives`` and ``negatives`` are (N, 4, 2) float64 arrays of corners (x = column, y = row);
``rgb()`` and ``depth()`` read the image (RGB uint8) and depth (float32 metres) on demand.)")
      .def_readonly("id", &data::Sample::id, "Cornell's digits ('0100'); Jacquard '<n>_<object>'.")
      .def_readonly("folder", &data::Sample::folder, "The dataset subfolder ('01'), or ''.")
      .def_readonly("name", &data::Sample::name, "The image's name: 'pcd0100', '0_<object>'.")
      .def_property_readonly(
          "positives", [](const data::Sample& s) { return rectangles_array(s.positives); },
          "The positive grasp rectangles, (N, 4, 2).")
      .def_property_readonly(
          "negatives", [](const data::Sample& s) { return rectangles_array(s.negatives); },
          "The negative grasp rectangles (Cornell), (N, 4, 2).")
      .def_readonly("dropped_nan_positive", &data::Sample::dropped_nan_positive,
                    "Positive rectangles dropped for NaN corners.")
      .def_property_readonly(
          "files",
          [](const data::Sample& s) {
            py::dict d;
            d["rgb"] = s.files.rgb;
            d["positive"] = s.files.positive;
            d["negative"] = s.files.negative;
            d["depth"] = s.files.depth;
            d["point_cloud"] = s.files.point_cloud;
            d["mask"] = s.files.mask;
            return d;
          },
          "The sample's files (empty paths for those it lacks).")
      .def(
          "rgb",
          [](const data::Sample& s) {
            cv::Mat image;
            {
              py::gil_scoped_release release;
              image = data::load_image(s);
            }
            return rgb_array(image);
          },
          "The image as an RGB uint8 (H, W, 3) array.")
      .def(
          "depth",
          [](const data::Sample& s) {
            cv::Mat depth;
            {
              py::gil_scoped_release release;
              depth = data::load_depth(s);
            }
            return to_array(depth);
          },
          "The depth in metres as a float32 (H, W) array (holes inpainted).")
      .def("__repr__", [](const data::Sample& s) {
        return "<vqgrasp.Sample " + s.name + " with " + std::to_string(s.positives.size()) +
               " positives>";
      });

  py::class_<data::GraspDataset, Dataset>(m, "Dataset", R"(A Cornell or Jacquard dataset folder.

``Dataset(folder, kind=None, jacquard_depth='perfect')``: the kind is detected from the folder's
layout unless given ('cornell' or 'jacquard'). CornellDataset and JacquardDataset name it. A
sequence of Sample objects; rectangle files are read when it is opened, images on demand.)")
      .def(py::init([](const fs::path& folder, const std::optional<std::string>& kind,
                       const std::string& jacquard_depth) {
             data::DatasetOptions options;
             if (kind) options.kind = data::parse_dataset_kind(*kind);
             if (jacquard_depth != "perfect" && jacquard_depth != "stereo")
               throw ValueError("jacquard_depth: expected perfect or stereo, got \"" +
                                jacquard_depth + "\"");
             options.jacquard_depth = jacquard_depth == "stereo" ? data::JacquardDepth::kStereo
                                                                 : data::JacquardDepth::kPerfect;
             py::gil_scoped_release release;
             return std::make_shared<data::GraspDataset>(folder, options);
           }),
           py::arg("folder"), py::arg("kind") = py::none(), py::arg("jacquard_depth") = "perfect")
      .def_property_readonly("root", &data::GraspDataset::root, "The dataset folder.")
      .def_property_readonly(
          "kind", [](const data::GraspDataset& d) { return data::to_string(d.kind()); },
          "'cornell' or 'jacquard'.")
      .def("__len__", &data::GraspDataset::size)
      .def(
          "__getitem__",
          [](const data::GraspDataset& d, py::ssize_t i) {
            const auto n = static_cast<py::ssize_t>(d.size());
            if (i < 0) i += n;
            if (i < 0 || i >= n) throw py::index_error("sample index out of range");
            return d[static_cast<std::size_t>(i)];
          },
          py::arg("index"))
      .def("__iter__", [](const data::GraspDataset& d) { return py::iter(py::cast(d.samples())); })
      .def_property_readonly(
          "incomplete",
          [](const data::GraspDataset& d) {
            py::list out;
            for (const data::IncompleteSample& s : d.incomplete())
              out.append(py::dict(py::arg("id") = s.id, py::arg("folder") = s.folder,
                                  py::arg("missing") = s.missing));
            return out;
          },
          "Ids that lack a required file: dicts of id, folder and what is missing.")
      .def(
          "split",
          [](const data::GraspDataset& d, const std::string& spec) {
            const data::Split split = data::make_split(d, spec);
            return py::make_tuple(split.train, split.test);
          },
          py::arg("spec"),
          "(train, test) sample positions of a split: 'all', 'image', 'object' or 'kfold:K:I'.")
      .def(
          "select",
          [](const data::GraspDataset& d, const std::string& split) {
            return data::select_images(d, split);
          },
          py::arg("split"), "The positions evaluate scores for a split (its test part; 'all').")
      .def("__repr__", [](const data::GraspDataset& d) {
        return "<vqgrasp.Dataset " + data::to_string(d.kind()) + " of " + std::to_string(d.size()) +
               " samples at " + d.root().string() + ">";
      });

  m.def(
      "default_dataset",
      [] {
        py::gil_scoped_release release;
        return data::default_dataset();
      },
      "The built-in synthetic Cornell-format dataset's folder (generated on first use into the "
      "cache folder).");
  m.def(
      "make_synthetic_dataset",
      [](const fs::path& folder, int count, std::uint64_t seed) {
        data::SyntheticOptions options;
        options.count = count;
        options.seed = seed;
        py::gil_scoped_release release;
        data::write_synthetic_dataset(folder, options);
      },
      py::arg("folder"), py::kw_only(), py::arg("count") = data::SyntheticOptions{}.count,
      py::arg("seed") = data::SyntheticOptions{}.seed,
      "Writes a synthetic dataset in Cornell's layout into a new folder (as "
      "make_synthetic_cornell does).");

  py::class_<detect::Evaluation>(m, "Evaluation", R"(A model scored on a dataset with the
rectangle metric (IoU > 0.25 within 30 degrees), image by image, as evaluate_iou scores it.)")
      .def_property_readonly(
          "accuracy", [](const detect::Evaluation& e) { return e.summary.accuracy; },
          "Successes over images.")
      .def_property_readonly(
          "ci95",
          [](const detect::Evaluation& e) {
            return py::make_tuple(e.summary.ci95.low, e.summary.ci95.high);
          },
          "The Wilson 95% interval of the accuracy.")
      .def_property_readonly(
          "images", [](const detect::Evaluation& e) { return e.summary.images; }, "Images scored.")
      .def_property_readonly(
          "successes", [](const detect::Evaluation& e) { return e.summary.successes; },
          "Images with a correct grasp.")
      .def_property_readonly(
          "per_image",
          [](const detect::Evaluation& e) {
            const py::dict whole = parsed_json(detect::to_json(e));
            return py::object(whole["per_image"]);
          },
          "evaluate_iou's per-image results: dicts of id, success, best_iou, angle_error_deg, "
          "missing, detected, quality_peak, opening_ratio.")
      .def(
          "as_dict", [](const detect::Evaluation& e) { return parsed_json(detect::to_json(e)); },
          "The whole result as evaluate_iou --json prints it.")
      .def("to_json", &detect::to_json, py::arg("indent") = -1,
           "evaluate_iou's JSON text (compact when indent < 0).")
      .def("to_csv", &detect::to_csv, "evaluate_iou's results.csv text.")
      .def("__str__", &detect::describe)
      .def("__repr__", [](const detect::Evaluation& e) {
        return "<vqgrasp.Evaluation " + detect::describe(e) + ">";
      });

  m.def(
      "evaluate",
      [](const Model& model, const data::GraspDataset& dataset, const std::string& split, int top_n,
         const std::string& iou, const std::string& protocol) {
        if (top_n < 1) throw ValueError("top_n: expected 1 or more, not " + std::to_string(top_n));
        if (iou != "exact" && iou != "rasterised")
          throw ValueError("iou: expected exact or rasterised, got \"" + iou + "\"");
        if (protocol != "vqgrasp" && protocol != "authors")
          throw ValueError("protocol: expected vqgrasp or authors, got \"" + protocol + "\"");
        grasp::MetricOptions options;
        options.top_n = top_n;
        options.iou_method =
            iou == "exact" ? grasp::IouMethod::kExact : grasp::IouMethod::kRasterised;
        detect::DetectorOptions detector_options = model.asked;
        detector_options.peaks.max_peaks = top_n;
        if (protocol == "authors") {
          options.iou_method = grasp::IouMethod::kRasterised;
          options.round_truths = true;
          detector_options.window = detect::WindowPlacement::kRoundedCorners;
        }
        const std::vector<std::size_t> images = images_of(dataset, split, &model);
        py::gil_scoped_release release;
        const bool as_loaded = detector_options.peaks.max_peaks == model.asked.peaks.max_peaks &&
                               detector_options.window == model.asked.window;
        const std::shared_ptr<const detect::GraspDetector> detector =
            as_loaded ? model.detector
                      : std::make_shared<const detect::GraspDetector>(model.path, detector_options);
        return detect::evaluate(dataset, images, detect::detector_predictor(*detector), options);
      },
      py::arg("model"), py::arg("dataset"), py::arg("split") = "all", py::kw_only(),
      py::arg("top_n") = 1, py::arg("iou") = "exact", py::arg("protocol") = "vqgrasp",
      R"(Scores ``model`` on the images of ``split`` of ``dataset`` as evaluate_iou does.

``split``: 'all', 'image', 'object', 'kfold:K:I' (their test part), or 'held_out' (the images
the model's training run held out). ``top_n``: an image succeeds when any of its first N grasps
is correct; ``iou``: 'exact' or 'rasterised'; ``protocol='authors'``: dougsm/ggcnn's and
skumra's (window about the rounded corners, rounded truths, rasterised IoU). Returns an
Evaluation with evaluate_iou's per-image results.)");
}

}  // namespace vqgrasp::python
