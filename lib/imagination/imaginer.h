// Imaginer: runs a trained U-Net on an egocentric observation and post-processes it as the
// paper does: mask = 31 x 31 Gaussian (sigma 5 px) convolved over the observed object hits
// (OpenCV), normalised to peak 1; result = mask x probability; occupied where result > theta.
// theta, sigma and the kernel come from the model metadata unless overridden: imaginav-train
// calibrates them on the validation split (the paper's sigma of 5 px removes most of each table
// top, which reaches up to 1.4 m from the legs, and all of the 100 x 100 window's unobserved
// border; a calibrated wider mask keeps the paper's scheme and what the network imagines).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/grid2d.h"
#include "core/options.h"
#include "imagination/model_info.h"
#include "imagination/network.h"

namespace imaginav::imagination {

// The post-processing of the network's probabilities:
//   calibrated  the model's own mask and threshold, from its metadata (imaginav-train picks
//               them on the model's validation maps)
//   paper       the original code's: the object hits dilated by a 6 x 6 square, convolved with
//               a 31 x 31 Gaussian of sigma 5 px (PaperMask), threshold 0.2
//   none        no mask (1 everywhere), threshold 0.5
// A threshold, mask sigma or mask kernel given in ImaginerOptions overrides the choice's.
enum class PostProcessing { kCalibrated, kPaper, kNone };
// calibrated, paper, none: the names in the enum's order (the option tables take them).
const std::vector<std::string>& PostProcessingNames();
const char* PostProcessingName(PostProcessing p);
// Parses calibrated | paper | none; throws ValidationError naming `field`.
PostProcessing ParsePostProcessing(const std::string& text, const std::string& field);

struct ImaginerOptions {
  int threads = 1;  // intra-op threads [1, 64]
  PostProcessing postprocess = PostProcessing::kCalibrated;
  double threshold = NAN;  // NaN: the model's; else (0, 1)
  bool fold_batch_norm = true;
  int mask_kernel = 0;      // Gaussian kernel size [px], odd; 0: the model's
  double mask_sigma = NAN;  // [px], > 0; NaN: the model's
  // The thresholded occupancy eroded by a disk of this radius [cells] (0: not eroded). Cells
  // beyond the window's border count as occupied, so an object cut by the border keeps its edge.
  int erode = 0;
  Precision precision = Precision::kFp32;  // inference arithmetic (network.h)
  // The numeric and boolean fields (postprocess and precision are set from the episode's text
  // options).
  void Declare(OptionTable& t);
  void Validate() const;
};

struct Imagination {
  GridF raw;       // network probability per cell
  GridF mask;      // the mask in [0, 1] (all 0 without object hits)
  GridF result;    // mask x raw
  Grid8 occupied;  // result > threshold (0/1)
};

// The calibrated masks: a 0/1 hit grid convolved with a Gaussian (zero outside the grid) and
// scaled to peak 1.
GridF GaussianHitMask(const Grid8& hits, int kernel = 31, double sigma = 5.0);
// The paper's mask, as its code makes it: the hits dilated by a 6 x 6 square (OpenCV's anchor,
// cells -2..+3 of each hit), then convolved with a normalised Gaussian (OpenCV's default
// reflecting border), not rescaled: an isolated hit peaks near 0.2, a cluster of hits near 1.
GridF PaperMask(const Grid8& hits, int kernel = 31, double sigma = 5.0);

class Imaginer {
 public:
  // Loads NAME.pt and NAME.yaml; throws InputError for missing, corrupted or mismatching files.
  explicit Imaginer(const std::string& model_path, ImaginerOptions options = {});
  // The same from the model's files, already read.
  explicit Imaginer(const ModelFiles& files, ImaginerOptions options = {});
  const ModelInfo& info() const { return info_; }
  // The post-processing in use: the options' values, or the model's calibrated ones.
  double threshold() const { return threshold_; }
  double mask_sigma() const { return options_.mask_sigma; }  // NaN: no mask
  int mask_kernel() const { return options_.mask_kernel; }   // 0: no mask
  int erode() const { return options_.erode; }               // 0: not eroded
  PostProcessing postprocess() const { return options_.postprocess; }
  const std::string& path() const { return path_; }
  // `labels`: the observation labels (sensing::Label) the model declares (info().observation),
  // or already embedded in the network's window; the result has the model's output size.
  // Throws ValidationError naming the model and observation.size on another size.
  Imagination Run(const Grid8& labels) const;
  // Post-processing alone, on a given probability grid (shared with baselines and tests).
  Imagination PostProcess(const Grid8& labels, GridF raw) const;

 private:
  std::string path_;
  ModelInfo info_;
  ImaginerOptions options_;
  double threshold_;
  Network net_;
};

}  // namespace imaginav::imagination
