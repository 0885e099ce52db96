// Fuzz target: load_safetensors on any bytes (header length, header JSON, dtypes, shapes,
// offsets), then the checkpoint metadata readers (the run's and the preprocessing's) on it.
#include "fuzz_input.hpp"
#include "vqgrasp/data/preprocessing.hpp"
#include "vqgrasp/io/safetensors.hpp"
#include "vqgrasp/models/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = vqgrasp::fuzz::scratch_dir("safetensors");
  const auto path = vqgrasp::fuzz::write_input(dir, "input.safetensors", data, size);
  vqgrasp::fuzz::expect_only_vqgrasp_errors([&] {
    const auto contents = vqgrasp::io::load_safetensors(path);
    vqgrasp::data::read_preprocessing(contents.metadata, path.string());
  });
  vqgrasp::fuzz::expect_only_vqgrasp_errors([&] { vqgrasp::models::read_checkpoint_info(path); });
  return 0;
}
