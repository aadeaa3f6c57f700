#include "imagination/imaginer.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/options.h"
#include "sensing/egocentric.h"

namespace imaginav::imagination {

void ImaginerOptions::Declare(OptionTable& t) {
  t.Integer("threads", threads, Range::Closed(1, 64), "model agents: intra-op threads")
      .Number("threshold", threshold, "", Range::Open(0.0, 1.0).OrNan(),
              "model agents: the threshold (NaN: each model's own)")
      .Bool("fold_batch_norm", fold_batch_norm,
            "model agents: fold batch norm into the convolutions (the same output, faster)")
      .Integer("mask_kernel", mask_kernel, Range::Closed(0, 2001),
               "model agents: Gaussian mask kernel [px], odd (0: each model's own)")
      .Number("mask_sigma", mask_sigma, "px", Range::Closed(1e-6, 1000.0).OrNan(),
              "model agents: Gaussian mask sigma (NaN: each model's own)")
      .Integer("erode", erode, Range::Closed(0, 50),
               "model agents: erode the thresholded occupancy by a disk of this radius [cells] "
               "(0: not eroded; the extended truth is the footprints dilated by 5)");
}

void ImaginerOptions::Validate() const {
  const std::string o = "imaginer options";
  ValidateDeclared(*this, o);
  if (mask_kernel != 0 && mask_kernel % 2 == 0)
    throw ValidationError(o, "mask_kernel", std::to_string(mask_kernel), "must be odd");
}

const std::vector<std::string>& PostProcessingNames() {
  static const std::vector<std::string> names = {"calibrated", "paper", "none"};
  return names;
}

const char* PostProcessingName(PostProcessing p) {
  return PostProcessingNames()[static_cast<size_t>(p)].c_str();
}

PostProcessing ParsePostProcessing(const std::string& text, const std::string& field) {
  return static_cast<PostProcessing>(ChoiceIndex("options", field, text, PostProcessingNames()));
}

namespace {

// A 0/1 hit grid as a float image (row iy, column ix), and a float image back as a mask grid,
// each value divided by `divisor`.
cv::Mat HitImage(const Grid8& hits) {
  cv::Mat src(hits.height(), hits.width(), CV_32F);
  for (int iy = 0; iy < hits.height(); ++iy)
    for (int ix = 0; ix < hits.width(); ++ix) src.at<float>(iy, ix) = hits.at(ix, iy) ? 1.f : 0.f;
  return src;
}

GridF MaskGrid(const Grid8& like, const cv::Mat& image, double divisor) {
  GridF mask(like.width(), like.height(), like.resolution(), like.origin(), 0.f);
  for (int iy = 0; iy < like.height(); ++iy)
    for (int ix = 0; ix < like.width(); ++ix)
      mask.at(ix, iy) = static_cast<float>(image.at<float>(iy, ix) / divisor);
  return mask;
}

}  // namespace

GridF GaussianHitMask(const Grid8& hits, int kernel, double sigma) {
  cv::Mat blurred;
  cv::GaussianBlur(HitImage(hits), blurred, cv::Size(kernel, kernel), sigma, sigma,
                   cv::BORDER_CONSTANT);
  double peak = 0.0;
  cv::minMaxLoc(blurred, nullptr, &peak);
  if (peak <= 0.0) return GridF(hits.width(), hits.height(), hits.resolution(), hits.origin(), 0.f);
  return MaskGrid(hits, blurred, peak);
}

GridF PaperMask(const Grid8& hits, int kernel, double sigma) {
  cv::Mat dilated, blurred;
  cv::dilate(HitImage(hits), dilated, cv::Mat::ones(6, 6, CV_8U));
  cv::GaussianBlur(dilated, blurred, cv::Size(kernel, kernel), sigma, sigma);
  return MaskGrid(hits, blurred, 1.0);
}

Imaginer::Imaginer(const std::string& model_path, ImaginerOptions options)
    : Imaginer(ModelFiles::Read(model_path), options) {}

Imaginer::Imaginer(const ModelFiles& files, ImaginerOptions options)
    : path_(files.weights_path),
      info_(ModelInfo::Parse(files.metadata, files.metadata_path())),
      options_(options),
      threshold_(options.threshold),
      net_(Network::FromBytes(files.weights, files.weights_path)) {
  options_.Validate();
  // The choice's threshold and mask, where the options leave them open.
  double threshold = info_.threshold, sigma = info_.mask_kernel == 0 ? NAN : info_.mask_sigma;
  int kernel = info_.mask_kernel;
  if (options_.postprocess == PostProcessing::kPaper) {
    threshold = 0.2, sigma = 5.0, kernel = 31;
  } else if (options_.postprocess == PostProcessing::kNone) {
    threshold = 0.5, sigma = NAN, kernel = 0;
  }
  if (std::isnan(threshold_)) threshold_ = threshold;
  if (options_.mask_kernel == 0) options_.mask_kernel = kernel;
  if (std::isnan(options_.mask_sigma)) options_.mask_sigma = sigma;
  if (options_.postprocess == PostProcessing::kNone &&
      (options_.mask_kernel != 0 || !std::isnan(options_.mask_sigma)) &&
      (options_.mask_kernel == 0 || std::isnan(options_.mask_sigma)))
    throw ValidationError("imaginer options", "mask_sigma",
                          std::isnan(options_.mask_sigma) ? "" : FormatValue(options_.mask_sigma),
                          "postprocess none with a mask needs both mask_sigma and mask_kernel");
  const std::string meta = files.metadata_path();
  if (net_.in_channels() != sensing::kNumChannels)
    throw ValidationError(meta, "channels", std::to_string(info_.channels.size()),
                          "metadata does not match the network in " + path_ + ", which has " +
                              std::to_string(net_.in_channels()) + " input channels");
  if (net_.base() != info_.base)
    throw ValidationError(meta, "base", std::to_string(info_.base),
                          "metadata does not match the network in " + path_ + ", whose base is " +
                              std::to_string(net_.base()));
  const TrainedFor& t = net_.trained();
  if (t.size != 0 && t.size != info_.size)
    throw ValidationError(meta, "size", std::to_string(info_.size),
                          "metadata does not match the network in " + path_ +
                              ", which was trained at " + std::to_string(t.size) + " x " +
                              std::to_string(t.size));
  if (t.size != 0) {
    const TrainedFor e = t.has_observation ? t : TrainedFor::Legacy(t.size);
    const std::string trained = ", which was trained on the " + e.observation.Describe() +
                                " observation imagining " + std::to_string(e.output) + " x " +
                                std::to_string(e.output);
    if (e.observation.kind != info_.observation.kind)
      throw ValidationError(meta, "observation.kind",
                            sensing::ObservationKindName(info_.observation.kind),
                            "metadata does not match the network in " + path_ + trained);
    if (e.observation.size != info_.observation.size)
      throw ValidationError(meta, "observation.size", std::to_string(info_.observation.size),
                            "metadata does not match the network in " + path_ + trained);
    if (e.observation.memory_s != info_.observation.memory_s)
      throw ValidationError(meta, "observation.memory_s", FormatValue(info_.observation.memory_s),
                            "metadata does not match the network in " + path_ + trained);
    if (e.output != info_.OutputSize())
      throw ValidationError(meta, "output.size", std::to_string(info_.OutputSize()),
                            "metadata does not match the network in " + path_ + trained);
  }
  net_.PrepareInference(options_.threads, options_.fold_batch_norm, options_.precision);
}

Imagination Imaginer::PostProcess(const Grid8& labels, GridF raw) const {
  Imagination out;
  if (options_.mask_kernel == 0)  // no mask
    out.mask = GridF(labels.width(), labels.height(), labels.resolution(), labels.origin(), 1.f);
  else if (options_.postprocess == PostProcessing::kPaper)
    out.mask = PaperMask(sensing::ObjectHits(labels), options_.mask_kernel, options_.mask_sigma);
  else
    out.mask =
        GaussianHitMask(sensing::ObjectHits(labels), options_.mask_kernel, options_.mask_sigma);
  out.raw = std::move(raw);
  out.result = out.raw;
  out.occupied = Grid8(labels.width(), labels.height(), labels.resolution(), labels.origin(), 0);
  for (size_t i = 0; i < out.result.size(); ++i) {
    out.result.data()[i] *= out.mask.data()[i];
    out.occupied.data()[i] = out.result.data()[i] > threshold_;
  }
  if (options_.erode > 0) {
    // OpenCV's default border for erosion is the largest value: outside the window is occupied.
    cv::Mat occupied(out.occupied.height(), out.occupied.width(), CV_8U,
                     out.occupied.data().data());
    const int k = 2 * options_.erode + 1;
    cv::erode(occupied, occupied, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  }
  return out;
}

Imagination Imaginer::Run(const Grid8& labels) const {
  const int size = info_.size;
  Grid8 input;
  if (labels.width() == size && labels.height() == size) {
    input = labels;
  } else if (labels.width() == info_.observation.size &&
             labels.height() == info_.observation.size) {
    input = sensing::EmbedObservation(labels, size);
  } else {
    throw ValidationError(
        ModelInfo::PathFor(path_), "observation.size", std::to_string(info_.observation.size),
        "model " + info_.name + " expects a " + std::to_string(info_.observation.size) + "x" +
            std::to_string(info_.observation.size) + " observation, got " +
            std::to_string(labels.width()) + "x" + std::to_string(labels.height()));
  }
  const std::vector<float> x = sensing::OneHot(input);
  GridF raw(size, size, input.resolution(), input.origin(), 0.f);
  raw.data() = net_.Predict(x.data(), 1, size);
  // A NaN anywhere would imagine nothing there, silently: the agent would act like `none`.
  for (const float p : raw.data())
    if (!std::isfinite(p))
      throw ValidationError(
          path_, "prediction", FormatValue(p),
          "model " + info_.name + " predicted a non-finite probability: its weights are broken");
  Imagination im = PostProcess(input, std::move(raw));
  const int output = info_.OutputSize();
  if (output == size) return im;
  // A wide observation imagining the central window: the mask is made over the whole window
  // (hits just outside the output still weigh in), then everything is cut to the output.
  im.raw = sensing::CentreCrop(im.raw, output);
  im.mask = sensing::CentreCrop(im.mask, output);
  im.result = sensing::CentreCrop(im.result, output);
  im.occupied = sensing::CentreCrop(im.occupied, output);
  return im;
}

}  // namespace imaginav::imagination
