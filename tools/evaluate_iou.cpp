// evaluate_iou: scores grasp predictions on a Cornell folder with the rectangle metric (IoU > 0.25
// within 30 degrees), from a folder of prediction files or a checkpoint, and reports accuracy
// with a Wilson 95% interval; --out writes per-image CSV/JSON and overlay PNGs (and, for a
// checkpoint, its grasps as prediction files that --predictions can score again);
// --write-calibrated copies the checkpoint with the width calibration these images call for.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <optional>

#include "dataset_cli.hpp"
#include "detection_cli.hpp"
#include "tool_app.hpp"
#include "vqgrasp/core/conv_engine.hpp"
#include "vqgrasp/data/dataset.hpp"
#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/data/split_spec.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/detect/detector.hpp"
#include "vqgrasp/detect/evaluation.hpp"
#include "vqgrasp/detect/prediction_files.hpp"
#include "vqgrasp/detect/width_calibration.hpp"
#include "vqgrasp/grasp/overlay.hpp"
#include "vqgrasp/io/png_file.hpp"
#include "vqgrasp/support/atomic_file.hpp"
#include "vqgrasp/support/error.hpp"

namespace fs = std::filesystem;
using namespace vqgrasp;

namespace {
// The images a --split names ("all" when empty); a malformed spelling is the caller's error.
std::vector<std::size_t> select(const data::GraspDataset& dataset, const std::string& split) {
  try {
    return data::select_images(dataset, split.empty() ? "all" : split);
  } catch (const ValueError& e) {
    throw UsageError(e.what());
  }
}

// A copy of the detector's checkpoint whose width calibration, times the one used, brings the
// median opening ratio of `evaluation` to 1.
void write_calibrated(const fs::path& checkpoint, const detect::GraspDetector& detector,
                      const detect::Evaluation& evaluation, const std::string& out) {
  const std::optional<double> calibration =
      detect::width_calibration(evaluation, detector.options().width_calibration);
  if (!calibration)
    throw Error("--write-calibrated: no image has a detection to measure the opening on");
  detect::write_width_calibration(checkpoint, *calibration, out);
  std::cerr << "evaluate_iou: width calibration " << *calibration << " (the median opening ratio "
            << evaluation.opening_ratios.median << " over " << evaluation.opening_ratios.images
            << " images) -> " << out << "\n";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Score grasp predictions on a Cornell or Jacquard folder with the rectangle metric",
               "evaluate_iou"};
  std::string data_dir, checkpoint, predictions_dir, split, out_dir, iou_name = "exact",
                                                                     protocol = "vqgrasp";
  int top_n = 1, overlays = 10;
  bool json = false;
  app.add_option("--data", data_dir,
                 "Cornell folder (pcdNNNNr.png, pcdNNNNcpos.txt, ...) or Jacquard folder (one "
                 "folder an object); default: the built-in synthetic dataset");
  tools::DatasetArgs dataset_args;
  tools::add_dataset_options(app, dataset_args);
  auto* source = app.add_option_group("source", "what to score (one of them)");
  source->add_option("--checkpoint", checkpoint,
                     "a grasp model checkpoint (.safetensors), or a train_rggcnn2 run folder "
                     "(its best.safetensors)");
  source->add_option("--predictions", predictions_dir,
                     "folder of pcdNNNNgrasps.txt files (best grasp first), flat or mirroring "
                     "--data");
  source->require_option(1);
  app.add_option("--split", split,
                 "all | image | object | kfold:K:I[:S] (default: a checkpoint's held-out images, "
                 "else all)");
  app.add_option("--top-n", top_n, "an image succeeds when any of its first N grasps is correct")
      ->check(tools::at_least(1));
  auto* iou =
      app.add_option("--iou", iou_name, "exact (polygon clipping) or rasterised (GGCNN's pixels)")
          ->check(CLI::IsMember({"exact", "rasterised"}));
  app.add_option("--protocol", protocol,
                 "vqgrasp, or authors: as dougsm/ggcnn's and skumra's evaluation (the window "
                 "about the mean of the corners rounded to pixels, truncated; the true corners "
                 "rounded; rasterised IoU)")
      ->check(CLI::IsMember({"vqgrasp", "authors"}))
      ->excludes(iou);
  app.add_option("--out", out_dir, "write results.csv, results.json and overlays/ here");
  app.add_option("--overlays", overlays, "overlay PNGs of the first N images with --out")
      ->check(tools::at_least(0));
  detect::DetectorOptions detector_options;
  app.add_option("--crop", detector_options.crop_size,
                 "window side about the grasps (default: the checkpoint's, else 300)")
      ->check(CLI::Range(32, 4096));
  app.add_option("--size", detector_options.input_size,
                 "network input side (default: the checkpoint's, else the crop side)")
      ->check(CLI::Range(32, 4096));
  app.add_option(
         "--width-calibration", detector_options.width_calibration,
         "factor on the width scale (default 0: the checkpoint's, found on the labelled and "
         "validation images in training; 1: none)")
      ->check(CLI::Range(0.0, 100.0));
  std::string calibrated_out;
  app.add_option("--write-calibrated", calibrated_out,
                 "write a copy of --checkpoint whose width calibration makes the median opening "
                 "ratio on these images 1 (calibrate a released network on labelled images)");
  std::string precision;
  tools::add_precision_option(app, precision);
  app.add_flag("--json", json, "print one JSON object on stdout");
  return tools::run_tool(app, argc, argv, [&] {
    if (!precision.empty()) set_conv_precision(parse_conv_precision(precision));
    const data::GraspDataset dataset = tools::open_dataset(
        data_dir.empty() ? data::default_dataset() : fs::path(data_dir), dataset_args);
    grasp::MetricOptions options;
    options.top_n = top_n;
    options.iou_method =
        iou_name == "exact" ? grasp::IouMethod::kExact : grasp::IouMethod::kRasterised;
    if (protocol == "authors") {
      options.iou_method = grasp::IouMethod::kRasterised;
      options.round_truths = true;
      detector_options.window = detect::WindowPlacement::kRoundedCorners;
    }

    if (!calibrated_out.empty() && checkpoint.empty())
      throw UsageError("--write-calibrated needs --checkpoint");
    std::vector<std::size_t> images;
    detect::Predictor predict;
    std::optional<detect::GraspDetector> detector;
    if (!checkpoint.empty()) {
      detector_options.peaks.max_peaks = top_n;
      const fs::path file = tools::checkpoint_file(checkpoint);
      try {
        detector.emplace(file, detector_options);
      } catch (const detect::TrainingMismatch& e) {
        throw UsageError(e.what());
      }
      const detect::DetectorOptions& used = detector->options();
      std::cerr << "evaluate_iou: " << detector->info().model << " from " << file.string() << ": "
                << data::to_string(detector->input()) << " input, "
                << (dataset.kind() == data::DatasetKind::kJacquard
                        ? std::string("the whole image")
                        : std::to_string(used.crop_size) + "-pixel window")
                << " resized to " << used.input_size << ", width scale "
                << used.post_process.width_scale << " x calibration " << used.width_calibration
                << "\n";
      const std::vector<std::string>& held_out = detector->info().held_out;
      const bool other_dataset = !held_out.empty() && !data::holds_any_id(dataset, held_out);
      if (split.empty() && held_out.empty())
        std::cerr << "evaluate_iou: the checkpoint lists no held-out images; scoring all\n";
      else if (split.empty() && other_dataset)
        std::cerr << "evaluate_iou: none of the checkpoint's " << held_out.size()
                  << " held-out images is in " << dataset.root().string()
                  << " (it was trained on another dataset); scoring all\n";
      images = split.empty() && !held_out.empty() && !other_dataset
                   ? data::select_ids(dataset, held_out)
                   : select(dataset, split);
      predict = detect::detector_predictor(*detector);
    } else {
      images = select(dataset, split);
      const detect::PredictionFolder folder(predictions_dir);
      // Refused before --out is made, so a refused run leaves nothing behind.
      const bool any_file = std::any_of(images.begin(), images.end(), [&](std::size_t i) {
        return !folder.find(dataset[i].id, dataset[i].folder).empty();
      });
      if (!images.empty() && !any_file)
        throw FileError(predictions_dir,
                        "no prediction file for any of the " + std::to_string(images.size()) +
                            " images (pcdNNNNgrasps.txt, flat or mirroring --data)");
      predict = detect::file_predictor(folder);
    }

    detect::ImageCallback on_image;
    std::optional<tools::NewOutputFolder> guard;
    if (!out_dir.empty()) {
      guard.emplace(out_dir);
      fs::create_directories(fs::path(out_dir) / "overlays");
      if (detector) fs::create_directories(fs::path(out_dir) / "predictions");
      on_image = [&](const data::Sample& s, const detect::ImagePrediction* p,
                     const detect::ImageResult& r, std::size_t position) {
        if (detector && p)
          data::write_rectangle_file(
              fs::path(out_dir) / "predictions" / detect::prediction_file_name(s.id), p->grasps);
        if (static_cast<int>(position) >= overlays) return;
        const cv::Mat panel = grasp::overlay_panel(
            data::load_image(s), s.positives, p ? p->grasps : std::vector<grasp::GraspRectangle>{},
            p ? p->maps : grasp::DetectionMaps{});
        const fs::path png = fs::path(out_dir) / "overlays" / (r.id + ".png");
        io::write_png(png, panel);
      };
    }

    const detect::Evaluation evaluation =
        detect::evaluate(dataset, images, predict, options, on_image);
    if (!out_dir.empty()) {
      write_text_atomically(fs::path(out_dir) / "results.csv", detect::to_csv(evaluation));
      write_text_atomically(fs::path(out_dir) / "results.json",
                            detect::to_json(evaluation, 2) + "\n");
    }
    if (!calibrated_out.empty())
      write_calibrated(tools::checkpoint_file(checkpoint), *detector, evaluation, calibrated_out);
    if (json)
      std::cout << detect::to_json(evaluation) << "\n";
    else
      std::cout << detect::describe(evaluation) << "\n";
    return 0;
  });
}
