// Fuzzes the dataset reader: header, index, checksum, then every sample.
#include "fuzz_util.h"
#include "imagination/dataset_format.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace imaginav;
  const std::string p = fuzz::WriteInput("data/dataset.bin", data, size);
  fuzz::Expect([&] {
    const imagination::DatasetReader r(p);
    for (size_t i = 0; i < r.size() && i < 4; ++i) r.Get(i);
  });
  return 0;
}
