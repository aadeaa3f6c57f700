#include "imagination/network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/io.h"
#include "imagination/dataset.h"
#include "imagination/evaluation.h"
#include "imagination/imaginer.h"
#include "imagination/train.h"
#include "sensing/egocentric.h"
#include "test_util.h"

namespace imaginav::imagination {
namespace {

using testing::TempDir;

std::vector<float> RandomOneHot(int n, int size, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<float> x(static_cast<size_t>(n) * 5 * size * size, 0.f);
  const size_t cells = static_cast<size_t>(size) * size;
  for (int b = 0; b < n; ++b)
    for (size_t c = 0; c < cells; ++c) x[(b * 5 + rng() % 5) * cells + c] = 1.f;
  return x;
}

double MaxDiff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(double(a[i]) - b[i]));
  return d;
}

TEST(Network, OutputShapeFor60And100AndParameterCount) {
  Network net;
  net.PrepareInference(1, false);
  EXPECT_NEAR(static_cast<double>(net.ParameterCount()), 3.35e6, 0.02e6);
  for (int size : {60, 100}) {
    const auto x = RandomOneHot(2, size, 1);
    const auto y = net.Predict(x.data(), 2, size);
    ASSERT_EQ(y.size(), 2u * size * size);
    for (float v : y) ASSERT_TRUE(v >= 0.f && v <= 1.f);
  }
}

TEST(Network, SaveLoadRerunGivesIdenticalOutput) {
  TempDir tmp;
  Network net(5, 32, 3);
  net.PrepareInference(1, false);
  const auto x = RandomOneHot(1, 60, 2);
  const auto y = net.Predict(x.data(), 1, 60);
  net.Save(tmp.File("full.pt"), false);
  net.Save(tmp.File("half.pt"), true);
  Network full = Network::Load(tmp.File("full.pt"));
  full.PrepareInference(1, false);
  EXPECT_EQ(full.Predict(x.data(), 1, 60), y);
  Network half = Network::Load(tmp.File("half.pt"));
  half.PrepareInference(1, false);
  EXPECT_LT(MaxDiff(half.Predict(x.data(), 1, 60), y), 1e-3);
}

// A model file depends on its contents only: two saves of the same weights, under other names
// and folders, are the same bytes (written from a temporary file, the archive named its records
// after that file's random name), and the temporary name is nowhere in them.
TEST(Network, TheSameWeightsSavedTwiceAreTheSameBytes) {
  TempDir tmp;
  Network net(5, 32, 3);
  std::filesystem::create_directories(tmp.File("other"));
  for (bool half : {false, true}) {
    net.Save(tmp.File("a.pt"), half);
    net.Save(tmp.File("other/b.pt"), half);
    const std::string a = ReadFile(tmp.File("a.pt"));
    EXPECT_EQ(a, ReadFile(tmp.File("other/b.pt"))) << "half " << half;
    EXPECT_EQ(a.find(".tmp~"), std::string::npos);
  }
  // Still a model that loads.
  EXPECT_NO_THROW(Network::Load(tmp.File("other/b.pt")));
}

// Experiments infer in several threads at once, each with its own network. A BLAS that shares
// buffers between callers (OpenBLAS' serial build) corrupted about 1 in 600 such inferences;
// every concurrent result must equal the serial one bit for bit.
TEST(Network, ConcurrentInferenceEqualsSerialInference) {
  std::vector<Network> nets;
  std::vector<std::vector<float>> inputs, expected;
  for (int k = 0; k < 2; ++k) {
    nets.emplace_back(5, 32, 10 + k);
    nets.back().PrepareInference(1, k == 1);  // one eager, one folded channels-last network
    inputs.push_back(RandomOneHot(1, 60, 20 + k));
    expected.push_back(nets.back().Predict(inputs.back().data(), 1, 60));
  }
  int wrong[2] = {0, 0};
  std::vector<std::thread> threads;
  for (int k = 0; k < 2; ++k)
    threads.emplace_back([&, k] {
      for (int i = 0; i < 400; ++i)
        if (nets[k].Predict(inputs[k].data(), 1, 60) != expected[k]) ++wrong[k];
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(wrong[0], 0);
  EXPECT_EQ(wrong[1], 0);
}

TEST(Network, BadModelFiles) {
  TempDir tmp;
  EXPECT_THROW(Network::Load(tmp.File("missing.pt")), IoError);
  Network(5, 32, 1).Save(tmp.File("m.pt"));
  const std::string bytes = ReadFile(tmp.File("m.pt"));
  std::ofstream(tmp.File("trunc.pt"), std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_THROW(Network::Load(tmp.File("trunc.pt")), ParseError);
  std::ofstream(tmp.File("junk.pt"), std::ios::binary) << "not a model";
  EXPECT_THROW(Network::Load(tmp.File("junk.pt")), ParseError);
  Network(5, 16, 1).Save(tmp.File("small.pt"));  // loads as what it is
  EXPECT_EQ(Network::Load(tmp.File("small.pt")).base(), 16);
}

// Hand computation: BCE(x, t) = log(1 + e^x) - t x, weighted and averaged over the 16 pixels.
TEST(Loss, WAlphaOnHandMadeBatch) {
  std::vector<float> logits(16), truth(16, 0.f), hits(16, 0.f);
  for (int i = 0; i < 16; ++i) logits[i] = 0.25f * (i - 8);
  truth[5] = truth[6] = 1.f;  // 2 positives: alpha = 16 / 2 = 8
  hits[0] = 1.f;              // a corner hit
  auto expected = [&](double gamma, const std::vector<int>& d) {
    double sum = 0;
    for (int i = 0; i < 16; ++i) {
      const double x = logits[i], t = truth[i];
      const double w = 1 + (8 - 1) * t + (gamma - 1) * d[i];
      sum += w * (std::log1p(std::exp(x)) - t * x);
    }
    return sum / 16;
  };
  // 31 x 31 pool: D covers all 16 pixels, gamma = 16 / 16 = 1.
  EXPECT_NEAR(WeightedBceLoss(logits, truth, hits, 1, 4, 4, 31),
              expected(1.0, std::vector<int>(16, 1)), 1e-6);
  // 3 x 3 pool: D = the 2 x 2 corner block, gamma = 16 / 4 = 4.
  std::vector<int> d(16, 0);
  d[0] = d[1] = d[4] = d[5] = 1;
  EXPECT_NEAR(WeightedBceLoss(logits, truth, hits, 1, 4, 4, 3), expected(4.0, d), 1e-6);
  // Caps: one positive pixel and one hit in 1024 give alpha = min(1024, 30) and, with a 3 x 3
  // pool around the hit at (10, 10), gamma = min(1024 / 9, 10) = 10; logits 0: BCE = ln 2.
  std::vector<float> l2(1024, 0.f), t2(1024, 0.f), h2(1024, 0.f);
  t2[0] = 1.f;
  h2[10 * 32 + 10] = 1.f;
  const double w_sum = 1024 * 1.0 + 29.0 + 9 * 9.0;
  EXPECT_NEAR(WeightedBceLoss(l2, t2, h2, 1, 32, 32, 3), w_sum / 1024 * std::log(2.0), 1e-5);
}

// A tiny dataset file for the training and Imaginer tests.
std::string TinyDataset(const TempDir& tmp, int samples) {
  const world::Map m = world::Map::Load(testing::SourcePath("maps/train/scenario3.yaml"));
  DatasetOptions o;
  o.samples = samples;
  o.seed = 11;
  DatasetHeader h;
  h.maps = {m.name()};
  const std::string path = tmp.File("tiny.bin");
  WriteDataset(path, h, GenerateDataset({&m}, o));
  return path;
}

TEST(Training, ThirtyStepsLowerTheLossAndFoldingKeepsOutputs) {
  TempDir tmp;
  TrainOptions o;
  o.data = TinyDataset(tmp, 9);
  o.size = 60;
  o.epochs = 30;
  o.batch = 8;
  o.val_fraction = 0.1;  // 1 validation sample, 8 training samples: one step per epoch
  o.lr = 2e-3;
  TrainResult r = Train(o);
  ASSERT_EQ(r.log.size(), 30u);
  EXPECT_EQ(r.split.train.size(), 8u);
  const double first = r.log[0].train_loss, last = r.log.back().train_loss;
  EXPECT_LT(last, 0.7 * first) << first << " -> " << last;

  // The trained batch norms hold real statistics: folding must not change the outputs.
  r.network.Save(tmp.File("t.pt"), false);
  Network a = Network::Load(tmp.File("t.pt")), b = Network::Load(tmp.File("t.pt"));
  a.PrepareInference(1, false);
  b.PrepareInference(1, true);
  for (int size : {60, 100}) {
    const auto x = RandomOneHot(2, size, 4);
    EXPECT_LT(MaxDiff(a.Predict(x.data(), 2, size), b.Predict(x.data(), 2, size)), 1e-4);
    EXPECT_LT(MaxDiff(a.PredictEager(x.data(), 2, size), b.Predict(x.data(), 2, size)), 1e-4);
  }
}

// Two maps, so that validation can be by map.
std::string TwoMapDataset(const TempDir& tmp, int samples) {
  const world::Map a = world::Map::Load(testing::SourcePath("maps/train/scenario3.yaml"));
  const world::Map b = world::Map::Load(testing::SourcePath("maps/train/scenario4.yaml"));
  DatasetOptions o;
  o.samples = samples;
  o.seed = 12;
  DatasetHeader h;
  h.maps = {a.name(), b.name()};
  const std::string path = tmp.File("two.bin");
  WriteDataset(path, h, GenerateDataset({&a, &b}, o));
  return path;
}

TEST(Training, ValidationByMapKeepsTheValidationMapsOutOfTraining) {
  TempDir tmp;
  TrainOptions o;
  o.data = TwoMapDataset(tmp, 40);
  const DatasetReader data(o.data);
  o.val_maps = {"scenario4"};
  const Split split = TrainValSplit(data, o);
  ASSERT_FALSE(split.train.empty());
  ASSERT_FALSE(split.val.empty());
  EXPECT_EQ(split.train.size() + split.val.size(), 40u);
  for (size_t i : split.train) EXPECT_EQ(data.Get(i).map, 0);
  for (size_t i : split.val) EXPECT_EQ(data.Get(i).map, 1);
  EXPECT_EQ(split.train_maps, std::vector<std::string>{"scenario3"});
  EXPECT_EQ(split.val_maps, std::vector<std::string>{"scenario4"});
  o.max_val_samples = 3;
  o.max_samples = 5;
  const Split capped = TrainValSplit(data, o);
  EXPECT_EQ(capped.val.size(), 3u);
  EXPECT_EQ(capped.train.size(), 5u);

  // An excluded map neither trains nor validates; names must be the dataset's.
  o.max_val_samples = o.max_samples = 0;
  o.val_maps = {"scenario3"};
  o.exclude_maps = {"scenario4"};
  EXPECT_THROW(TrainValSplit(data, o), ValidationError);  // nothing left to train on
  o.val_maps = {"scenario9"};
  o.exclude_maps = {};
  EXPECT_THROW(TrainValSplit(data, o), ValidationError);
  o.val_maps = {"scenario4"};
  o.exclude_maps = {"scenario4"};
  EXPECT_THROW(TrainValSplit(data, o), ValidationError);

  // A sample whose map index names no map (the checksum is right): a clear error, not a read
  // past the list of names.
  DatasetHeader h;
  h.maps = {"only"};
  DatasetSample bad = data.Get(0);
  bad.map = 7;
  WriteDataset(tmp.File("bad.bin"), h, {bad, bad});
  TrainOptions b;
  b.data = tmp.File("bad.bin");
  b.val_maps = {"only"};
  EXPECT_THROW(TrainValSplit(DatasetReader(b.data), b), ParseError);
  // The same by fraction, and a label byte that is no class: refused naming the sample.
  b.val_maps = {};
  b.epochs = 1;
  EXPECT_THROW(Train(b), ParseError);
  bad.map = 0;
  bad.labels[17] = 9;
  WriteDataset(tmp.File("bad.bin"), h, {bad, bad, bad});
  try {
    Train(b);
    ADD_FAILURE() << "a label of 9 trained";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("sample 0 labels = 9"), std::string::npos) << e.what();
  }
  // Maps left out without validation maps: the fraction split cannot honour it.
  o.val_maps = {};
  o.exclude_maps = {"scenario4"};
  EXPECT_THROW(TrainValSplit(data, o), ValidationError);
}

TEST(Training, MixedPrecisionLowersTheLossWhereTheCpuHasBf16) {
  if (!CpuHasFastBf16()) GTEST_SKIP() << "this CPU has no bf16 units";
  TempDir tmp;
  TrainOptions o;
  o.data = TinyDataset(tmp, 9);
  o.epochs = 30;
  o.batch = 8;
  o.lr = 2e-3;
  o.precision = Precision::kBf16;
  TrainResult r = Train(o);
  const double first = r.log[0].train_loss, last = r.log.back().train_loss;
  EXPECT_LT(last, 0.7 * first) << first << " -> " << last;
  // The master weights stay fp32: the saved model loads and predicts in fp32.
  r.network.Save(tmp.File("b.pt"), false);
  Network n = Network::Load(tmp.File("b.pt"));
  n.PrepareInference(1);
  const auto x = RandomOneHot(1, 60, 5);
  for (float p : n.Predict(x.data(), 1, 60)) ASSERT_TRUE(p >= 0.f && p <= 1.f);
}

TEST(Training, ResumeFromCheckpointEqualsAnUninterruptedRun) {
  TempDir tmp;
  TrainOptions o;
  o.data = TinyDataset(tmp, 9);
  o.batch = 8;
  o.epochs = 3;
  o.checkpoint = tmp.File("full.ckpt");
  TrainResult full = Train(o);
  o.checkpoint = tmp.File("part.ckpt");
  struct Killed {};
  // Killed after epoch 2: its checkpoint is written before the epoch callback runs.
  EXPECT_THROW(Train(o, {},
                     [](const EpochLog& l) {
                       if (l.epoch == 2) throw Killed{};
                     }),
               Killed);
  o.resume = true;
  TrainResult resumed = Train(o);
  ASSERT_EQ(resumed.log.size(), 3u);
  EXPECT_EQ(resumed.log[2].train_loss, full.log[2].train_loss);
  full.network.PrepareInference(1, false);
  resumed.network.PrepareInference(1, false);
  const auto x = RandomOneHot(1, 60, 8);
  EXPECT_EQ(full.network.Predict(x.data(), 1, 60), resumed.network.Predict(x.data(), 1, 60));
  // A checkpoint of other options (here: the truth) is refused, naming both.
  o.extended = true;
  try {
    Train(o);
    ADD_FAILURE() << "resumed a checkpoint of the normal truth with the extended one";
  } catch (const ValidationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("part.ckpt: options = size 60, observation scan 60, truth normal"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("truth ext"), std::string::npos) << what;
  }
}

TEST(PostProcessing, GaussianMaskEqualsOpenCvReference) {
  Grid8 hits(40, 30, 0.05, Point2(0, 0), 0);
  hits.at(3, 4) = hits.at(20, 15) = hits.at(21, 15) = hits.at(39, 29) = 1;
  const GridF mask = GaussianHitMask(hits, 31, 5.0);
  // Reference: the separable 31-tap Gaussian applied by direct summation, zero outside.
  std::vector<double> k(31);
  double ks = 0;
  for (int i = 0; i < 31; ++i) ks += k[i] = std::exp(-(i - 15) * (i - 15) / (2.0 * 25.0));
  for (auto& v : k) v /= ks;
  std::vector<double> ref(hits.size(), 0.0);
  double peak = 0;
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      double s = 0;
      for (int dy = -15; dy <= 15; ++dy)
        for (int dx = -15; dx <= 15; ++dx)
          if (hits.InBounds(x + dx, y + dy) && hits.at(x + dx, y + dy))
            s += k[dx + 15] * k[dy + 15];
      ref[y * 40 + x] = s;
      peak = std::max(peak, s);
    }
  float max_mask = 0;
  for (size_t i = 0; i < ref.size(); ++i) {
    ASSERT_NEAR(mask.data()[i], ref[i] / peak, 1e-5) << i;
    max_mask = std::max(max_mask, mask.data()[i]);
  }
  EXPECT_FLOAT_EQ(max_mask, 1.0f);
  EXPECT_EQ(GaussianHitMask(Grid8(10, 10, 0.05, Point2(0, 0), 0)).data(),
            std::vector<float>(100, 0.f));
}

// The paper's mask by hand: one hit, dilated by OpenCV's 6 x 6 square (anchor 3: cells -2..+3),
// convolved with the normalised 31-tap Gaussian of sigma 5 px, not rescaled. The mask at a cell
// is the product of the kernel's sums over the dilated block's offsets in x and in y.
TEST(PostProcessing, PaperMaskEqualsHandComputedValues) {
  Grid8 hits(40, 40, 0.05, Point2(0, 0), 0);
  hits.at(20, 20) = 1;
  std::vector<double> k(31);
  double ks = 0;
  for (int i = 0; i < 31; ++i) ks += k[i] = std::exp(-(i - 15) * (i - 15) / (2.0 * 25.0));
  auto sum = [&](int from, int to) {  // kernel weights at offsets from..to
    double s = 0;
    for (int d = from; d <= to; ++d)
      if (std::abs(d) <= 15) s += k[d + 15] / ks;
    return s;
  };
  const GridF mask = PaperMask(hits);
  // At the hit the block spans offsets -3..+2 from the cell.
  EXPECT_NEAR(mask.at(20, 20), sum(-3, 2) * sum(-3, 2), 1e-6);
  EXPECT_NEAR(mask.at(20, 20), 0.2034, 1e-3);  // an isolated hit stays near theta
  EXPECT_NEAR(mask.at(25, 20), sum(2, 7) * sum(-3, 2), 1e-6);
  EXPECT_NEAR(mask.at(17, 24), sum(-6, -1) * sum(1, 6), 1e-6);
  EXPECT_FLOAT_EQ(mask.at(20, 39), 0.f);  // beyond the kernel's reach of the block
  // Six hits side by side: wider support, peak higher, still below 1 (not rescaled).
  for (int x = 18; x < 24; ++x) hits.at(x, 20) = 1;
  const GridF row = PaperMask(hits);
  EXPECT_NEAR(row.at(20, 20), sum(-4, 6) * sum(-3, 2), 1e-6);
  EXPECT_LT(row.at(20, 20), 1.f);
  EXPECT_EQ(PaperMask(Grid8(10, 10, 0.05, Point2(0, 0), 0)).data(), std::vector<float>(100, 0.f));
}

// A model file with metadata for Imaginer tests.
std::string WriteModel(const TempDir& tmp, int size, double threshold, int base = 32) {
  const std::string path = tmp.File("m" + std::to_string(size) + ".pt");
  Network(5, base, 1).Save(path);
  ModelInfo info;
  info.name = "m";
  info.size = size;
  info.threshold = threshold;
  WriteFileAtomic(ModelInfo::PathFor(path), info.ToYaml());
  return path;
}

TEST(PostProcessing, ThresholdingAtTheta) {
  TempDir tmp;
  const Imaginer im(WriteModel(tmp, 60, 0.3));
  EXPECT_DOUBLE_EQ(im.threshold(), 0.3);
  Grid8 labels(60, 60, 0.05, Point2(0, 0), sensing::kFree);
  labels.at(30, 30) = sensing::kTable;
  GridF raw(60, 60, 0.05, Point2(0, 0), 0.f);
  for (size_t i = 0; i < raw.size(); ++i) raw.data()[i] = static_cast<float>(i % 100) / 100.f;
  const Imagination out = im.PostProcess(labels, raw);
  int occupied = 0;
  for (size_t i = 0; i < raw.size(); ++i) {
    ASSERT_FLOAT_EQ(out.result.data()[i], raw.data()[i] * out.mask.data()[i]);
    ASSERT_EQ(out.occupied.data()[i], static_cast<double>(out.result.data()[i]) > 0.3);
    occupied += out.occupied.data()[i];
  }
  EXPECT_GT(occupied, 0);
  ImaginerOptions o;
  o.threshold = 0.9;
  EXPECT_DOUBLE_EQ(Imaginer(WriteModel(tmp, 60, 0.3), o).threshold(), 0.9);
}

TEST(PostProcessing, ErosionShrinksTheOccupancyByItsRadiusAndKeepsTheBorder) {
  TempDir tmp;
  const std::string model = WriteModel(tmp, 60, 0.5);
  ImaginerOptions o;
  o.postprocess = PostProcessing::kNone;  // no mask: the occupancy is raw > 0.5
  Grid8 labels(60, 60, 0.05, Point2(0, 0), sensing::kFree);
  GridF raw(60, 60, 0.05, Point2(0, 0), 0.f);
  for (int y = 20; y < 41; ++y)  // a 21 x 21 block, cells 20..40
    for (int x = 20; x < 41; ++x) raw.at(x, y) = 0.9f;
  for (int y = 0; y < 10; ++y)  // a block cut by the window's left border, cells 0..9
    for (int x = 0; x < 10; ++x) raw.at(x, y + 45) = 0.9f;
  raw.at(50, 10) = 0.9f;  // a single cell
  const Imagination plain = Imaginer(model, o).PostProcess(labels, raw);
  o.erode = 3;
  const Imaginer eroding(model, o);
  EXPECT_EQ(eroding.erode(), 3);
  const Imagination e = eroding.PostProcess(labels, raw);
  EXPECT_EQ(e.result.data(), plain.result.data());  // only the occupancy changes
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 60; ++x) {
      const bool in_block = x >= 23 && x <= 37 && y >= 23 && y <= 37;  // 3 cells in from each side
      const bool in_cut = x <= 6 && y >= 48 && y <= 51;  // kept at the border, eroded elsewhere
      ASSERT_EQ(e.occupied.at(x, y), in_block || in_cut ? 1 : 0) << x << ", " << y;
    }
  // A disk, not a square: with the block's corner cell gone, the cell 3 in from that corner
  // still holds (a 7 x 7 square would reach the missing cell).
  raw.at(20, 20) = 0.f;
  EXPECT_EQ(eroding.PostProcess(labels, raw).occupied.at(23, 23), 1);
  raw.at(21, 21) = 0.f;  // within the disk of (23, 23)
  EXPECT_EQ(eroding.PostProcess(labels, raw).occupied.at(23, 23), 0);
  o.erode = 51;
  EXPECT_THROW(o.Validate(), ValidationError);
}

TEST(PostProcessing, PaperCalibratedAndNoneUseTheirMasksAndThresholds) {
  TempDir tmp;
  const std::string model = WriteModel(tmp, 60, 0.3);
  {  // the metadata's own (calibrated): threshold 0.3, sigma 5, kernel 31 by default
    ModelInfo info = ModelInfo::Load(ModelInfo::PathFor(model));
    info.mask_sigma = 40;
    info.mask_kernel = 241;
    WriteFileAtomic(ModelInfo::PathFor(model), info.ToYaml());
  }
  ImaginerOptions o;
  const Imaginer calibrated(model, o);
  EXPECT_EQ(calibrated.postprocess(), PostProcessing::kCalibrated);
  EXPECT_DOUBLE_EQ(calibrated.threshold(), 0.3);
  EXPECT_DOUBLE_EQ(calibrated.mask_sigma(), 40);
  EXPECT_EQ(calibrated.mask_kernel(), 241);
  o.postprocess = PostProcessing::kPaper;
  const Imaginer paper(model, o);
  EXPECT_DOUBLE_EQ(paper.threshold(), 0.2);
  EXPECT_DOUBLE_EQ(paper.mask_sigma(), 5);
  EXPECT_EQ(paper.mask_kernel(), 31);
  o.postprocess = PostProcessing::kNone;
  const Imaginer none(model, o);
  EXPECT_DOUBLE_EQ(none.threshold(), 0.5);
  EXPECT_EQ(none.mask_kernel(), 0);
  Grid8 labels(60, 60, 0.05, Point2(0, 0), sensing::kFree);
  for (int y = 28; y < 34; ++y)  // a 6 x 6 block of returns: the paper's mask near 1 inside
    for (int x = 28; x < 34; ++x) labels.at(x, y) = sensing::kTable;
  GridF raw(60, 60, 0.05, Point2(0, 0), 0.6f);
  raw.at(0, 0) = 0.4f;
  const Imagination n = none.PostProcess(labels, raw);
  EXPECT_EQ(n.mask.data(), std::vector<float>(3600, 1.f));  // no mask
  EXPECT_EQ(n.occupied.at(59, 59), 1);                      // far from the hit, still imagined
  EXPECT_EQ(n.occupied.at(0, 0), 0);
  const Imagination p = paper.PostProcess(labels, raw);
  EXPECT_EQ(p.occupied.at(59, 59), 0);  // outside the paper's 31 x 31 mask
  EXPECT_EQ(p.occupied.at(30, 30), 1);
  EXPECT_EQ(p.mask.data(), PaperMask(sensing::ObjectHits(labels)).data());
  // Overrides still win over the choice's values.
  o.postprocess = PostProcessing::kPaper;
  o.threshold = 0.7;
  EXPECT_DOUBLE_EQ(Imaginer(model, o).threshold(), 0.7);
  EXPECT_EQ(ParsePostProcessing("paper", "f"), PostProcessing::kPaper);
  EXPECT_THROW(ParsePostProcessing("Paper", "f"), ValidationError);
}

TEST(Imaginer, ChecksMetadataAgainstInputAndNetwork) {
  TempDir tmp;
  const Imaginer im60(WriteModel(tmp, 60, 0.2));
  EXPECT_THROW(im60.Run(Grid8(100, 100, 0.05, Point2(0, 0), 0)), ValidationError);
  EXPECT_EQ(im60.Run(Grid8(60, 60, 0.05, Point2(0, 0), 0)).occupied.width(), 60);
  const Imaginer im100(WriteModel(tmp, 100, 0.2));
  EXPECT_EQ(im100.Run(Grid8(60, 60, 0.05, Point2(0, 0), 0)).raw.width(), 100);  // embedded
  // Metadata that claims another network.
  const std::string p = WriteModel(tmp, 60, 0.2, 16);
  ModelInfo info = ModelInfo::Load(ModelInfo::PathFor(p));
  info.base = 32;
  WriteFileAtomic(ModelInfo::PathFor(p), info.ToYaml());
  EXPECT_THROW(Imaginer bad(p), ValidationError);
  // Missing metadata.
  std::filesystem::remove(ModelInfo::PathFor(p));
  EXPECT_THROW(Imaginer missing(p), IoError);
}

// The weights record the window they were trained at; metadata that claims another is refused
// naming the metadata file, the field and both sizes.
TEST(Imaginer, MetadataSizeMustMatchTheTrainedWindow) {
  TempDir tmp;
  const std::string p = tmp.File("w.pt");
  Network(5, 32, 1).Save(p, true, TrainedFor::Legacy(60));
  EXPECT_EQ(Network::Load(p).trained_size(), 60);
  ModelInfo info;
  info.name = "w";
  info.size = 100;
  WriteFileAtomic(ModelInfo::PathFor(p), info.ToYaml());
  try {
    Imaginer bad(p);
    ADD_FAILURE() << "size 100 accepted on weights trained at 60";
  } catch (const ValidationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("w.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("size"), std::string::npos) << what;
    EXPECT_NE(what.find("trained at 60 x 60"), std::string::npos) << what;
  }
  info.size = 60;
  WriteFileAtomic(ModelInfo::PathFor(p), info.ToYaml());
  EXPECT_NO_THROW(Imaginer good(p));
  // Files written before the size was recorded still load (the size cannot be checked there).
  Network(5, 32, 1).Save(p, true);
  EXPECT_EQ(Network::Load(p).trained_size(), 0);
}

// An untrained model that sees the 100 x 100 memory and imagines the central 60 x 60, written to
// tmp/wide.pt with its metadata.
ModelInfo WriteWideModel(const TempDir& tmp, std::string* path) {
  *path = tmp.File("wide.pt");
  Network(5, 32, 1).Save(*path, true,
                         {100, true, {sensing::ObservationKind::kMemory, 100, 4.0}, 60});
  ModelInfo info;
  info.name = "wide";
  info.size = 100;
  info.observation = {sensing::ObservationKind::kMemory, 100, 4.0};
  info.output = 60;
  WriteFileAtomic(ModelInfo::PathFor(*path), info.ToYaml());
  return info;
}

// What a model file was trained on is recorded beside the weights; metadata that declares
// another observation or output is refused naming the field. A file without the record is a
// model of the 60 x 60 scan imagining its whole window.
TEST(Imaginer, TheWeightsRecordTheirObservation) {
  TempDir tmp;
  std::string p;
  ModelInfo info = WriteWideModel(tmp, &p);
  const TrainedFor t = Network::Load(p).trained();
  EXPECT_TRUE(t.has_observation);
  EXPECT_EQ(t.observation, info.observation);
  EXPECT_EQ(t.output, 60);
  EXPECT_NO_THROW(Imaginer ok(p));
  auto refused = [&](const ModelInfo& claim, const std::string& field) {
    WriteFileAtomic(ModelInfo::PathFor(p), claim.ToYaml());
    try {
      Imaginer bad(p);
      ADD_FAILURE() << field << " accepted";
    } catch (const ValidationError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("wide.yaml: " + field), std::string::npos) << what;
      EXPECT_NE(what.find("trained on the memory 100"), std::string::npos) << what;
    }
  };
  ModelInfo scan = info;
  scan.observation = {sensing::ObservationKind::kScan, 100, 0.0};
  refused(scan, "observation.kind");
  ModelInfo longer = info;
  longer.observation.memory_s = 8.0;
  refused(longer, "observation.memory_s");
  ModelInfo whole = info;
  whole.output = 100;
  refused(whole, "output.size");
  // A file from before the record: metadata declaring a memory is refused.
  Network(5, 32, 1).Save(p, true, TrainedFor::Legacy(100));
  EXPECT_FALSE(Network::Load(p).trained().has_observation);
  WriteFileAtomic(ModelInfo::PathFor(p), info.ToYaml());
  try {
    Imaginer bad(p);
    ADD_FAILURE() << "a memory model accepted on unrecorded weights";
  } catch (const ValidationError& e) {
    EXPECT_NE(std::string(e.what()).find("trained on the scan 60"), std::string::npos) << e.what();
  }
  ModelInfo paper;  // the paper's 100 model: the 60 scan in the 100 window
  paper.name = "wide";
  paper.size = 100;
  WriteFileAtomic(ModelInfo::PathFor(p), paper.ToYaml());
  EXPECT_NO_THROW(Imaginer legacy(p));
}

// The observation and output a model declares: a wide observation imagines the central window,
// a memory model refuses a grid of another size naming itself and the field, and metadata whose
// sizes do not add up is refused.
TEST(Imaginer, DeclaredObservationAndOutput) {
  TempDir tmp;
  std::string p;
  ModelInfo info = WriteWideModel(tmp, &p);
  const Imaginer wide(p);
  EXPECT_EQ(wide.info().observation, info.observation);
  const Imagination im = wide.Run(Grid8(100, 100, 0.05, Point2(-2.5, -2.5), 0));
  EXPECT_EQ(im.occupied.width(), 60);
  EXPECT_EQ(im.raw.width(), 60);
  EXPECT_NEAR(im.occupied.origin().x(), -1.5, 1e-12);  // the centre of the 100 x 100 window
  try {
    wide.Run(Grid8(60, 60, 0.05, Point2(0, 0), 0));
    ADD_FAILURE() << "a 60 x 60 grid fed to a 100 x 100 memory model";
  } catch (const ValidationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("wide"), std::string::npos) << what;
    EXPECT_NE(what.find("observation.size"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  // The network's window is the larger of observation and output.
  std::string text = ReadFile(ModelInfo::PathFor(p));
  text.replace(text.find("size: 100\n"), 10, "size: 60\n");
  EXPECT_THROW(ModelInfo::Parse(text, "bad.yaml"), ValidationError);
  // A calibration that chose no mask.
  info.mask_sigma = 0;
  info.mask_kernel = 0;
  WriteFileAtomic(ModelInfo::PathFor(p), info.ToYaml());
  const Imaginer unmasked(p);
  EXPECT_EQ(unmasked.mask_kernel(), 0);
  EXPECT_EQ(unmasked.Run(Grid8(100, 100, 0.05, Point2(0, 0), 0)).mask.data(),
            std::vector<float>(3600, 1.f));
}

// The imagination table of a memory model imagining the centre of a wider window: evaluated on
// poses with history, its output against the output's truth, both post-processings.
TEST(Evaluation, ColumnsNameTheirPostProcessingAndThePapersFigures) {
  EXPECT_EQ(PostProcessedColumn("unet60", PostProcessing::kCalibrated), "unet60");
  EXPECT_EQ(PostProcessedColumn("unet60", PostProcessing::kPaper), "unet60+postprocess_paper");
  EXPECT_EQ(PostProcessedColumn("u-t9", PostProcessing::kNone), "u-t9+postprocess_none");
  EXPECT_EQ(PublishedColumn("unet60"), "paper:unet60");
  // Tables written before these names read under them.
  EXPECT_EQ(CurrentImaginationColumn("unet60:paper"), "unet60+postprocess_paper");
  EXPECT_EQ(CurrentImaginationColumn("u-t9:none"), "u-t9+postprocess_none");
  EXPECT_EQ(CurrentImaginationColumn("unet60_paper"), "paper:unet60");
  // Only the paper's own models had a published column; any other name stays as it is.
  EXPECT_EQ(CurrentImaginationColumn("mine_paper"), "mine_paper");
  EXPECT_EQ(CurrentImaginationColumn("dilate60"), "dilate60");
  EXPECT_EQ(CurrentImaginationColumn("paper:unet60"), "paper:unet60");
}

TEST(Evaluation, AWideMemoryModelIsJudgedOnItsOutputWindow) {
  TempDir tmp;
  std::string p;
  WriteWideModel(tmp, &p);
  const Imaginer calibrated(p);
  ImaginerOptions po;
  po.postprocess = PostProcessing::kPaper;
  const Imaginer paper(p, po);
  const world::Map m = world::Map::Load(testing::SourcePath("maps/train/scenario1.yaml"));
  EvaluationOptions eo;
  eo.samples = 3;
  eo.examples = 1;
  eo.paper_columns = false;
  const Evaluation e = Evaluate({&m}, {&calibrated, &paper}, eo);
  EXPECT_NE(e.table_csv.find("metric,wide,wide+postprocess_paper,"), std::string::npos)
      << e.table_csv;
  EXPECT_NE(e.table_csv.find("\nwindow,60,60,"), std::string::npos) << e.table_csv;
  eo.names = {"wide-t90", ""};  // an experiment's column running the model with its own options
  eo.examples = 0;
  const Evaluation named = Evaluate({&m}, {&calibrated, &paper}, eo);
  EXPECT_NE(named.table_csv.find("metric,wide-t90,wide+postprocess_paper,"), std::string::npos)
      << named.table_csv;
}

// A model is built from the bytes read once: replacing the files afterwards changes nothing.
TEST(Imaginer, BuiltFromTheBytesReadNotTheFileNow) {
  TempDir tmp;
  const std::string p = WriteModel(tmp, 60, 0.3);
  const ModelFiles files = ModelFiles::Read(p);
  const std::string hash = files.Hash();
  WriteModel(tmp, 60, 0.7);  // the same path, other metadata
  EXPECT_NE(ModelFiles::Read(p).Hash(), hash);
  EXPECT_DOUBLE_EQ(Imaginer(files).threshold(), 0.3);
  EXPECT_DOUBLE_EQ(Imaginer(p).threshold(), 0.7);
}

}  // namespace
}  // namespace imaginav::imagination

namespace imaginav::imagination {
namespace {

TEST(Precision, ParsesTheThreeNamesAndRefusesOthers) {
  EXPECT_EQ(ParsePrecision("fp32", "f"), Precision::kFp32);
  EXPECT_EQ(ParsePrecision("bf16", "f"), Precision::kBf16);
  EXPECT_EQ(ParsePrecision("auto", "f"), CpuHasFastBf16() ? Precision::kBf16 : Precision::kFp32);
  EXPECT_THROW(ParsePrecision("fp16", "f"), ValidationError);
  EXPECT_STREQ(PrecisionName(Precision::kBf16), "bf16");
}

// bf16 inference stays close to fp32 on the same weights (8 bits of mantissa per activation).
TEST(Precision, Bf16ProbabilitiesStayCloseToFp32) {
  if (!CpuHasFastBf16()) GTEST_SKIP() << "this CPU has no bf16 units";
  Network a(5, 32, 3), b(5, 32, 3);
  a.PrepareInference(1, true, Precision::kFp32);
  b.PrepareInference(1, true, Precision::kBf16);
  for (const int size : {60, 100}) {
    const std::vector<float> x = RandomOneHot(2, size, 9);
    const std::vector<float> pa = a.Predict(x.data(), 2, size), pb = b.Predict(x.data(), 2, size);
    EXPECT_LT(MaxDiff(pa, pb), 0.05) << size;
    double mean = 0;
    for (size_t i = 0; i < pa.size(); ++i) mean += std::abs(pa[i] - pb[i]);
    EXPECT_LT(mean / pa.size(), 0.01) << size;
    EXPECT_GT(MaxDiff(pa, pb), 0.0) << "bf16 ran in fp32";
  }
}

}  // namespace
}  // namespace imaginav::imagination
