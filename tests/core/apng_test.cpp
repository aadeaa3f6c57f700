#include "core/apng.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "core/error.h"

namespace imaginav {
namespace {

std::vector<cv::Mat> Frames(int n) {
  std::vector<cv::Mat> frames;
  for (int i = 0; i < n; ++i) {
    cv::Mat f(30, 40, CV_8UC3, cv::Scalar(255, 255, 255));
    f(cv::Rect(i * 5, 10, 5, 5)).setTo(cv::Scalar(0, 0, 200));
    frames.push_back(f);
  }
  return frames;
}

// The animation holds every frame in order; a viewer without APNG shows the first frame.
TEST(Apng, HoldsEveryFrameAndShowsTheFirstWithoutAnimation) {
  const std::vector<cv::Mat> frames = Frames(5);
  const std::string apng = EncodeApng(frames, 250);
  const ApngInfo info = InspectApng(apng, "a.png");
  EXPECT_EQ(info.width, 40);
  EXPECT_EQ(info.height, 30);
  EXPECT_EQ(info.frames, 5);
  EXPECT_EQ(info.plays, 0);
  EXPECT_EQ(info.delay_ms, 250);
  const cv::Mat first =
      cv::imdecode(std::vector<unsigned char>(apng.begin(), apng.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(cv::norm(first, frames[0], cv::NORM_L1), 0.0);
}

TEST(Apng, InspectionFindsCorruption) {
  const std::string apng = EncodeApng(Frames(3), 100);
  std::string bad = apng;
  bad[bad.size() / 2] = static_cast<char>(bad[bad.size() / 2] ^ 0x5a);
  EXPECT_THROW(InspectApng(bad, "a.png"), ParseError);
  EXPECT_THROW(InspectApng(apng.substr(0, apng.size() - 20), "a.png"), ParseError);
  // A plain PNG is not an animation.
  std::vector<unsigned char> png;
  cv::imencode(".png", Frames(1)[0], png);
  EXPECT_THROW(InspectApng(std::string(png.begin(), png.end()), "b.png"), ParseError);
}

}  // namespace
}  // namespace imaginav
