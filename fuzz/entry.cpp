// One libFuzzer binary per target: CMake compiles this file once per target
// with HIPPO_FUZZ_TARGET set to the function's name (fuzz/targets.h).
#include "targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return hippo::fuzz::HIPPO_FUZZ_TARGET(data, size);
}
