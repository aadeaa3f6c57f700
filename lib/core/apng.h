// Animated PNG (APNG: the PNG extension that browsers, ffmpeg and image viewers play; a viewer
// without it shows the first frame), written from OpenCV's PNG encoder without another library.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace imaginav {

// The animation of `frames` (8-bit BGR, all of one size, at least one), each shown `delay_ms`,
// looping forever.
std::string EncodeApng(const std::vector<cv::Mat>& frames, int delay_ms);

// What an APNG holds, its structure checked: the signature, every chunk's CRC, the frame control
// chunks' sequence numbers, the frame count acTL announces. Throws ParseError naming `source`.
struct ApngInfo {
  int width = 0, height = 0, frames = 0, plays = 0;
  int delay_ms = 0;  // of the first frame
};
ApngInfo InspectApng(const std::string& bytes, const std::string& source);

}  // namespace imaginav
