// Fuzzes the experiment file loader (maps and models resolve as from experiments/).
#include "experiment/config.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace imaginav;
  const std::string p = fuzz::WriteInput("experiments/exp.yaml", data, size);
  fuzz::Expect([&] { experiment::ExperimentConfig::Load(p); });
  return 0;
}
