#pragma once
// Line-by-line reading of text data files (dataset readers of Source plugins), with every error
// a DataError that names file:line, the field, what was expected and what was found.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wisp/error.hpp"

namespace wisp {

/// Reads a text file one line at a time and remembers where it is, so a reader can say
/// "data.csv:17: column 3 (rssi_dbm): expected a number, found 'abc'".
class TextReader {
 public:
  /// Opens `path`; a missing or unreadable file is a DataError naming the path.
  explicit TextReader(std::string path);

  /// The next line without its terminator ("\n" or "\r\n"); false at the end of the file.
  bool next(std::string& line);
  /// 1-based number of the last line returned (0 before the first).
  size_t line_number() const { return line_; }
  const std::string& path() const { return path_; }
  /// "path:line" of the last line returned ("path" before the first).
  std::string where() const;
  /// Throws DataError("path:line: " + message).
  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::string path_;
  std::ifstream in_;
  size_t line_ = 0;
};

/// Splits `line` at every `delimiter`, keeping empty fields ("a,,b" has three). The views point
/// into `line`.
std::vector<std::string_view> split_fields(std::string_view line, char delimiter);
/// Splits `line` at runs of spaces and tabs, dropping empty fields.
std::vector<std::string_view> split_whitespace(std::string_view line);
/// `text` without leading and trailing spaces, tabs and carriage returns.
std::string_view trim(std::string_view text);

/// The whole of `text` (trimmed) as a finite number, or nullopt (locale-independent).
std::optional<double> parse_double(std::string_view text);
/// The whole of `text` (trimmed) as an integer, or nullopt.
std::optional<int64_t> parse_int(std::string_view text);

/// The fields of the line a TextReader just returned, with checked access: every failure is a
/// DataError naming file:line, the 1-based column and its name.
class LineFields {
 public:
  LineFields(const TextReader& reader, std::vector<std::string_view> fields)
      : reader_(reader), fields_(std::move(fields)) {}

  size_t size() const { return fields_.size(); }
  /// Fails unless there are at least `n` fields; `layout` names them for the message, e.g.
  /// "t_ms, TYPE_WIFI, ssid, bssid, rssi_dbm, freq_mhz, last_seen_ms".
  void expect_at_least(size_t n, const std::string& layout) const;
  /// Field `i` (0-based) as text; fails when the line has fewer fields.
  std::string_view text(size_t i, const std::string& name) const;
  /// Field `i` as a finite number.
  double number(size_t i, const std::string& name) const;
  /// Field `i` as an integer.
  int64_t integer(size_t i, const std::string& name) const;
  [[noreturn]] void fail(size_t i, const std::string& name, const std::string& message) const;

 private:
  const TextReader& reader_;
  std::vector<std::string_view> fields_;
};

}  // namespace wisp
