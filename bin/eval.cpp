// imaginav-eval: Table II of the paper and more, on a seeded evaluation set from the test maps:
// per model the imagination pixels, in-object and out-of-object pixels, the in-object share,
// and IoU / precision / recall / F1 against its own and the normal ground truth; the same for
// the baselines `dilate` (best radius) and `none` (hits only).
#include <map>

#include "bin/common.h"
#include "core/io.h"
#include "imagination/dataset.h"
#include "imagination/figure.h"
#include "imagination/imaginer.h"
#include "imagination/metrics.h"
#include "sensing/egocentric.h"

using namespace imaginav;
using namespace imaginav::imagination;

namespace {

struct Column {
  std::string name;
  int size = 60;
  bool extended = false;
  double threshold = NAN;
  int radius = -1;
  Confusion own, normal;
  Confusion raw_own;  // models only: raw probability > 0.5, without the mask
};

// The paper's Table II (pixels over its three evaluation scenarios).
struct PaperRow {
  double pixels, in_object, out_object;
};
const std::map<std::string, PaperRow> kPaper = {{"unet60", {32570, 23616, 8954}},
                                                {"unet60ext", {36529, 24322, 12207}},
                                                {"unet100", {32391, 21737, 10654}},
                                                {"unet100ext", {37754, 26110, 11644}}};

std::vector<std::uint8_t> Input(const DatasetSample& s, int size) {
  return size == kIn ? s.labels : s.Input100();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app(
      "Evaluates imagination models and baselines on seeded poses from the test maps;\n"
      "writes table_imagination.csv and examples.png.",
      "imaginav-eval");
  std::vector<std::string> models, map_paths;
  std::string out_dir;
  int samples = 200, examples = 4, max_radius = 12;
  unsigned long long seed = 7;
  int threads = 1;
  app.add_option("--models", models, "model files models/NAME.pt")->required();
  app.add_option("--maps", map_paths, "evaluation maps")->required();
  app.add_option("--samples", samples, "poses per map");
  app.add_option("--seed", seed, "seed of the evaluation set");
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--examples", examples, "example rows in examples.png");
  app.add_option("--max-radius", max_radius, "largest dilation radius tried by `dilate` [px]");
  app.add_option("--threads", threads, "intra-op threads");

  return RunTool(app, argc, argv, [&] {
    RequireIntRange("command line", "--samples", samples, 1, 100000);
    RequireIntRange("command line", "--examples", examples, 0, 100);
    RequireIntRange("command line", "--max-radius", max_radius, 1, 50);
    CheckOutputDir(out_dir);
    std::vector<world::Map> maps;
    for (const auto& p : map_paths) maps.push_back(tools::LoadMap(p));
    ImaginerOptions io;
    io.threads = threads;
    std::vector<Imaginer> imaginers;
    for (const auto& m : models) imaginers.emplace_back(m, io);

    // The evaluation set: `samples` poses per map, each map with its own seed.
    std::vector<DatasetSample> set;
    for (size_t m = 0; m < maps.size(); ++m) {
      DatasetOptions o;
      o.samples = samples;
      o.seed = seed * 1000 + m;
      auto part = GenerateDataset({&maps[m]}, o);
      for (auto& s : part) s.map = static_cast<int>(m);
      set.insert(set.end(), part.begin(), part.end());
    }

    std::vector<Column> cols;
    for (const auto& im : imaginers)
      cols.push_back(
          {im.info().name, im.info().size, im.info().extended, im.threshold(), -1, {}, {}, {}});
    Progress progress("imaginav-eval", static_cast<long long>(set.size()));
    std::vector<cv::Mat> rows;
    for (size_t i = 0; i < set.size(); ++i) {
      const DatasetSample& s = set[i];
      for (size_t k = 0; k < imaginers.size(); ++k) {
        Column& c = cols[k];
        Grid8 labels(c.size, c.size, 0.05, Point2(0, 0));
        labels.data() = Input(s, c.size);
        const Imagination im = imaginers[k].Run(labels);
        c.own.Add(im.occupied.data(), s.Truth(c.size, c.extended));
        c.normal.Add(im.occupied.data(), s.Truth(c.size, false));
        std::vector<std::uint8_t> raw(im.raw.size());
        for (size_t p = 0; p < raw.size(); ++p) raw[p] = im.raw.data()[p] > 0.5f;
        c.raw_own.Add(raw, s.Truth(c.size, c.extended));
        if (static_cast<int>(i) % std::max<size_t>(1, set.size() / std::max(1, examples)) == 0 &&
            static_cast<int>(rows.size()) < examples * static_cast<int>(imaginers.size())) {
          Grid8 gt(c.size, c.size, 0.05, Point2(0, 0));
          gt.data() = s.Truth(c.size, c.extended);
          rows.push_back(FigureRow({{c.name + " truth", MaskPanel(gt)},
                                    {"semantic scan", LabelPanel(labels)},
                                    {"mask", ProbabilityPanel(im.mask)},
                                    {"raw", ProbabilityPanel(im.raw)},
                                    {"result", MaskPanel(im.occupied)}},
                                   c.size == 60 ? 3 : 2));
        }
      }
      progress.Update(static_cast<long long>(i + 1));
    }
    progress.Finish();

    // Baselines for each window and truth: `dilate` at its best radius, `none` (hits only).
    for (int size : {60, 100})
      for (bool ext : {false, true}) {
        Column best;
        for (int r = 1; r <= max_radius; ++r) {
          Column c{
              "dilate" + std::to_string(size) + (ext ? "ext" : ""), size, ext, NAN, r, {}, {}, {}};
          for (const auto& s : set) {
            const auto pred = DilatedHits(Input(s, size), size, r);
            c.own.Add(pred, s.Truth(size, ext));
            c.normal.Add(pred, s.Truth(size, false));
          }
          if (best.radius < 0 || c.own.IoU() > best.own.IoU()) best = c;
        }
        cols.push_back(best);
      }
    for (int size : {60, 100}) {
      Column c{"none" + std::to_string(size), size, false, NAN, 0, {}, {}, {}};
      for (const auto& s : set) {
        const auto pred = DilatedHits(Input(s, size), size, 0);
        c.own.Add(pred, s.Truth(size, false));
        c.normal.Add(pred, s.Truth(size, false));
      }
      cols.push_back(c);
    }

    std::vector<std::string> header = {"metric"};
    for (const auto& c : cols) {
      header.push_back(c.name);
      if (kPaper.count(c.name)) header.push_back(c.name + "_paper");
    }
    CsvWriter csv(header);
    auto row = [&](const std::string& metric, auto ours, auto paper) {
      csv.Col(metric);
      for (const auto& c : cols) {
        const double v_ours = ours(c);
        if (std::isnan(v_ours))
          csv.Col("");
        else
          csv.Col(v_ours);
        if (kPaper.count(c.name)) {
          const double v = paper(kPaper.at(c.name));
          if (std::isnan(v))
            csv.Col("");
          else
            csv.Col(v);
        }
      }
      csv.EndRow();
    };
    auto none = [](const PaperRow&) { return NAN; };
    row(
        "imagination_pixels", [](const Column& c) { return c.normal.Predicted(); },
        [](const PaperRow& p) { return p.pixels; });
    row(
        "in_object_pixels", [](const Column& c) { return c.normal.tp; },
        [](const PaperRow& p) { return p.in_object; });
    row(
        "out_of_object_pixels", [](const Column& c) { return c.normal.fp; },
        [](const PaperRow& p) { return p.out_object; });
    row(
        "in_object_share", [](const Column& c) { return c.normal.Precision(); },
        [](const PaperRow& p) { return p.in_object / p.pixels; });
    row(
        "iou_own", [](const Column& c) { return c.own.IoU(); }, none);
    row(
        "precision_own", [](const Column& c) { return c.own.Precision(); }, none);
    row(
        "recall_own", [](const Column& c) { return c.own.Recall(); }, none);
    row(
        "f1_own", [](const Column& c) { return c.own.F1(); }, none);
    row(
        "iou_own_raw_unmasked",
        [](const Column& c) {
          return c.raw_own.tp + c.raw_own.fp + c.raw_own.fn > 0 ? c.raw_own.IoU() : NAN;
        },
        none);
    row(
        "iou_normal", [](const Column& c) { return c.normal.IoU(); }, none);
    row(
        "precision_normal", [](const Column& c) { return c.normal.Precision(); }, none);
    row(
        "recall_normal", [](const Column& c) { return c.normal.Recall(); }, none);
    row(
        "f1_normal", [](const Column& c) { return c.normal.F1(); }, none);
    row(
        "window", [](const Column& c) { return static_cast<double>(c.size); }, none);
    row(
        "truth_extended", [](const Column& c) { return c.extended ? 1.0 : 0.0; }, none);
    row(
        "threshold", [](const Column& c) { return c.threshold; }, none);
    row(
        "dilate_radius_px", [](const Column& c) { return static_cast<double>(c.radius); }, none);
    row(
        "samples", [&](const Column&) { return static_cast<double>(set.size()); }, none);

    OutputSet out(out_dir);
    out.Add("table_imagination.csv", csv.str());
    if (!rows.empty()) out.Add("examples.png", EncodePng(StackRows(rows)));
    out.Add("run.yaml", RunMetadataYaml(app));
    out.Commit();
    std::fprintf(stderr, "imaginav-eval: wrote %s/table_imagination.csv\n", out_dir.c_str());
  });
}
