// One libFuzzer target: MANTA_FUZZ_TARGET names the reader (targets.hpp), set per executable
// by fuzz/CMakeLists.txt.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "targets.hpp"

#define MANTA_STRINGIFY2(x) #x
#define MANTA_STRINGIFY(x) MANTA_STRINGIFY2(x)

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const manta::fuzz::Target read = manta::fuzz::target(MANTA_STRINGIFY(MANTA_FUZZ_TARGET));
  read({reinterpret_cast<const char*>(data), size});
  return 0;
}
