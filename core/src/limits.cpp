#include "wisp/limits.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>

namespace wisp {

std::string byte_size_text(uint64_t bytes) {
  if (bytes >= (1ull << 20) && bytes % (1ull << 20) == 0)
    return std::to_string(bytes >> 20) + " MiB";
  if (bytes >= (1ull << 10) && bytes % (1ull << 10) == 0)
    return std::to_string(bytes >> 10) + " KiB";
  return std::to_string(bytes) + " bytes";
}

namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "something that is not a file";
}

}  // namespace

std::string input_file_problem(const std::string& path, uint64_t max_bytes) {
  struct stat st {};
  // stat, not lstat: a symlink to a regular file is fine, one to /dev/zero is not.
  if (::stat(path.c_str(), &st) != 0) return std::string("cannot open: ") + std::strerror(errno);
  if (!S_ISREG(st.st_mode)) return std::string("expected a regular file, found ") + kind_of(st.st_mode);
  if (static_cast<uint64_t>(st.st_size) > max_bytes) {
    return "the file holds " + std::to_string(st.st_size) + " bytes, more than the limit of " +
           byte_size_text(max_bytes) + " (largest input file)";
  }
  return "";
}

std::string read_input_file(const std::string& path, std::string* text, uint64_t max_bytes) {
  std::string problem = input_file_problem(path, max_bytes);
  if (!problem.empty()) return problem;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::string("cannot open: ") + std::strerror(errno);
  // Read at most one byte past the limit: a file growing after stat() is still bounded.
  text->assign(max_bytes + 1 > (1u << 16) ? (1u << 16) : max_bytes + 1, '\0');
  std::string out;
  while (in && out.size() <= max_bytes) {
    in.read(&(*text)[0], static_cast<std::streamsize>(text->size()));
    out.append(text->data(), static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) return "read error";
  if (out.size() > max_bytes)
    return "the file holds more than the limit of " + byte_size_text(max_bytes) +
           " (largest input file)";
  *text = std::move(out);
  return "";
}

LineRead read_line(std::istream& in, std::string& line, size_t max_bytes) {
  line.clear();
  std::streambuf* buffer = in.rdbuf();
  bool any = false;
  for (int c = buffer->sbumpc(); c != std::char_traits<char>::eof(); c = buffer->sbumpc()) {
    any = true;
    if (c == '\n') break;
    if (line.size() >= max_bytes + 1) return LineRead::kTooLong;  // +1: room for a '\r'
    line.push_back(static_cast<char>(c));
  }
  if (!any) {
    in.setstate(std::ios::eofbit);
    return LineRead::kEnd;
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line.size() > max_bytes ? LineRead::kTooLong : LineRead::kLine;
}

}  // namespace wisp
