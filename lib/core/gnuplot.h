// Figures drawn by gnuplot (Debian's gnuplot-nox, installed by `make deps`). A figure is its
// script and its data files; the script reads the data by bare file names and writes NAME.png
// and NAME.pdf,
// so a user can restyle it and run `gnuplot NAME.gp` in the folder that holds them.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/io.h"

namespace imaginav {

struct GnuplotFigure {
  std::string name;                         // NAME: NAME.gp, NAME.png, NAME.pdf
  std::string script;                       // gnuplot commands, without terminal and output
  std::map<std::string, std::string> data;  // file name -> contents, beside the script
  int width = 900, height = 540;            // [px]
  // The script as written: terminal, output NAME.png, `script`, then the PDF by `replot`.
  std::string FullScript() const;
};

// Renders the figure in a scratch folder: the PNG (pngcairo) and the vector PDF (pdfcairo) of
// the same plot. Throws IoError naming gnuplot and its last line of error output when it is
// missing or fails.
struct RenderedFigure {
  std::string png, pdf;
};
RenderedFigure RenderGnuplot(const GnuplotFigure& figure);

// Adds NAME.gp, the data files, NAME.png and NAME.pdf (rendered now) under `folder` of the set.
void AddGnuplotFigure(OutputSet& out, const std::string& folder, const GnuplotFigure& figure);

// The one way text reaches a gnuplot script; every script writer uses these two. Data goes
// through data files; names and titles through these literals, never interpolated bare.
// A gnuplot string literal: single-quoted (no command or macro substitution inside), quotes
// doubled, control characters (a line break would end the command) as spaces.
std::string GnuplotQuote(const std::string& text);
// A string expression of several lines (a title over two lines): each line a GnuplotQuote
// literal, joined by the constant "\n".
std::string GnuplotLines(const std::vector<std::string>& lines);
// "#rrggbb" of a BGR triple as OpenCV holds colours.
std::string GnuplotColor(double b, double g, double r);

}  // namespace imaginav
