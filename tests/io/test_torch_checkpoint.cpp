// PyTorch checkpoints read without PyTorch: the authors' released files (two state dicts and a
// whole pickled module, legacy format) against figures Python's own pickle machinery gives for
// them (tests/fixtures/torch_checkpoint_fixtures.py's approach, with stand-ins for torch's
// globals), the zip format and strided and integer storages on committed fixtures, and hostile
// or broken files refused with one clear error naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "vqgrasp/io/torch_checkpoint.hpp"
#include "vqgrasp/io/torch_pickle.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::io {
namespace {
namespace fs = std::filesystem;
const fs::path kFixtures = fs::path(VQG_FIXTURE_DIR) / "torch";
const fs::path kPretrained = fs::path(VQG_SHARED_DATA_DIR) / "pretrained";

double sum_of(const Tensor& t) {
  const std::vector<float> v = t.to_vector();
  return std::accumulate(v.begin(), v.end(), 0.0);
}

const Tensor& named(const TorchCheckpoint& c, const std::string& name) {
  for (const auto& [n, t] : c.tensors)
    if (n == name) return t;
  throw std::runtime_error("no tensor " + name);
}

std::int64_t elements(const TorchCheckpoint& c) {
  std::int64_t n = 0;
  for (const auto& [name, t] : c.tensors) n += t.numel();
  return n;
}

std::string message_of(const std::string& bytes) {
  try {
    parse_torch_checkpoint(bytes, "F.pt");
  } catch (const FileError& e) {
    return e.what();
  }
  return "no error";
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

TEST(TorchCheckpoint, ReadsTheZipFormatWithViewsAndIntegerStorages) {
  const TorchCheckpoint c = read_torch_checkpoint(kFixtures / "state_dict_zip.pt");
  EXPECT_EQ(c.format, "zip");
  EXPECT_EQ(c.root, "state_dict");
  ASSERT_EQ(c.tensors.size(), 4u);
  EXPECT_EQ(c.tensors[0].first, "layer.weight");
  EXPECT_EQ(named(c, "layer.weight").to_vector(),
            (std::vector<float>{0.5f, -1.25f, 2.0f, 3.5f, -4.0f, 8.25f}));
  EXPECT_EQ(named(c, "layer.weight").shape(), (Shape{2, 3}));
  // The transposed view (strides 1, 3) of the same storage.
  EXPECT_EQ(named(c, "layer.bias").to_vector(),
            (std::vector<float>{0.5f, 3.5f, -1.25f, -4.0f, 2.0f, 8.25f}));
  EXPECT_EQ(named(c, "layer.tail").to_vector(), (std::vector<float>{-4.0f, 8.25f}));
  EXPECT_EQ(named(c, "bn.num_batches_tracked").shape(), Shape{});
  EXPECT_EQ(named(c, "bn.num_batches_tracked").item(), 30971.0f);
  EXPECT_EQ(c.storage_types[3], "torch.LongStorage");
}

TEST(TorchCheckpoint, ReadsALegacyTrainingCheckpointsStateDict) {
  const TorchCheckpoint c = read_torch_checkpoint(kFixtures / "checkpoint_legacy.pt");
  EXPECT_EQ(c.format, "legacy");
  ASSERT_EQ(c.tensors.size(), 4u);
  EXPECT_EQ(named(c, "layer.bias").to_vector(),
            (std::vector<float>{0.5f, 3.5f, -1.25f, -4.0f, 2.0f, 8.25f}));
}

TEST(TorchCheckpoint, TheAuthorsReleasedNetworks) {
  if (!fs::exists(kPretrained)) GTEST_SKIP() << "no released networks under " << kPretrained;
  // dougsm/ggcnn's GG-CNN2: a state dict of 24 tensors, 66,676 values.
  const TorchCheckpoint g2 =
      read_torch_checkpoint(kPretrained / "dougsm_ggcnn" / "ggcnn2_epoch_50_cornell_statedict.pt");
  EXPECT_EQ(g2.format, "legacy");
  EXPECT_EQ(g2.root, "state_dict");
  ASSERT_EQ(g2.tensors.size(), 24u);
  EXPECT_EQ(elements(g2), 66676);
  EXPECT_EQ(g2.tensors[0].first, "features.0.weight");
  EXPECT_EQ(named(g2, "features.0.weight").shape(), (Shape{16, 1, 11, 11}));
  EXPECT_NEAR(sum_of(named(g2, "features.0.weight")), 6.8523325, 1e-5);
  EXPECT_NEAR(sum_of(named(g2, "features.12.weight")), -1274.9995, 1e-3);
  EXPECT_FLOAT_EQ(named(g2, "width_output.bias").item(), 0.215489283f);
  // GG-CNN: 20 tensors, 62,420 values.
  const TorchCheckpoint g1 =
      read_torch_checkpoint(kPretrained / "dougsm_ggcnn" / "ggcnn_epoch_23_cornell_statedict.pt");
  ASSERT_EQ(g1.tensors.size(), 20u);
  EXPECT_EQ(elements(g1), 62420);
  EXPECT_EQ(named(g1, "conv1.weight").shape(), (Shape{32, 1, 9, 9}));
  EXPECT_NEAR(sum_of(named(g1, "conv1.weight")), 5.7535529, 1e-5);
  // skumra's GR-ConvNet3: a whole pickled module; its parameters and buffers by dotted name.
  const TorchCheckpoint gr =
      read_torch_checkpoint(kPretrained / "skumra_grconvnet" /
                            "cornell-randsplit-rgbd-grconvnet3-drop1-ch16_epoch_30_iou_0.97");
  EXPECT_EQ(gr.root, "inference.models.grconvnet3.GenerativeResnet");
  ASSERT_EQ(gr.tensors.size(), 115u);
  EXPECT_EQ(elements(gr), 480771);
  EXPECT_EQ(gr.tensors[0].first, "conv1.weight");
  EXPECT_EQ(named(gr, "conv1.weight").shape(), (Shape{16, 4, 9, 9}));
  EXPECT_NEAR(sum_of(named(gr, "conv1.weight")), 39.5294202, 1e-4);
  EXPECT_NEAR(sum_of(named(gr, "bn1.running_var")), 151.126334, 1e-4);
  EXPECT_EQ(named(gr, "bn1.num_batches_tracked").item(), 30971.0f);
  EXPECT_NEAR(sum_of(named(gr, "width_output.weight")), 0.0940793972, 1e-6);
}

TEST(TorchCheckpoint, RefusesHostileAndBrokenFilesNamingThem) {
  // A pickle asking for os.system to be called is refused; nothing is run.
  try {
    read_torch_checkpoint(kFixtures / "calls_os_system.pt");
    ADD_FAILURE() << "a call of os.system was not refused";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("calls_os_system.pt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("refuses to call os.system"), std::string::npos)
        << e.what();
  }
  const std::string zip = read_bytes(kFixtures / "state_dict_zip.pt");
  const std::string legacy = read_bytes(kFixtures / "checkpoint_legacy.pt");
  EXPECT_NE(message_of("").find("neither a PyTorch zip archive"), std::string::npos);
  EXPECT_NE(message_of("hello").find("F.pt"), std::string::npos);
  // Every truncation of both files is refused with an error (none crashes or reads past the end).
  for (const std::string* bytes : {&zip, &legacy})
    for (std::size_t n = 0; n < bytes->size(); n += 7)
      EXPECT_NE(message_of(bytes->substr(0, n)), "no error") << n;
  // An unknown opcode after the legacy header, named with its byte.
  std::string bad = legacy;
  const std::size_t main_pickle = bad.find("\x80\x02\x7d", 40);  // PROTO 2, EMPTY_DICT
  ASSERT_NE(main_pickle, std::string::npos);
  bad[main_pickle + 2] = '\xff';
  EXPECT_NE(message_of(bad).find("unknown or unsupported opcode 0xff"), std::string::npos)
      << message_of(bad);
}

TEST(TorchPickle, RefusesAValueContainingItselfOrNestedTooDeepAndFreesEverything) {
  // A list given itself (EMPTY_LIST, BINPUT 0, BINGET 0, APPEND), then handed to the persistent
  // loader (BINGET 0, BINPERSID) so that the test can watch it, in a tuple (TUPLE2), STOP. The
  // stream is refused, and the list is freed though it held itself.
  std::weak_ptr<PickleValue> watched;
  const PersistentLoad watch = [&](const PickleRef& id) {
    watched = id;
    auto v = std::make_shared<PickleValue>();
    v->kind = PickleValue::Kind::kString;
    return v;
  };
  const auto message = [&](const std::string& bytes) {
    std::size_t at = 0;
    try {
      read_pickle(bytes, &at, "F.pkl", watch);
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  using namespace std::string_literals;  // the streams hold NUL bytes
  const std::string cycle =
      "\x80\x02]q\x00h\x00"
      "ah\x00Q\x86."s;
  EXPECT_NE(message(cycle).find("F.pkl"), std::string::npos);
  EXPECT_NE(message(cycle).find("contains itself"), std::string::npos) << message(cycle);
  EXPECT_TRUE(watched.expired());
  // The same list with the stream broken before its STOP (an unknown opcode): freed as well.
  watched.reset();
  EXPECT_NE(message("\x80\x02]q\x00h\x00"
                    "ah\x00Q\xff"s)
                .find("opcode 0xff"),
            std::string::npos);
  EXPECT_TRUE(watched.expired());
  // A list holding another list that holds the first: a cycle of two.
  EXPECT_NE(message("\x80\x02]q\x00]q\x01h\x00"
                    "aa."s)
                .find("contains itself"),
            std::string::npos);
  // Tuples nested 1000 levels deep are read; 1001 are refused (a destructor recurses).
  const auto nested = [](int levels) {
    return "\x80\x02)" + std::string(static_cast<std::size_t>(levels - 1), '\x85') + ".";
  };
  EXPECT_EQ(message(nested(1000)), "no error");
  EXPECT_NE(message(nested(1001)).find("nested deeper than 1000 levels"), std::string::npos)
      << message(nested(1001));
  // A value shared twice (the same list in a tuple twice) is a tree of values, not a cycle.
  EXPECT_EQ(message("\x80\x02]q\x00h\x00\x86."s), "no error");
}

}  // namespace vqgrasp::io
