// safetensors: round trip with metadata, files written by Python (the committed fixtures were
// written with json + struct only), and clear errors on truncated or corrupted files.
#include <gtest/gtest.h>

#include <algorithm>
#include <utility>

#include <fstream>

#include "support/scratch_folder.hpp"
#include "vqgrasp/core/random.hpp"
#include "vqgrasp/io/safetensors.hpp"
#include "vqgrasp/support/error.hpp"

namespace vqgrasp::io {
namespace {
namespace fs = std::filesystem;

fs::path temp_path(const std::string& name) {
  return testing::process_scratch_folder() / name;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

std::string error_of(const fs::path& path) {
  try {
    load_safetensors(path);
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Safetensors, RoundTripKeepsOrderValuesAndMetadata) {
  Generator gen(1);
  const NamedTensors tensors = {{"encoder.0.weight", Tensor::normal({4, 3, 2, 2}, 0, 1, gen)},
                                {"a.bias", Tensor::normal({4}, 0, 1, gen)},
                                {"scalar", Tensor::scalar(2.5f)}};
  const fs::path path = temp_path("round.safetensors");
  save_safetensors(path, tensors, {{"model", "ggcnn2"}, {"epoch", "3"}});
  const SafetensorsContents back = load_safetensors(path);
  ASSERT_EQ(back.tensors.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.tensors[i].first, tensors[i].first);
    EXPECT_EQ(back.tensors[i].second.shape(), tensors[i].second.shape());
    EXPECT_EQ(back.tensors[i].second.to_vector(), tensors[i].second.to_vector());
  }
  EXPECT_EQ(back.metadata.at("model"), "ggcnn2");
  EXPECT_EQ(back.metadata.at("epoch"), "3");
  EXPECT_EQ(read_bytes(path).size() % 4, 0u);
  for (const auto& entry : fs::directory_iterator(path.parent_path()))
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos)
        << "temporary file left behind";
}

TEST(Safetensors, ReadsFilesWrittenByPython) {
  const auto contents =
      load_safetensors(fs::path(VQG_FIXTURE_DIR) / "ops" / "conv2d_s2_p1.safetensors");
  EXPECT_EQ(contents.find("x").shape(), (Shape{2, 3, 9, 10}));
  EXPECT_EQ(contents.find("weight").shape(), (Shape{4, 3, 3, 3}));
  EXPECT_EQ(contents.metadata.at("op"), "conv2d");
  EXPECT_FALSE(contents.find("no_such").defined());
}

TEST(Safetensors, TruncatedAndCorruptFilesGiveClearErrors) {
  const fs::path good = temp_path("good.safetensors");
  save_safetensors(good, {{"w", Tensor::ones({16})}});
  const std::string bytes = read_bytes(good);

  const fs::path truncated = temp_path("truncated.safetensors");
  write_bytes(truncated, bytes.substr(0, bytes.size() - 5));
  EXPECT_NE(error_of(truncated).find("truncated.safetensors"), std::string::npos);
  EXPECT_NE(error_of(truncated).find("offsets"), std::string::npos) << error_of(truncated);

  const fs::path tiny = temp_path("tiny.safetensors");
  write_bytes(tiny, bytes.substr(0, 3));
  EXPECT_NE(error_of(tiny).find("too short"), std::string::npos);

  std::string bad_json = bytes;
  bad_json[9] = '#';
  const fs::path corrupt = temp_path("corrupt.safetensors");
  write_bytes(corrupt, bad_json);
  EXPECT_NE(error_of(corrupt).find("not valid JSON"), std::string::npos) << error_of(corrupt);

  std::string huge = bytes;
  huge[6] = '\x7f';
  const fs::path huge_header = temp_path("huge.safetensors");
  write_bytes(huge_header, huge);
  EXPECT_NE(error_of(huge_header).find("exceeds"), std::string::npos);

  EXPECT_NE(error_of(temp_path("missing.safetensors")).find("cannot open"), std::string::npos);
}

// A file written by hand: an 8-byte little-endian header length, the header, the data.
std::string safetensors_bytes(const std::string& header, const std::string& data) {
  std::string bytes(8, '\0');
  for (int i = 0; i < 8; ++i)
    bytes[static_cast<std::size_t>(i)] = static_cast<char>((header.size() >> (8 * i)) & 0xff);
  return bytes + header + data;
}

// The stored dtype is reported, a caller can refuse what it cannot take, and a shape larger than
// the file (even one whose element count overflows 64 bits) is refused before any allocation.
TEST(Safetensors, StoredDtypesAreReportedAndShapesBoundedByTheFile) {
  const fs::path half = temp_path("half.safetensors");
  write_bytes(half, safetensors_bytes(R"({"h":{"dtype":"F16","shape":[2],"data_offsets":[0,4]}})",
                                      std::string("\x00\x3c\x00\xc0", 4)));  // 1.0 and -2.0
  const SafetensorsContents contents = load_safetensors(half);
  EXPECT_EQ(contents.dtypes.at("h"), "F16");
  EXPECT_EQ(contents.find("h").to_vector(), (std::vector<float>{1.0f, -2.0f}));
  try {
    load_safetensors(half, {"F32"});
    ADD_FAILURE() << "an F16 tensor was taken by an F32-only caller";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("stored as F16; F32 is accepted"), std::string::npos)
        << e.what();
  }
  const auto refused = [&](const std::string& name, const std::string& header,
                           const std::string& expected) {
    const fs::path path = temp_path(name);
    write_bytes(path, safetensors_bytes(header, std::string(16, '\0')));
    EXPECT_NE(error_of(path).find(expected), std::string::npos) << name << ": " << error_of(path);
  };
  refused("int.safetensors", R"({"i":{"dtype":"I32","shape":[4],"data_offsets":[0,16]}})",
          "stored as I32");
  refused("negative.safetensors", R"({"n":{"dtype":"F32","shape":[-4],"data_offsets":[0,16]}})",
          "does not fit in the file's 16 data bytes");
  // 2^62 x 4 elements of 4 bytes wrap around to 0 bytes in 64-bit arithmetic.
  refused("overflow.safetensors",
          R"({"o":{"dtype":"F32","shape":[4611686018427387904,4,0],"data_offsets":[0,0]}})",
          "does not fit");
  refused("large.safetensors", R"({"l":{"dtype":"F32","shape":[1000,1000],"data_offsets":[0,16]}})",
          "does not fit");
}

// A float where an integer belongs (1e300 cast to an integer is undefined behaviour inside
// nlohmann's get) is refused, naming the field.
TEST(Safetensors, NonIntegerShapesAndOffsetsAreRefused) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"f":{"dtype":"F32","shape":[1e300],"data_offsets":[0,16]}})",
       "the shape of tensor 'f' holds 1e+300, not an integer"},
      {R"({"f":{"dtype":"F32","shape":[4],"data_offsets":[0,-1e300]}})",
       "the data offsets of tensor 'f'"},
      {R"({"f":{"dtype":"F32","shape":"4","data_offsets":[0,16]}})", "is not an array"},
      {R"({"f":{"dtype":"F32","shape":[4],"data_offsets":[-16,0]}})", "data offsets"}};
  const fs::path path = temp_path("non_integer.safetensors");
  for (const auto& [header, expected] : cases) {
    write_bytes(path, safetensors_bytes(header, std::string(16, '\0')));
    EXPECT_NE(error_of(path).find(expected), std::string::npos) << header << ": " << error_of(path);
  }
}

TEST(Safetensors, FailedWriteKeepsTheOldFile) {
  const fs::path path = temp_path("keep.safetensors");
  save_safetensors(path, {{"w", Tensor::ones({2})}});
  EXPECT_THROW(save_safetensors(path, {{"w", Tensor::ones({3})}, {"w", Tensor::ones({3})}}),
               FileError);  // repeated name: refused before anything is written
  EXPECT_EQ(load_safetensors(path).find("w").numel(), 2);
  EXPECT_THROW(save_safetensors("/nonexistent-dir/x.safetensors", {{"w", Tensor::ones({1})}}),
               FileError);
}

}  // namespace vqgrasp::io
