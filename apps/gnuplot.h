// Figures rendered by gnuplot (apps/plot_command.cpp): a figure is one or more panels of lines
// over inline data blocks; each is written as DIR/NAME.gp next to its images DIR/NAME.png
// (pngcairo when the installed gnuplot has it, else png) and DIR/NAME.svg. Used by `lobatto plot`,
// `lobatto solve --plot` and `lobatto compare`.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace lobatto::gnuplot {

struct Line {
  std::string data;     // name of a data block of the figure
  std::string columns;  // gnuplot "using" spec, e.g. "1:2" or "1:2:3"
  std::string title;    // legend entry ("" for none)
  std::string style = "lines lw 2";
};

struct Panel {
  std::string title, xlabel, ylabel, zlabel;
  bool three_d = false, logx = false, logy = false, equal_axes = false;
  std::string key;                 // gnuplot "set key" arguments; "" for the default (below the plot)
  std::vector<std::string> extra;  // further gnuplot commands, before the plot
  std::vector<Line> lines;
};

struct Figure {
  std::string name;   // file base name
  std::string title;  // over the whole figure
  int width = 1280, height = 800;
  int rows = 1, cols = 1;
  std::string layout;  // further "set multiplot layout" options, e.g. margins and spacing
  std::vector<Panel> panels;
  std::map<std::string, std::string> data;  // block name -> rows of whitespace-separated numbers
};

// Throws InputError naming the Debian package when gnuplot is not on PATH.
void require();
// "pngcairo" or "png", from `gnuplot -e "set terminal"`.
const std::string& png_terminal();
// Writes DIR/NAME.gp, runs gnuplot on it and returns the files written (script, PNG, SVG).
// Throws std::runtime_error with gnuplot's messages when it fails.
std::vector<std::string> render(const Figure& figure, const std::string& dir);

// A gnuplot double-quoted string literal.
std::string quote(const std::string& s);

}  // namespace lobatto::gnuplot
