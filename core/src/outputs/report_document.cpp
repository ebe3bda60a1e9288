#include "outputs/report_document.hpp"

#include <sstream>

#include "outputs/svg_plot.hpp"

namespace wisp {
namespace {

// A Markdown table cell: a '|' would end the cell, a line break the row.
std::string md_cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out;
}

// `code`, **bold** and [text](target) to HTML; the rest escaped.
std::string inline_html(const std::string& text) {
  std::string out;
  size_t i = 0;
  while (i < text.size()) {
    if (text[i] == '`') {
      const size_t end = text.find('`', i + 1);
      if (end != std::string::npos) {
        out += "<code>" + svg::xml_escape(text.substr(i + 1, end - i - 1)) + "</code>";
        i = end + 1;
        continue;
      }
    }
    if (text.compare(i, 2, "**") == 0) {
      const size_t end = text.find("**", i + 2);
      if (end != std::string::npos) {
        out += "<strong>" + inline_html(text.substr(i + 2, end - i - 2)) + "</strong>";
        i = end + 2;
        continue;
      }
    }
    if (text[i] == '[') {
      const size_t close = text.find("](", i);
      const size_t end = close == std::string::npos ? close : text.find(')', close);
      if (end != std::string::npos && text.find('\n', i) > end) {
        out += "<a href=\"" + svg::xml_escape(text.substr(close + 2, end - close - 2)) + "\">" +
               inline_html(text.substr(i + 1, close - i - 1)) + "</a>";
        i = end + 1;
        continue;
      }
    }
    out += svg::xml_escape(std::string(1, text[i]));
    ++i;
  }
  return out;
}

// An SVG document without its XML prolog, ready to sit inside HTML.
std::string inline_svg(const std::string& svg) {
  const size_t start = svg.find("<svg");
  return start == std::string::npos ? std::string() : svg.substr(start);
}

constexpr const char* kStyle =
    "body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}"
    "table{border-collapse:collapse;margin:0.5em 0 1em}"
    "th,td{border:1px solid #ccc;padding:3px 8px;text-align:left}"
    "th{background:#f2f2f2}td{font-variant-numeric:tabular-nums}"
    "code{background:#f4f4f4;padding:0 3px}"
    "figure{margin:1em 0}figure svg{max-width:100%;height:auto;display:block}"
    "figcaption{color:#555;font-size:90%}";

}  // namespace

void ReportDocument::heading(int level, const std::string& text) {
  ReportBlock b;
  b.kind = ReportBlock::Kind::kHeading;
  b.level = level;
  b.text = text;
  blocks_.push_back(std::move(b));
}

void ReportDocument::paragraph(const std::string& text) {
  ReportBlock b;
  b.kind = ReportBlock::Kind::kParagraph;
  b.text = text;
  blocks_.push_back(std::move(b));
}

void ReportDocument::table(std::vector<std::string> header,
                           std::vector<std::vector<std::string>> rows) {
  ReportBlock b;
  b.kind = ReportBlock::Kind::kTable;
  b.header = std::move(header);
  b.rows = std::move(rows);
  blocks_.push_back(std::move(b));
}

void ReportDocument::list(const std::vector<std::string>& items) {
  ReportBlock b;
  b.kind = ReportBlock::Kind::kList;
  for (const auto& item : items) b.rows.push_back({item});
  blocks_.push_back(std::move(b));
}

void ReportDocument::plot(const std::string& file, const std::string& caption) {
  ReportBlock b;
  b.kind = ReportBlock::Kind::kPlot;
  b.file = file;
  b.text = caption;
  blocks_.push_back(std::move(b));
}

std::string render_markdown(const ReportDocument& document) {
  std::ostringstream out;
  out << "# " << document.title() << "\n\n";
  for (const ReportBlock& b : document.blocks()) {
    switch (b.kind) {
      case ReportBlock::Kind::kHeading:
        out << std::string(b.level, '#') << ' ' << b.text << "\n\n";
        break;
      case ReportBlock::Kind::kParagraph:
        out << b.text << "\n\n";
        break;
      case ReportBlock::Kind::kTable: {
        out << '|';
        for (const auto& h : b.header) out << ' ' << md_cell(h) << " |";
        out << "\n|";
        for (size_t i = 0; i < b.header.size(); ++i) out << "---|";
        out << '\n';
        for (const auto& row : b.rows) {
          out << '|';
          for (const auto& c : row) out << ' ' << md_cell(c) << " |";
          out << '\n';
        }
        out << '\n';
        break;
      }
      case ReportBlock::Kind::kList:
        for (const auto& row : b.rows) out << "- " << row.at(0) << '\n';
        out << '\n';
        break;
      case ReportBlock::Kind::kPlot:
        out << "![" << b.text << "](" << b.file << ")\n\n";
        break;
    }
  }
  return out.str();
}

std::string render_html(const ReportDocument& document,
                        const std::map<std::string, std::string>& svgs) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
      << svg::xml_escape(document.title()) << "</title>\n<style>" << kStyle
      << "</style>\n</head>\n<body>\n<h1>" << inline_html(document.title()) << "</h1>\n";
  for (const ReportBlock& b : document.blocks()) {
    switch (b.kind) {
      case ReportBlock::Kind::kHeading:
        out << "<h" << b.level << '>' << inline_html(b.text) << "</h" << b.level << ">\n";
        break;
      case ReportBlock::Kind::kParagraph:
        out << "<p>" << inline_html(b.text) << "</p>\n";
        break;
      case ReportBlock::Kind::kTable:
        out << "<table>\n<tr>";
        for (const auto& h : b.header) out << "<th>" << inline_html(h) << "</th>";
        out << "</tr>\n";
        for (const auto& row : b.rows) {
          out << "<tr>";
          for (const auto& c : row) out << "<td>" << inline_html(c) << "</td>";
          out << "</tr>\n";
        }
        out << "</table>\n";
        break;
      case ReportBlock::Kind::kList:
        out << "<ul>\n";
        for (const auto& row : b.rows) out << "<li>" << inline_html(row.at(0)) << "</li>\n";
        out << "</ul>\n";
        break;
      case ReportBlock::Kind::kPlot: {
        const auto found = svgs.find(b.file);
        out << "<figure class=\"plot\" data-file=\"" << svg::xml_escape(b.file) << "\">\n";
        if (found != svgs.end())
          out << inline_svg(found->second);
        else
          out << "<a href=\"" << svg::xml_escape(b.file) << "\">" << svg::xml_escape(b.file)
              << "</a>\n";
        out << "<figcaption>" << inline_html(b.text) << " (<a href=\"" << svg::xml_escape(b.file)
            << "\">" << svg::xml_escape(b.file) << "</a>)</figcaption>\n</figure>\n";
        break;
      }
    }
  }
  out << "</body>\n</html>\n";
  return out.str();
}

}  // namespace wisp
