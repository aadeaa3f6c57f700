// imaginav-dataset: samples poses near objects, casts noisy semantic scans, and writes the
// egocentric inputs with their four ground truths to one binary dataset file.
#include "imagination/dataset.h"

#include <unistd.h>

#include <filesystem>

#include "bin/common.h"
#include "core/io.h"

using namespace imaginav;
namespace fs = std::filesystem;

namespace {

struct Args {
  std::vector<std::string> map_paths;
  std::string out_dir, format = "bin", from;
  int dump = 0;
  imagination::DatasetOptions o;
};

void AddFlags(CLI::App& app, Args& a) {
  auto* maps_opt = app.add_option("--maps", a.map_paths, "map files (YAML)");
  app.add_option("--format", a.format,
                 "bin (DIR/dataset.bin, what imaginav-train reads), npz (DIR/dataset.npz: the same "
                 "samples as NumPy arrays, docs/pytorch.md) or both");
  app.add_option("--from", a.from,
                 "convert this existing dataset.bin (or its folder) to DIR/dataset.npz instead of "
                 "generating one")
      ->excludes(maps_opt);
  app.add_option("--out", a.out_dir, "output folder")->required();
  app.add_option("--seed", a.o.seed, "seed");
  app.add_option("--dump-pgm", a.dump, "write the first K samples as PGM for inspection");
  // The dataset's options from their declarations (docs/options.md); the laser's as everywhere.
  tools::AddFieldFlags(app, tools::FieldsOf(a.o, ""), "Dataset options", tools::LaserFormerFlags());
  tools::AddOptionsTableFlag(
      app, [&a] { return tools::FieldsOf(a.o, ""); }, "the dataset's options");
}

// --from: the samples of an existing dataset.bin as DIR/dataset.npz.
void Convert(Args& a, const CLI::App& app) {
  if (a.format == "bin")
    throw ValidationError("command line", "--format", a.format,
                          "--from converts to npz: give --format npz");
  if (fs::is_directory(a.from)) a.from = (fs::path(a.from) / "dataset.bin").string();
  const imagination::DatasetReader data(a.from);
  // Its run.yaml would describe the conversion in the dataset's own folder.
  std::error_code ec;
  if (fs::equivalent(fs::absolute(a.from).parent_path(), a.out_dir, ec))
    throw ValidationError(
        "command line", "--out", a.out_dir,
        "holds the input " + a.from + "; write the conversion into a folder of its own");
  std::vector<imagination::DatasetSample> samples;
  samples.reserve(data.size());
  Progress progress("imaginav-dataset " + a.from, static_cast<long long>(data.size()));
  for (size_t i = 0; i < data.size(); ++i) {
    samples.push_back(data.Get(i));
    progress.Update(static_cast<long long>(i) + 1);
  }
  progress.Finish();
  OutputSet out(a.out_dir);
  out.Add("dataset.npz", imagination::DatasetNpz(data.header(), samples));
  out.Add("dataset.npz.md", imagination::DatasetNpzReadme());
  out.Add("run.yaml", RunMetadataYaml(app));
  out.RefuseOverwriting({a.from}, "--out");
  out.Commit();
  std::fprintf(stderr, "imaginav-dataset: wrote %s/dataset.npz (%zu samples of %s)\n",
               a.out_dir.c_str(), samples.size(), a.from.c_str());
}

// The samples are held in memory and the file is built there too: refuses what cannot fit.
void CheckMemory(const imagination::DatasetOptions& o) {
  const double per_sample =
      2.0 * (3 * imagination::kIn * imagination::kIn +
             (o.memory_s > 0 ? 4 : 2) * imagination::kBig * imagination::kBig);
  const double ram = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * sysconf(_SC_PAGE_SIZE);
  if (static_cast<double>(o.samples) * per_sample <= 0.75 * ram) return;
  char why[200];
  std::snprintf(why, sizeof why,
                "needs about %.1f GB in memory, more than 75 %% of this machine's %.1f GB",
                o.samples * per_sample / 1e9, ram / 1e9);
  throw ValidationError("command line", "--samples", std::to_string(o.samples), why);
}

// The first `count` samples as PGM images, for inspection.
void AddDumps(const std::vector<imagination::DatasetSample>& samples, int count, OutputSet& out) {
  auto grid = [](const std::vector<std::uint8_t>& cells, int size, bool labels) {
    Grid8 g(size, size, 0.05, Point2(0, 0));
    g.data() = cells;
    if (labels)
      for (auto& v : g.data()) v = static_cast<unsigned char>(v * 60);  // labels 0..4 -> 0..240
    return g;
  };
  for (int i = 0; i < std::min<int>(count, samples.size()); ++i) {
    const auto& s = samples[i];
    char stem[32];
    std::snprintf(stem, sizeof stem, "sample%05d_", i);
    const std::string st = stem;
    out.Add(st + "input60.pgm", EncodePgm(grid(s.labels, imagination::kIn, true)));
    if (!s.memory100.empty()) {
      out.Add(st + "scan100.pgm", EncodePgm(grid(s.scan100, imagination::kBig, true)));
      out.Add(st + "memory100.pgm", EncodePgm(grid(s.memory100, imagination::kBig, true)));
    }
    out.Add(st + "gt60.pgm", EncodePgm(grid(s.gt60, 60, false), true));
    out.Add(st + "gt60ext.pgm", EncodePgm(grid(s.gt60ext, 60, false), true));
    out.Add(st + "gt100.pgm", EncodePgm(grid(s.gt100, 100, false), true));
    out.Add(st + "gt100ext.pgm", EncodePgm(grid(s.gt100ext, 100, false), true));
  }
}

// Writes DIR/dataset.bin on its own (it is large) and first: if it fails (a full disk), nothing
// else is written; if the rest fails, it is removed again.
void WriteAll(const std::string& out_dir, const imagination::DatasetHeader& header,
              const std::vector<imagination::DatasetSample>& samples, OutputSet& out) {
  const std::string dataset = (fs::path(out_dir) / "dataset.bin").string();
  const bool existed = fs::exists(dataset);
  CheckOutputDir(out_dir);
  fs::create_directories(out_dir);
  imagination::WriteDataset(dataset, header, samples);
  try {
    out.Commit();
  } catch (...) {
    if (!existed) fs::remove(dataset);
    throw;
  }
}

void Generate(Args& a, const CLI::App& app) {
  if (a.map_paths.empty())
    throw ValidationError("command line", "--maps", "", "give the map files (or --from)");
  a.o.Validate();
  a.o.jobs = tools::CapJobs(a.o.jobs, "--jobs");
  CheckMemory(a.o);
  RequireIntRange("command line", "--dump-pgm", a.dump, 0, 10000);
  CheckOutputDir(a.out_dir);
  std::vector<world::Map> maps;
  maps.reserve(a.map_paths.size());
  for (const auto& p : a.map_paths) maps.push_back(tools::LoadMap(p));
  std::vector<const world::Map*> ptrs;
  imagination::DatasetHeader header;
  header.seed = a.o.seed;
  if (a.o.memory_s > 0) {
    header.version = imagination::kDatasetVersionHistory;
    header.memory_s = a.o.memory_s;
  }
  for (const auto& m : maps) {
    ptrs.push_back(&m);
    header.maps.push_back(m.name());
  }
  Progress progress("imaginav-dataset", a.o.samples);
  const auto samples =
      imagination::GenerateDataset(ptrs, a.o, [&](long long done) { progress.Update(done); });
  progress.Finish();
  header.sample_count = static_cast<std::uint32_t>(samples.size());
  OutputSet out(a.out_dir);
  AddDumps(samples, a.dump, out);
  out.Add("run.yaml", RunMetadataYaml(app));
  if (a.format != "bin") {
    out.Add("dataset.npz", imagination::DatasetNpz(header, samples));
    out.Add("dataset.npz.md", imagination::DatasetNpzReadme());
  }
  if (a.format == "npz")
    out.Commit();
  else
    WriteAll(a.out_dir, header, samples, out);
  std::fprintf(stderr, "imaginav-dataset: wrote %s/%s (%zu samples)\n", a.out_dir.c_str(),
               a.format == "npz" ? "dataset.npz" : "dataset.bin", samples.size());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Generates a dataset file (DIR/dataset.bin) of semantic-scan inputs and ground\n"
      "truths from poses sampled near the objects of the given maps.",
      "imaginav-dataset");
  app.footer(
      "Example: imaginav-dataset --maps maps/train/*.yaml --out data/train --samples 10000 --seed "
      "1 --jobs 2\n         imaginav-dataset --from data/train --format npz --out data/npz");
  Args a;
  AddFlags(app, a);
  return RunTool(app, argc, argv, [&] {
    RequireOneOf("command line", "--format", a.format, {"bin", "npz", "both"});
    if (a.from.empty())
      Generate(a, app);
    else
      Convert(a, app);
  });
}
