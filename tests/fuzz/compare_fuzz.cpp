// Fuzzes imaginav-compare's readers: the first byte picks which file of folder B the rest
// replaces (episodes.csv, stats.csv, table_navigation.csv, table_imagination.csv, run.yaml, a
// figure's PGM); A and the rest of B are the committed quick reference.
#include <filesystem>

#include "core/io.h"
#include "experiment/compare.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace imaginav;
  namespace fs = std::filesystem;
  static const char* const kFiles[] = {"episodes.csv",          "stats.csv", "table_navigation.csv",
                                       "table_imagination.csv", "run.yaml",  "extra.pgm"};
  static const std::string a = IMAGINAV_SOURCE_DIR "/results/reference/quick";
  static const std::string b = [] {
    const std::string dir = fuzz::Root() + "/compare_b";
    fs::remove_all(dir);
    fs::create_directories(dir);
    for (const char* f :
         {"episodes.csv", "stats.csv", "table_navigation.csv", "table_imagination.csv", "run.yaml"})
      fs::copy_file(a + "/" + f, dir + "/" + f);
    return dir;
  }();
  static const std::vector<std::string> originals = [] {
    std::vector<std::string> v;
    for (int i = 0; i < 5; ++i) v.push_back(ReadFile(a + "/" + kFiles[i]));
    return v;
  }();
  if (size == 0) return 0;
  for (int i = 0; i < 5; ++i) WriteFileAtomic(b + "/" + kFiles[i], originals[i]);
  std::error_code ec;
  fs::remove(b + "/extra.pgm", ec);
  const int which = data[0] % 6;
  fuzz::WriteInput("compare_b/" + std::string(kFiles[which]), data + 1, size - 1);
  // A PGM needs its counterpart in A to be compared: the input against itself.
  if (which == 5) {
    fuzz::Expect([&] { experiment::CompareFolders(b, b, experiment::CompareOptions::Defaults()); });
  } else {
    fuzz::Expect([&] { experiment::CompareFolders(a, b, experiment::CompareOptions::Defaults()); });
  }
  return 0;
}
