// Animated PNG (APNG: the PNG extension that browsers, ffmpeg and image viewers play; a viewer
// without it shows the first frame), written from OpenCV's PNG encoder without another library.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace imaginav {

// The animation of `frames` (8-bit BGR, all of one size, at least one), each shown `delay_ms`,
// looping forever.
std::string EncodeApng(const std::vector<cv::Mat>& frames, int delay_ms);

// The same animation written frame by frame into a file, so that memory holds one frame at a
// time, not the animation (imaginav-replay of a long episode). The frame count is announced
// first; Finish checks it was met. The file is removed unless Finish succeeded.
class ApngFileWriter {
 public:
  ApngFileWriter(std::string path, int frames, int delay_ms);
  ~ApngFileWriter();
  ApngFileWriter(const ApngFileWriter&) = delete;
  ApngFileWriter& operator=(const ApngFileWriter&) = delete;
  void Add(const cv::Mat& frame);
  void Finish();

 private:
  void Write(const std::string& bytes);
  std::string path_;
  int fd_ = -1, frames_ = 0, added_ = 0, delay_ms_ = 0;
  std::uint32_t seq_ = 0;
  cv::Size size_;
  bool finished_ = false;
};

// What an APNG holds, its structure checked: the signature, every chunk's CRC, the frame control
// chunks' sequence numbers, the frame count acTL announces. Throws ParseError naming `source`.
struct ApngInfo {
  int width = 0, height = 0, frames = 0, plays = 0;
  int delay_ms = 0;  // of the first frame
};
ApngInfo InspectApng(const std::string& bytes, const std::string& source);

}  // namespace imaginav
