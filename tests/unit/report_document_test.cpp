// The report model and its two renderings, and the plot behaviours the reports rely on.
#include <gtest/gtest.h>

#include "outputs/report_document.hpp"
#include "outputs/svg_plot.hpp"

namespace wisp {
namespace {

ReportDocument sample_document() {
  ReportDocument doc("wisp run: <demo>");
  doc.paragraph("**Summary.** rmse `0.1 m` & [details](a.svg)");
  doc.table({"id", "value"}, {{"a|b", "1"}, {"<c>", "2"}});
  doc.list({"one", "two"});
  doc.plot("a.svg", "the plot");
  return doc;
}

TEST(ReportDocument, MarkdownKeepsTheMarksAndEscapesCellPipes) {
  const std::string md = render_markdown(sample_document());
  EXPECT_EQ(md.rfind("# wisp run: <demo>\n\n", 0), 0u) << md;
  EXPECT_NE(md.find("**Summary.** rmse `0.1 m` & [details](a.svg)\n"), std::string::npos);
  EXPECT_NE(md.find("| id | value |\n|---|---|\n| a\\|b | 1 |\n| <c> | 2 |\n"), std::string::npos)
      << md;
  EXPECT_NE(md.find("- one\n- two\n"), std::string::npos);
  EXPECT_NE(md.find("![the plot](a.svg)"), std::string::npos);
}

TEST(ReportDocument, HtmlInlinesThePlotEscapesTextAndRendersTheMarks) {
  const std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"></svg>\n";
  const std::string html = render_html(sample_document(), {{"a.svg", svg}});
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<title>wisp run: &lt;demo&gt;</title>"), std::string::npos);
  EXPECT_NE(html.find("<strong>Summary.</strong> rmse <code>0.1 m</code> &amp; "
                      "<a href=\"a.svg\">details</a>"),
            std::string::npos)
      << html;
  EXPECT_NE(html.find("<td>a|b</td><td>1</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>&lt;c&gt;</td>"), std::string::npos);
  EXPECT_NE(html.find("<figure class=\"plot\" data-file=\"a.svg\">\n" + svg), std::string::npos);
  // Self-contained: nothing is fetched.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
}

TEST(ReportDocument, HtmlLinksAPlotWhoseSvgIsMissing) {
  const std::string html = render_html(sample_document(), {});
  EXPECT_NE(html.find("<a href=\"a.svg\">a.svg</a>\n<figcaption>"), std::string::npos) << html;
}

TEST(SvgPlot, MarkersThatDoNotSetTheExtentLeaveTheAxesToTheLineAndAreCounted) {
  svg::PlotOptions options{"t", "x [m]", "y [m]"};
  svg::Plot plot(options);
  plot.add_line("path", {0, 10}, {0, 5});
  plot.add_markers("far", {0, 500}, {0, 500}, {"#000000", svg::MarkerShape::kCross, 4, false});
  const std::string s = plot.render();
  EXPECT_NE(s.find("far (1 outside the view)"), std::string::npos);
  EXPECT_EQ(s.find(">500<"), std::string::npos);  // no tick out at the far marker
  EXPECT_NE(s.find(">10<"), std::string::npos);
}

TEST(SvgPlot, ColouredLineSpansTheScaleWithABar) {
  svg::PlotOptions options{"t", "x", "y"};
  svg::Plot plot(options);
  plot.add_coloured_line("estimate", {0, 1, 2, 3}, {0, 1, 0, 1}, {0.0, 1.0, 2.0, 3.0}, "error [m]");
  const std::string s = plot.render();
  EXPECT_NE(s.find(svg::scale_colour(0.5 / 16)), std::string::npos);   // lowest step
  EXPECT_NE(s.find(svg::scale_colour(15.5 / 16)), std::string::npos);  // highest step
  EXPECT_NE(s.find(">error [m]<"), std::string::npos);
  EXPECT_NE(s.find(">3.0<"), std::string::npos);  // the top of the bar
  EXPECT_EQ(svg::scale_colour(0), "#440154");
  EXPECT_EQ(svg::scale_colour(1), "#fde725");
}

}  // namespace
}  // namespace wisp
