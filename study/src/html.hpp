#pragma once
// A small typed HTML writer for the study report (private to delam::study). Text is escaped by
// default: every function taking a std::string_view escapes it. Markup (already well-formed
// HTML) is a separate type that only this writer makes; the one way to put unescaped text into
// a page is html::raw, meant for literals of this program (a stylesheet, an entity such as
// &Aring;), never for data read from a study directory.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace delam::study::html {

/// `s` with < > & " ' replaced by their entities: safe as element text and as a double-quoted
/// attribute value (also XML: junit_xml uses it).
std::string escape(std::string_view s);

/// A fragment of HTML made by this writer: escaped text, elements, and html::raw literals.
class Markup {
 public:
  Markup() = default;
  const std::string& str() const { return s_; }
  bool empty() const { return s_.empty(); }
  Markup& operator+=(const Markup& m) {
    s_ += m.s_;
    return *this;
  }
  friend Markup operator+(Markup a, const Markup& b) { return a += b; }

 private:
  explicit Markup(std::string s) : s_(std::move(s)) {}
  friend Markup text(std::string_view s);
  friend Markup raw(std::string_view s);
  std::string s_;
};

/// Text: `s` escaped.
Markup text(std::string_view s);
/// Markup taken as it is, unescaped: for literals of this program only (see the file comment).
Markup raw(std::string_view s);
/// A line break in the page source ("\n"): it keeps the page readable as text.
Markup newline();

/// One attribute; the value is escaped. An attribute with an empty value is written (class="").
struct Attr {
  std::string name, value;
};
using Attrs = std::vector<Attr>;

/// <tag a="v" ...>content</tag>
Markup element(std::string_view tag, const Attrs& attrs, const Markup& content);
Markup element(std::string_view tag, const Markup& content);
/// <tag>escaped text</tag>
Markup element(std::string_view tag, std::string_view text);
/// <tag a="v" ...> with no content and no end tag (img, br, meta).
Markup void_element(std::string_view tag, const Attrs& attrs = {});

/// <code>escaped text</code>
Markup code(std::string_view text);
/// <span class="cls">content</span>
Markup span(std::string_view cls, const Markup& content);
/// <a href="href">content</a>
Markup link(std::string_view href, const Markup& content);
/// <img src="src" alt="alt">
Markup image(std::string_view src, std::string_view alt);
/// <figure>content<figcaption>caption</figcaption></figure>; no figcaption when `caption` is
/// nullopt.
Markup figure(const Markup& content, const std::optional<Markup>& caption = std::nullopt);

/// A table cell: <th> or <td>, with a class attribute when `cls` is given.
struct Cell {
  Markup content;
  std::optional<std::string> cls;
  bool header = false;
};
/// <td>text</td>, <td>content</td>, <td class="cls">content</td>, <th>text</th>.
Cell td(std::string_view text);
Cell td(const Markup& content);
Cell td(std::string_view cls, const Markup& content);
Cell th(std::string_view text);

/// A table built a row at a time: markup() is <table attrs>rows</table> and a line break.
class Table {
 public:
  /// Where the page source breaks lines inside the table: after every row (`rows`), after the
  /// opening tag too (`lines`), or nowhere (`compact`, a one-row table on one line).
  enum class Layout { rows, lines, compact };
  explicit Table(Attrs attrs = {}, Layout layout = Layout::rows);
  /// A header row: one <th> per name (escaped).
  Table& header(const std::vector<std::string>& names);
  /// A row of cells, <tr attrs>.
  Table& row(const std::vector<Cell>& cells, const Attrs& attrs = {});
  Markup markup() const;

 private:
  Attrs attrs_;
  Layout layout_;
  Markup rows_;
};

/// An HTML5 page: <!DOCTYPE html>, <html lang>, a UTF-8 head with `title` and the stylesheet
/// `css` (a literal of this program), then `body`.
Markup document(std::string_view lang, std::string_view title, std::string_view css,
                const Markup& body);

}  // namespace delam::study::html
