// What the training tests share: a small synthetic Cornell-format set (10 images, written once
// per test process), small fast options, a module's state as one vector of values, and a fixture
// that runs each test on one thread.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "support/scratch_folder.hpp"
#include "vqgrasp/data/synthetic_dataset.hpp"
#include "vqgrasp/nn/module.hpp"
#include "vqgrasp/support/threads.hpp"
#include "vqgrasp/train/two_phase.hpp"

namespace vqgrasp::train {

inline const data::GraspDataset& small_dataset() {
  namespace fs = std::filesystem;
  static const fs::path dir = [] {
    const fs::path d = testing::process_scratch_folder() / "small_dataset";
    data::write_synthetic_dataset(d, {5, 10});
    return d;
  }();
  static const data::GraspDataset dataset(dir);
  return dataset;
}

/// RGGCNN2 at 64x64, batches of 4, one loader thread, 1 + 6 epochs, half labelled, no validation.
inline TrainOptions small_options() {
  TrainOptions o;
  o.batch_size = 4;
  o.workers = 1;
  o.sample.crop.crop_size = 240;
  o.sample.crop.output_size = 64;
  o.pretrain_epochs = 1;
  o.grasp_epochs = 6;
  o.grasp_learning_rate = 3e-3;
  o.labelled_ratio = 0.5;
  o.seed = 3;
  o.validation_share = 0;
  return o;
}

inline std::vector<float> values_of(const nn::Module& m) {
  std::vector<float> all;
  for (const auto& [name, t] : m.state())
    for (float v : t.to_vector()) all.push_back(v);
  return all;
}

/// Runs each test on one thread (so runs compare bit for bit), then restores the thread count.
class OneThreadTest : public ::testing::Test {
 protected:
  void SetUp() override {
    threads_ = num_threads();
    set_num_threads(1);
  }
  void TearDown() override { set_num_threads(threads_); }
  int threads_ = 1;
};

}  // namespace vqgrasp::train
