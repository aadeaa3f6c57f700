#include "experiment/folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/io.h"

namespace imaginav::experiment {

namespace fs = std::filesystem;

namespace {

const char* const kLockFile = "experiment.lock";

std::string LineValue(const std::string& text, const std::string& key) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key + ": ", 0) == 0) return line.substr(key.size() + 2);
  return "";
}

// The experiment a folder's results belong to: its lock file's name, or for a folder written
// before lock files existed, summary.md's title.
std::string HeldName(const std::string& out_dir, const std::string& identity) {
  if (!identity.empty()) return LineValue(identity, "name");
  const fs::path summary = fs::path(out_dir) / "summary.md";
  std::error_code ec;
  if (!fs::is_regular_file(summary, ec)) return "";
  const std::string text = ReadFile(summary.string());
  const std::string title = "# Experiment ";
  if (text.rfind(title, 0) != 0) return "";
  return text.substr(title.size(), text.find('\n') - title.size());
}

std::string ReadAll(int fd) {
  std::string text;
  char buf[4096];
  ::lseek(fd, 0, SEEK_SET);
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0;) text.append(buf, static_cast<size_t>(n));
  return text;
}

void Clear(const std::string& out_dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out_dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name == kLockFile || !IsExperimentOutput(name)) continue;
    fs::remove_all(e.path(), ec);
    if (ec) throw IoError(e.path().string(), "--force", "", "cannot remove: " + ec.message());
  }
}

}  // namespace

bool IsExperimentOutput(const std::string& name) {
  const auto has = [&](const char* prefix, const char* suffix) {
    const std::string p(prefix), s(suffix);
    return name.size() >= p.size() + s.size() && name.rfind(p, 0) == 0 &&
           name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  return name == "episodes" || name == "episodes.csv" || name == "summary.md" ||
         name == "report.html" || name == "stats.csv" || name == "figures" || name == "run.yaml" ||
         name == "INCOMPLETE" || name == kLockFile || has("table_", ".csv") ||
         has("trajectories_", ".png") || has("imagination_", ".png");
}

std::string ChangedLines(const std::string& before, const std::string& now, size_t max) {
  auto lines = [](const std::string& t) {
    std::vector<std::string> v;
    std::istringstream in(t);
    for (std::string l; std::getline(in, l);) v.push_back(l);
    return v;
  };
  const std::vector<std::string> old_lines = lines(before), new_lines = lines(now);
  auto key = [](const std::string& l) { return l.substr(0, l.find(':')); };
  auto trim = [](std::string s) { return s.erase(0, s.find_first_not_of(' ')); };
  std::string out;
  size_t n = 0;
  for (const auto& l : new_lines) {
    if (std::find(old_lines.begin(), old_lines.end(), l) != old_lines.end()) continue;
    std::string change = trim(l) + " (new)";
    for (const auto& o : old_lines)
      if (key(o) == key(l) && std::find(new_lines.begin(), new_lines.end(), o) == new_lines.end()) {
        change =
            trim(key(l)) + ":" + o.substr(key(o).size() + 1) + " ->" + l.substr(key(l).size() + 1);
        break;
      }
    if (n++ < max) out += (out.empty() ? "" : "; ") + change;
  }
  if (n > max) out += "; and " + std::to_string(n - max) + " more";
  return out;
}

FolderLock::FolderLock(const ExperimentConfig& config, const std::string& out_dir, bool force) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw IoError(out_dir, "--out", "", "cannot create folder: " + ec.message());
  const std::string file = (fs::path(out_dir) / kLockFile).string();
  const bool had_lock = fs::exists(file, ec);
  // The experiment file itself among what the run writes (-e DIR/run.yaml --out DIR).
  // and any input of the run (the experiment file, a map, a catalog, a model) inside a folder
  // of what the run writes or --force clears (-e OUT/figures/e.yaml --out OUT).
  for (const auto& e : fs::directory_iterator(out_dir, ec)) {
    if (!IsExperimentOutput(e.path().filename().string())) continue;
    if (e.is_regular_file(ec) && fs::equivalent(e.path(), config.file, ec))
      throw ValidationError(config.file, "--out", out_dir,
                            "the experiment file is one of the files the run writes there (" +
                                e.path().filename().string() +
                                "); keep experiment files outside their output folder");
    if (e.is_directory(ec))
      for (const std::string& input : InputsUnder(e.path().string()))
        throw ValidationError(config.file, "--out", out_dir,
                              "the run's input " + input + " lies in " +
                                  e.path().filename().string() +
                                  "/, which the run writes (and --force clears); keep inputs "
                                  "outside their output folder");
  }
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw IoError(file, "--out", "", std::string("cannot open: ") + std::strerror(errno));
  const std::string identity = config.IdentityText();
  try {
    // Alone: exclusive. In use: shared, then the identity decides. The exclusive holder keeps
    // it only while it checks and writes, so a shared lock comes within moments.
    for (int attempt = 0;; ++attempt) {
      if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) break;
      if (::flock(fd_, LOCK_SH | LOCK_NB) == 0) {
        const std::string held = ReadAll(fd_);
        if (held == identity) {
          joined_ = true;
          previous_ = held;
          return;
        }
        throw ValidationError(out_dir, "--out", "",
                              "in use by a running experiment '" + LineValue(held, "name") +
                                  "' with another configuration (" +
                                  ChangedLines(held, identity, 2) +
                                  "); wait for it to finish or choose another folder");
      }
      if (attempt > 200) throw IoError(file, "--out", "", "lock not obtained within 10 s");
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    previous_ = ReadAll(fd_);
    const std::string held_name = HeldName(out_dir, previous_);
    // An empty lock that was there before: a run killed before it wrote its identity; its
    // episode files carry their configuration's hash, so the resume sorts them.
    if (held_name.empty() && previous_.empty() && !had_lock && !force) {
      // No experiment wrote here: what has an output's name is the user's, not ours to replace.
      for (const auto& e : fs::directory_iterator(out_dir, ec)) {
        const std::string name = e.path().filename().string();
        if (name == kLockFile || !IsExperimentOutput(name)) continue;
        ::unlink(file.c_str());  // the lock this run created
        throw ValidationError(out_dir, "--out", "",
                              "holds " + name +
                                  ", which no experiment wrote there (the folder has no "
                                  "experiment.lock); choose another folder, or add --force to "
                                  "replace it");
      }
    }
    if (!held_name.empty() && held_name != config.name) {
      if (!force)
        throw ValidationError(out_dir, "--out", "",
                              "holds the results of another experiment, '" + held_name +
                                  "'; choose another folder, or add --force to replace them");
      Clear(out_dir);
      previous_.clear();
    } else if (force) {
      Clear(out_dir);
      previous_.clear();
    }
    // Written over the old identity, then cut to length: a kill in between leaves the old one
    // (a resume writes the same) or the new one with the old one's tail, never an empty lock.
    if (::pwrite(fd_, identity.data(), identity.size(), 0) !=
            static_cast<ssize_t>(identity.size()) ||
        ::ftruncate(fd_, static_cast<off_t>(identity.size())) != 0)
      throw IoError(file, "--out", "", std::string("cannot write: ") + std::strerror(errno));
    ::flock(fd_, LOCK_SH);  // others of the same identity may join now
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

}  // namespace imaginav::experiment
