// Progress for long work: count/total, rate and ETA.
// - On a terminal (stderr is a tty): one line on stderr, redrawn at most twice a second and
//   ended once by Finish. The error handler clears it (ClearLine) before it prints an error, so
//   that an error is exactly one line.
// - Otherwise (a log file, a pipe): a line on stdout every 5 s, so that stderr holds only the
//   tool's messages and errors.
#pragma once

#include <string>

namespace imaginav {

class Progress {
 public:
  // `already`: work done before this run (a resumed run counts on from it; the rate and ETA
  // cover this run's work only).
  Progress(std::string label, long long total, long long already = 0);
  void Update(long long done);
  // Prints the final count once (unless it was the last printed) and ends the line.
  void Finish();
  // Clears an open progress line on the terminal; a no-op otherwise.
  static void ClearLine();

 private:
  void Print(long long done, double now);
  std::string label_;
  long long total_, already_;
  double start_;
  double last_ = -1.0;
  long long printed_ = -1;  // the count last printed
  bool tty_;
};

}  // namespace imaginav
