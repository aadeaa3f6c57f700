// imaginav-dataset: samples poses near objects, casts noisy semantic scans, and writes the
// egocentric inputs with their four ground truths to one binary dataset file.
#include "imagination/dataset.h"

#include <unistd.h>

#include <filesystem>

#include "bin/common.h"
#include "core/io.h"

using namespace imaginav;

int main(int argc, char** argv) {
  CLI::App app(
      "Generates a dataset file (DIR/dataset.bin) of semantic-scan inputs and ground\n"
      "truths from poses sampled near the objects of the given maps.",
      "imaginav-dataset");
  app.footer(
      "Example: imaginav-dataset --maps maps/train/*.yaml --out data/train --samples 10000 --seed "
      "1 --jobs 2\n         imaginav-dataset --from data/train --format npz --out data/npz");
  std::vector<std::string> map_paths;
  std::string out_dir;
  int dump = 0;
  imagination::DatasetOptions o;
  std::string format = "bin", from;
  auto* maps_opt = app.add_option("--maps", map_paths, "map files (YAML)");
  app.add_option("--format", format,
                 "bin (DIR/dataset.bin, what imaginav-train reads), npz (DIR/dataset.npz: the same "
                 "samples as NumPy arrays, docs/pytorch.md) or both");
  app.add_option("--from", from,
                 "convert this existing dataset.bin (or its folder) to DIR/dataset.npz instead of "
                 "generating one")
      ->excludes(maps_opt);
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--samples", o.samples, "number of samples");
  app.add_option("--seed", o.seed, "seed");
  app.add_option("--jobs", o.jobs, "worker threads");
  app.add_option("--max-object-distance", o.max_object_distance,
                 "distance of a pose to its object's footprint [m]");
  app.add_option("--robot-radius", o.robot_radius, "clearance to legs, walls and tops [m]");
  app.add_option("--hard-share", o.hard_share,
                 "share of poses drawn from the hard cases: beside a long table's top with its "
                 "legs out of reach, or with the object only partly in view (0: none)");
  app.add_option("--long-table-weight", o.long_table_weight,
                 "sampling weight of tables longer than 1.5 m (1: uniform)");
  app.add_option("--rotated-weight", o.rotated_weight,
                 "sampling weight of rotated objects (1: uniform)");
  app.add_option("--memory-s", o.memory_s,
                 "history: each sample is the end of a collision-free approach, and the dataset "
                 "keeps the semantic memory of its last S seconds and the 100 x 100 scan "
                 "(dataset version 2; 0: no history)");
  app.add_option("--approach-min", o.approach_min, "shortest approach path [m]");
  app.add_option("--approach-max", o.approach_max, "longest approach path [m]");
  app.add_option("--approach-speed", o.approach_speed, "speed along the approach [m/s]");
  app.add_option("--scan-rate", o.scan_rate, "scans per second along the approach");
  app.add_option("--dump-pgm", dump, "write the first K samples as PGM for inspection");
  tools::AddLaserFlags(app, o.laser);

  return RunTool(app, argc, argv, [&] {
    if (format != "bin" && format != "npz" && format != "both")
      throw ValidationError("command line", "--format", format, "expected bin, npz or both");
    const std::string npz_path = (std::filesystem::path(out_dir) / "dataset.npz").string();
    if (!from.empty()) {
      if (format == "bin")
        throw ValidationError("command line", "--format", format,
                              "--from converts to npz: give --format npz");
      if (std::filesystem::is_directory(from))
        from = (std::filesystem::path(from) / "dataset.bin").string();
      const imagination::DatasetReader data(from);
      // Its run.yaml would describe the conversion in the dataset's own folder.
      std::error_code ec;
      const std::filesystem::path from_dir = std::filesystem::absolute(from).parent_path();
      if (std::filesystem::equivalent(from_dir, out_dir, ec))
        throw ValidationError(
            "command line", "--out", out_dir,
            "holds the input " + from + "; write the conversion into a folder of its own");
      std::vector<imagination::DatasetSample> samples;
      samples.reserve(data.size());
      Progress progress("imaginav-dataset " + from, static_cast<long long>(data.size()));
      for (size_t i = 0; i < data.size(); ++i) {
        samples.push_back(data.Get(i));
        progress.Update(static_cast<long long>(i) + 1);
      }
      progress.Finish();
      OutputSet out(out_dir);
      out.Add("dataset.npz", imagination::DatasetNpz(data.header(), samples));
      out.Add("dataset.npz.md", imagination::DatasetNpzReadme());
      out.Add("run.yaml", RunMetadataYaml(app));
      out.RefuseOverwriting({from}, "--out");
      out.Commit();
      std::fprintf(stderr, "imaginav-dataset: wrote %s (%zu samples of %s)\n", npz_path.c_str(),
                   samples.size(), from.c_str());
      return;
    }
    if (map_paths.empty())
      throw ValidationError("command line", "--maps", "", "give the map files (or --from)");
    o.Validate();
    o.jobs = tools::CapJobs(o.jobs, "--jobs");
    // The samples are held in memory and the file is built there too: refuse what cannot fit.
    const double per_sample =
        2.0 * (3 * imagination::kIn * imagination::kIn +
               (o.memory_s > 0 ? 4 : 2) * imagination::kBig * imagination::kBig);
    const double ram = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE);
    if (static_cast<double>(o.samples) * per_sample > 0.75 * ram) {
      char why[200];
      std::snprintf(why, sizeof why,
                    "needs about %.1f GB in memory, more than 75 %% of this machine's %.1f GB",
                    o.samples * per_sample / 1e9, ram / 1e9);
      throw ValidationError("command line", "--samples", std::to_string(o.samples), why);
    }
    RequireIntRange("command line", "--dump-pgm", dump, 0, 10000);
    CheckOutputDir(out_dir);
    std::vector<world::Map> maps;
    maps.reserve(map_paths.size());
    for (const auto& p : map_paths) maps.push_back(tools::LoadMap(p));
    std::vector<const world::Map*> ptrs;
    ptrs.reserve(maps.size());
    imagination::DatasetHeader header;
    header.seed = o.seed;
    if (o.memory_s > 0) {
      header.version = imagination::kDatasetVersionHistory;
      header.memory_s = o.memory_s;
    }
    for (const auto& m : maps) {
      ptrs.push_back(&m);
      header.maps.push_back(m.name());
    }
    Progress progress("imaginav-dataset", o.samples);
    const auto samples =
        imagination::GenerateDataset(ptrs, o, [&](long long done) { progress.Update(done); });
    progress.Finish();
    header.sample_count = static_cast<std::uint32_t>(samples.size());

    OutputSet out(out_dir);
    for (int i = 0; i < std::min<int>(dump, samples.size()); ++i) {
      const auto& s = samples[i];
      const Point2 robot(s.x, s.y);
      auto grid = [&](const std::vector<std::uint8_t>& cells, int size) {
        Grid8 g(size, size, 0.05, Point2(0, 0));
        g.data() = cells;
        return g;
      };
      char stem[32];
      std::snprintf(stem, sizeof stem, "sample%05d_", i);
      Grid8 labels = grid(s.labels, imagination::kIn);
      for (auto& v : labels.data())
        v = static_cast<unsigned char>(v * 60);  // labels 0..4 -> 0..240
      out.Add(std::string(stem) + "input60.pgm", EncodePgm(labels));
      if (!s.memory100.empty()) {
        for (const auto* v : {&s.scan100, &s.memory100}) {
          Grid8 g = grid(*v, imagination::kBig);
          for (auto& c : g.data()) c = static_cast<unsigned char>(c * 60);
          out.Add(std::string(stem) + (v == &s.scan100 ? "scan100.pgm" : "memory100.pgm"),
                  EncodePgm(g));
        }
      }
      out.Add(std::string(stem) + "gt60.pgm", EncodePgm(grid(s.gt60, 60), true));
      out.Add(std::string(stem) + "gt60ext.pgm", EncodePgm(grid(s.gt60ext, 60), true));
      out.Add(std::string(stem) + "gt100.pgm", EncodePgm(grid(s.gt100, 100), true));
      out.Add(std::string(stem) + "gt100ext.pgm", EncodePgm(grid(s.gt100ext, 100), true));
    }
    out.Add("run.yaml", RunMetadataYaml(app));
    if (format != "bin") {
      out.Add("dataset.npz", imagination::DatasetNpz(header, samples));
      out.Add("dataset.npz.md", imagination::DatasetNpzReadme());
    }
    if (format == "npz") {
      out.Commit();
      std::fprintf(stderr, "imaginav-dataset: wrote %s (%zu samples)\n", npz_path.c_str(),
                   samples.size());
      return;
    }
    // The dataset is written atomically on its own (it is large), and first: if it fails (a
    // full disk), nothing else is written; if the rest fails, it is removed again.
    const std::string dataset = (std::filesystem::path(out_dir) / "dataset.bin").string();
    const bool existed = std::filesystem::exists(dataset);
    CheckOutputDir(out_dir);
    std::filesystem::create_directories(out_dir);
    imagination::WriteDataset(dataset, header, samples);
    try {
      out.Commit();
    } catch (...) {
      if (!existed) std::filesystem::remove(dataset);
      throw;
    }
    std::fprintf(stderr, "imaginav-dataset: wrote %s/dataset.bin (%zu samples)\n", out_dir.c_str(),
                 samples.size());
  });
}
