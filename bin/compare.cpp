// imaginav-compare: compares two result folders (CSV cell by cell with tolerances, PGM pixel by
// pixel); prints a short report; exit 0 when they agree, 3 when anything differs beyond
// tolerance, 2 on bad input, 1 only for an internal error (so that a crash never reads as a
// difference).
#include "experiment/compare.h"

#include <cstdio>

#include "bin/tool.h"
#include "core/io.h"
#include "experiment/compare_report.h"

using namespace imaginav;

int main(int argc, char** argv) {
  CLI::App app(
      "Compares two result folders: first what differs in their configurations (run.yaml) and\n"
      "each agent's paired differences B - A over the shared episodes with their intervals,\n"
      "then the CSV tables cell by cell (numeric tolerance per column,\n"
      "counts exact, wall-clock cycle times ignored by default) and PGM images pixel by\n"
      "pixel. Exit status 0: they agree; 3: something differs beyond tolerance; 2: bad input;\n"
      "1: internal error.",
      "imaginav-compare");
  std::string a, b, tol;
  app.add_option("A", a, "first result folder")->required();
  app.add_option("B", b, "second result folder")->required();
  app.add_option("--tol", tol, "tolerance file (YAML: numbers, columns, pixel_share)");
  std::string report;
  app.add_option("--report", report,
                 "also write DIR/compare.html: the configuration diff, the paired table, A's and "
                 "B's trajectories over one map and their box plots side by side (PNG and PDF "
                 "under DIR/figures)");
  app.footer(
      "Example: imaginav-compare results/reference/paper results/paper --report /tmp/compare");
  int status = 0;
  const int rc = RunTool(app, argc, argv, [&] {
    experiment::CompareOptions o = experiment::CompareOptions::Defaults();
    if (!tol.empty()) o.LoadFile(tol);
    if (!report.empty()) CheckOutputDir(report);
    const experiment::CompareReport r = experiment::CompareFolders(a, b, o);
    if (!report.empty()) experiment::WriteCompareReport(a, b, r, report);
    for (const auto& l : r.lines) std::printf("%s\n", l.c_str());
    std::printf("%d files compared, %d differences beyond tolerance\n", r.files_compared,
                r.differences);
    status = r.differences > 0 ? 3 : 0;
  });
  return rc != 0 ? rc : status;
}
