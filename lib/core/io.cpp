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

namespace {

// The writer's host and pid of a temporary's file name; pid -1 when the name is not a
// temporary's.
struct TempOwner {
  std::string host;
  long pid = -1;
};
TempOwner TemporaryOwner(const std::string& n) {
  TempOwner o;
  if (n.size() < 2 || n[0] != '.') return o;
  const size_t tmp = n.rfind(".tmp~");
  if (tmp == std::string::npos || tmp == 0) return o;
  std::string rest = n.substr(tmp + 5);  // host~pid~hex8, then the extension kept, if any
  const size_t ext = rest.find('.', rest.rfind('~') == std::string::npos ? 0 : rest.rfind('~'));
  if (ext != std::string::npos) rest.resize(ext);
  const size_t a = rest.find('~'), b = rest.rfind('~');
  if (a == std::string::npos || a == 0 || b == a || rest.size() - b != 9) return o;
  for (size_t i = b + 1; i < rest.size(); ++i)
    if (!std::isxdigit(static_cast<unsigned char>(rest[i]))) return o;
  long pid = 0;
  if (b - a < 2) return o;
  for (size_t i = a + 1; i < b; ++i) {
    if (!std::isdigit(static_cast<unsigned char>(rest[i])) || pid > 100000000L) return o;
    pid = pid * 10 + (rest[i] - '0');
  }
  o.host = rest.substr(0, a);
  o.pid = pid;
  return o;
}

void WriteRaw(const std::string& path, const std::string& data) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(path, "", "", std::string("cannot create: ") + std::strerror(errno));
  size_t off = 0;
  while (off < data.size()) {
    const ssize_t n = ::write(fd, data.data() + off, data.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(path.c_str());
      throw IoError(path, "", "", std::string("write failed: ") + std::strerror(err));
    }
    off += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(path.c_str());
    throw IoError(path, "", "", std::string("close failed: ") + std::strerror(err));
  }
}

}  // namespace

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

namespace {

struct NotedInput {
  dev_t dev;
  ino_t ino;
  std::string path;
};
std::mutex inputs_mu;
std::vector<NotedInput>& NotedInputs() {
  static std::vector<NotedInput> inputs;
  return inputs;
}

// Adds `path` (a regular file) to `inputs` by its identity, once.
void AddIdentity(std::vector<NotedInput>& inputs, const std::string& path) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return;
  for (const auto& n : inputs)
    if (n.dev == st.st_dev && n.ino == st.st_ino) return;
  inputs.push_back({st.st_dev, st.st_ino, path});
}

// Throws ValidationError naming `field` when `target` is one of `inputs`, under any name.
void RefuseInputs(const std::string& target, const std::vector<NotedInput>& inputs,
                  const std::string& field) {
  struct stat st {};
  if (::stat(target.c_str(), &st) != 0) return;
  for (const auto& n : inputs)
    if (n.dev == st.st_dev && n.ino == st.st_ino)
      throw ValidationError("command line", field, target,
                            "is the tool's own input " + n.path + "; write elsewhere");
}

const char* FileKind(mode_t mode) {
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISDIR(mode)) return "a folder";
  return "not a regular file";
}

// The `tool:` value of the first line of a writer list (".imaginav-written": "# imaginav-X").
std::string WriterListTool(const std::string& dir) {
  const fs::path list = fs::path(dir) / ".imaginav-written";
  std::error_code ec;
  if (!fs::is_regular_file(list, ec)) return "";
  std::ifstream in(list);
  std::string line;
  if (!std::getline(in, line) || line.rfind("# ", 0) != 0) return "";
  return line.substr(2);
}

}  // namespace

static std::atomic<bool> inputs_guarded{false};

void GuardInputs() { inputs_guarded = true; }

void NoteInput(const std::string& path) {
  if (!inputs_guarded) return;
  const std::lock_guard<std::mutex> lock(inputs_mu);
  AddIdentity(NotedInputs(), path);
}

void ForgetInput(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return;
  const std::lock_guard<std::mutex> lock(inputs_mu);
  auto& v = NotedInputs();
  v.erase(
      std::remove_if(v.begin(), v.end(),
                     [&](const NotedInput& n) { return n.dev == st.st_dev && n.ino == st.st_ino; }),
      v.end());
}

std::string ReadInput(const std::string& path) {
  std::string data = ReadFile(path);
  NoteInput(path);
  return data;
}

void CheckWriteTarget(const std::string& path, const std::string& field) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;  // a new path; other failures surface on writing
  if (!S_ISREG(st.st_mode))
    throw ValidationError("command line", field, path,
                          std::string("is ") + FileKind(st.st_mode) +
                              "; a tool writes only regular files or paths that do not exist: "
                              "remove it or write elsewhere");
  const std::lock_guard<std::mutex> lock(inputs_mu);
  RefuseInputs(path, NotedInputs(), field);
}

std::vector<std::string> InputsUnder(const std::string& dir) {
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  std::vector<std::string> under;
  const std::lock_guard<std::mutex> lock(inputs_mu);
  for (const auto& n : NotedInputs()) {
    const fs::path p = fs::weakly_canonical(fs::absolute(n.path, ec), ec);
    const auto rel = p.lexically_relative(root);
    if (!rel.empty() && *rel.begin() != ".." && rel != ".") under.push_back(n.path);
  }
  return under;
}

std::string RunYamlTool(const std::string& text) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("tool:", 0) == 0) {
      std::string v = line.substr(5);
      v.erase(0, v.find_first_not_of(" \t\"'"));
      while (!v.empty() &&
             (v.back() == ' ' || v.back() == '\r' || v.back() == '"' || v.back() == '\''))
        v.pop_back();
      return v;
    }
  return "";
}

void CheckFolderOwner(const std::string& dir, const std::string& tool, const std::string& field) {
  std::error_code ec;
  const fs::path run = fs::path(dir) / "run.yaml";
  const bool has_run = fs::is_regular_file(fs::symlink_status(run, ec));
  const std::string owner = has_run ? RunYamlTool(ReadFile(run.string())) : WriterListTool(dir);
  if (!owner.empty() && owner != tool)
    throw ValidationError("command line", field, dir,
                          "is a folder of " + owner + " (its " +
                              (has_run ? "run.yaml" : "writer list .imaginav-written") + "); " +
                              tool + " writes only into folders of its own: write elsewhere");
}

void WriteFileAtomic(const std::string& path, const std::string& data, const std::string& field) {
  CheckWriteTarget(path, field);
  const std::string tmp = TempName(path);
  WriteRaw(tmp, data);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw IoError(path, "", "", std::string("rename failed: ") + std::strerror(err));
  }
}

void OutputSet::Add(const std::string& name, std::string data) { files_[name] = std::move(data); }

OutputSet::~OutputSet() {
  if (committed_) return;
  for (const auto& [name, temp] : written_) ::unlink(temp.c_str());
}

std::string OutputSet::TempFor(const std::string& name) const {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw IoError(dir_, field_, "", "cannot create folder: " + ec.message());
  return TempName((fs::path(dir_) / name).string());
}

void OutputSet::AddWritten(const std::string& name, const std::string& temp_path) {
  written_[name] = temp_path;
}
void OutputSet::Add(const std::string& name, const Bytes& data) {
  files_[name] = std::string(data.begin(), data.end());
}

void CheckOutputDir(const std::string& dir) {
  if (dir.empty()) throw ValidationError("command line", "--out", "", "names no folder");
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(dir, ec)) && !fs::exists(dir, ec))
    throw IoError(dir, "--out", "", "is a symbolic link to nothing (a dangling link)");
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw IoError(dir, "--out", "", "exists and is not a folder");
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
      throw IoError(dir, "--out", "", std::string("not writable: ") + std::strerror(errno));
    return;
  }
  // Walk up to the nearest existing ancestor and check that it is writable.
  fs::path p = fs::absolute(dir, ec).parent_path();
  while (!p.empty() && !fs::exists(p, ec)) p = p.parent_path();
  if (p.empty() || !fs::is_directory(p, ec) || ::access(p.c_str(), W_OK | X_OK) != 0)
    throw IoError(dir, "--out", "", "cannot create folder (parent not writable)");
}

void OutputSet::RemoveOtherOutputs(const std::vector<std::string>& outputs) const {
  std::error_code ec;
  for (const auto& name : outputs)
    if (!files_.count(name)) fs::remove(fs::path(dir_) / name, ec);
}

void OutputSet::RefuseOverwriting(const std::vector<std::string>& inputs,
                                  const std::string& field) {
  // The writer rule's own check, on the inputs named here (in-process too, where nothing is
  // noted), then on the noted ones.
  field_ = field;
  std::vector<NotedInput> named;
  for (const std::string& input : inputs) AddIdentity(named, input);
  for (const std::string& name : Names()) {
    const std::string target = (fs::path(dir_) / name).string();
    RefuseInputs(target, named, field_);
    CheckWriteTarget(target, field_);
  }
}

std::vector<std::string> OutputSet::Names() const {
  std::vector<std::string> names;
  names.reserve(files_.size() + written_.size());
  for (const auto& [name, data] : files_) names.push_back(name);
  for (const auto& [name, temp] : written_)
    if (!files_.count(name)) names.push_back(name);
  std::sort(names.begin(), names.end());
  return names;
}

WriterLock::WriterLock(const std::string& dir, const std::string& tool) : dir_(dir), tool_(tool) {
  std::error_code ec;
  created_dir_ = !fs::exists(dir, ec);
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir, "--out", "", "cannot create folder: " + ec.message());
  const std::string file = (fs::path(dir) / ".imaginav-written").string();
  created_file_ = !fs::exists(file, ec);
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw IoError(file, "--out", "", std::string("cannot open: ") + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    created_file_ = created_dir_ = false;  // the other writer's
    throw ValidationError(dir, "--out", "",
                          "another imaginav tool is writing into this folder now; wait for it or "
                          "choose another folder");
  }
  // Held: what a killed writer left here (its temporaries, its process gone) goes now.
  RemoveStaleTemporaries(dir);
  std::string text;
  char buf[4096];
  for (ssize_t n; (n = ::read(fd_, buf, sizeof buf)) > 0;) text.append(buf, static_cast<size_t>(n));
  std::istringstream in(text);
  std::string line;
  if (std::getline(in, line) && line == "# " + tool_)
    while (std::getline(in, line))
      // Only plain names inside the folder: a hand-edited list cannot reach outside it.
      if (!line.empty() && line.find("..") == std::string::npos && line[0] != '/')
        written_.push_back(line);
}

WriterLock::~WriterLock() {
  std::error_code ec;
  if (!replaced_ && created_file_) fs::remove(fs::path(dir_) / ".imaginav-written", ec);
  if (fd_ >= 0) ::close(fd_);
  if (!replaced_ && created_dir_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);
}

void WriterLock::Replace(const OutputSet& out) {
  std::error_code ec;
  for (const auto& old : written_)
    if (!out.Has(old)) {
      fs::path p = fs::path(dir_) / old;
      if (!fs::is_regular_file(fs::symlink_status(p, ec))) continue;  // only the files it wrote
      fs::remove(p, ec);
      // and the subfolders that this leaves empty (record/ of an earlier run)
      for (p = p.parent_path(); p.has_relative_path() && p != fs::path(dir_) && fs::is_empty(p, ec);
           p = p.parent_path())
        fs::remove(p, ec);
    }
  std::string text = "# " + tool_ + "\n";
  for (const auto& name : out.Names()) text += name + "\n";
  if (::ftruncate(fd_, 0) != 0 ||
      ::pwrite(fd_, text.data(), text.size(), 0) != static_cast<ssize_t>(text.size()))
    throw IoError((fs::path(dir_) / ".imaginav-written").string(), "", "",
                  std::string("cannot write: ") + std::strerror(errno));
  written_ = out.Names();
  replaced_ = true;
}

void OutputSet::Commit() const {
  CheckOutputDir(dir_);
  std::error_code ec;
  std::vector<fs::path> created;
  for (fs::path p = fs::absolute(dir_, ec); !p.empty() && !fs::exists(p, ec); p = p.parent_path())
    created.push_back(p);
  fs::create_directories(dir_, ec);
  if (ec) throw IoError(dir_, "--out", "", "cannot create folder: " + ec.message());
  // The writer rule before anything is written: each target, and the folder's owner.
  for (const std::string& name : Names())
    CheckWriteTarget((fs::path(dir_) / name).string(), field_);
  if (files_.count("run.yaml")) CheckFolderOwner(dir_, RunYamlTool(files_.at("run.yaml")), field_);
  std::vector<std::pair<std::string, std::string>> temps;
  auto cleanup = [&] {
    for (auto& t : temps) ::unlink(t.first.c_str());
    for (auto& c : created) fs::remove(c, ec);  // only removes folders left empty
  };
  try {
    for (const auto& [name, data] : files_) {
      const std::string final_path = (fs::path(dir_) / name).string();
      const fs::path sub = fs::path(final_path).parent_path();
      if (!fs::exists(sub)) {  // a file in a subfolder of the set, e.g. models/x.yaml
        fs::create_directories(sub, ec);
        if (ec) throw IoError(sub.string(), "--out", "", "cannot create folder: " + ec.message());
        created.insert(created.begin(), sub);
      }
      const std::string tmp = TempName(final_path);
      WriteRaw(tmp, data);
      temps.emplace_back(tmp, final_path);
    }
  } catch (...) {
    cleanup();
    throw;
  }
  for (const auto& [name, temp] : written_)
    temps.emplace_back(temp, (fs::path(dir_) / name).string());
  const std::string marker = (fs::path(dir_) / kIncompleteMarker).string();
  const bool several = temps.size() > 1;
  if (several) {
    std::string text =
        "A run was interrupted while it renamed these results into place, so they may mix two "
        "runs.\nRun the same command again to write them all anew. The set:\n";
    for (const auto& [name, data] : files_) text += "  " + name + "\n";
    try {
      WriteFileAtomic(marker, text);
    } catch (...) {
      cleanup();
      throw;
    }
  }
  const char* kill_after = std::getenv("IMAGINAV_TEST_KILL_AFTER_RENAMES");
  const int kill_at = kill_after ? std::atoi(kill_after) : -1;
  int renamed = 0;
  for (auto& [tmp, final_path] : temps) {
    if (renamed++ == kill_at) ::raise(SIGKILL);
    if (std::rename(tmp.c_str(), final_path.c_str()) != 0) {
      const int err = errno;
      cleanup();
      throw IoError(final_path, "", "", std::string("rename failed: ") + std::strerror(err));
    }
  }
  if (several) ::unlink(marker.c_str());
  committed_ = true;
}

const char* const kIncompleteMarker = "INCOMPLETE";

void RequireCommitted(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(fs::path(dir) / kIncompleteMarker, ec))
    throw ValidationError(dir, kIncompleteMarker, "",
                          "these results are incomplete: a run was interrupted while writing "
                          "them; run it again to repair them");
}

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

namespace {

std::string MapServerYaml(const MapServerInfo& info) {
  std::ostringstream s;
  s << "image: " << info.image << "\n"
    << "resolution: " << FormatDouble(info.resolution) << "\n"
    << "origin: [" << FormatDouble(info.origin.x()) << ", " << FormatDouble(info.origin.y())
    << ", 0.0]\n"
    << "negate: " << info.negate << "\n"
    << "occupied_thresh: " << FormatDouble(info.occupied_thresh) << "\n"
    << "free_thresh: " << FormatDouble(info.free_thresh) << "\n";
  if (info.mode != "trinary") s << "mode: " << info.mode << "\n";
  return s.str();
}

}  // namespace

void AddMapServerRaw(OutputSet& out, const std::string& stem, const Grid8& pixels) {
  MapServerInfo info;
  info.image = stem + ".pgm";
  info.resolution = pixels.resolution();
  info.origin = pixels.origin();
  out.Add(stem + ".pgm", EncodePgm(pixels));
  out.Add(stem + ".yaml", MapServerYaml(info));
}

void AddMapServerCosts(OutputSet& out, const std::string& stem, const Grid8& costs) {
  MapServerInfo info;
  info.image = stem + ".pgm";
  info.resolution = costs.resolution();
  info.origin = costs.origin();
  info.mode = "scale";
  info.occupied_thresh = kCostOccupiedThresh;
  info.free_thresh = kCostFreeThresh;
  Grid8 pix(costs.width(), costs.height(), costs.resolution(), costs.origin());
  for (size_t i = 0; i < pix.size(); ++i) pix.data()[i] = 255 - costs.data()[i];
  out.Add(stem + ".pgm", EncodePgm(pix));
  out.Add(stem + ".yaml", MapServerYaml(info));
}

void AddMapServer(OutputSet& out, const std::string& stem, const Grid8& occupancy) {
  Grid8 pix(occupancy.width(), occupancy.height(), occupancy.resolution(), occupancy.origin());
  for (size_t i = 0; i < pix.size(); ++i) {
    const unsigned char v = occupancy.data()[i];
    pix.data()[i] = v == kOccUnknown ? 205 : (v >= 65 ? 0 : 254);
  }
  AddMapServerRaw(out, stem, pix);
}

namespace {

MapServerInfo ReadMapServerYaml(const std::string& yaml_path) {
  const YamlReader root(yaml_path, LoadYamlFile(yaml_path));
  root.RequireMap();
  root.RequireKnownKeys(
      {"image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"});
  MapServerInfo info;
  info.image = root["image"].AsString();
  info.resolution = root["resolution"].AsDouble();
  if (!(info.resolution > 0.0 && info.resolution <= 10.0))
    root["resolution"].Fail("must be in (0, 10] m per cell");
  const YamlReader o = root["origin"].RequireSequence();
  if (o.size() != 3) o.Fail("expected [x, y, yaw]");
  const auto xyz = o.AsDoubles(3);
  info.origin = {xyz[0], xyz[1]};
  if (xyz[2] != 0.0) o.Fail("a rotated map (yaw != 0) is not supported");
  if (root.Has("occupied_thresh")) info.occupied_thresh = root["occupied_thresh"].AsDouble();
  if (root.Has("free_thresh")) info.free_thresh = root["free_thresh"].AsDouble();
  if (!(info.free_thresh >= 0.0 && info.free_thresh < info.occupied_thresh &&
        info.occupied_thresh <= 1.0))
    root["free_thresh"].Fail("thresholds need 0 <= free_thresh < occupied_thresh <= 1");
  if (root.Has("negate")) {
    info.negate = root["negate"].AsInt32();
    if (info.negate != 0 && info.negate != 1) root["negate"].Fail("expected 0 or 1");
  }
  if (root.Has("mode")) {
    info.mode = root["mode"].AsString();
    if (info.mode != "trinary" && info.mode != "scale" && info.mode != "raw")
      root["mode"].Fail("unknown mode (expected trinary, scale or raw)");
  }
  const fs::path img = fs::path(yaml_path).parent_path() / info.image;
  if (!fs::is_regular_file(img))
    root["image"].Fail("image file not found (resolved to " + img.string() + ")");
  return info;
}

// The mean of the colour channels, as map_server reads a pixel; alpha 0 marks unknown (255).
cv::Mat MeanOfChannels(const cv::Mat& img, bool* has_alpha) {
  *has_alpha = img.channels() == 4 || img.channels() == 2;
  if (img.channels() == 1) return img;
  std::vector<cv::Mat> ch;
  cv::split(img, ch);
  const int colours = *has_alpha ? img.channels() - 1 : img.channels();
  cv::Mat sum(img.size(), CV_32S, cv::Scalar(0));
  for (int c = 0; c < colours; ++c) {
    cv::Mat c32;
    ch[c].convertTo(c32, CV_32S);
    sum += c32;
  }
  cv::Mat mean;
  sum.convertTo(mean, CV_8U, 1.0 / colours);
  if (*has_alpha) mean.setTo(cv::Scalar(255), ch.back() == 0);
  return mean;
}

}  // namespace

Grid8 ReadMapServer(const std::string& yaml_path, MapServerInfo* info_out) {
  const MapServerInfo info = ReadMapServerYaml(yaml_path);
  const std::string img_path = (fs::path(yaml_path).parent_path() / info.image).string();
  const cv::Mat decoded = DecodeImageBytes(img_path, ReadFile(img_path), cv::IMREAD_UNCHANGED);
  if (decoded.empty() || decoded.depth() != CV_8U)
    throw ParseError(img_path, "", "", "not a readable 8-bit PGM/PNG image");
  bool has_alpha = false;
  const cv::Mat mean = MeanOfChannels(decoded, &has_alpha);
  cv::Mat alpha;
  if (has_alpha) cv::extractChannel(decoded, alpha, decoded.channels() - 1);
  Grid8 pix = ImageToGrid(mean, info.resolution, info.origin);
  Grid8 transparent(pix.width(), pix.height(), pix.resolution(), pix.origin());
  if (has_alpha) transparent = ImageToGrid(alpha == 0, info.resolution, info.origin);
  Grid8 occ(pix.width(), pix.height(), pix.resolution(), pix.origin());
  for (size_t i = 0; i < pix.size(); ++i) {
    const int v = pix.data()[i];
    if (info.mode == "raw") {  // the pixel is the occupancy value itself
      occ.data()[i] = v <= 100 ? static_cast<unsigned char>(v) : kOccUnknown;
      continue;
    }
    const double p = (info.negate ? v : 255 - v) / 255.0;
    const bool scale = info.mode == "scale";
    if (p > info.occupied_thresh && !(scale && transparent.data()[i])) {
      occ.data()[i] = kOccOccupied;
    } else if (p < info.free_thresh && !(scale && transparent.data()[i])) {
      occ.data()[i] = kOccFree;
    } else if (scale && !transparent.data()[i]) {
      occ.data()[i] = static_cast<unsigned char>(99.0 * (p - info.free_thresh) /
                                                 (info.occupied_thresh - info.free_thresh));
    } else {
      occ.data()[i] = kOccUnknown;
    }
  }
  if (info_out) *info_out = info;
  return occ;
}

std::string FormatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // The shortest text that reads back as the same double (std::to_chars), e.g. 60, 0.1, 1e+300.
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

CsvWriter::CsvWriter(const std::vector<std::string>& header) : columns_(header.size()) {
  for (size_t i = 0; i < header.size(); ++i) text_ += (i ? "," : "") + header[i];
  text_ += "\n";
}

CsvWriter& CsvWriter::Col(const std::string& s) {
  IMAGINAV_CHECK(in_row_ < columns_, "too many CSV columns");
  const bool quote = s.find_first_of(",\"\n") != std::string::npos;
  std::string cell = s;
  if (quote) {
    cell = "\"";
    for (char c : s) cell += c == '"' ? std::string("\"\"") : std::string(1, c);
    cell += "\"";
  }
  text_ += (in_row_++ ? "," : "") + cell;
  return *this;
}
CsvWriter& CsvWriter::Col(double v) { return Col(FormatDouble(v)); }
CsvWriter& CsvWriter::Col(long long v) { return Col(std::to_string(v)); }
void CsvWriter::EndRow() {
  IMAGINAV_CHECK(in_row_ == columns_, "CSV row has the wrong number of columns");
  text_ += "\n";
  in_row_ = 0;
}

int CsvTable::Column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

CsvTable ParseCsv(const std::string& text, const std::string& source) {
  CsvTable t;
  std::vector<std::string> row;
  std::string cell;
  bool quoted = false, any = false;
  int line = 1;
  auto end_row = [&] {
    row.push_back(cell);
    cell.clear();
    if (t.header.empty() && t.rows.empty() && row.size() >= 1 && !any) {
      t.header = row;
    } else {
      if (row.size() != t.header.size())
        throw ParseError(source, "line " + std::to_string(line), std::to_string(row.size()),
                         "row has " + std::to_string(row.size()) + " cells, header " +
                             std::to_string(t.header.size()));
      t.rows.push_back(row);
    }
    any = true;
    row.clear();
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        cell += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(cell);
      cell.clear();
    } else if (c == '\n') {
      end_row();
      ++line;
    } else if (c != '\r') {
      cell += c;
    }
  }
  if (quoted) throw ParseError(source, "line " + std::to_string(line), "", "unterminated quote");
  if (!cell.empty() || !row.empty()) end_row();
  if (t.header.empty()) throw ParseError(source, "", "", "empty CSV file (no header)");
  return t;
}

bool IsStaleTemporary(const std::string& filename) {
  const TempOwner o = TemporaryOwner(filename);
  if (o.pid <= 0 || o.host != HostName()) return false;  // another host's: not ours to judge
  if (o.pid == static_cast<long>(getpid())) return false;
  return ::kill(static_cast<pid_t>(o.pid), 0) != 0 && errno == ESRCH;
}

void RemoveStaleTemporaries(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file(ec) && !e.is_directory(ec)) continue;
    if (IsStaleTemporary(e.path().filename().string())) fs::remove_all(e.path(), ec);
  }
}

}  // namespace imaginav
