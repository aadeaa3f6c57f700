// The shared frame of every imaginav command-line tool: CLI11 flags, options from a YAML file
// (--config; flags override it), one-line errors with exit status 2 for bad input, and the
// resolved options written next to every result.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

#include "core/geometry.h"

namespace imaginav {

// Parses argv and runs body. Returns the process exit status: 0 on success (and for --help),
// 2 for bad input (flags, files, options), 1 for an internal error.
int RunTool(CLI::App& app, int argc, char** argv, const std::function<void()>& body);

// "x,y,theta" -> Pose2; throws ValidationError naming `field`.
Pose2 ParsePose(const std::string& text, const std::string& field);
// "x,y" -> Point2; throws ValidationError naming `field`.
Point2 ParsePoint(const std::string& text, const std::string& field);

// YAML text describing the run: the tool, the git revision and every resolved option.
std::string RunMetadataYaml(const CLI::App& app);

// The git revision the binaries were built from ("unknown" outside a git checkout).
const char* GitRevision();

// Progress on stderr for long work: count/total, rate and ETA, at most twice a second.
class Progress {
 public:
  Progress(std::string label, long long total);
  void Update(long long done);
  void Finish();

 private:
  std::string label_;
  long long total_;
  double start_;
  double last_ = -1.0;
  bool tty_;
};

}  // namespace imaginav
