#include "delam/scenario/toml_reader.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "delam/common/error.hpp"

namespace delam::scenario {

struct TomlDocument::Impl {
  toml::table table;
};

TomlDocument::TomlDocument(std::string_view text, std::string file)
    : impl_(nullptr), file_(std::move(file)) {
  try {
    impl_ = new Impl{toml::parse(text, file_)};
  } catch (const toml::parse_error& e) {
    throw InputError(file_, static_cast<int>(e.source().begin.line),
                     fmt::format("TOML syntax error: {}", e.description()));
  }
}

TomlDocument::~TomlDocument() { delete impl_; }

TomlTable TomlDocument::root() { return TomlTable(impl_->table, file_, ""); }

TomlTable::TomlTable(const toml::table& table, std::string file, std::string prefix)
    : table_(&table), file_(std::move(file)), prefix_(std::move(prefix)) {}

std::string TomlTable::path(std::string_view key) const {
  return prefix_.empty() ? std::string(key) : fmt::format("{}.{}", prefix_, key);
}

bool TomlTable::has(std::string_view key) const { return table_->contains(key); }

int TomlTable::line() const { return static_cast<int>(table_->source().begin.line); }

int TomlTable::line(std::string_view key) const {
  if (const toml::node* n = table_->get(key)) return static_cast<int>(n->source().begin.line);
  return line();
}

std::string TomlTable::value_text(std::string_view key) const {
  const toml::node* n = table_->get(key);
  if (!n) return "(missing)";
  if (auto str = n->as_string()) return fmt::format("\"{}\"", str->get());
  if (auto f = n->as_floating_point()) {
    // Shortest round-trip form (toml++ prints 17 digits: 1e300 as 1.0000000000000001e+300),
    // with ".0" kept on whole numbers as TOML writes them.
    std::string text = fmt::format("{}", f->get());
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
    return text;
  }
  std::ostringstream out;
  n->visit([&](const auto& v) { out << v; });
  return one_line(out.str());
}

void TomlTable::fail(std::string_view key, std::string_view reason) const {
  throw InputError(file_, line(key), path(key), value_text(key), reason);
}

void TomlTable::fail_table(std::string_view reason) const {
  throw InputError(file_, line(),
                   fmt::format("{}: {}", prefix_.empty() ? "(top level)" : prefix_, reason));
}

const toml::node* TomlTable::get(std::string_view key) {
  const toml::node* n = table_->get(key);
  if (n) used_.emplace_back(key);
  return n;
}

const toml::node& TomlTable::require(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) throw InputError(file_, line(), fmt::format("{}: required key is missing", path(key)));
  return *n;
}

static std::optional<double> as_number(const toml::node& n) {
  if (auto f = n.as_floating_point()) return f->get();
  if (auto i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

double TomlTable::number(std::string_view key) {
  auto v = as_number(require(key));
  if (!v) fail(key, "expected a number");
  if (!std::isfinite(*v)) fail(key, "expected a finite number");
  return *v;
}

double TomlTable::number(std::string_view key, double fallback) {
  return has(key) ? number(key) : fallback;
}

std::int64_t TomlTable::integer(std::string_view key) {
  const toml::node& n = require(key);
  auto i = n.as_integer();
  if (!i) fail(key, "expected an integer");
  return i->get();
}

std::int64_t TomlTable::integer(std::string_view key, std::int64_t fallback) {
  return has(key) ? integer(key) : fallback;
}

std::string TomlTable::string(std::string_view key) {
  const toml::node& n = require(key);
  auto s = n.as_string();
  if (!s) fail(key, "expected a string");
  return s->get();
}

std::string TomlTable::string(std::string_view key, std::string fallback) {
  return has(key) ? string(key) : fallback;
}

bool TomlTable::boolean(std::string_view key, bool fallback) {
  if (!has(key)) return fallback;
  auto b = require(key).as_boolean();
  if (!b) fail(key, "expected true or false");
  return b->get();
}

std::vector<double> TomlTable::numbers(std::string_view key, std::size_t length) {
  const toml::node& n = require(key);
  auto arr = n.as_array();
  if (!arr || arr->size() != length)
    fail(key, fmt::format("expected an array of {} numbers", length));
  std::vector<double> out;
  for (const toml::node& e : *arr) {
    auto v = as_number(e);
    if (!v) fail(key, fmt::format("expected an array of {} numbers", length));
    if (!std::isfinite(*v)) fail(key, "expected finite numbers");
    out.push_back(*v);
  }
  return out;
}

int TomlTable::choice(std::string_view key, std::initializer_list<std::string_view> choices,
                      int fallback) {
  if (!has(key)) return fallback;
  std::string s = string(key);
  int index = 0;
  for (auto c : choices) {
    if (s == c) return index;
    ++index;
  }
  std::string allowed;
  for (auto c : choices) allowed += fmt::format("{}\"{}\"", allowed.empty() ? "" : " | ", c);
  fail(key, fmt::format("expected one of {}", allowed));
}

std::optional<TomlTable> TomlTable::table(std::string_view key) {
  const toml::node* n = get(key);
  if (!n) return std::nullopt;
  auto t = n->as_table();
  if (!t) fail(key, "expected a table");
  return TomlTable(*t, file_, path(key));
}

std::vector<TomlTable> TomlTable::tables(std::string_view key) {
  std::vector<TomlTable> out;
  const toml::node* n = get(key);
  if (!n) return out;
  auto arr = n->as_array();
  if (!arr) fail(key, fmt::format("expected an array of tables ([[{}]])", key));
  std::size_t index = 0;
  for (const toml::node& e : *arr) {
    auto t = e.as_table();
    if (!t) fail(key, fmt::format("expected an array of tables ([[{}]])", key));
    out.emplace_back(*t, file_, fmt::format("{}[{}]", path(key), index++));
  }
  return out;
}

void TomlTable::finish() const {
  for (auto&& [k, v] : *table_) {
    if (std::find(used_.begin(), used_.end(), k.str()) == used_.end())
      throw InputError(file_, static_cast<int>(k.source().begin.line), path(k.str()),
                       value_text(k.str()), "unknown key");
  }
}

}  // namespace delam::scenario
