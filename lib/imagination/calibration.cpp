#include "imagination/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/progress.h"
#include "core/version.h"
#include "imagination/imaginer.h"
#include "sensing/egocentric.h"

namespace imaginav::imagination {

namespace {

const std::vector<double> kSigmas = {5.0, 10.0, 20.0, 40.0};
constexpr double kMaxSigma = 640.0;

}  // namespace

const std::vector<double>& CalibrationThresholds() {
  static const std::vector<double> t = {0.005, 0.01, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.25,
                                        0.3,   0.35, 0.4,  0.45, 0.5,  0.6,  0.7, 0.8,  0.9};
  return t;
}

int MaskKernelFor(double sigma) {
  return sigma == 5.0 ? 31 : 2 * static_cast<int>(std::lround(3 * sigma)) + 1;
}

CalibrationGrid SearchCalibration(const std::vector<CalibrationSample>& samples) {
  const std::vector<double>& thresholds = CalibrationThresholds();
  const size_t nt = thresholds.size();
  CalibrationGrid g;
  // One row of the grid: sigma 0 is no mask.
  auto row = [&](double sigma) {
    std::vector<double> inter(nt, 0), uni(nt, 0);
    for (const CalibrationSample& s : samples) {
      const int out = s.raw.width(), off = (s.hits.width() - out) / 2;
      const GridF mask = sigma > 0 ? GaussianHitMask(s.hits, MaskKernelFor(sigma), sigma) : GridF();
      for (int iy = 0; iy < out; ++iy)
        for (int ix = 0; ix < out; ++ix) {
          const size_t c = static_cast<size_t>(iy) * out + ix;
          const double m = sigma > 0 ? mask.at(ix + off, iy + off) : 1.0;
          const double v = s.raw.data()[c] * m;
          for (size_t k = 0; k < nt; ++k) {
            const bool p = v > thresholds[k];
            inter[k] += p && s.truth[c];
            uni[k] += p || s.truth[c];
          }
        }
    }
    std::vector<double> iou(nt, 1.0);
    for (size_t k = 0; k < nt; ++k)
      if (uni[k] > 0) iou[k] = inter[k] / uni[k];
    g.sigmas.push_back(sigma);
    g.iou.push_back(iou);
  };
  row(0.0);
  for (double sigma : kSigmas) row(sigma);
  // Extend while the best mask is the widest searched.
  for (;;) {
    const double best = BestCalibration(g).sigma, widest = g.sigmas.back();
    if (best != widest || widest * 2 > kMaxSigma) break;
    row(widest * 2);
  }
  const size_t half = static_cast<size_t>(std::find(thresholds.begin(), thresholds.end(), 0.5) -
                                          thresholds.begin());
  g.none_iou = g.iou[0][half];
  double inter = 0, uni = 0;
  for (const CalibrationSample& s : samples) {
    const int out = s.raw.width(), off = (s.hits.width() - out) / 2;
    const GridF mask = PaperMask(s.hits);
    for (int iy = 0; iy < out; ++iy)
      for (int ix = 0; ix < out; ++ix) {
        const size_t c = static_cast<size_t>(iy) * out + ix;
        const bool p = s.raw.data()[c] * mask.at(ix + off, iy + off) > 0.2;
        inter += p && s.truth[c];
        uni += p || s.truth[c];
      }
  }
  g.paper_iou = uni > 0 ? inter / uni : 1.0;
  return g;
}

CalibrationChoice BestCalibration(const CalibrationGrid& g) {
  const std::vector<double>& thresholds = CalibrationThresholds();
  CalibrationChoice best;
  double best_iou = -1;
  for (size_t a = 0; a < g.sigmas.size(); ++a)
    for (size_t k = 0; k < thresholds.size() && k < g.iou[a].size(); ++k)
      if (g.iou[a][k] > best_iou) {
        best_iou = g.iou[a][k];
        best.sigma = g.sigmas[a];
        best.threshold = thresholds[k];
        best.kernel = g.sigmas[a] > 0 ? MaskKernelFor(g.sigmas[a]) : 0;
      }
  best.iou = best_iou;
  return best;
}

void CalibrateModel(const std::string& model, const DatasetReader& data, const TrainOptions& o,
                    const std::vector<size_t>& samples, ModelInfo& info, bool verbose) {
  ImaginerOptions io;
  io.threads = o.threads;
  io.precision = o.precision;
  io.postprocess = PostProcessing::kNone;
  const Imaginer imaginer(model, io);
  const int window = o.Window(), out = o.size;
  // The network's probabilities, the window's object hits and the truth, once per sample.
  std::vector<CalibrationSample> seen;
  Progress progress("calibration", static_cast<long long>(samples.size()));
  for (size_t j = 0; j < samples.size(); ++j) {
    const DatasetSample s = data.Get(samples[j]);
    Grid8 labels(window, window, 0.05, Point2(0, 0));
    labels.data() = s.Observation(o.observation, window, data.header().memory_s, o.data);
    seen.push_back(
        {imaginer.Run(labels).raw, sensing::ObjectHits(labels), s.Truth(out, o.extended)});
    progress.Update(static_cast<long long>(j) + 1);
  }
  progress.Finish();
  const CalibrationGrid g = SearchCalibration(seen);
  const CalibrationChoice best = BestCalibration(g);
  if (verbose) {  // per mask its best threshold, then the choice (the grid is in the metadata)
    for (size_t a = 0; a < g.sigmas.size(); ++a) {
      size_t top = 0;
      for (size_t k = 1; k < CalibrationThresholds().size(); ++k)
        if (g.iou[a][k] > g.iou[a][top]) top = k;
      std::fprintf(stderr, "calibration: %s%.0f px%s: best threshold %.3f, validation IoU %.4f\n",
                   g.sigmas[a] == 0 ? "" : "mask sigma ", g.sigmas[a],
                   g.sigmas[a] == 0 ? " (no mask)" : "", CalibrationThresholds()[top],
                   g.iou[a][top]);
    }
    if (best.sigma > 0)
      std::fprintf(stderr,
                   "calibration: chose the mask sigma %.0f px (kernel %d px) and threshold %.3f: "
                   "validation IoU %.4f\n",
                   best.sigma, best.kernel, best.threshold, best.iou);
    else
      std::fprintf(stderr, "calibration: chose no mask and threshold %.3f: validation IoU %.4f\n",
                   best.threshold, best.iou);
  }
  info.threshold = best.threshold;
  info.mask_sigma = best.sigma;
  info.mask_kernel = best.kernel;
  info.val_iou_post = best.iou;
  info.calibration.revision = GitRevision();
  info.calibration.sigmas = g.sigmas;
  info.calibration.thresholds = CalibrationThresholds();
  info.calibration.paper_iou = g.paper_iou;
  info.calibration.none_iou = g.none_iou;
}

}  // namespace imaginav::imagination
