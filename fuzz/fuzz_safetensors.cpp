// Fuzz target: load_safetensors on any bytes (header length, header JSON, dtypes, shapes,
// offsets), then the checkpoint metadata reader on the same file.
#include "fuzz_input.hpp"
#include "vqgrasp/io/safetensors.hpp"
#include "vqgrasp/models/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path dir = vqgrasp::fuzz::scratch_dir("safetensors");
  const auto path = vqgrasp::fuzz::write_input(dir, "input.safetensors", data, size);
  vqgrasp::fuzz::expect_only_vqgrasp_errors([&] { vqgrasp::io::load_safetensors(path); });
  vqgrasp::fuzz::expect_only_vqgrasp_errors([&] { vqgrasp::models::read_checkpoint_info(path); });
  return 0;
}
