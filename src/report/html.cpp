// The run's index.html: one self-contained HTML5 document (inline stylesheet, no scripts, no
// external CSS, JS or fonts) with the run's metadata, tables given as data, and figure
// thumbnails linking to the full-size PNGs, so a results/<name>/ folder opens offline in any
// browser. Every text is escaped here, once; callers pass plain text.
#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <vector>

#include "report/report.hpp"

namespace symgrasp::report {
namespace {

/// Escapes text for element content and quoted attribute values alike. C0 controls (other than
/// tab, newline and carriage return) and DEL are not allowed in HTML text: they become spaces.
std::string escape(const std::string& s) {
  std::string o;
  o.reserve(s.size() + s.size() / 8);
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default:
        if ((c < 0x20 && ch != '\t' && ch != '\n' && ch != '\r') || c == 0x7F) o += ' ';
        else o += ch;
    }
  }
  return o;
}

/// A page-relative path as a URL path: bytes outside A–Z a–z 0–9 - . _ ~ / percent-encoded, so
/// spaces, '#', '?', '%' and non-ASCII names still point at the file.
std::string url_path(const std::string& path) {
  static const char* hex = "0123456789ABCDEF";
  std::string o;
  for (char ch : path) {
    const auto c = static_cast<unsigned char>(ch);
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       ch == '-' || ch == '.' || ch == '_' || ch == '~' || ch == '/';
    if (plain) {
      o += ch;
    } else {
      o += '%';
      o += hex[c >> 4];
      o += hex[c & 0xF];
    }
  }
  return o;
}

/// Escaped text with http:// and https:// URLs made links. A URL runs to the next space or
/// quote/angle bracket; trailing punctuation (".,;:!?" and an unmatched ')') stays text, as in
/// "see https://example.org/x." at the end of a sentence.
std::string linked(const std::string& text) {
  std::string o;
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t at = std::string::npos;
    for (const char* scheme : {"http://", "https://"}) {
      const std::size_t p = text.find(scheme, i);
      if (p != std::string::npos && (at == std::string::npos || p < at)) at = p;
    }
    if (at == std::string::npos) break;
    std::size_t end = at;
    while (end < text.size() && !std::isspace(static_cast<unsigned char>(text[end])) &&
           text[end] != '"' && text[end] != '\'' && text[end] != '<' && text[end] != '>')
      ++end;
    while (end > at) {
      const char last = text[end - 1];
      const std::string url = text.substr(at, end - at);
      const bool unmatched_paren = last == ')' && url.find('(') == std::string::npos;
      if (std::string(".,;:!?").find(last) != std::string::npos || unmatched_paren) --end;
      else break;
    }
    const std::string url = text.substr(at, end - at);
    o += escape(text.substr(i, at - i));
    if (url.find("://") + 3 < url.size()) {
      o += "<a href=\"" + escape(url) + "\">" + escape(url) + "</a>";
    } else {
      o += escape(url);  // a bare "http://" is no link
    }
    i = end;
  }
  return o + escape(text.substr(i));
}

/// Anchor from a heading: lower-case ASCII letters and digits, other runs become one '-'.
std::string slug(const std::string& heading) {
  std::string o;
  for (char ch : heading) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9')) o += ch;
    else if (c >= 'A' && c <= 'Z') o += char(c - 'A' + 'a');
    else if (!o.empty() && o.back() != '-') o += '-';
  }
  while (!o.empty() && o.back() == '-') o.pop_back();
  return o;
}

// Small and self-contained: system fonts only, tabular figures in tables, first column left and
// the others right as in the Markdown tables, thumbnails in a wrapping row.
const char* const kStyle = R"css(
:root { color-scheme: light; }
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif;
       max-width: 1040px; margin: 0 auto; padding: 1rem 1.5rem 3rem; line-height: 1.45;
       color: #1e1e1e; background: #fff; }
h1 { font-size: 1.6rem; margin: 0.5rem 0; }
h2 { font-size: 1.25rem; margin: 2rem 0 0.5rem; padding-bottom: 0.2rem; border-bottom: 1px solid #ddd; }
a { color: #0b5cad; }
nav ol { display: flex; flex-wrap: wrap; gap: 0.25rem 1.25rem; list-style: none; padding: 0; margin: 0.75rem 0; }
.table-wrap { overflow-x: auto; }
table { border-collapse: collapse; margin: 0.75rem 0; font-size: 0.9rem; font-variant-numeric: tabular-nums; }
caption { caption-side: top; text-align: left; font-weight: 600; padding: 0.25rem 0; }
th, td { padding: 0.25rem 0.6rem; border-bottom: 1px solid #e3e3e3; text-align: left; vertical-align: top; }
th:not(:first-child), td:not(:first-child) { text-align: right; }
thead th { border-bottom: 2px solid #999; }
tbody tr:nth-child(even) { background: #f7f7f7; }
table.meta { font-size: 0.85rem; }
table.meta th { font-weight: 600; color: #555; }
table.meta td { text-align: left; }
.figures { display: flex; flex-wrap: wrap; gap: 1rem; align-items: flex-start; }
figure { margin: 0; max-width: 100%; }
figure img { display: block; width: 100%; height: auto; box-sizing: border-box; border: 1px solid #ddd; }
figcaption { font-size: 0.85rem; color: #444; margin-top: 0.3rem; }
.attribution { margin-top: 3rem; padding-top: 0.5rem; border-top: 1px solid #ddd; font-size: 0.85rem; color: #444; }
.attribution h2 { border: 0; font-size: 1rem; margin: 0.5rem 0; }
)css";

void table_html(std::string& o, const Table& t, const std::string& where) {
  for (std::size_t r = 0; r < t.rows.size(); ++r)
    if (!t.header.empty() && t.rows[r].size() > t.header.size())
      throw std::invalid_argument("html_page: " + where + ": row " + std::to_string(r) + " has " +
                                  std::to_string(t.rows[r].size()) + " cells for " +
                                  std::to_string(t.header.size()) + " columns");
  std::size_t columns = t.header.size();
  for (const auto& row : t.rows) columns = std::max(columns, row.size());
  o += "<div class=\"table-wrap\">\n<table>\n";
  if (!t.caption.empty()) o += "<caption>" + escape(t.caption) + "</caption>\n";
  if (!t.header.empty()) {
    o += "<thead><tr>";
    for (const std::string& h : t.header) o += "<th scope=\"col\">" + escape(h) + "</th>";
    o += "</tr></thead>\n";
  }
  o += "<tbody>\n";
  for (const auto& row : t.rows) {
    o += "<tr>";
    for (std::size_t c = 0; c < columns; ++c) o += "<td>" + (c < row.size() ? escape(row[c]) : std::string()) + "</td>";
    o += "</tr>\n";
  }
  o += "</tbody>\n</table>\n</div>\n";
}

void figure_html(std::string& o, const Figure& f, const std::string& where) {
  for (const std::string* p : {&f.image, &f.thumbnail})
    if (!is_page_relative(*p))
      throw std::invalid_argument("html_page: " + where + ": figure path '" + *p +
                                  "' is not a relative path under the page's folder");
  if (f.thumb_width < 1 || f.thumb_height < 1)
    throw std::invalid_argument("html_page: " + where + ": figure '" + f.image +
                                "' has no thumbnail size (write_figure fills it)");
  const std::string& alt = f.alt.empty() ? f.caption : f.alt;
  // The figure is as wide as its thumbnail, so the caption wraps under the image; on a narrow
  // screen both shrink with the page (max-width in the stylesheet).
  o += "<figure style=\"width: " + std::to_string(f.thumb_width) + "px\"><a href=\"" + escape(url_path(f.image)) + "\"><img src=\"" + escape(url_path(f.thumbnail)) +
       "\" width=\"" + std::to_string(f.thumb_width) + "\" height=\"" + std::to_string(f.thumb_height) +
       "\" alt=\"" + escape(alt) + "\"></a>";
  if (!f.caption.empty()) o += "<figcaption>" + escape(f.caption) + "</figcaption>";
  o += "</figure>\n";
}

}  // namespace

std::string html_page(const Page& page) {
  const std::string title = page.title.empty() ? std::string("symgrasp results") : page.title;
  std::string o;
  o += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  o += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  o += "<meta name=\"generator\" content=\"symgrasp\">\n";
  o += "<title>" + escape(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  o += "<header>\n<h1>" + escape(title) + "</h1>\n";
  if (!page.intro.empty()) o += "<p>" + linked(page.intro) + "</p>\n";
  if (!page.metadata.empty()) {
    o += "<table class=\"meta\">\n<caption>Run</caption>\n<tbody>\n";
    for (const auto& [name, value] : page.metadata)
      o += "<tr><th scope=\"row\">" + escape(name) + "</th><td>" + escape(value) + "</td></tr>\n";
    o += "</tbody>\n</table>\n";
  }
  o += "</header>\n";

  // Anchors: given or from the heading, made unique in page order.
  std::vector<std::string> ids;
  std::unordered_set<std::string> used;
  for (std::size_t i = 0; i < page.sections.size(); ++i) {
    const Section& s = page.sections[i];
    std::string base = slug(s.id.empty() ? s.heading : s.id);
    if (base.empty()) base = "section-" + std::to_string(i + 1);
    std::string id = base;
    for (int k = 2; used.count(id); ++k) id = base + "-" + std::to_string(k);
    used.insert(id);
    ids.push_back(id);
  }
  if (page.sections.size() > 1) {
    o += "<nav aria-label=\"Contents\">\n<ol>\n";
    for (std::size_t i = 0; i < page.sections.size(); ++i) {
      const std::string& h = page.sections[i].heading;
      o += "<li><a href=\"#" + ids[i] + "\">" + escape(h.empty() ? ids[i] : h) + "</a></li>\n";
    }
    o += "</ol>\n</nav>\n";
  }

  o += "<main>\n";
  for (std::size_t i = 0; i < page.sections.size(); ++i) {
    const Section& s = page.sections[i];
    const std::string where = "section '" + (s.heading.empty() ? ids[i] : s.heading) + "'";
    o += "<section id=\"" + ids[i] + "\">\n";
    if (!s.heading.empty()) o += "<h2>" + escape(s.heading) + "</h2>\n";
    for (const std::string& p : s.paragraphs) o += "<p>" + linked(p) + "</p>\n";
    for (const Table& t : s.tables) table_html(o, t, where);
    if (!s.figures.empty()) {
      o += "<div class=\"figures\">\n";
      for (const Figure& f : s.figures) figure_html(o, f, where);
      o += "</div>\n";
    }
    o += "</section>\n";
  }
  o += "</main>\n";

  if (!page.attribution.empty()) {
    o += "<footer class=\"attribution\">\n<h2>Attribution</h2>\n";
    for (const std::string& p : page.attribution) o += "<p>" + linked(p) + "</p>\n";
    o += "</footer>\n";
  }
  o += "</body>\n</html>\n";
  return o;
}

void write_html_page(const Page& page, const std::filesystem::path& path) {
  write_file_atomic(path.string(), html_page(page));
}

}  // namespace symgrasp::report
