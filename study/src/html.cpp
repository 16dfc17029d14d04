#include "html.hpp"

namespace delam::study::html {

std::string escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

Markup text(std::string_view s) { return Markup(escape(s)); }

Markup raw(std::string_view s) { return Markup(std::string(s)); }

Markup newline() { return raw("\n"); }

namespace {

/// <tag a="v" ...>
Markup start_tag(std::string_view tag, const Attrs& attrs) {
  std::string s = "<";
  s += tag;
  for (const Attr& a : attrs) {
    s += ' ';
    s += a.name;
    s += "=\"";
    s += escape(a.value);
    s += '"';
  }
  s += '>';
  return raw(s);
}

/// </tag>
Markup end_tag(std::string_view tag) {
  std::string s = "</";
  s += tag;
  s += '>';
  return raw(s);
}

}  // namespace

Markup element(std::string_view tag, const Attrs& attrs, const Markup& content) {
  return start_tag(tag, attrs) + content + end_tag(tag);
}

Markup element(std::string_view tag, const Markup& content) { return element(tag, {}, content); }

Markup element(std::string_view tag, std::string_view s) { return element(tag, {}, text(s)); }

Markup void_element(std::string_view tag, const Attrs& attrs) { return start_tag(tag, attrs); }

Markup code(std::string_view s) { return element("code", s); }

Markup span(std::string_view cls, const Markup& content) {
  return element("span", {{"class", std::string(cls)}}, content);
}

Markup link(std::string_view href, const Markup& content) {
  return element("a", {{"href", std::string(href)}}, content);
}

Markup image(std::string_view src, std::string_view alt) {
  return void_element("img", {{"src", std::string(src)}, {"alt", std::string(alt)}});
}

Markup figure(const Markup& content, const std::optional<Markup>& caption) {
  return element("figure", caption ? content + element("figcaption", *caption) : content);
}

Cell td(std::string_view s) { return {text(s), std::nullopt, false}; }

Cell td(const Markup& content) { return {content, std::nullopt, false}; }

Cell td(std::string_view cls, const Markup& content) { return {content, std::string(cls), false}; }

Cell th(std::string_view s) { return {text(s), std::nullopt, true}; }

Table::Table(Attrs attrs, Layout layout) : attrs_(std::move(attrs)), layout_(layout) {}

Table& Table::header(const std::vector<std::string>& names) {
  std::vector<Cell> cells;
  for (const std::string& n : names) cells.push_back(th(n));
  return row(cells);
}

Table& Table::row(const std::vector<Cell>& cells, const Attrs& attrs) {
  Markup r;
  for (const Cell& c : cells)
    r += element(c.header ? "th" : "td", c.cls ? Attrs{{"class", *c.cls}} : Attrs{}, c.content);
  rows_ += element("tr", attrs, r);
  if (layout_ != Layout::compact) rows_ += newline();
  return *this;
}

Markup Table::markup() const {
  return start_tag("table", attrs_) + (layout_ == Layout::lines ? newline() : Markup()) + rows_ +
         raw("</table>") + newline();
}

Markup document(std::string_view lang, std::string_view title, std::string_view css,
                const Markup& body) {
  return raw("<!DOCTYPE html>\n") +
         element("html", {{"lang", std::string(lang)}},
                 element("head", void_element("meta", {{"charset", "utf-8"}}) +
                                     element("title", title) + element("style", raw(css))) +
                     element("body", newline() + body)) +
         newline();
}

}  // namespace delam::study::html
