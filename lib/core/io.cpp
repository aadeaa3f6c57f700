// core/io.h: hashes, base64, reading files, temporary names.
#include "core/io.h"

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

#include "core/yaml_reader.h"

namespace imaginav {
namespace fs = std::filesystem;

std::uint64_t Fnv1a64(const char* p, size_t n, std::uint64_t h) {
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(p[i]);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string HashHex(const std::string& data) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx",
                static_cast<unsigned long long>(Fnv1a64(data.data(), data.size())));
  return buf;
}

std::string Base64(const std::string& data) {
  static const char* const kDigits =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  for (size_t i = 0; i < data.size(); i += 3) {
    const size_t n = std::min<size_t>(3, data.size() - i);
    std::uint32_t v = 0;
    for (size_t k = 0; k < 3; ++k)
      v = (v << 8) | (k < n ? static_cast<unsigned char>(data[i + k]) : 0u);
    for (size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

std::string ReadFile(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw IoError(path, "", "", "is a folder, not a file");
  // A FIFO would block and a device such as /dev/zero never ends: only regular files are read.
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec))
    throw IoError(path, "", "", "not a regular file");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxInputBytes)
    throw IoError(path, "", std::to_string(size) + " bytes",
                  "larger than the input limit of " + std::to_string(kMaxInputBytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "", "", std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw IoError(path, "", "", "read failed");
  return s.str();
}

std::string HostName() {
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) != 0 || host[0] == '\0') return "localhost";
  std::string h(host);
  for (char& c : h)
    if (c == '~' || c == '/') c = '_';
  return h;
}

std::string RelativePath(const std::string& target, const std::string& from_dir) {
  return fs::relative(fs::weakly_canonical(fs::absolute(target)),
                      fs::weakly_canonical(fs::absolute(from_dir)))
      .generic_string();
}

std::string TempName(const std::string& path, bool keep_extension) {
  static std::mt19937_64 rng(std::random_device{}());
  static std::mutex mu;
  unsigned long long r = 0;
  {
    const std::lock_guard<std::mutex> lock(mu);
    r = rng() & 0xffffffffULL;
  }
  const fs::path p(path);
  char buf[48];
  std::snprintf(buf, sizeof buf, "~%d~%08llx", static_cast<int>(getpid()), r);
  if (keep_extension && p.has_extension())
    return (p.parent_path() /
            ("." + p.stem().string() + ".tmp~" + HostName() + buf + p.extension().string()))
        .string();
  return (p.parent_path() / ("." + p.filename().string() + ".tmp~" + HostName() + buf)).string();
}

std::string LastLineOf(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return "";
  std::string text = ReadFile(path);
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  const size_t nl = text.find_last_of('\n');
  return nl == std::string::npos ? text : text.substr(nl + 1);
}

}  // namespace imaginav
