#include "sim/bag_recorder.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "core/error.h"
#include "core/io.h"
#include "sensing/semantic_laser.h"
#include "world/raster.h"

namespace fs = std::filesystem;

namespace imaginav::sim {

namespace {

constexpr const char* kPython = "/usr/bin/python3";
constexpr const char* kMagic = "imaginav-episode-stream 1\n";
enum Kind : unsigned char { kMap = 1, kScan = 2, kCycle = 3, kGrid = 4, kPlan = 5, kEnd = 6 };
constexpr size_t kFlushBytes = 1 << 18;

}  // namespace

void BagOptions::Validate() const {
  if (!(fused_period > 0.0 && std::isfinite(fused_period)))
    throw ValidationError("bag", "fused_period", FormatValue(fused_period), "must be > 0");
  if (!(time_offset >= 0.0 && std::isfinite(time_offset)))
    throw ValidationError("bag", "time_offset", FormatValue(time_offset), "must be >= 0");
}

std::string BagRecorder::PythonDir() {
  // Found at run time, so that a moved or installed build finds its writer: the environment's
  // IMAGINAV_PYTHON_DIR, then beside the program (an install's share/imaginav/python, a build
  // folder's ../../python in the tree), then the tree the program was built from.
  std::vector<fs::path> candidates;
  if (const char* env = std::getenv("IMAGINAV_PYTHON_DIR"); env && *env)
    candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path() / ".." / "share" / "imaginav" / "python");
    candidates.push_back(exe.parent_path() / ".." / ".." / "python");
  }
  candidates.emplace_back(IMAGINAV_PYTHON_DIR);
  std::string tried;
  for (const fs::path& c : candidates) {
    if (fs::is_regular_file(c / "imaginav" / "rosbag_writer.py", ec))
      return c.lexically_normal().string();
    tried += (tried.empty() ? "" : ", ") + c.lexically_normal().string();
  }
  throw IoError("imaginav/rosbag_writer.py", "", "",
                "the bag writer's Python package is in none of " + tried +
                    " (set IMAGINAV_PYTHON_DIR to the folder that holds imaginav/)");
}

BagRecorder::BagRecorder(std::string bag_path, BagOptions options)
    : path_(std::move(bag_path)), options_(options) {
  options_.Validate();
  if (path_.empty()) throw ValidationError("command line", "--bag", "", "names no file");
  std::error_code ec;
  // The writer rule (core/io.h): no device, FIFO, link or folder, and none of the tool's inputs.
  CheckWriteTarget(path_, "--bag");
  const fs::path parent = fs::path(path_).parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec))
    throw IoError(path_, "--bag", "", "its folder does not exist");
  // What a killed run left there (its partial bag and the writer's error file) goes now.
  RemoveStaleTemporaries(parent.empty() ? std::string(".") : parent.string());
  partial_ = TempName(path_);
  err_file_ = partial_ + ".err";
  int sv[2], ready[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0 ||
      ::pipe2(ready, O_CLOEXEC) != 0)
    throw IoError(path_, "", "", std::string("cannot open a stream: ") + std::strerror(errno));
  const std::string offset = FormatValue(options_.time_offset);
  // Everything the child needs is made before fork: it only calls async-signal-safe functions.
  std::vector<std::string> env_text = {"PYTHONPATH=" + PythonDir()};
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "PYTHONPATH=", 11) != 0) env_text.emplace_back(*e);
  std::vector<char*> env;
  env.reserve(env_text.size() + 1);
  for (std::string& e : env_text) env.push_back(e.data());
  env.push_back(nullptr);
  const std::string module = "imaginav.rosbag_writer";
  std::vector<const char*> args = {kPython,          "-m",       module.c_str(), "--out",
                                   partial_.c_str(), "--offset", offset.c_str(), nullptr};
  const pid_t pid = ::fork();
  if (pid < 0) throw IoError(path_, "", "", "cannot start the bag writer");
  if (pid == 0) {
    const int err = ::open(err_file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(sv[1], STDIN_FILENO);
    ::dup2(ready[1], STDOUT_FILENO);
    if (err >= 0) ::dup2(err, STDERR_FILENO);
    ::execve(kPython, const_cast<char* const*>(args.data()), env.data());
    ::_exit(127);
  }
  pid_ = pid;
  ::close(sv[1]);
  ::close(ready[1]);
  fd_ = sv[0];
  ready_fd_ = ready[0];
  // A deep socket buffer lets the episode run ahead of the writer.
  const int bytes = 8 << 20;
  ::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &bytes, sizeof bytes);
  buffer_ = kMagic;
}

BagRecorder::~BagRecorder() {
  if (!finished_) Stop();
}

int BagRecorder::Reap(bool kill) {
  for (int* fd : {&ready_fd_, &fd_}) {
    if (*fd >= 0) ::close(*fd);  // the writer then reads the end of its stream
    *fd = -1;
  }
  int status = 0;
  if (pid_ > 0) {
    if (kill) ::kill(pid_, SIGTERM);
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  pid_ = -1;
  return status;
}

void BagRecorder::Stop() {
  Reap(true);
  ::unlink(partial_.c_str());
  ::unlink(err_file_.c_str());
}

void BagRecorder::Fail(const std::string& what) {
  Reap(false);
  const std::string why = LastLineOf(err_file_);
  finished_ = true;
  ::unlink(partial_.c_str());
  ::unlink(err_file_.c_str());
  throw IoError(path_, "", "", why.empty() ? what : what + ": " + why);
}

void BagRecorder::AwaitReady() {
  // The writer says `ready` once its imports are done (while the episode has been running);
  // anything else is its one-line reason.
  char buf[8] = {};
  ssize_t got = 0;
  while ((got = ::read(ready_fd_, buf, sizeof buf - 1)) < 0 && errno == EINTR) {
  }
  ::close(ready_fd_);
  ready_fd_ = -1;
  if (got >= 5 && std::strncmp(buf, "ready", 5) == 0) return;
  const int status = Reap(false);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    Stop();
    finished_ = true;
    throw IoError(path_, "--bag", "", std::string(kPython) + " not found; `make ros` installs it");
  }
  Fail("cannot write a bag");
}

void BagRecorder::Flush() {
  if (ready_fd_ >= 0) AwaitReady();
  size_t off = 0;
  while (off < buffer_.size()) {
    const ssize_t n = ::send(fd_, buffer_.data() + off, buffer_.size() - off, MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      Fail("the bag writer stopped");
    }
    off += static_cast<size_t>(n);
  }
  buffer_.clear();
}

void BagRecorder::Put(const void* data, size_t n) {
  buffer_.append(static_cast<const char*>(data), n);
}

void BagRecorder::Head(unsigned char kind, double t) {
  if (buffer_.size() >= kFlushBytes) Flush();
  Put(kind);
  Put(t);
}

void BagRecorder::PutGrid(const Grid8& cells, const std::vector<signed char>& values) {
  Put(static_cast<std::int32_t>(cells.width()));
  Put(static_cast<std::int32_t>(cells.height()));
  Put(cells.resolution());
  Put(cells.origin().x());
  Put(cells.origin().y());
  Put(values.data(), values.size());
}

std::vector<signed char> TrueOccupancy(const world::Map& map, const Grid8& geometry) {
  Grid8 truth(geometry.width(), geometry.height(), geometry.resolution(), geometry.origin(), 0);
  world::RasteriseLayer(map, world::Layer::kWalls, truth, 1);
  world::RasteriseLayer(map, world::Layer::kFootprints, truth, 1);
  std::vector<signed char> v(truth.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = truth.data()[i] ? 100 : 0;
  return v;
}

void BagRecorder::OnStart(const world::Map& map, const Grid8& walls) {
  geometry_ = Grid8(walls.width(), walls.height(), walls.resolution(), walls.origin(), 0);
  Head(kMap, 0.0);
  PutGrid(geometry_, TrueOccupancy(map, geometry_));
}

void BagRecorder::OnScan(double t, const sensing::Scan& scan) {
  const sensing::LaserScanFields f = sensing::ToLaserScanFields(scan);
  Head(kScan, t);
  Put(f.angle_min);
  Put(f.angle_increment);
  Put(f.range_min);
  Put(f.range_max);
  Put(static_cast<std::int32_t>(f.ranges.size()));
  Put(f.ranges.data(), f.ranges.size() * sizeof(float));
  for (float c : f.intensities) Put(static_cast<unsigned char>(c));
}

void BagRecorder::OnFused(double t, const mapping::FusedMap& fused) {
  if (t - last_fused_ < options_.fused_period - 1e-9) return;
  last_fused_ = t;
  const std::vector<signed char> v = fused.Occupancy(geometry_);
  Head(kGrid, t);
  Put(static_cast<unsigned char>(0));
  PutGrid(geometry_, v);
}

void BagRecorder::OnImagination(double t, const imagination::ImaginationWindow& w) {
  const std::vector<signed char> v = imagination::ImaginationOccupancy(w);
  Head(kGrid, t);
  Put(static_cast<unsigned char>(1));
  PutGrid(w.occupied, v);
}

void BagRecorder::OnGlobalPlan(double t, const std::vector<Point2>& path, bool fallback) {
  Head(kPlan, t);
  Put(static_cast<unsigned char>(fallback));
  Put(static_cast<std::int32_t>(path.size()));
  for (const Point2& p : path) {
    Put(p.x());
    Put(p.y());
  }
}

void BagRecorder::OnCycle(double t, const Cycle& c) {
  Head(kCycle, t);
  for (double d : {c.pose.x, c.pose.y, c.pose.theta, c.odom.x, c.odom.y, c.odom.theta, c.robot_v,
                   c.robot_w, c.v, c.w})
    Put(d);
  Put(static_cast<unsigned char>(c.under_object));
  const size_t n = c.local_plan.size();
  Put(static_cast<std::int32_t>(n));
  for (size_t i = 0; i < n; ++i) {
    const Pose2& p = c.local_plan[i];
    Put(p.x);
    Put(p.y);
    Put(p.theta);
  }
}

void BagRecorder::OnEnd(double t, EndReason reason, const Pose2& pose) {
  Head(kEnd, t);
  Put(static_cast<unsigned char>(reason == EndReason::kCollision));
  Put(pose.x);
  Put(pose.y);
  Put(pose.theta);
  const std::string name = EndReasonName(reason);
  Put(static_cast<std::uint32_t>(name.size()));
  Put(name.data(), name.size());
}

void BagRecorder::Finish() {
  IMAGINAV_CHECK(!finished_, "a bag is finished once");
  Flush();
  const int status = Reap(false);
  if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0)) Fail("the bag writer failed");
  finished_ = true;
  ::unlink(err_file_.c_str());
  try {
    CheckWriteTarget(path_, "--bag");  // again: the path may have changed during the episode
  } catch (...) {
    ::unlink(partial_.c_str());
    throw;
  }
  if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(partial_.c_str());
    throw IoError(path_, "", "", std::string("rename failed: ") + std::strerror(err));
  }
}

}  // namespace imaginav::sim
