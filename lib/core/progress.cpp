#include "core/progress.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>

namespace imaginav {
namespace {

double Now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace

Progress::Progress(std::string label, long long total)
    : label_(std::move(label)), total_(total), start_(Now()), tty_(isatty(2)) {}

void Progress::Update(long long done) {
  const double now = Now();
  if (last_ >= 0.0 && now - last_ < (tty_ ? 0.5 : 5.0) && done < total_) return;
  last_ = now;
  const double el = now - start_;
  const double rate = el > 0 ? done / el : 0.0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
  std::fprintf(stderr, "%s%s: %lld/%lld (%.1f%%) %.1f/s ETA %.0fs%s", tty_ ? "\r" : "",
               label_.c_str(), done, total_, total_ ? 100.0 * done / total_ : 100.0, rate, eta,
               tty_ ? "   " : "\n");
}

void Progress::Finish() {
  last_ = -1.0;
  Update(total_);
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace imaginav
