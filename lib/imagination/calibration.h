// The calibration of a model's post-processing: the mask sigma and threshold with the best pooled
// IoU on the validation samples (imaginav-train, and --calibrate-only). The grid: no mask and
// Gaussian hit masks of sigma 5, 10, 20 and 40 px (kernel 6 sigma + 1; the paper's 31 for 5 px),
// doubled while the best lies on the widest, up to 640 px, so the optimum is never the edge of
// the search unless the edge is that large (a mask that wide is flat over the window: no mask,
// which is searched too); thresholds 0.005 to 0.9. The paper's post-processing (5 px, 31, 0.2)
// and the raw network (no mask, 0.5) are points of it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/grid2d.h"
#include "imagination/dataset_format.h"
#include "imagination/model_info.h"
#include "imagination/train.h"

namespace imaginav::imagination {

// The thresholds searched, ascending.
const std::vector<double>& CalibrationThresholds();
// The mask kernel of a sigma [px]: 31 for 5 px (the paper's), else 2 round(3 sigma) + 1.
int MaskKernelFor(double sigma);

// What the network saw and predicted on the calibration samples.
struct CalibrationSample {
  GridF raw;                        // the network's probabilities (output window)
  Grid8 hits;                       // the observation's object hits (observation window)
  std::vector<std::uint8_t> truth;  // output window, row-major, 0/1
};

struct CalibrationGrid {
  std::vector<double> sigmas;            // searched; 0 stands for no mask
  std::vector<std::vector<double>> iou;  // [sigma][threshold], pooled over the samples
  double none_iou = 0;                   // raw probability > 0.5, no mask
  double paper_iou = 0;                  // the paper's post-processing (PaperMask, 0.2)
};

// The grid of pooled IoUs over `samples` (all of one output size; the observation window is
// centred on it).
CalibrationGrid SearchCalibration(const std::vector<CalibrationSample>& samples);

// The best point of the grid: the first in (no mask, then widening masks; thresholds ascending)
// with the highest IoU, so that a mask must be strictly better to be chosen.
struct CalibrationChoice {
  double sigma = 0, threshold = 0.5, iou = 0;
  int kernel = 0;  // 0: no mask
};
CalibrationChoice BestCalibration(const CalibrationGrid& grid);

// Runs `model` (post-processing off) on the `samples` of `data` as `options` builds their
// observations and truth (the model's window and output), searches the grid and records the
// choice and the search in `info` (threshold, mask, val_iou_post, calibration). Prints each grid
// point to stderr when `verbose`.
void CalibrateModel(const std::string& model, const DatasetReader& data,
                    const TrainOptions& options, const std::vector<size_t>& samples,
                    ModelInfo& info, bool verbose);

}  // namespace imaginav::imagination
