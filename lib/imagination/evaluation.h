// Evaluation of imagination models and baselines on a seeded set of poses from evaluation maps
// (the paper's Table II and more): per model the imagination pixels, in-object and
// out-of-object pixels against the normal ground truth, the in-object share, and IoU /
// precision / recall / F1 against its own and the normal truth; `dilate` (the laser's object
// hits dilated by a disk) and `none` (hits only) as baselines for each window and truth.
// The dilation radii were chosen on the dev maps (maps/dev, 60 poses per map, seed 11, the
// best IoU against each column's own truth for radii 1..40 px: `imaginav-eval --choose-dilate`),
// never on the maps an evaluation reports.
#pragma once

#include <array>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/options.h"
#include "core/progress.h"
#include "imagination/imaginer.h"
#include "world/map.h"

namespace imaginav::imagination {

// The radii chosen on the dev maps (see above); the navigation agent `dilate` uses the first.
constexpr std::array<int, 4> kDevDilateRadiusPx = {7, 10, 24, 25};

struct EvaluationOptions {
  int samples = 200;            // poses per map, [1, 100000]
  unsigned long long seed = 7;  // map m uses seed * 1000 + m
  int examples = 4;             // example rows of the examples figure, [0, 100]
  // The `dilate` radius [px] of the columns dilate60, dilate60ext, dilate100, dilate100ext.
  std::array<int, 4> dilate_radius_px = kDevDilateRadiusPx;
  bool choose_dilate = false;  // instead: the best radius on this set, up to max_radius
  int max_radius = 12;         // largest dilation radius tried then [px], [1, 50]
  bool paper_columns = true;   // the paper's Table II beside ours (only on the paper's maps)
  // One per model given to Evaluate: the name its columns take (an experiment's column running
  // a model with its own options); empty, or "" for a model: the model's own name.
  std::vector<std::string> names;
  // samples, examples and max_radius (core/options.h); the tool gives the rest.
  void Declare(OptionTable& t);
  void Validate() const;
};

// The columns of table_imagination.csv: a model NAME with `postprocess: paper` is
// "NAME+postprocess_paper", with `none` "NAME+postprocess_none" (the calibrated one is NAME), and
// the paper's published figure for NAME is "paper:NAME", as in the navigation tables.
std::string PostProcessedColumn(const std::string& name, PostProcessing p);
std::string PublishedColumn(const std::string& name);
// A column of a table written before those names (NAME:paper, NAME:none, NAME_paper) as it is
// named now; any other name unchanged. Comparisons and the docs read old tables through it.
std::string CurrentImaginationColumn(const std::string& name);

struct Evaluation {
  std::string table_csv;         // table_imagination.csv
  cv::Mat examples;              // rows of truth, scan, mask, raw, result (empty when examples = 0)
  std::vector<cv::Mat> per_map;  // per map: one window per model, imagination over the truth,
                                 // with its IoU, in a grid three panels wide
  std::vector<std::string> per_map_pose;  // per map: the pose those panels show, in words
};

Evaluation Evaluate(const std::vector<const world::Map*>& maps,
                    const std::vector<const Imaginer*>& models, const EvaluationOptions& options,
                    Progress* progress = nullptr);

}  // namespace imaginav::imagination
