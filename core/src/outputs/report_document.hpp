#pragma once
// A report as structured content (headings, paragraphs, tables, lists, plots) rendered two
// ways: Markdown (report.md, compare.md) and one self-contained HTML page (report.html,
// compare.html) with every plot's SVG inline, so both always say the same thing.
//
// Inline text takes two Markdown marks in either rendering: `code` and **bold**; links are
// written [text](target). Everything else is escaped for HTML.
#include <map>
#include <string>
#include <vector>

namespace wisp {

struct ReportBlock {
  enum class Kind { kHeading, kParagraph, kTable, kList, kPlot } kind = Kind::kParagraph;
  int level = 2;                                ///< kHeading: 1–3
  std::string text;                             ///< kHeading, kParagraph; kPlot: its caption
  std::vector<std::string> header;              ///< kTable
  std::vector<std::vector<std::string>> rows;   ///< kTable; kList: one cell a row
  std::string file;                             ///< kPlot: the SVG file beside the report
};

class ReportDocument {
 public:
  explicit ReportDocument(std::string title) : title_(std::move(title)) {}

  void heading(int level, const std::string& text);
  void paragraph(const std::string& text);
  void table(std::vector<std::string> header, std::vector<std::vector<std::string>> rows);
  void list(const std::vector<std::string>& items);
  /// A plot: Markdown links the file and shows it as an image; HTML inlines `svg`.
  void plot(const std::string& file, const std::string& caption);

  const std::string& title() const { return title_; }
  const std::vector<ReportBlock>& blocks() const { return blocks_; }

 private:
  std::string title_;
  std::vector<ReportBlock> blocks_;
};

/// The Markdown text (title as the level-1 heading).
std::string render_markdown(const ReportDocument& document);
/// One HTML page holding everything: the style sheet, and each plot's SVG from `svgs` (by
/// file name; a plot whose file is not there is linked instead). No script, no external
/// resource, so it opens anywhere and the same document gives the same bytes.
std::string render_html(const ReportDocument& document,
                        const std::map<std::string, std::string>& svgs);

}  // namespace wisp
