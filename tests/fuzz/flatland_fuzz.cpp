// Fuzzes the Flatland importer: the first byte picks what the rest is, a world file (its map and
// models those of scenario8 as imaginav-export writes them) or one model file.
#include <filesystem>

#include "core/io.h"
#include "fuzz_util.h"
#include "scenario/interchange.h"
#include "world/map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace imaginav;
  namespace fs = std::filesystem;
  static const std::string dir = [] {
    const std::string d = fuzz::Root() + "/flatland";
    fs::remove_all(d);
    const world::Map map = world::Map::Load(IMAGINAV_SOURCE_DIR "/maps/test/scenario8.yaml");
    OutputSet out(d);
    scenario::ExportFlatland(map, {}, out);
    out.Commit();
    return d;
  }();
  if (size == 0) return 0;
  if (data[0] & 1) {
    const std::string p = fuzz::WriteInput("flatland/models/1_fuzz.model.yaml", data + 1, size - 1);
    fuzz::Expect([&] { scenario::ReadFlatlandModel(p, {}); });
  } else {
    const std::string p = fuzz::WriteInput("flatland/fuzz.world.yaml", data + 1, size - 1);
    fuzz::Expect([&] { scenario::ImportFlatland(p, "", {}); });
  }
  return 0;
}
