// Running the command-line tools as subprocesses in tests, and the bad-input contract: exit
// status 2, exactly one error line naming the file and field, nothing written.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "core/io.h"
#include "test_util.h"

namespace imaginav::testing {

struct ToolRun {
  int status;
  std::string err;
};

// Runs build/bin/imaginav-<tool> <args> from the source folder; stderr is captured.
inline ToolRun RunTool(const std::string& tool, const std::string& args, const TempDir& tmp) {
  const std::string err_file = tmp.File("stderr.txt");
  const std::string cmd = "cd " + std::string(IMAGINAV_SOURCE_DIR) + " && " +
                          std::string(IMAGINAV_BIN_DIR) + "/imaginav-" + tool + " " + args +
                          " > /dev/null 2> " + err_file;
  const int raw = std::system(cmd.c_str());
  ToolRun r{WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, ReadFile(err_file)};
  std::filesystem::remove(err_file);
  return r;
}

// A page rendered by Debian's headless Chromium: what its #report-status element says after the
// page loaded (--dump-dom), the console messages it logged at error level or as uncaught
// exceptions, and whether the PNG and the PDF were written.
struct BrowserRun {
  int status = -1;
  std::string report_status, console_errors;
  bool png = false, pdf = false;
};

inline BrowserRun RenderInChromium(const std::string& html, const std::string& png,
                                   const std::string& pdf, const TempDir& tmp) {
  // The flags keep Chromium off the network (the machine has none) and out of the user's profile.
  const std::string base =
      "chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync "
      "--allow-file-access-from-files --user-data-dir=" +
      tmp.File("chromium-profile") + " --window-size=1200,2400 ";
  const std::string url = "file://" + std::filesystem::absolute(html).string();
  BrowserRun r;
  const std::string dom = tmp.File("dom.html"), log = tmp.File("chromium.log");
  int raw = std::system(
      (base + "--enable-logging=stderr --v=0 --dump-dom '" + url + "' > " + dom + " 2> " + log)
          .c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  const std::string text = ReadFile(dom);
  const size_t at = text.find("id=\"report-status\">");
  if (at != std::string::npos) {
    const size_t start = text.find('>', at) + 1;
    r.report_status = text.substr(start, text.find('<', start) - start);
  }
  std::istringstream lines(ReadFile(log));
  for (std::string line; std::getline(lines, line);)
    if (line.find("CONSOLE") != std::string::npos &&
        (line.find("ERROR") != std::string::npos || line.find("Uncaught") != std::string::npos))
      r.console_errors += line + "\n";
  raw = std::system((base + "--screenshot=" + png + " '" + url + "' > /dev/null 2>&1").c_str());
  raw |= std::system((base + "--print-to-pdf=" + pdf + " '" + url + "' > /dev/null 2>&1").c_str());
  r.png = std::filesystem::exists(png) && std::filesystem::file_size(png) > 1000;
  r.pdf = std::filesystem::exists(pdf) && std::filesystem::file_size(pdf) > 1000;
  if (raw != 0 && r.status == 0) r.status = 1;
  return r;
}

inline int Lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

inline void ExpectBadInput(const std::string& tool, const std::string& args, const TempDir& tmp,
                           const std::string& out, const std::vector<std::string>& fragments) {
  const ToolRun r = RunTool(tool, args, tmp);
  EXPECT_EQ(r.status, 2) << tool << " " << args << "\n" << r.err;
  EXPECT_EQ(Lines(r.err), 1) << tool << " " << args << "\n" << r.err;
  for (const auto& f : fragments)
    EXPECT_NE(r.err.find(f), std::string::npos) << tool << " " << args << "\n" << r.err;
  namespace fs = std::filesystem;
  EXPECT_FALSE(fs::exists(out) && fs::is_directory(out) && !fs::is_empty(out))
      << "output written for: " << tool << " " << args;
}

}  // namespace imaginav::testing
