#include "core/gnuplot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "core/error.h"

namespace imaginav {
namespace {

// A gnuplot figure is a PNG and a PDF of the same plot, the same bytes every time it is drawn
// (cairo's creation date is fixed), and a broken script is an error naming gnuplot's line.
TEST(Gnuplot, APngAndAReproduciblePdfOfOnePlot) {
  GnuplotFigure f;
  f.name = "line";
  f.data["line.dat"] = "0 0\n1 1\n2 4\n";
  f.script = "plot 'line.dat' using 1:2 with lines title 'y'\n";
  const RenderedFigure a = RenderGnuplot(f), b = RenderGnuplot(f);
  EXPECT_EQ(a.png.rfind("\x89PNG", 0), 0u);
  EXPECT_EQ(a.pdf.rfind("%PDF", 0), 0u);
  EXPECT_EQ(a.pdf, b.pdf);
  EXPECT_NE(a.pdf.find("/CreationDate (D:19700101000000"), std::string::npos);
  f.script = "plot 'missing.dat' using 1:2\n";
  try {
    RenderGnuplot(f);
    FAIL() << "a missing data file rendered";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("line.gp"), std::string::npos) << e.what();
  }
}

// No text reaches gnuplot's shell: a name holding a line break and a `system` command, a
// backquoted command in a two-line title and a macro stay text in the figure.
TEST(Gnuplot, NoNameOrTitleRunsACommand) {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("imaginav_gp_inject_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string mark1 = (dir / "mark1").string(), mark2 = (dir / "mark2").string(),
                    mark3 = (dir / "mark3").string();
  GnuplotFigure f;
  f.name = "safe";
  f.data["safe.dat"] = "0 0\n1 1\n";
  f.script = "cmd = 'touch " + mark3 + "'\nset title " +
             GnuplotLines({"map `touch " + mark2 + "`", "second @cmd line"}) + "\nplot " +
             GnuplotQuote("safe.dat") + " using 1:2 with lines title " +
             GnuplotQuote("x'\nsystem 'touch " + mark1 + "'\n") + "\n";
  EXPECT_NO_THROW(RenderGnuplot(f)) << f.FullScript();
  EXPECT_FALSE(fs::exists(mark1)) << f.FullScript();
  EXPECT_FALSE(fs::exists(mark2)) << f.FullScript();
  EXPECT_FALSE(fs::exists(mark3)) << f.FullScript();
  EXPECT_EQ(GnuplotQuote("a'b\nc\td"), "'a''b c d'");
  EXPECT_EQ(GnuplotLines({"a", "b"}), "'a'.\"\\n\".'b'");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace imaginav
