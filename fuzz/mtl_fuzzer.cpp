// libFuzzer entry: hrad::fuzz::run_mtl (harnesses.h) on each input.
#include <cstddef>
#include <cstdint>

#include "fuzz/harnesses.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  hrad::fuzz::run_mtl(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
