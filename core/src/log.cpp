#include "wisp/log.hpp"

#include <cstdio>
#include <mutex>
#include <vector>

#include "wisp/error.hpp"

namespace wisp {
namespace {

class StderrSink : public LogSink {
 public:
  void write(LogLevel, const std::string& line) override {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::fwrite(line.data(), 1, line.size(), stderr);
    std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  std::mutex mutex_;
};

}  // namespace

LogLevel parse_log_level(const std::string& text) {
  for (LogLevel l : {LogLevel::kDebug, LogLevel::kInfo, LogLevel::kWarning, LogLevel::kError,
                     LogLevel::kOff})
    if (text == to_string(l)) return l;
  throw ConfigError("expected a log level: debug, info, warning, error or off, found '" + text + "'");
}

const char* to_string(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarning: return "warning";
    case LogLevel::kError: return "error";
    case LogLevel::kOff: return "off";
  }
  return "?";
}

std::shared_ptr<LogSink> stderr_log_sink() {
  static const std::shared_ptr<LogSink> sink = std::make_shared<StderrSink>();
  return sink;
}

Logger::Logger() : sink_(stderr_log_sink()), source_("wisp") {}

Logger::Logger(std::shared_ptr<LogSink> sink, std::string source, LogLevel threshold)
    : sink_(std::move(sink)), source_(std::move(source)), threshold_(threshold) {}

Logger Logger::named(std::string source) const { return Logger(sink_, std::move(source), threshold_); }

void Logger::log(LogLevel level, const std::string& message) const {
  if (!enabled(level)) return;
  sink_->write(level, std::string(to_string(level)) + ": " + source_ + ": " + message);
}

void Logger::logf(LogLevel level, const char* format, ...) const {
  if (!enabled(level)) return;
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  const int n = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string text(n > 0 ? size_t(n) : 0, '\0');
  if (n > 0) std::vsnprintf(text.data(), size_t(n) + 1, format, args);
  va_end(args);
  log(level, text);
}

}  // namespace wisp
