// The HTML pages of `lobatto report`, `solve --report`, `compare` and `sweep` (DIR/report.html):
// each one self-contained file, its CSS embedded and its figures inline SVG, so it opens offline
// and can be archived or mailed alone. Every piece of text passes through escape().
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lobatto::html {

// Text for an element or a double-quoted attribute: & < > " ' as entities.
std::string escape(std::string_view text);

// <h2 id=...>title</h2> and the body (HTML already), in a <section>.
std::string section(const std::string& id, const std::string& title, const std::string& body);
// An escaped paragraph.
std::string paragraph(const std::string& text);
// A table of text cells (escaped here); cells that read as numbers are right-aligned. A row
// shorter than the header is padded. `caption` ("" for none) goes above it.
std::string table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                  const std::string& caption = "");
// Two columns, name and value.
std::string key_values(const std::vector<std::pair<std::string, std::string>>& rows);
// A collapsible block: <details><summary>title</summary>body</details>.
std::string details(const std::string& title, const std::string& body);
// An SVG file's content exactly as it is (a report's figure is byte for byte its file), in a
// <figure> captioned with `file` (its name, linked relative to the page).
std::string svg_figure(const std::string& svg, const std::string& file);
// The whole page: title, a line under it, the body, the style sheet in <head>.
std::string page(const std::string& title, const std::string& subtitle, const std::string& body);

// A file's bytes; InputError naming it when it cannot be read.
std::string read_file(const std::string& path);
// RFC 4180 text (quoted fields, doubled quotes, line breaks inside quotes) as rows of fields.
std::vector<std::vector<std::string>> parse_csv(const std::string& text);

}  // namespace lobatto::html
