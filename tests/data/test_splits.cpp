// Splits (image-wise, object-wise, k-fold) and the labelled partition: sizes, disjointness,
// determinism by seed, nesting across ratios.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <set>

#include "temp_dir.hpp"
#include "vqgrasp/data/splits.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::data {
namespace {
// True when train and test are disjoint, sorted and together hold 0 .. n-1.
bool covers(const Split& s, std::size_t n) {
  std::set<std::size_t> all(s.train.begin(), s.train.end());
  all.insert(s.test.begin(), s.test.end());
  return all.size() == n && s.train.size() + s.test.size() == n &&
         (n == 0 || *all.rbegin() == n - 1) && std::is_sorted(s.train.begin(), s.train.end()) &&
         std::is_sorted(s.test.begin(), s.test.end());
}

// The images of `train` in the order partition_labelled labels them (without images to label
// first): at ratio k / n, the one its labelled set has beyond the set at (k - 1) / n.
std::vector<std::size_t> seeded_order_of(const std::vector<std::size_t>& train,
                                         std::uint64_t seed) {
  std::vector<std::size_t> order, before;
  const double n = static_cast<double>(train.size());
  for (std::size_t k = 1; k <= train.size(); ++k) {
    const std::vector<std::size_t> now =
        partition_labelled(train, static_cast<double>(k) / n, seed).labelled;
    std::vector<std::size_t> added;
    std::set_difference(now.begin(), now.end(), before.begin(), before.end(),
                        std::back_inserter(added));
    EXPECT_EQ(added.size(), 1u) << k;
    order.insert(order.end(), added.begin(), added.end());
    before = now;
  }
  return order;
}
}  // namespace

TEST(Splits, ImageWiseTakesTheFirstNinetyPercentOrAShuffle) {
  const Split s = split_image_wise(20);
  ASSERT_EQ(s.train.size(), 18u);
  EXPECT_EQ(s.train.back(), 17u);
  EXPECT_EQ(s.test, (std::vector<std::size_t>{18, 19}));
  const Split a = split_image_wise(100, 0.9, 5), b = split_image_wise(100, 0.9, 5);
  EXPECT_TRUE(covers(a, 100));
  EXPECT_EQ(a.test.size(), 10u);
  EXPECT_EQ(a.test, b.test);
  EXPECT_NE(a.test, split_image_wise(100, 0.9, 6).test);
  EXPECT_NE(a.test, split_image_wise(100).test);
  EXPECT_THROW(split_image_wise(10, 1.5), ValueError);
}

TEST(Splits, ObjectWiseKeepsEveryObjectOnOneSide) {
  const std::vector<std::string> objects = {"a", "a", "b", "c", "c", "c", "d", "e",
                                            "e", "f", "g", "h", "h", "i", "j", "j"};
  for (std::optional<std::uint64_t> seed :
       {std::optional<std::uint64_t>(), std::optional<std::uint64_t>(3)}) {
    const Split s = split_object_wise(objects, 0.8, seed);
    EXPECT_TRUE(covers(s, objects.size()));
    std::set<std::string> train_objects, test_objects;
    for (std::size_t i : s.train) train_objects.insert(objects[i]);
    for (std::size_t i : s.test) test_objects.insert(objects[i]);
    EXPECT_EQ(train_objects.size(), 8u);
    EXPECT_EQ(test_objects.size(), 2u);
    for (const std::string& o : test_objects) EXPECT_EQ(train_objects.count(o), 0u) << o;
  }
  EXPECT_EQ(split_object_wise(objects, 0.8).test, (std::vector<std::size_t>{13, 14, 15}));
  EXPECT_THROW(split_object_wise({"a", "a"}), ValueError);
}

TEST(Splits, ObjectIdsFromZListOrFolders) {
  testing::TempDir dir;
  for (const std::string p : {"01/pcd0100", "01/pcd0101", "02/pcd0200"}) {
    dir.write(p + "cpos.txt", "");
    const cv::Mat black(4, 4, CV_8UC3, cv::Scalar::all(0));
    ASSERT_TRUE(cv::imwrite((dir.path() / (p + "r.png")).string(), black));
  }
  const GraspDataset d(dir.path());
  EXPECT_EQ(object_ids(d), (std::vector<std::string>{"01", "01", "02"}));
  const auto z = dir.write("z.txt", "100 7 mug\r\n0101 7 mug\npcd0200 9 shoe \n");
  EXPECT_EQ(object_ids(d, z), (std::vector<std::string>{"7", "7", "9"}));
  const auto missing = dir.write("z2.txt", "100 7 mug\n");
  EXPECT_THROW(object_ids(d, missing), FileError);
  const auto bad = dir.write("z3.txt", "100 7\nmug\n");
  try {
    object_ids(d, bad);
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_EQ(e.line(), 2);
  }
}

TEST(Splits, KFoldPartitionsIntoBalancedFolds) {
  const std::vector<Split> folds = k_fold(23, 5, 1);
  ASSERT_EQ(folds.size(), 5u);
  std::set<std::size_t> tested;
  for (const Split& f : folds) {
    EXPECT_TRUE(covers(f, 23));
    EXPECT_GE(f.test.size(), 4u);
    EXPECT_LE(f.test.size(), 5u);
    tested.insert(f.test.begin(), f.test.end());
  }
  EXPECT_EQ(tested.size(), 23u);
  EXPECT_EQ(k_fold(10, 2)[0].test, (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_THROW(k_fold(3, 4), ValueError);
  EXPECT_THROW(k_fold(3, 1), ValueError);
}

TEST(Partition, SizesFollowTheRatioAndAreNestedAndSeeded) {
  std::vector<std::size_t> train;
  for (std::size_t i = 0; i < 200; i += 2) train.push_back(i);  // 100 samples, not 0..n-1
  std::vector<std::size_t> previous;
  for (double ratio : {0.01, 0.1, 0.3, 0.5, 0.75, 1.0}) {
    const Partition p = partition_labelled(train, ratio, 9);
    EXPECT_EQ(p.labelled.size(), static_cast<std::size_t>(std::max(1.0, std::round(ratio * 100))));
    EXPECT_EQ(p.labelled.size() + p.unlabelled.size(), 100u);
    std::vector<std::size_t> both = p.labelled;
    both.insert(both.end(), p.unlabelled.begin(), p.unlabelled.end());
    std::sort(both.begin(), both.end());
    EXPECT_EQ(both, train);
    EXPECT_TRUE(
        std::includes(p.labelled.begin(), p.labelled.end(), previous.begin(), previous.end()))
        << ratio;
    previous = p.labelled;
    EXPECT_EQ(p.labelled, partition_labelled(train, ratio, 9).labelled);
  }
  EXPECT_NE(partition_labelled(train, 0.3, 9).labelled,
            partition_labelled(train, 0.3, 10).labelled);
  EXPECT_EQ(partition_labelled({4, 5, 6}, 0.001, 1).labelled.size(), 1u);
  // The partition depends on the set, not on the order it is given in.
  EXPECT_EQ(partition_labelled({6, 4, 5}, 0.5, 1).labelled,
            partition_labelled({4, 5, 6}, 0.5, 1).labelled);
  EXPECT_THROW(partition_labelled(train, 0.0, 1), ValueError);
  EXPECT_THROW(partition_labelled(train, 1.01, 1), ValueError);
  EXPECT_THROW(partition_labelled({}, 0.5, 1), ValueError);
  // It is the seeded split's first n1 (the partition of every run recorded before `first`).
  EXPECT_EQ(partition_labelled(train, 0.3, 9).labelled, seeded_split(train, 30, 9).first);
}

// Images to label first come before the seeded order, in the order given (each once): the
// labelled set is theirs while n1 does not exceed them, then the seeded order fills it up.
TEST(Partition, ImagesToLabelFirstComeBeforeTheSeededOrder) {
  std::vector<std::size_t> train;
  for (std::size_t i = 0; i < 200; i += 2) train.push_back(i);
  const std::vector<std::size_t> first{98, 4, 98, 150, 60};  // 98 twice: counted once
  EXPECT_EQ(partition_labelled(train, 0.02, 9, first).labelled, (std::vector<std::size_t>{4, 98}));
  EXPECT_EQ(partition_labelled(train, 0.04, 9, first).labelled,
            (std::vector<std::size_t>{4, 60, 98, 150}));
  // Past them, the seeded order of the other images, as without `first`.
  std::vector<std::size_t> others;
  for (const std::size_t i : seeded_order_of(train, 9))
    if (i != 4 && i != 60 && i != 98 && i != 150) others.push_back(i);
  std::vector<std::size_t> want{4,         60,        98,        150,       others[0],
                                others[1], others[2], others[3], others[4], others[5]};
  std::sort(want.begin(), want.end());
  const Partition ten = partition_labelled(train, 0.1, 9, first);
  EXPECT_EQ(ten.labelled, want);
  EXPECT_EQ(ten.labelled.size() + ten.unlabelled.size(), 100u);
  EXPECT_EQ(partition_labelled(train, 1.0, 9, first).labelled, train);
  try {
    partition_labelled(train, 0.1, 9, {4, 5});
    ADD_FAILURE() << "an image outside the training set was labelled first";
  } catch (const ValueError& e) {
    EXPECT_NE(std::string(e.what()).find("image 5 to label first is not a training image"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace vqgrasp::data
