#include "outputs/atomic_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "wisp/error.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw Error("cannot write output file " + path + ": " + reason, kExitFailure);
}

// A sibling in the same directory, so the rename stays within one file system (atomic).
std::string temporary_name(const std::string& path) { return path + ".partial"; }

void remove_quietly(const std::string& path) {
  std::error_code ignored;
  fs::remove(path, ignored);
}

}  // namespace

void write_atomically_with(const std::string& path,
                           const std::function<void(const std::string&)>& write) {
  const std::string temporary = temporary_name(path);
  try {
    write(temporary);
  } catch (const std::exception& e) {
    remove_quietly(temporary);
    fail(path, e.what());
  }
  std::error_code error;
  fs::rename(temporary, path, error);
  if (error) {
    remove_quietly(temporary);
    fail(path, "rename from " + temporary + " failed: " + error.message());
  }
}

void write_file_atomically(const std::string& path, const std::string& content) {
  write_atomically_with(path, [&content](const std::string& temporary) {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(std::strerror(errno));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw std::runtime_error("write failed (disk full?)");
  });
}

}  // namespace wisp
