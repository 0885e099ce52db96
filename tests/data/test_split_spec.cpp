// Choosing the images to score: --split spellings and held-out ids, on the real Cornell samples.
#include <gtest/gtest.h>

#include <filesystem>

#include "vqgrasp/data/split_spec.hpp"
#include "vqgrasp/data/splits.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
const std::filesystem::path kCornell = std::filesystem::path(VQG_SHARED_DATA_DIR) / "cornell";

class ImageSelection : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::is_directory(kCornell / "01"))
      GTEST_SKIP() << "the real Cornell samples are not at " << kCornell;
  }
};
}  // namespace

TEST_F(ImageSelection, SplitSpellings) {
  const GraspDataset dataset(kCornell / "01");
  const std::vector<std::size_t> all = select_images(dataset, "all");
  ASSERT_EQ(all.size(), 20u);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i], i);
  EXPECT_EQ(select_images(dataset, "image"), split_image_wise(20).test);
  EXPECT_EQ(select_images(dataset, "image").size(), 2u);
  EXPECT_EQ(select_images(dataset, "kfold:4:3"), k_fold(20, 4)[3].test);
  EXPECT_EQ(select_images(dataset, "kfold:4:3").size(), 5u);
  // With a seed: the folds of the shuffled images, another test set than the contiguous one.
  EXPECT_EQ(select_images(dataset, "kfold:4:3:7"), k_fold(20, 4, 7)[3].test);
  EXPECT_EQ(select_images(dataset, "kfold:4:3:7").size(), 5u);
  EXPECT_NE(select_images(dataset, "kfold:4:3:7"), select_images(dataset, "kfold:4:3"));
  // Object-wise over folders: one folder is one object, too few to split.
  EXPECT_THROW(select_images(dataset, "object"), Error);
}

TEST_F(ImageSelection, BadSpellingsAreValueErrors) {
  const GraspDataset dataset(kCornell / "01");
  for (const char* bad : {"images", "kfold:4", "kfold:x:1", "kfold:4:4", "kfold:1:0", "kfold:30:0",
                          "kfold:4:-1", "kfold:4:1:-2", "kfold:4:1:x", "kfold:4:1:2:3", ""})
    EXPECT_THROW(select_images(dataset, bad), ValueError) << bad;
}

TEST_F(ImageSelection, HeldOutIdsWithOrWithoutPrefix) {
  const GraspDataset dataset(kCornell / "01");
  const std::vector<std::size_t> picked = select_ids(dataset, {"pcd0199", "0100", "0120"});
  ASSERT_EQ(picked.size(), 3u);
  EXPECT_EQ(dataset[picked[0]].id, "0199");
  EXPECT_EQ(dataset[picked[1]].id, "0100");
  EXPECT_EQ(dataset[picked[2]].id, "0120");
  try {
    select_ids(dataset, {"0100", "0555"});
    FAIL() << "no error for an unknown id";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("0555"), std::string::npos) << e.what();
  }
}

}  // namespace vqgrasp::data
