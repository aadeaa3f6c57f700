#include "imagination/evaluation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/io.h"
#include "core/options.h"
#include "core/paper.h"
#include "imagination/dataset.h"
#include "imagination/figure.h"
#include "imagination/metrics.h"
#include "sensing/egocentric.h"

namespace imaginav::imagination {

void EvaluationOptions::Declare(OptionTable& t) {
  t.Integer("samples", samples, Range::Closed(1, 100000), "poses per map")
      .Integer("examples", examples, Range::Closed(0, 100), "example rows in examples.png")
      .Integer("max_radius", max_radius, Range::Closed(1, 50),
               "largest dilation radius tried with --choose-dilate [px of 0.05 m]");
}

void EvaluationOptions::Validate() const {
  const std::string o = "evaluation options";
  ValidateDeclared(*this, o);
  for (const int r : dilate_radius_px) RequireIntRange(o, "dilate_radius_px", r, 0, 50);
}

namespace {

struct Column {
  std::string name;
  int size = 60;
  bool extended = false;
  double threshold = NAN;
  double mask_sigma = NAN;  // models: the mask's sigma [px]; NaN without a mask
  int radius = -1;
  Confusion own, normal;
  Confusion raw_own;  // models only: raw probability > 0.5, without the mask
};

std::vector<std::uint8_t> Input(const DatasetSample& s, int size) {
  return size == kIn ? s.labels : s.Input100();
}

// Truth light blue, imagination red, both purple; row 0 = top of the grid.
cv::Mat OverlayPanel(const std::vector<std::uint8_t>& truth, const Grid8& imagined) {
  const int n = imagined.width();
  cv::Mat img(n, n, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int iy = 0; iy < n; ++iy)
    for (int ix = 0; ix < n; ++ix) {
      const bool t = truth[static_cast<size_t>(iy) * n + ix] != 0, p = imagined.at(ix, iy) != 0;
      cv::Vec3b c(255, 255, 255);
      if (t && p)
        c = kOverlayBoth;
      else if (t)
        c = kOverlayMissed;
      else if (p)
        c = kOverlayFalse;
      img.at<cv::Vec3b>(n - 1 - iy, ix) = c;
    }
  return img;
}

// The evaluation set: `samples` poses per map, each map with its own seed; with history when
// `memory_s` > 0 (a model sees a memory or a 100 x 100 scan).
std::vector<DatasetSample> EvaluationSet(const std::vector<const world::Map*>& maps,
                                         const EvaluationOptions& opt, double memory_s) {
  std::vector<DatasetSample> set;
  for (size_t m = 0; m < maps.size(); ++m) {
    DatasetOptions o;
    o.samples = opt.samples;
    o.seed = opt.seed * 1000 + m;
    o.memory_s = memory_s;
    auto part = GenerateDataset({maps[m]}, o);
    for (auto& s : part) s.map = static_cast<int>(m);
    set.insert(set.end(), part.begin(), part.end());
  }
  return set;
}

// Fig. 6: per map, the pose whose 60x60 scan returns from the most object cells (legs).
std::vector<size_t> ExamplePoses(const std::vector<DatasetSample>& set, size_t maps) {
  std::vector<size_t> example(maps, 0);
  std::vector<long> example_cells(maps, -1);
  for (size_t i = 0; i < set.size(); ++i) {
    const auto& labels = set[i].labels;
    const long n = std::count_if(labels.begin(), labels.end(), [](std::uint8_t l) {
      return l == sensing::kChair || l == sensing::kTable;
    });
    const size_t m = static_cast<size_t>(set[i].map);
    if (n > example_cells[m]) {
      example_cells[m] = n;
      example[m] = i;
    }
  }
  return example;
}

// Every model on every pose: its confusion counts, the per-map panels and the example rows.
struct ModelRun {
  std::vector<Column> cols;
  std::vector<std::vector<std::pair<std::string, cv::Mat>>> per_map;
  std::vector<const DatasetSample*> per_map_sample;  // the pose the panels show
  std::vector<cv::Mat> rows;
};

// IoU of an imagination against a truth (1 when both are empty).
double PanelIou(const Grid8& occupied, const std::vector<std::uint8_t>& truth) {
  long both = 0, either = 0;
  for (size_t k = 0; k < truth.size(); ++k) {
    const bool a = occupied.data()[k] != 0, b = truth[k] != 0;
    both += a && b;
    either += a || b;
  }
  return either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either);
}

}  // namespace

std::string PostProcessedColumn(const std::string& name, PostProcessing p) {
  return p == PostProcessing::kCalibrated ? name : name + "+postprocess_" + PostProcessingName(p);
}

std::string PublishedColumn(const std::string& name) { return "paper:" + name; }

std::string CurrentImaginationColumn(const std::string& name) {
  auto ends = [&](const std::string& suffix) {
    return name.size() > suffix.size() &&
           name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  const std::string stem = name.substr(0, name.rfind(ends("_paper") ? '_' : ':'));
  if (ends(":paper")) return PostProcessedColumn(stem, PostProcessing::kPaper);
  if (ends(":none")) return PostProcessedColumn(stem, PostProcessing::kNone);
  if (ends("_paper") && paper::TableII(stem)) return PublishedColumn(stem);
  return name;
}

namespace {

ModelRun RunModels(const std::vector<DatasetSample>& set, double memory_s, size_t maps,
                   const std::vector<const Imaginer*>& models,
                   const std::vector<std::string>& names, int examples, Progress* progress) {
  ModelRun run;
  run.per_map.resize(maps);
  run.per_map_sample.assign(maps, nullptr);
  const std::vector<size_t> example = ExamplePoses(set, maps);
  for (size_t k = 0; k < models.size(); ++k) {
    const Imaginer& im = *models[k];
    const std::string& name = k < names.size() && !names[k].empty() ? names[k] : im.info().name;
    run.cols.push_back({PostProcessedColumn(name, im.postprocess()),
                        im.info().OutputSize(),
                        im.info().extended,
                        im.threshold(),
                        im.mask_kernel() == 0 ? NAN : im.mask_sigma(),
                        -1,
                        {},
                        {},
                        {}});
  }
  for (size_t i = 0; i < set.size(); ++i) {
    const DatasetSample& s = set[i];
    GridF raw;
    for (size_t k = 0; k < models.size(); ++k) {
      Column& c = run.cols[k];
      const ModelInfo& info = models[k]->info();
      Grid8 labels(info.size, info.size, 0.05, Point2(0, 0));
      labels.data() = s.Observation(info.observation, info.size, memory_s, info.name);
      // The same network as the column before (another post-processing): its probabilities,
      // unless they are the centre of a wider window (the mask is made over the whole window).
      const bool same =
          k > 0 && models[k]->path() == models[k - 1]->path() && info.OutputSize() == info.size;
      const Imagination im = same ? models[k]->PostProcess(labels, raw) : models[k]->Run(labels);
      raw = im.raw;
      if (i == example[static_cast<size_t>(s.map)]) {
        auto& panels = run.per_map[static_cast<size_t>(s.map)];
        if (panels.empty()) {
          Grid8 scan(kBig, kBig, 0.05, Point2(0, 0));
          scan.data() = s.Input100();
          panels.emplace_back("semantic scan", LabelPanel(scan));
          run.per_map_sample[static_cast<size_t>(s.map)] = &s;
        }
        char iou[32];
        std::snprintf(iou, sizeof iou, " IoU %.2f",
                      PanelIou(im.occupied, s.Truth(c.size, c.extended)));
        panels.emplace_back(c.name + iou, OverlayPanel(s.Truth(c.size, c.extended), im.occupied));
      }
      c.own.Add(im.occupied.data(), s.Truth(c.size, c.extended));
      c.normal.Add(im.occupied.data(), s.Truth(c.size, false));
      std::vector<std::uint8_t> raw(im.raw.size());
      for (size_t p = 0; p < raw.size(); ++p) raw[p] = im.raw.data()[p] > 0.5f;
      c.raw_own.Add(raw, s.Truth(c.size, c.extended));
      if (static_cast<int>(i) % std::max<size_t>(1, set.size() / std::max(1, examples)) == 0 &&
          static_cast<int>(run.rows.size()) < examples * static_cast<int>(models.size())) {
        Grid8 gt(c.size, c.size, 0.05, Point2(0, 0));
        gt.data() = s.Truth(c.size, c.extended);
        run.rows.push_back(FigureRow({{c.name + " truth", MaskPanel(gt)},
                                      {"semantic scan",  // the observation over the output
                                       LabelPanel(sensing::CentreCrop(labels, c.size))},
                                      {"mask", ProbabilityPanel(im.mask)},
                                      {"raw", ProbabilityPanel(im.raw)},
                                      {"result", MaskPanel(im.occupied)}},
                                     c.size == 60 ? 3 : 2));
      }
    }
    if (progress) progress->Update(static_cast<long long>(i) + 1);
  }
  if (progress) progress->Finish();
  return run;
}

// Baselines for each window and truth: `dilate` at its radius (or the best on this set when
// choosing), `none` (hits only).
std::vector<Column> Baselines(const std::vector<DatasetSample>& set, const EvaluationOptions& o) {
  std::vector<Column> cols;
  size_t column = 0;
  for (int size : {60, 100})
    for (bool ext : {false, true}) {
      Column best;
      const int fixed = o.dilate_radius_px[column++];
      for (int r = o.choose_dilate ? 1 : fixed; r <= (o.choose_dilate ? o.max_radius : fixed);
           ++r) {
        Column c{"dilate" + std::to_string(size) + (ext ? "ext" : ""),
                 size,
                 ext,
                 NAN,
                 NAN,
                 r,
                 {},
                 {},
                 {}};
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
    Column c{"none" + std::to_string(size), size, false, NAN, NAN, 0, {}, {}, {}};
    for (const auto& s : set) {
      const auto pred = DilatedHits(Input(s, size), size, 0);
      c.own.Add(pred, s.Truth(size, false));
      c.normal.Add(pred, s.Truth(size, false));
    }
    cols.push_back(c);
  }
  return cols;
}

// table_imagination.csv: one column per model and baseline (with the paper's where it has one).
std::string TableCsv(const std::vector<Column>& cols, size_t samples, bool paper_columns) {
  std::vector<std::string> header = {"metric"};
  auto paper_of = [&](const std::string& name) {
    return paper_columns ? paper::TableII(name) : nullptr;
  };
  for (const auto& c : cols) {
    header.push_back(c.name);
    if (paper_of(c.name)) header.push_back(PublishedColumn(c.name));
  }
  CsvWriter csv(header);
  auto row = [&](const std::string& metric, auto ours, auto paper_value) {
    csv.Col(metric);
    for (const auto& c : cols) {
      const double v_ours = ours(c);
      if (std::isnan(v_ours))
        csv.Col("");
      else
        csv.Col(v_ours);
      if (const paper::Imagination* p = paper_of(c.name)) {
        const double v = paper_value(*p);
        if (std::isnan(v))
          csv.Col("");
        else
          csv.Col(v);
      }
    }
    csv.EndRow();
  };
  auto none = [](const paper::Imagination&) { return NAN; };
  row(
      "imagination_pixels", [](const Column& c) { return c.normal.Predicted(); },
      [](const paper::Imagination& p) { return p.pixels; });
  row(
      "in_object_pixels", [](const Column& c) { return c.normal.tp; },
      [](const paper::Imagination& p) { return p.in_object; });
  row(
      "out_of_object_pixels", [](const Column& c) { return c.normal.fp; },
      [](const paper::Imagination& p) { return p.out_object; });
  row(
      "in_object_share", [](const Column& c) { return c.normal.Precision(); },
      [](const paper::Imagination& p) { return p.in_object / p.pixels; });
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
      "mask_sigma_px", [](const Column& c) { return c.mask_sigma; }, none);
  row(
      "dilate_radius_px", [](const Column& c) { return static_cast<double>(c.radius); }, none);
  row(
      "samples", [&](const Column&) { return static_cast<double>(samples); }, none);

  return csv.str();
}

}  // namespace

Evaluation Evaluate(const std::vector<const world::Map*>& maps,
                    const std::vector<const Imaginer*>& models, const EvaluationOptions& opt,
                    Progress* progress) {
  opt.Validate();
  // A model that sees a memory or the 100 x 100 scan needs poses with history: then every model
  // and baseline is judged on those poses (one memory length for all).
  double memory_s = 0.0;
  bool history = false;
  for (const Imaginer* m : models) {
    const sensing::ObservationSpec& ob = m->info().observation;
    if (ob.kind == sensing::ObservationKind::kScan && ob.size == kIn) continue;
    history = true;
    if (ob.kind != sensing::ObservationKind::kMemory) continue;
    if (memory_s > 0 && ob.memory_s != memory_s)
      throw ValidationError(m->info().name, "observation.memory_s", FormatValue(ob.memory_s),
                            "one evaluation takes one memory length, and another model has " +
                                FormatValue(memory_s) + " s");
    memory_s = ob.memory_s;
  }
  if (history && memory_s == 0) memory_s = 4.0;  // 100 x 100 scans alone: any history holds them
  const std::vector<DatasetSample> set = EvaluationSet(maps, opt, memory_s);
  IMAGINAV_CHECK(opt.names.empty() || opt.names.size() == models.size(),
                 "one column name per model");
  ModelRun run = RunModels(set, memory_s, maps.size(), models, opt.names, opt.examples, progress);
  for (Column& c : Baselines(set, opt)) run.cols.push_back(std::move(c));
  Evaluation result;
  result.table_csv = TableCsv(run.cols, set.size(), opt.paper_columns);
  if (!run.rows.empty()) result.examples = StackRows(run.rows);
  for (size_t m = 0; m < run.per_map.size(); ++m) {
    const auto& panels = run.per_map[m];
    const DatasetSample* s = run.per_map_sample[m];
    result.per_map.push_back(panels.empty() ? cv::Mat() : FigureGrid(panels, 3, 180, s->theta));
    char pose[96] = "";
    if (s)
      std::snprintf(pose, sizeof pose, "pose (%.2f m, %.2f m, %.0f deg)", s->x, s->y,
                    s->theta * 180.0 / M_PI);
    result.per_map_pose.emplace_back(pose);
  }
  return result;
}

}  // namespace imaginav::imagination
