// core/io.h: grids as images, PGM and PNG encoding, checked image decoding.
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <sstream>

#include "core/io.h"
#include "core/yaml_reader.h"

namespace imaginav {
namespace fs = std::filesystem;
cv::Mat GridToImage(const Grid8& grid) {
  cv::Mat img(grid.height(), grid.width(), CV_8UC1);
  for (int iy = 0; iy < grid.height(); ++iy) {
    const unsigned char* src = grid.data().data() + static_cast<size_t>(iy) * grid.width();
    std::memcpy(img.ptr(grid.height() - 1 - iy), src, grid.width());
  }
  return img;
}

Grid8 ImageToGrid(const cv::Mat& image, double resolution, const Point2& origin) {
  IMAGINAV_CHECK(image.type() == CV_8UC1, "expected an 8-bit single-channel image");
  Grid8 grid(image.cols, image.rows, resolution, origin);
  for (int iy = 0; iy < grid.height(); ++iy)
    std::memcpy(grid.data().data() + static_cast<size_t>(iy) * grid.width(),
                image.ptr(grid.height() - 1 - iy), grid.width());
  return grid;
}

Bytes EncodePgm(const Grid8& grid, bool scale_mask) {
  cv::Mat img = GridToImage(grid);
  if (scale_mask) img = (img > 0);  // 0 / 255
  Bytes buf;
  IMAGINAV_CHECK(cv::imencode(".pgm", img, buf, {cv::IMWRITE_PXM_BINARY, 1}), "PGM encoding");
  return buf;
}

Bytes EncodePng(const cv::Mat& image) {
  Bytes buf;
  IMAGINAV_CHECK(cv::imencode(".png", image, buf), "PNG encoding");
  return buf;
}

void CheckImageHeader(const std::string& path, const std::string& data) {
  long long w = -1, h = -1, maxval = 255;
  if (data.size() >= 24 && data.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) {
    auto be32 = [&](size_t at) {
      long long v = 0;
      for (size_t i = 0; i < 4; ++i) v = v * 256 + static_cast<unsigned char>(data[at + i]);
      return v;
    };
    w = be32(16);
    h = be32(20);
  } else if (data.size() >= 2 && data[0] == 'P' && (data[1] == '5' || data[1] == '2')) {
    long long* fields[] = {&w, &h, &maxval};
    size_t i = 2;
    for (long long* f : fields) {
      while (i < data.size() &&
             (std::isspace(static_cast<unsigned char>(data[i])) || data[i] == '#')) {
        if (data[i] == '#')
          while (i < data.size() && data[i] != '\n') ++i;
        else
          ++i;
      }
      long long v = 0;
      size_t digits = 0;
      for (; i < data.size() && std::isdigit(static_cast<unsigned char>(data[i])) && digits < 12;
           ++i, ++digits)
        v = v * 10 + (data[i] - '0');
      if (digits == 0)
        throw ParseError(path, "", "", "not a readable PGM/PNG image (bad PGM header)");
      *f = v;
    }
    if (maxval > 255)
      throw ParseError(path, "maxval", std::to_string(maxval),
                       "a 16-bit PGM; only 8-bit images are read");
  } else {
    // Only PGM and PNG are read: the decoder would take other formats (a PPM, a BMP, a TIFF)
    // without the size check above, and OpenCV throws on the ones it finds too large.
    throw ParseError(path, "", "", "not a PGM or PNG image");
  }
  if (w <= 0 || h <= 0 || w > kMaxImageSide || h > kMaxImageSide || w * h > kMaxImagePixels)
    throw ParseError(path, "size", std::to_string(w) + " x " + std::to_string(h),
                     "beyond the image limit (" + std::to_string(kMaxImagePixels) + " pixels, " +
                         std::to_string(kMaxImageSide) + " per side)");
}

cv::Mat DecodeImageBytes(const std::string& path, const std::string& data, int flags) {
  if (data.empty()) return {};
  CheckImageHeader(path, data);
  const cv::Mat raw(1, static_cast<int>(data.size()), CV_8UC1, const_cast<char*>(data.data()));
  try {
    return cv::imdecode(raw, flags);
  } catch (const cv::Exception& e) {
    throw ParseError(path, "", "", "not a readable PGM/PNG image (" + e.msg + ")");
  }
}

cv::Mat DecodeImageFile(const std::string& path) {
  cv::Mat img = DecodeImageBytes(path, ReadFile(path), cv::IMREAD_GRAYSCALE);
  if (img.empty()) throw ParseError(path, "", "", "not a readable PGM/PNG image");
  return img;
}

}  // namespace imaginav
