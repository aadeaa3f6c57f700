// Progress on stderr for long work: count/total, rate and ETA, at most twice a second on a
// terminal (every 5 s otherwise).
#pragma once

#include <string>

namespace imaginav {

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
