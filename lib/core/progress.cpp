#include "core/progress.h"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>

namespace imaginav {
namespace {

double Now() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::atomic<bool> g_line_open{false};  // a progress line on the terminal not yet ended

}  // namespace

Progress::Progress(std::string label, long long total, long long already)
    : label_(std::move(label)), total_(total), already_(already), start_(Now()), tty_(isatty(2)) {}

void Progress::Print(long long done, double now) {
  last_ = now;
  printed_ = done;
  const double el = now - start_;
  // A rate over less than a second of work says nothing yet (the first update of a run came
  // out as 59840/s): until then the line shows no rate and no ETA.
  const bool measured = el >= 1.0 || (done >= total_ && el > 0);
  const double rate = measured ? static_cast<double>(done - already_) / el : 0.0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
  char speed[64] = "-/s ETA -";
  if (measured) std::snprintf(speed, sizeof speed, "%.1f/s ETA %.0fs", rate, eta);
  std::FILE* out = tty_ ? stderr : stdout;
  std::fprintf(out, "%s%s: %lld/%lld (%.1f%%) %s%s", tty_ ? "\r" : "", label_.c_str(), done, total_,
               total_ ? 100.0 * done / total_ : 100.0, speed, tty_ ? "   " : "\n");
  std::fflush(out);
  if (tty_) g_line_open = true;
}

void Progress::Update(long long done) {
  const double now = Now();
  if (last_ >= 0.0 && now - last_ < (tty_ ? 0.5 : 5.0) && done < total_) return;
  if (done == printed_) return;
  Print(done, now);
}

void Progress::Finish() {
  if (printed_ != total_) Print(total_, Now());
  if (tty_ && g_line_open.exchange(false)) std::fprintf(stderr, "\n");
}

void Progress::ClearLine() {
  if (g_line_open.exchange(false)) std::fprintf(stderr, "\r\033[K");
}

}  // namespace imaginav
