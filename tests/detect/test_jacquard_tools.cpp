// The tools on the real Jacquard samples, as a user runs them with no dataset flag (the kind is
// detected from the folder): cornell_info's counts, GGCNN2 and RGGCNN2 trained briefly with the
// default object-wise split and scored on the held-out object by evaluate_iou, a model trained
// on Cornell scored on Jacquard images with no extra flags, and predict_grasp on one Jacquard
// image seen whole.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <set>

#include "tool_runner.hpp"

namespace vqgrasp {
namespace {
namespace fs = std::filesystem;
using Json = nlohmann::json;
using testing::jacquard_dir;
using testing::quoted;
using testing::run_tool;

class JacquardTools : public testing::SharedDataToolTest {
 protected:
  JacquardTools() : SharedDataToolTest(testing::jacquard_dir()) {}

  // A short training run on `data` (small crops: the network sees 64x64), its --json report.
  Json train(const std::string& model, const fs::path& data, const fs::path& out,
             const std::string& extra = "") {
    const testing::ToolRun run =
        run_tool("train_rggcnn2", "--model " + model + " --data " + quoted(data) +
                                      " --epochs 1 --pretrain-epochs 1 --batch 4 --size 64 "
                                      "--threads 2 --json --out " +
                                      quoted(out) + " " + extra);
    EXPECT_EQ(run.status, 0) << run.err;
    return Json::parse(run.out, nullptr, false);
  }
};
}  // namespace

TEST_F(JacquardTools, InfoCountsTheSharedSamples) {
  const testing::ToolRun run = run_tool("cornell_info", quoted(jacquard_dir()) + " --json");
  ASSERT_EQ(run.status, 0) << run.err;
  const Json j = Json::parse(run.out);
  EXPECT_EQ(j["dataset"], "jacquard");
  EXPECT_EQ(j["images"], 33);
  EXPECT_EQ(j["grasps"], 3712);
  EXPECT_EQ(j["objects"], 7);
  EXPECT_EQ(j["dropped"], 0);
  EXPECT_EQ(j["image_sizes"]["1024x1024"], 33);
  const testing::ToolRun as_cornell =
      run_tool("cornell_info", quoted(jacquard_dir()) + " --dataset cornell --json");
  // Read as Cornell, the folder holds no sample: an error naming it, as every tool gives.
  EXPECT_EQ(as_cornell.status, 1) << as_cornell.err;
  EXPECT_NE(as_cornell.err.find("jacquard_samples: no cornell samples found"), std::string::npos)
      << as_cornell.err;
  EXPECT_TRUE(as_cornell.out.empty()) << as_cornell.out;
  EXPECT_EQ(run_tool("cornell_info", quoted(jacquard_dir()) + " --dataset coco").status, 2);
}

TEST_F(JacquardTools, ModelsTrainedObjectWiseAreScoredOnTheHeldOutObject) {
  for (const std::string model : {"ggcnn2", "rggcnn2"}) {
    const fs::path run_dir = dir_ / model;
    const Json report = train(model, jacquard_dir(), run_dir);
    ASSERT_TRUE(report.is_object()) << model;
    const testing::ToolRun scored =
        run_tool("evaluate_iou", "--data " + quoted(jacquard_dir()) + " --checkpoint " +
                                     quoted(run_dir / "last.safetensors") + " --json");
    ASSERT_EQ(scored.status, 0) << scored.err;
    const Json j = Json::parse(scored.out);
    // Object-wise: 6 of the 7 objects train, the last object's images are held out.
    std::set<std::string> objects;
    for (const Json& image : j["per_image"]) {
      const std::string id = image["id"];
      objects.insert(id.substr(id.find('_') + 1));
    }
    EXPECT_EQ(objects, (std::set<std::string>{"61921ef74746301497380cf93ab53c21"})) << model;
    EXPECT_EQ(j["images"], j["per_image"].size());
    EXPECT_GE(j["accuracy"].get<double>(), 0.0);
    EXPECT_NE(scored.err.find("the whole image resized to 64"), std::string::npos) << scored.err;
  }
}

TEST_F(JacquardTools, ACornellModelIsScoredOnJacquardImagesWithNoExtraFlags) {
  const fs::path cornell = testing::cornell_dir();
  if (!fs::is_directory(cornell)) GTEST_SKIP() << "the real Cornell samples are not at " << cornell;
  ASSERT_TRUE(train("ggcnn2", cornell, dir_ / "cornell", "--crop 300").is_object());
  const testing::ToolRun scored =
      run_tool("evaluate_iou", "--data " + quoted(jacquard_dir()) + " --checkpoint " +
                                   quoted(dir_ / "cornell" / "last.safetensors") + " --json");
  ASSERT_EQ(scored.status, 0) << scored.err;
  EXPECT_EQ(Json::parse(scored.out)["images"], 33);
  EXPECT_NE(scored.err.find("trained on another dataset"), std::string::npos) << scored.err;

  const fs::path image = jacquard_dir() / "1a9fa4c269cfcc1b738e43095496b061" /
                         "0_1a9fa4c269cfcc1b738e43095496b061_RGB.png";
  const testing::ToolRun predicted = run_tool(
      "predict_grasp", quoted(image) + " --checkpoint " +
                           quoted(dir_ / "cornell" / "last.safetensors") + " --grasps 3 --json");
  ASSERT_EQ(predicted.status, 0) << predicted.err;
  EXPECT_EQ(Json::parse(predicted.out)["image"], image.string());
}

}  // namespace vqgrasp
