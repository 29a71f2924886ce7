// gnuplot::render and its helpers (apps/gnuplot.h).
#include "apps/gnuplot.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "driver/output_folder.h"
#include "framework/errors.h"

namespace lobatto {

namespace gnuplot {

namespace {

std::string shell_quote(const std::string& s) {
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

std::string run(const std::string& command, int* status) {
  std::string out;
  FILE* p = popen(command.c_str(), "r");
  if (!p) {
    *status = -1;
    return out;
  }
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  *status = pclose(p);
  return out;
}

}  // namespace

std::string quote(const std::string& s) {
  std::string r = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') r += '\\';
    if (c == '\n') {
      r += "\\n";
      continue;
    }
    r += c;
  }
  return r + "\"";
}

void require() {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0)
    throw InputError(
        "gnuplot is not on PATH; plots need it: install the Debian package gnuplot-nox "
        "(apt-get install gnuplot-nox)");
}

const std::string& png_terminal() {
  static const std::string terminal = [] {
    int status = 0;
    const std::string list = run("gnuplot -e 'set terminal' </dev/null 2>&1", &status);
    return std::string(list.find("pngcairo") != std::string::npos ? "pngcairo" : "png");
  }();
  return terminal;
}

std::vector<std::string> render(const Figure& f, const std::string& dir) {
  const std::string base = dir + "/" + f.name;
  std::ostringstream gp;
  std::string comment = f.title;  // one comment line, whatever lines the title has
  std::replace(comment.begin(), comment.end(), '\n', ' ');
  gp << "# " << comment << "\n# written by lobatto; re-run with: gnuplot " << f.name << ".gp\n";
  for (const auto& [name, rows] : f.data) {
    gp << "$" << name << " << EOD\n" << rows;
    if (!rows.empty() && rows.back() != '\n') gp << "\n";
    gp << "EOD\n";
  }
  auto body = [&](std::ostream& o) {
    const bool multi = f.panels.size() > 1;
    if (multi)
      o << "set multiplot layout " << f.rows << "," << f.cols << " title " << quote(f.title) << " font ',14'"
        << (f.layout.empty() ? "" : " " + f.layout) << "\n";
    for (const auto& p : f.panels) {
      o << "reset\nset grid\nset border lw 1\n"
        << "set key "
        << (!p.key.empty() ? p.key : "below box")  // outside the plot area: a key never covers a curve
        << "\n";
      std::string title = multi ? p.title : (p.title.empty() ? f.title : f.title + "\n" + p.title);
      o << "set title " << quote(title) << (multi ? "" : " font ',13'") << "\n";
      o << "set xlabel " << quote(p.xlabel) << "\nset ylabel " << quote(p.ylabel) << "\n";
      if (p.three_d)
        o << "set zlabel " << quote(p.zlabel) << " rotate parallel\nset ticslevel 0\nset view 58,30,1.25\n";
      if (p.logx) o << "set logscale x\nset format x '%g'\n";
      if (p.logy) o << "set logscale y\nset format y '%.0e'\n";
      if (p.equal_axes) o << (p.three_d ? "set view equal xyz\n" : "set size ratio -1\n");
      for (const auto& e : p.extra) o << e << "\n";
      o << (p.three_d ? "splot " : "plot ");
      for (size_t i = 0; i < p.lines.size(); ++i) {
        const auto& l = p.lines[i];
        o << (i ? ", \\\n     " : "") << "$" << l.data << " using " << l.columns << " with " << l.style << " "
          << (l.title.empty() ? std::string("notitle") : "title " + quote(l.title));
      }
      o << "\n";
    }
    if (multi) o << "unset multiplot\n";
  };
  const std::string png = base + ".png", svg = base + ".svg";
  const std::string font = png_terminal() == "pngcairo" ? " font 'Sans,11'" : "";
  gp << "set encoding utf8\n";  // labels may carry Greek letters
  gp << "set terminal " << png_terminal() << " size " << f.width << "," << f.height << " noenhanced" << font
     << "\n";
  gp << "set output " << quote(png + ".tmp") << "\n";
  body(gp);
  gp << "set terminal svg size " << f.width << "," << f.height
     << " noenhanced font 'Sans,11' background rgb 'white'\n";
  gp << "set output " << quote(svg + ".tmp") << "\n";
  body(gp);
  gp << "unset output\n";
  const std::string script = base + ".gp";
  write_file_atomically(script, gp.str());
  int status = 0;
  const std::string messages = run("gnuplot " + shell_quote(script) + " </dev/null 2>&1", &status);
  if (status != 0) throw std::runtime_error("gnuplot failed on " + script + ":\n" + messages);
  if (!messages.empty()) std::fprintf(stderr, "gnuplot (%s): %s", script.c_str(), messages.c_str());
  std::vector<std::string> files = {script};
  for (const auto& file : {png, svg}) {
    std::error_code ec;
    std::filesystem::rename(file + ".tmp", file, ec);
    if (ec) throw std::runtime_error("gnuplot did not write " + file + ".tmp: " + messages);
    files.push_back(file);
  }
  return files;
}

}  // namespace gnuplot

}  // namespace lobatto
