// Progress off a terminal (as under ctest): lines on stdout, never on stderr (so that an error is
// the only line there), and the final count printed once.
#include "core/progress.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

namespace imaginav {
namespace {

int Count(const std::string& text, const std::string& part) {
  int n = 0;
  for (size_t p = text.find(part); p != std::string::npos; p = text.find(part, p + 1)) ++n;
  return n;
}

TEST(Progress, OffATerminalItGoesToStdoutAndEndsOnce) {
  ASSERT_FALSE(isatty(2)) << "run this test with stderr redirected";
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  Progress p("work", 3);
  p.Update(1);
  p.Update(3);
  p.Finish();
  Progress::ClearLine();  // nothing to clear off a terminal
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "");
  EXPECT_EQ(Count(out, "work: 1/3"), 1) << out;
  EXPECT_EQ(Count(out, "work: 3/3"), 1) << out;  // Finish does not repeat it
  EXPECT_EQ(Count(out, "\n"), 2) << out;
}

}  // namespace
}  // namespace imaginav
