// The study report's HTML writer (study/src/html.hpp): text and attribute values are escaped,
// html::raw passes through unchanged, and elements, tables and figures come out as the report
// has always written them (its pages stay byte-identical).
#include "html.hpp"

#include <gtest/gtest.h>

namespace {
namespace html = delam::study::html;

TEST(Html, EscapeReplacesTheFiveSpecialCharacters) {
  EXPECT_EQ(html::escape(R"(<a href="x">Tom & Jerry's</a>)"),
            "&lt;a href=&quot;x&quot;&gt;Tom &amp; Jerry&#39;s&lt;/a&gt;");
  EXPECT_EQ(html::escape("plain text 1.5e+03 / -"), "plain text 1.5e+03 / -");
  EXPECT_EQ(html::escape(""), "");
}

TEST(Html, TextIsEscapedAndRawPassesThrough) {
  EXPECT_EQ(html::text("<script>&").str(), "&lt;script&gt;&amp;");
  EXPECT_EQ(html::raw("E2D (eV/&Aring;<sup>2</sup>)").str(), "E2D (eV/&Aring;<sup>2</sup>)");
  EXPECT_EQ((html::text("a<b") + html::raw("<br>") + html::newline()).str(), "a&lt;b<br>\n");
  EXPECT_TRUE(html::Markup().empty());
}

TEST(Html, ElementTextAndAttributeValuesAreEscaped) {
  EXPECT_EQ(html::element("p", "1 < 2 & \"3\"").str(), "<p>1 &lt; 2 &amp; &quot;3&quot;</p>");
  EXPECT_EQ(html::element("h3", {{"id", "case-\"x\"<"}, {"class", ""}}, html::text("x")).str(),
            "<h3 id=\"case-&quot;x&quot;&lt;\" class=\"\">x</h3>");
  EXPECT_EQ(html::element("td", html::raw("<b>bold</b>")).str(), "<td><b>bold</b></td>");
  EXPECT_EQ(html::void_element("br").str(), "<br>");
  EXPECT_EQ(html::code("a&b").str(), "<code>a&amp;b</code>");
  EXPECT_EQ(html::span("notreq", html::text("why")).str(), "<span class=\"notreq\">why</span>");
  EXPECT_EQ(html::link("#cmp-a'b", html::text("a'b")).str(),
            "<a href=\"#cmp-a&#39;b\">a&#39;b</a>");
}

TEST(Html, ImagesAndFigures) {
  const html::Markup img = html::image("img/a\"b.png", "x > y");
  EXPECT_EQ(img.str(), "<img src=\"img/a&quot;b.png\" alt=\"x &gt; y\">");
  EXPECT_EQ(html::figure(img).str(), "<figure>" + img.str() + "</figure>");
  EXPECT_EQ(html::figure(img, html::text("one & two")).str(),
            "<figure>" + img.str() + "<figcaption>one &amp; two</figcaption></figure>");
}

TEST(Html, TablesHaveAHeaderRowRowsOfCellsAndCellClasses) {
  html::Table t(html::Attrs{{"class", "references"}});
  t.header({"a<", "b"});
  t.row({html::td("x&y"), html::td("fail", html::text("FAIL"))}, {{"class", "failed"}});
  t.row({html::th("k"), html::td(html::code("v"))});
  EXPECT_EQ(t.markup().str(),
            "<table class=\"references\"><tr><th>a&lt;</th><th>b</th></tr>\n"
            "<tr class=\"failed\"><td>x&amp;y</td><td class=\"fail\">FAIL</td></tr>\n"
            "<tr><th>k</th><td><code>v</code></td></tr>\n</table>\n");

  html::Table compact(html::Attrs{}, html::Table::Layout::compact);
  compact.header({"h"}).row({html::td("1")});
  EXPECT_EQ(compact.markup().str(), "<table><tr><th>h</th></tr><tr><td>1</td></tr></table>\n");

  html::Table lines(html::Attrs{}, html::Table::Layout::lines);
  lines.row({html::td("1")});
  EXPECT_EQ(lines.markup().str(), "<table>\n<tr><td>1</td></tr>\n</table>\n");
}

TEST(Html, DocumentEscapesTheTitleNotTheStylesheet) {
  EXPECT_EQ(html::document("en", "study <x>", "a>b{}", html::raw("<p>x</p>\n")).str(),
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>study "
            "&lt;x&gt;</title><style>a>b{}</style></head><body>\n<p>x</p>\n</body></html>\n");
}

}  // namespace
