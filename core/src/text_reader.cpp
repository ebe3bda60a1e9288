#include "wisp/text_reader.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "wisp/error.hpp"
#include "wisp/limits.hpp"

namespace wisp {

TextReader::TextReader(std::string path) : path_(std::move(path)) {
  // Any size: the file is read a line at a time. Devices and FIFOs never end (or never start).
  const std::string problem = input_file_problem(path_, UINT64_MAX);
  if (!problem.empty() && problem.rfind("cannot open", 0) != 0)
    throw DataError(path_ + ": " + problem + " (a data file)");
  in_.open(path_, std::ios::binary);
  if (!in_) throw DataError(path_ + ": cannot open data file: " + std::strerror(errno));
}

bool TextReader::next(std::string& line) {
  const LineRead read = read_line(in_, line);
  if (read == LineRead::kEnd) return false;
  ++line_;
  if (read == LineRead::kTooLong)
    fail("the line is longer than " + byte_size_text(kMaxLineBytes) +  // fail() names file:line
         " (the limit on a line of a data file; not a text file?)");
  return true;
}

std::string TextReader::where() const {
  return line_ == 0 ? path_ : path_ + ":" + std::to_string(line_);
}

void TextReader::fail(const std::string& message) const { throw DataError(where() + ": " + message); }

std::vector<std::string_view> split_fields(std::string_view line, char delimiter) {
  std::vector<std::string_view> out;
  size_t start = 0;
  while (true) {
    const size_t end = line.find(delimiter, start);
    if (end == std::string_view::npos) {
      out.push_back(line.substr(start));
      return out;
    }
    out.push_back(line.substr(start, end - start));
    start = end + 1;
  }
}

std::vector<std::string_view> split_whitespace(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::string_view trim(std::string_view text) {
  const char* blank = " \t\r";
  const size_t b = text.find_first_not_of(blank);
  if (b == std::string_view::npos) return {};
  return text.substr(b, text.find_last_not_of(blank) - b + 1);
}

std::optional<double> parse_double(std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);  // from_chars rejects '+'
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v))
    return std::nullopt;
  return v;
}

std::optional<int64_t> parse_int(std::string_view text) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  int64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

void LineFields::expect_at_least(size_t n, const std::string& layout) const {
  if (fields_.size() < n)
    reader_.fail("expected " + std::to_string(n) + " fields (" + layout + "), found " +
                 std::to_string(fields_.size()) + " (truncated line?)");
}

std::string_view LineFields::text(size_t i, const std::string& name) const {
  if (i >= fields_.size())
    reader_.fail("column " + std::to_string(i + 1) + " (" + name + "): missing, the line has " +
                 std::to_string(fields_.size()) + " fields (truncated line?)");
  return fields_[i];
}

double LineFields::number(size_t i, const std::string& name) const {
  const std::string_view t = text(i, name);
  const auto v = parse_double(t);
  if (!v) fail(i, name, "expected a number, found '" + std::string(t) + "'");
  return *v;
}

int64_t LineFields::integer(size_t i, const std::string& name) const {
  const std::string_view t = text(i, name);
  const auto v = parse_int(t);
  if (!v) fail(i, name, "expected an integer, found '" + std::string(t) + "'");
  return *v;
}

void LineFields::fail(size_t i, const std::string& name, const std::string& message) const {
  reader_.fail("column " + std::to_string(i + 1) + " (" + name + "): " + message);
}

}  // namespace wisp
