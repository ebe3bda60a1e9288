#pragma once
// The logger a plugin gets with its configuration (Config::log()): every message of a plugin
// goes through it, never straight to stdout/stderr, so that a run decides what is shown
// (`run.log_level`) and the runs of one `wisp compare` process, each on its own thread, never
// interleave half lines.
//
// Thread safety: a Logger is immutable and may be used from any thread; a LogSink's write() is
// called concurrently and must write each line whole.
#include <cstdarg>
#include <memory>
#include <string>

namespace wisp {

enum class LogLevel { kDebug = 0, kInfo = 1, kWarning = 2, kError = 3, kOff = 4 };

/// "debug", "info", "warning", "error" or "off"; ConfigError naming the text otherwise.
LogLevel parse_log_level(const std::string& text);
/// The spelling parse_log_level reads.
const char* to_string(LogLevel level);

/// Where a run's lines go.
class LogSink {
 public:
  virtual ~LogSink() = default;
  /// One whole line, without its newline. Called from any thread.
  virtual void write(LogLevel level, const std::string& line) = 0;
};

/// The process's standard error, one locked write a line.
std::shared_ptr<LogSink> stderr_log_sink();

class Logger {
 public:
  /// Warnings and errors to standard error (a plugin made outside a run, as in a test).
  Logger();
  /// Lines at `threshold` or above to `sink` (none: discarded), each "<level>: <source>: ...".
  Logger(std::shared_ptr<LogSink> sink, std::string source, LogLevel threshold);

  /// The same sink and threshold for another source (a plugin instance's name).
  Logger named(std::string source) const;
  const std::string& source() const { return source_; }
  LogLevel threshold() const { return threshold_; }

  /// False when a message at `level` would be discarded: test before building a costly one.
  bool enabled(LogLevel level) const { return sink_ && level >= threshold_ && level != LogLevel::kOff; }
  void log(LogLevel level, const std::string& message) const;
  void debug(const std::string& message) const { log(LogLevel::kDebug, message); }
  void info(const std::string& message) const { log(LogLevel::kInfo, message); }
  void warning(const std::string& message) const { log(LogLevel::kWarning, message); }
  void error(const std::string& message) const { log(LogLevel::kError, message); }
  /// printf-style; formatted only when enabled(level).
  void logf(LogLevel level, const char* format, ...) const __attribute__((format(printf, 3, 4)));

 private:
  std::shared_ptr<LogSink> sink_;
  std::string source_;
  LogLevel threshold_ = LogLevel::kWarning;
};

}  // namespace wisp
