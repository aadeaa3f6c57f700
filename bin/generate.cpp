// imaginav-generate: N furnished rooms in the project's map format, each with its paths, and
// manifest.csv describing them (lib/scenario/generator.h has the rules every map satisfies).
#include <filesystem>
#include <iostream>

#include "bin/common.h"
#include "bin/episode_flags.h"
#include "core/io.h"
#include "scenario/generator.h"

using namespace imaginav;
namespace fs = std::filesystem;

namespace {

void CheckFolder(const std::string& dir, bool force) {
  if (!fs::is_directory(dir)) return;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const bool ours = e.path().extension() == ".yaml" || name == "manifest.csv";
    if (ours && !force)
      throw ValidationError(dir, "--out", name,
                            "the folder holds maps already; use --force to replace the set an "
                            "earlier imaginav-generate wrote there");
  }
}

// The generator's options from its declarations (docs/options.md), in the order they were
// always written to run.yaml: the role, the prefix, then the rest.
void AddGeneratorFlags(CLI::App& app, scenario::GeneratorOptions& o) {
  std::vector<OptionField> fields = tools::FieldsOf(o, "");
  OptionField prefix;
  prefix.name = "prefix";
  prefix.text = &o.prefix;
  prefix.help = "map name prefix (lower-case letters, digits, _ and -)";
  fields.insert(fields.begin() + 1, prefix);
  tools::AddFieldFlags(app, fields, "Generator options");
  tools::AddOptionsTableFlag(
      app, [&o] { return tools::FieldsOf(o, ""); }, "the generator's options");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Generates furnished rooms: walls, optional partitions with doorways, tables with chairs,\n"
      "rows of joined tables, chair rows and single pieces at any orientation, with paths of\n"
      "which at least --crossing-share pass under a top on the laser-only plan.",
      "imaginav-generate");
  app.footer(
      "Example: imaginav-generate --count 10 --seed 202 --role dev --prefix dev --out maps/dev\n"
      "Writes <prefix>NNNN.yaml per map, manifest.csv and run.yaml. The same options and seed\n"
      "give byte-identical maps. Every path is planned with the global costmap and planner of an\n"
      "episode with the episode options given (--robot-radius 0.2, --global-planner dijkstra).");
  int count = 0;
  std::uint64_t seed = 1;
  std::string out_dir, catalog;
  bool force = false;
  scenario::GeneratorOptions o;
  app.add_option("--count", count, "number of maps")->required();
  app.add_option("--seed", seed, "seed of the set (map i draws from seed and i)")->required();
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--catalog", catalog, "object catalog; maps refer to it by a relative path")
      ->default_str("maps/objects.yaml here, else the repository's");
  app.add_flag("--force", force, "replace the set of an earlier run in --out");
  AddGeneratorFlags(app, o);
  // The paths are checked with the global costmap and planner of the episodes that will drive
  // them; the episode options that shape those (robot radius, inflation, planner) are flags here.
  sim::EpisodeOptions episode;
  tools::AddEpisodeFlags(app, episode);

  return RunTool(app, argc, argv, [&] {
    RequireIntRange("command line", "--count", count, 1, 10000);
    catalog = tools::CatalogPath(catalog);
    episode.Validate();
    o.planning = episode.Resolve().GlobalPlanning();
    o.Validate("command line");
    CheckOutputDir(out_dir);
    WriterLock lock(out_dir, "imaginav-generate");
    CheckFolder(out_dir, force);
    std::vector<scenario::ManifestRow> rows;
    OutputSet out(out_dir);
    Progress progress("maps", count);
    for (int i = 0; i < count; ++i) {
      const scenario::GeneratedMap g = scenario::GenerateMap(o, catalog, out_dir, seed, i);
      out.Add(g.file, g.text);
      rows.push_back(g.row);
      progress.Update(i + 1);
    }
    progress.Finish();
    out.Add("manifest.csv", scenario::ManifestCsv(rows));
    out.Add("run.yaml", RunMetadataYaml(app));
    out.Commit();
    lock.Replace(out);  // what the replaced set wrote that the new one lacks, nothing else
    std::fprintf(stderr, "imaginav-generate: wrote %d maps to %s\n", count, out_dir.c_str());
  });
}
