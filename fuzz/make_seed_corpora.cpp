// Writes the seed corpora of the fuzz targets on vqgrasp::vqgrasp's parsers with the library's
// own writers: make_seed_corpora DIR fills DIR/<target>/ (make_kinematics_seed_corpora does the
// kinematics targets). Cornell's PCD point clouds have no writer in the library, which only reads
// them; their seeds are written here in the format read_point_cloud_depth documents.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "vqgrasp/core/tensor.hpp"
#include "vqgrasp/data/rectangle_file.hpp"
#include "vqgrasp/detect/prediction_files.hpp"
#include "vqgrasp/io/safetensors.hpp"
#include "vqgrasp/models/checkpoint.hpp"
#include "vqgrasp/models/factory.hpp"
#include "vqgrasp/models/registry.hpp"
#include "vqgrasp/optim/factory.hpp"
#include "vqgrasp/train/options_json.hpp"

namespace fs = std::filesystem;
using namespace vqgrasp;

namespace {
fs::path folder(const fs::path& root, const std::string& target) {
  fs::create_directories(root / target);
  return root / target;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

void safetensors_seeds(const fs::path& dir) {
  Tensor a = Tensor::zeros({2, 3});
  for (std::int64_t i = 0; i < a.numel(); ++i) a.data()[i] = 0.5f * static_cast<float>(i);
  io::save_safetensors(dir / "two.safetensors", {{"a", a}, {"b", Tensor::zeros({4})}},
                       {{"note", "seed"}});
  io::save_safetensors(dir / "empty.safetensors", {});
  const auto model = models::make_model("ggcnn", R"({"filters":[2,2,2,2,2,2]})");
  auto adam = optim::make_optimizer("adam", model->named_parameters());
  models::CheckpointInfo info;
  info.phase = "grasp";
  info.epoch = 3;
  info.held_out = {"0100", "0101"};
  models::save_checkpoint(dir / "checkpoint.safetensors", *model, info, adam.get());
}

std::vector<grasp::GraspRectangle> rectangles() {
  return {grasp::GraspRectangle({cv::Point2d(253, 320.7), cv::Point2d(309, 324),
                                 cv::Point2d(307, 350), cv::Point2d(251, 346.5)}),
          grasp::GraspRectangle({cv::Point2d(10, 20), cv::Point2d(40, 20), cv::Point2d(40, 35),
                                 cv::Point2d(10, 35)})};
}

void point_cloud_seeds(const fs::path& dir) {
  std::string text =
      "# .PCD v.7 - Point Cloud Data file format\nVERSION .7\nFIELDS x y z rgb index\n"
      "SIZE 4 4 4 4 4\nTYPE F F F F U\nCOUNT 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\n"
      "DATA ascii\n";
  text += "-10.5 20.25 600 4.2108e+06 0\n12 -3 610.5 4.2108e+06 65\n0.5 0.5 590 4.2e+06 3071\n";
  write_text(dir / "pcd0100.txt", text);
}

// fuzz_options: a first byte choosing the reader, then the JSON text.
void options_seeds(const fs::path& dir) {
  const std::vector<std::string> names = models::model_names();
  for (std::size_t k = 0; k < names.size(); ++k)
    write_text(dir / (names[k] + ".json"),
               std::string(1, static_cast<char>(k)) + models::make_model(names[k])->options_json());
  const Tensor weight = Tensor::zeros({2, 3}, true);
  write_text(dir / "adam.json",
             std::string(1, static_cast<char>(names.size())) +
                 optim::make_optimizer("adam", {{"weight", weight}})->options_json());
  write_text(dir / "sgd.json", std::string(1, static_cast<char>(names.size() + 1)) +
                                   R"({"lr":0.01,"momentum":0.9,"nesterov":true})");
  write_text(dir / "train.json", std::string(1, static_cast<char>(names.size() + 2)) +
                                     train::options_json(train::TrainOptions()));
}
// fuzz_label_request: "METHOD PATH?QUERY", a newline, the body ("@V": the current version).
void label_request_seeds(const fs::path& dir) {
  write_text(dir / "list.txt", "GET /api/images?order=random&seed=3\n");
  write_text(dir / "load.txt", "GET /api/images/pcd0100\n");
  write_text(dir / "save.txt",
             "PUT /api/images/pcd0100/labels\n"
             R"({"version": "@V", "positives": [[[10, 10], [30, 10], [30, 20], [10, 20]]],)"
             R"( "negatives": [[[1.5, 2], [9, 2], [9, 7.25], [1.5, 7.25]]]})");
  write_text(dir / "conflict.txt",
             "PUT /api/images/pcd0100/labels\n"
             R"({"version": "0", "positives": [], "negatives": []})");
  write_text(dir / "traversal.txt", "GET /api/images/../../etc/passwd\n");
  write_text(dir / "number_overflow.txt",  // once answered 500 (CI's fuzzing found it)
             "PUT /api/images/pcd0100/labels\n"
             R"({"version": "@V", "positiver":  10e7777777725]]]})");
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_seed_corpora DIR\n";
    return 2;
  }
  try {
    const fs::path root = argv[1];
    safetensors_seeds(folder(root, "safetensors"));
    data::write_rectangle_file(folder(root, "rectangle_file") / "pcd0100cpos.txt", rectangles());
    data::write_rectangle_file(folder(root, "rectangle_file") / "pcd0100cneg.txt", {});
    data::write_rectangle_file(
        folder(root, "prediction_file") / detect::prediction_file_name("0100"), rectangles());
    point_cloud_seeds(folder(root, "point_cloud"));
    options_seeds(folder(root, "options"));
    label_request_seeds(folder(root, "label_request"));
  } catch (const std::exception& e) {
    std::cerr << "make_seed_corpora: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
