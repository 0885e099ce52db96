// Fuzz target: parse_torch_checkpoint on any bytes (both of torch.save's formats: the legacy
// stream's pickles and storages, the zip archive's directory and entries, the restricted
// unpickler's opcodes, memo and stack, views of storages). Seeds: tests/fixtures/torch/.
#include <string>

#include "fuzz_input.hpp"
#include "vqgrasp/io/torch_checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  vqgrasp::fuzz::expect_only_vqgrasp_errors(
      [&] { vqgrasp::io::parse_torch_checkpoint(bytes, "input.pt"); });
  return 0;
}
