#include "imagination/calibration.h"

#include <gtest/gtest.h>

namespace imaginav::imagination {
namespace {

// A 20 x 20 output in a 20 x 20 observation: probability `inside` on the truth's square
// [5, 10)^2 and `outside` elsewhere; object hits where `hits` says.
CalibrationSample Sample(float inside, float outside, bool hits_on_square) {
  CalibrationSample s{GridF(20, 20, 0.05, Point2(0, 0), outside),
                      Grid8(20, 20, 0.05, Point2(0, 0), 0), std::vector<std::uint8_t>(400, 0)};
  for (int y = 5; y < 10; ++y)
    for (int x = 5; x < 10; ++x) {
      s.raw.at(x, y) = inside;
      s.truth[static_cast<size_t>(y) * 20 + x] = 1;
      if (hits_on_square && x == 7 && y == 7) s.hits.at(x, y) = 1;
    }
  return s;
}

TEST(Calibration, MaskKernelsAreThePapersFor5PxElseSixSigma) {
  EXPECT_EQ(MaskKernelFor(5.0), 31);
  EXPECT_EQ(MaskKernelFor(10.0), 61);
  EXPECT_EQ(MaskKernelFor(40.0), 241);
  const auto& t = CalibrationThresholds();
  EXPECT_TRUE(std::is_sorted(t.begin(), t.end()));
  EXPECT_NE(std::find(t.begin(), t.end(), 0.2), t.end());  // the paper's
  EXPECT_NE(std::find(t.begin(), t.end(), 0.5), t.end());  // the raw network's
}

TEST(Calibration, PicksTheLowestThresholdThatSeparatesWithoutAMask) {
  // No hits: every mask is zero, so only "no mask" can predict anything.
  const CalibrationGrid g = SearchCalibration({Sample(0.3f, 0.08f, false)});
  ASSERT_EQ(g.sigmas.size(), 5u);  // no mask and 5, 10, 20, 40 px
  EXPECT_EQ(g.sigmas[0], 0.0);
  const CalibrationChoice best = BestCalibration(g);
  EXPECT_EQ(best.sigma, 0.0);
  EXPECT_EQ(best.kernel, 0);
  EXPECT_DOUBLE_EQ(best.threshold, 0.1);  // the first above 0.08
  EXPECT_DOUBLE_EQ(best.iou, 1.0);
  EXPECT_DOUBLE_EQ(g.none_iou, 0.0);  // nothing above 0.5
  EXPECT_DOUBLE_EQ(g.paper_iou, 0.0);
}

TEST(Calibration, AMaskWinsOnlyWhenStrictlyBetter) {
  // Flat probabilities: only a mask around the hit separates the square from the rest.
  const CalibrationGrid masked = SearchCalibration({Sample(0.6f, 0.6f, true)});
  const CalibrationChoice m = BestCalibration(masked);
  EXPECT_GT(m.sigma, 0.0);
  EXPECT_EQ(m.kernel, MaskKernelFor(m.sigma));
  EXPECT_GT(m.iou, masked.iou[0][0]);  // better than any threshold without a mask
  // A tie keeps no mask.
  CalibrationGrid tie;
  tie.sigmas = {0.0, 5.0};
  tie.iou = {std::vector<double>(CalibrationThresholds().size(), 0.5),
             std::vector<double>(CalibrationThresholds().size(), 0.5)};
  EXPECT_EQ(BestCalibration(tie).sigma, 0.0);
  EXPECT_EQ(BestCalibration(tie).threshold, CalibrationThresholds().front());
}

}  // namespace
}  // namespace imaginav::imagination
