#include "core/gnuplot.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace imaginav
