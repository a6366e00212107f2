// A libFuzzer executable of one target, chosen at compile time (WE_FUZZ_TARGET).
#include "testbench/fuzz/targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  we::fuzz::WE_FUZZ_TARGET(data, size);
  return 0;
}
