#include "core/apng.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "core/npz.h"

namespace imaginav {

namespace {

const char kSignature[8] = {'\x89', 'P', 'N', 'G', '\r', '\n', '\x1a', '\n'};

void U32(std::string& out, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8) out += static_cast<char>((v >> s) & 0xFFU);
}
void U16(std::string& out, std::uint16_t v) {
  out += static_cast<char>(v >> 8);
  out += static_cast<char>(v & 0xFFU);
}
std::uint32_t ReadU32(const std::string& s, size_t at) {
  std::uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(s[at + i]);
  return v;
}

void Chunk(std::string& out, const char* type, const std::string& data) {
  U32(out, static_cast<std::uint32_t>(data.size()));
  const std::string body = std::string(type, 4) + data;
  out += body;
  U32(out, Crc32(body.data(), body.size()));
}

struct PngChunk {
  std::string type, data;
};

// The chunks of a PNG file; throws ParseError naming `source` on a broken structure.
std::vector<PngChunk> Chunks(const std::string& png, const std::string& source) {
  if (png.size() < 8 || png.compare(0, 8, std::string(kSignature, 8)) != 0)
    throw ParseError(source, "", "", "not a PNG file (no PNG signature)");
  std::vector<PngChunk> chunks;
  size_t at = 8;
  while (at < png.size()) {
    if (png.size() - at < 12) throw ParseError(source, "", "", "truncated PNG chunk");
    const std::uint32_t n = ReadU32(png, at);
    if (n > png.size() - at - 12) throw ParseError(source, "", "", "truncated PNG chunk");
    const std::string body = png.substr(at + 4, 4 + static_cast<size_t>(n));
    if (Crc32(body.data(), body.size()) != ReadU32(png, at + 8 + n))
      throw ParseError(source, "chunk " + body.substr(0, 4), "", "CRC mismatch");
    chunks.push_back({body.substr(0, 4), body.substr(4)});
    at += 12 + static_cast<size_t>(n);
    if (chunks.back().type == "IEND") break;
  }
  if (chunks.empty() || chunks.front().type != "IHDR" || chunks.back().type != "IEND")
    throw ParseError(source, "", "", "a PNG file starts with IHDR and ends with IEND");
  return chunks;
}

std::string FrameControl(std::uint32_t seq, int w, int h, int delay_ms) {
  std::string d;
  U32(d, seq);
  U32(d, static_cast<std::uint32_t>(w));
  U32(d, static_cast<std::uint32_t>(h));
  U32(d, 0);  // x offset
  U32(d, 0);  // y offset
  U16(d, static_cast<std::uint16_t>(delay_ms));
  U16(d, 1000);  // the delay's denominator: milliseconds
  d += '\0';     // dispose: none
  d += '\0';     // blend: source
  return d;
}

// The chunks of one frame after the previous ones: the header and acTL before the first, then
// its fcTL and its image data (IDAT for the first frame, fdAT after), appended to `out`.
void AppendFrame(std::string& out, const cv::Mat& frame, int index, int count, int delay_ms,
                 std::uint32_t& seq) {
  std::vector<unsigned char> png;
  cv::imencode(".png", frame, png);
  const std::vector<PngChunk> chunks =
      Chunks(std::string(png.begin(), png.end()), "the PNG encoder's frame");
  if (index == 0) {
    Chunk(out, "IHDR", chunks.front().data);
    std::string actl;
    U32(actl, static_cast<std::uint32_t>(count));
    U32(actl, 0);  // loop forever
    Chunk(out, "acTL", actl);
  }
  Chunk(out, "fcTL", FrameControl(seq++, frame.cols, frame.rows, delay_ms));
  for (const PngChunk& c : chunks) {
    if (c.type != "IDAT") continue;
    if (index == 0) {
      Chunk(out, "IDAT", c.data);
    } else {
      std::string d;
      U32(d, seq++);
      Chunk(out, "fdAT", d + c.data);
    }
  }
}

}  // namespace

std::string EncodeApng(const std::vector<cv::Mat>& frames, int delay_ms) {
  IMAGINAV_CHECK(!frames.empty(), "an animation has frames");
  IMAGINAV_CHECK(delay_ms > 0 && delay_ms < 65536, "frame delay in (0, 65535] ms");
  const cv::Size size = frames.front().size();
  std::string out(kSignature, 8);
  std::uint32_t seq = 0;
  for (size_t i = 0; i < frames.size(); ++i) {
    IMAGINAV_CHECK(frames[i].size() == size && frames[i].type() == CV_8UC3,
                   "frames are 8-bit BGR of one size");
    AppendFrame(out, frames[i], static_cast<int>(i), static_cast<int>(frames.size()), delay_ms,
                seq);
  }
  Chunk(out, "IEND", "");
  return out;
}

ApngFileWriter::ApngFileWriter(std::string path, int frames, int delay_ms)
    : path_(std::move(path)), frames_(frames), delay_ms_(delay_ms) {
  IMAGINAV_CHECK(frames > 0, "an animation has frames");
  IMAGINAV_CHECK(delay_ms > 0 && delay_ms < 65536, "frame delay in (0, 65535] ms");
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(path_, "", "", std::string("cannot create: ") + std::strerror(errno));
  Write(std::string(kSignature, 8));
}

ApngFileWriter::~ApngFileWriter() {
  if (fd_ >= 0) ::close(fd_);
  if (!finished_) ::unlink(path_.c_str());
}

void ApngFileWriter::Write(const std::string& bytes) {
  size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::write(fd_, bytes.data() + off, bytes.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw IoError(path_, "", "", std::string("write failed: ") + std::strerror(errno));
    off += static_cast<size_t>(n);
  }
}

void ApngFileWriter::Add(const cv::Mat& frame) {
  IMAGINAV_CHECK(added_ < frames_, "no more frames than announced");
  IMAGINAV_CHECK(frame.type() == CV_8UC3 && (added_ == 0 || frame.size() == size_),
                 "frames are 8-bit BGR of one size");
  if (added_ == 0) size_ = frame.size();
  std::string out;
  AppendFrame(out, frame, added_++, frames_, delay_ms_, seq_);
  Write(out);
}

void ApngFileWriter::Finish() {
  IMAGINAV_CHECK(added_ == frames_, "every announced frame added");
  std::string out;
  Chunk(out, "IEND", "");
  Write(out);
  if (::close(fd_) != 0) {
    fd_ = -1;
    throw IoError(path_, "", "", std::string("close failed: ") + std::strerror(errno));
  }
  fd_ = -1;
  finished_ = true;
}

ApngInfo InspectApng(const std::string& bytes, const std::string& source) {
  const std::vector<PngChunk> chunks = Chunks(bytes, source);
  ApngInfo info;
  const std::string& ihdr = chunks.front().data;
  if (ihdr.size() != 13) throw ParseError(source, "IHDR", "", "not 13 bytes");
  info.width = static_cast<int>(ReadU32(ihdr, 0));
  info.height = static_cast<int>(ReadU32(ihdr, 4));
  int announced = -1;
  std::uint32_t seq = 0;
  for (const PngChunk& c : chunks) {
    if (c.type == "acTL") {
      if (c.data.size() != 8) throw ParseError(source, "acTL", "", "not 8 bytes");
      announced = static_cast<int>(ReadU32(c.data, 0));
      info.plays = static_cast<int>(ReadU32(c.data, 4));
    } else if (c.type == "fcTL" || c.type == "fdAT") {
      if (c.data.size() < 4 || ReadU32(c.data, 0) != seq)
        throw ParseError(source, c.type, "", "sequence number out of order");
      ++seq;
      if (c.type == "fcTL") {
        if (c.data.size() != 26) throw ParseError(source, "fcTL", "", "not 26 bytes");
        if (info.frames == 0) {
          const int num = (static_cast<unsigned char>(c.data[20]) << 8) |
                          static_cast<unsigned char>(c.data[21]);
          const int den = (static_cast<unsigned char>(c.data[22]) << 8) |
                          static_cast<unsigned char>(c.data[23]);
          info.delay_ms = den == 0 ? num * 10 : num * 1000 / den;
        }
        ++info.frames;
      }
    }
  }
  if (announced < 0) throw ParseError(source, "acTL", "", "not an animated PNG");
  if (announced != info.frames)
    throw ParseError(source, "acTL", std::to_string(announced),
                     "announces another number of frames than the file has (" +
                         std::to_string(info.frames) + ")");
  return info;
}

}  // namespace imaginav
