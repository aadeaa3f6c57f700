// Fuzzes the model metadata reader (NAME.yaml beside a model).
#include "fuzz_util.h"
#include "imagination/model_info.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace imaginav;
  const std::string p = fuzz::WriteInput("data/model.yaml", data, size);
  fuzz::Expect([&] { imagination::ModelInfo::Load(p); });
  return 0;
}
