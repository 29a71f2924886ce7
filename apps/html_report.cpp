#include "apps/html_report.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "framework/errors.h"

namespace lobatto::html {

namespace {

// Plain, printable, and readable without the network: system fonts only.
constexpr const char* kStyle = R"(
:root { color-scheme: light; }
body { font: 15px/1.45 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif;
       color: #1d2430; background: #fff; margin: 0 auto; max-width: 1400px; padding: 0 24px 48px; }
header { border-bottom: 2px solid #2b5d8c; margin-bottom: 8px; padding: 16px 0 10px; }
h1 { font-size: 24px; margin: 0 0 4px; }
header p { margin: 0; color: #556; }
h2 { font-size: 19px; margin: 28px 0 8px; padding-bottom: 3px; border-bottom: 1px solid #d5dbe3; }
nav { font-size: 14px; margin: 6px 0 0; }
nav a { margin-right: 14px; }
a { color: #2b5d8c; }
table { border-collapse: collapse; margin: 6px 0 14px; font-size: 14px; }
caption { text-align: left; font-weight: 600; padding: 4px 0; }
th, td { border: 1px solid #d5dbe3; padding: 3px 9px; vertical-align: top; }
th { background: #eef2f7; text-align: left; }
tbody tr:nth-child(even) { background: #f8fafc; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
details { margin: 8px 0; }
summary { cursor: pointer; font-weight: 600; }
pre, code { font-family: ui-monospace, "DejaVu Sans Mono", monospace; font-size: 13px; }
pre { background: #f4f6f9; padding: 8px; overflow-x: auto; white-space: pre-wrap; }
figure { margin: 14px 0 22px; }
figure svg { display: block; max-width: 100%; height: auto; border: 1px solid #d5dbe3; }
figcaption { font-size: 13px; color: #556; margin-top: 3px; }
.scroll { overflow-x: auto; }
@media print { figure { break-inside: avoid; } }
)";

bool is_number(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

}  // namespace

std::string escape(std::string_view text) {
  std::string r;
  r.reserve(text.size());
  for (char c : text) switch (c) {
      case '&':
        r += "&amp;";
        break;
      case '<':
        r += "&lt;";
        break;
      case '>':
        r += "&gt;";
        break;
      case '"':
        r += "&quot;";
        break;
      case '\'':
        r += "&#39;";
        break;
      default:
        r += c;
    }
  return r;
}

std::string section(const std::string& id, const std::string& title, const std::string& body) {
  return "<section id=\"" + escape(id) + "\">\n<h2>" + escape(title) + "</h2>\n" + body + "</section>\n";
}

std::string paragraph(const std::string& text) { return "<p>" + escape(text) + "</p>\n"; }

std::string table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                  const std::string& caption) {
  std::ostringstream o;
  o << "<div class=\"scroll\"><table>\n";
  if (!caption.empty()) o << "<caption>" << escape(caption) << "</caption>\n";
  o << "<thead><tr>";
  for (const auto& h : header) o << "<th>" << escape(h) << "</th>";
  o << "</tr></thead>\n<tbody>\n";
  for (const auto& row : rows) {
    o << "<tr>";
    for (size_t k = 0; k < std::max(row.size(), header.size()); ++k) {
      const std::string cell = k < row.size() ? row[k] : "";
      o << (is_number(cell) ? "<td class=\"num\">" : "<td>") << escape(cell) << "</td>";
    }
    o << "</tr>\n";
  }
  o << "</tbody></table></div>\n";
  return o.str();
}

std::string key_values(const std::vector<std::pair<std::string, std::string>>& rows) {
  std::ostringstream o;
  o << "<table>\n<tbody>\n";
  for (const auto& [k, v] : rows) o << "<tr><th>" << escape(k) << "</th><td>" << escape(v) << "</td></tr>\n";
  o << "</tbody></table>\n";
  return o.str();
}

std::string details(const std::string& title, const std::string& body) {
  return "<details>\n<summary>" + escape(title) + "</summary>\n" + body + "</details>\n";
}

std::string svg_figure(const std::string& svg, const std::string& file) {
  // The content as it is: an XML declaration in HTML is a comment to the parser, and gnuplot's
  // <defs> (the same in every figure) may repeat from figure to figure.
  return "<figure>\n" + svg + "\n<figcaption><a href=\"" + escape(file) + "\">" + escape(file) +
         "</a></figcaption>\n</figure>\n";
}

std::string page(const std::string& title, const std::string& subtitle, const std::string& body) {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
    << "<meta name=\"generator\" content=\"lobatto\">\n"
    << "<title>" << escape(title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n"
    << "<header>\n<h1>" << escape(title) << "</h1>\n";
  if (!subtitle.empty()) o << "<p>" << escape(subtitle) << "</p>\n";
  o << "</header>\n" << body << "</body>\n</html>\n";
  return o.str();
}

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError("cannot read '" + path + "'");
  std::ostringstream s;
  s << f.rdbuf();
  if (f.bad()) throw InputError("cannot read '" + path + "'");
  return s.str();
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
      continue;
    }
    any = true;
    if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(std::move(field));
      field.clear();
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      row.push_back(std::move(field));
      field.clear();
      rows.push_back(std::move(row));
      row.clear();
      any = false;
    } else {
      field += c;
    }
  }
  if (any || !field.empty() || !row.empty()) {
    row.push_back(std::move(field));
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace lobatto::html
