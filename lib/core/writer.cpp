// core/io.h: the writer rule: noted inputs, write targets, OutputSet's all-at-once commit, the
// folder's writer lock and list, and a killed writer's stale temporaries.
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
