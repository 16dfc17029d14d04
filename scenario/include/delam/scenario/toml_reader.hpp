#pragma once
// Strict typed access to TOML tables: every key read is ticked off, and finish() rejects any key
// left over, naming it and its line. Shared by every versioned TOML format delam reads
// (scenarios, tolerance files).
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace toml {
inline namespace v3 {
class table;
class node;
class array;
}  // namespace v3
}  // namespace toml

namespace delam::scenario {

class TomlTable {
 public:
  /// file: for messages; prefix: dotted path of this table ("" for the root, "coarse", ...).
  TomlTable(const toml::table& table, std::string file, std::string prefix);

  bool has(std::string_view key) const;

  double number(std::string_view key);  ///< required float/integer
  double number(std::string_view key, double fallback);
  std::int64_t integer(std::string_view key);
  std::int64_t integer(std::string_view key, std::int64_t fallback);
  std::string string(std::string_view key);
  std::string string(std::string_view key, std::string fallback);
  bool boolean(std::string_view key, bool fallback);
  /// A fixed-length array of numbers, e.g. [x, y].
  std::vector<double> numbers(std::string_view key, std::size_t length);
  /// A string that must be one of `choices`; returns its index.
  int choice(std::string_view key, std::initializer_list<std::string_view> choices, int fallback);

  std::optional<TomlTable> table(std::string_view key);
  /// An array of tables ([[key]]); empty when absent.
  std::vector<TomlTable> tables(std::string_view key);

  /// Throw for the first key that was not read.
  void finish() const;

  /// Error at `key` of this table (value printed as in the file).
  [[noreturn]] void fail(std::string_view key, std::string_view reason) const;
  /// Error at this table itself (e.g. "particles[2]").
  [[noreturn]] void fail_table(std::string_view reason) const;
  int line(std::string_view key) const;
  int line() const;
  const std::string& file() const { return file_; }
  std::string path(std::string_view key) const;
  std::string value_text(std::string_view key) const;

 private:
  const toml::node* get(std::string_view key);
  const toml::node& require(std::string_view key);

  const toml::table* table_;
  std::string file_, prefix_;
  std::vector<std::string> used_;
};

/// Parse TOML text; syntax errors become delam::InputError with file and line.
class TomlDocument {
 public:
  TomlDocument(std::string_view text, std::string file);
  ~TomlDocument();
  TomlDocument(const TomlDocument&) = delete;
  TomlDocument& operator=(const TomlDocument&) = delete;
  TomlTable root();

 private:
  struct Impl;
  Impl* impl_;
  std::string file_;
};

}  // namespace delam::scenario
