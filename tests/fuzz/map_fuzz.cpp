// Fuzzes the map and catalog loaders: the first byte picks which one reads the rest.
#include "fuzz_util.h"
#include "world/map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace imaginav;
  if (size == 0) return 0;
  if (data[0] & 1) {
    const std::string p = fuzz::WriteInput("data/catalog.yaml", data + 1, size - 1);
    fuzz::Expect([&] { world::Catalog::Load(p); });
  } else {
    // In sub/, so that `catalog: ../objects.yaml` resolves to the shipped catalog.
    const std::string p = fuzz::WriteInput("sub/map.yaml", data + 1, size - 1);
    fuzz::Expect([&] { world::Map::Load(p); });
  }
  return 0;
}
