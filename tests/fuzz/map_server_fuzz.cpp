// Fuzzes the map_server importer: the first byte picks what the rest is, the map's YAML (its
// image a valid PGM beside it) or the image (under a valid YAML), and a third case the
// placements file against a valid map.
#include "fuzz_util.h"
#include "scenario/interchange.h"
#include "world/map.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace imaginav;
  static const world::Catalog catalog =
      world::Catalog::Load(IMAGINAV_SOURCE_DIR "/maps/objects.yaml");
  static const bool ready = [] {
    // A 40 x 30 cell room: a wall around free space, 0.05 m cells.
    std::string pgm = "P5\n40 30\n255\n";
    for (int y = 0; y < 30; ++y)
      for (int x = 0; x < 40; ++x)
        pgm += static_cast<char>(x == 0 || y == 0 || x == 39 || y == 29 ? 0 : 254);
    const auto* p = reinterpret_cast<const uint8_t*>(pgm.data());
    fuzz::WriteInput("data/room.pgm", p, pgm.size());
    const std::string yaml =
        "image: room.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    fuzz::WriteInput("data/room.yaml", reinterpret_cast<const uint8_t*>(yaml.data()), yaml.size());
    return true;
  }();
  (void)ready;
  if (size == 0) return 0;
  switch (data[0] % 3) {
    case 0: {
      const std::string p = fuzz::WriteInput("data/fuzz_map.yaml", data + 1, size - 1);
      fuzz::Expect([&] { scenario::ImportMapServerWalls(p, {}, catalog); });
      break;
    }
    case 1: {
      const std::string yaml =
          "image: fuzz_image.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
          "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
      const std::string y = fuzz::WriteInput(
          "data/fuzz_image.yaml", reinterpret_cast<const uint8_t*>(yaml.data()), yaml.size());
      fuzz::WriteInput("data/fuzz_image.pgm", data + 1, size - 1);
      fuzz::Expect([&] { scenario::ImportMapServerWalls(y, {}, catalog); });
      break;
    }
    default: {
      const std::string p = fuzz::WriteInput("data/placements.yaml", data + 1, size - 1);
      fuzz::Expect([&] {
        const scenario::Placements placed = scenario::ReadPlacements(p, catalog);
        scenario::ImportMapServerWalls(fuzz::Root() + "/data/room.yaml", placed, catalog);
      });
    }
  }
  return 0;
}
