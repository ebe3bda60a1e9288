// The logger a plugin gets with its configuration: levels, whole lines from many threads,
// and the same logger in every section of the plugin's configuration.
#include <gtest/gtest.h>

#include <mutex>
#include <thread>
#include <vector>

#include "wisp/config.hpp"
#include "wisp/error.hpp"
#include "wisp/log.hpp"

namespace wisp {
namespace {

class CapturingSink : public LogSink {
 public:
  void write(LogLevel level, const std::string& line) override {
    const std::lock_guard<std::mutex> lock(mutex);
    lines.push_back(line);
    levels.push_back(level);
  }
  std::mutex mutex;
  std::vector<std::string> lines;
  std::vector<LogLevel> levels;
};

TEST(Logger, ShowsItsLevelAndThoseAboveWithLevelAndSourceOnEachLine) {
  auto sink = std::make_shared<CapturingSink>();
  const Logger log(sink, "pdr", LogLevel::kInfo);
  EXPECT_FALSE(log.enabled(LogLevel::kDebug));
  EXPECT_TRUE(log.enabled(LogLevel::kInfo));
  log.debug("not shown");
  log.info("walks: 3");
  log.warning("a gap");
  log.logf(LogLevel::kError, "%d samples at t=%.2f s", 12, 1.5);
  log.logf(LogLevel::kDebug, "%s", "not formatted either");
  ASSERT_EQ(sink->lines.size(), 3u);
  EXPECT_EQ(sink->lines[0], "info: pdr: walks: 3");
  EXPECT_EQ(sink->lines[1], "warning: pdr: a gap");
  EXPECT_EQ(sink->lines[2], "error: pdr: 12 samples at t=1.50 s");
  EXPECT_EQ(sink->levels[2], LogLevel::kError);
  const Logger off(sink, "pdr", LogLevel::kOff);
  off.error("silent");
  EXPECT_EQ(sink->lines.size(), 3u);
  EXPECT_EQ(log.named("wifi").source(), "wifi");
  EXPECT_EQ(log.named("wifi").threshold(), LogLevel::kInfo);
}

TEST(Logger, LinesFromManyThreadsArriveWhole) {
  auto sink = std::make_shared<CapturingSink>();
  const Logger log(sink, "run", LogLevel::kDebug);
  std::vector<std::thread> threads;
  for (int k = 0; k < 8; ++k)
    threads.emplace_back([&, k] {
      const Logger mine = log.named("thread" + std::to_string(k));
      for (int i = 0; i < 500; ++i) mine.logf(LogLevel::kDebug, "line %d of %d", i, k);
    });
  for (auto& t : threads) t.join();
  ASSERT_EQ(sink->lines.size(), 4000u);
  for (const std::string& l : sink->lines) {
    const size_t of = l.rfind(" of ");
    ASSERT_NE(of, std::string::npos) << l;
    EXPECT_EQ(l.rfind("debug: thread" + l.substr(of + 4) + ": line ", 0), 0u) << l;
  }
}

TEST(Logger, ParsesTheLevelsItPrintsAndNamesWhatItDoesNot) {
  for (LogLevel l : {LogLevel::kDebug, LogLevel::kInfo, LogLevel::kWarning, LogLevel::kError,
                     LogLevel::kOff})
    EXPECT_EQ(parse_log_level(to_string(l)), l);
  try {
    parse_log_level("verbose");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'verbose'"), std::string::npos) << e.what();
  }
}

TEST(Logger, EverySectionOfAPluginsConfigurationCarriesItsLogger) {
  auto root = std::make_shared<ConfigNode>(
      parse_config_string("model: {sigma_db: 4}\nwalls: [{loss_db: 3}]\n", "test"));
  auto sink = std::make_shared<CapturingSink>();
  const Config c(root, root.get(), "sensors[0]", 7,
                 std::make_shared<const Logger>(sink, "wifi", LogLevel::kWarning));
  c.child("model").log().warning("from a child");
  c.items("walls").front().log().warning("from an item");
  ASSERT_EQ(sink->lines.size(), 2u);
  EXPECT_EQ(sink->lines[0], "warning: wifi: from a child");
  EXPECT_EQ(sink->lines[1], "warning: wifi: from an item");
  // Made outside a run: warnings to standard error, from "wisp".
  EXPECT_EQ(Config().log().source(), "wisp");
  EXPECT_EQ(Config().log().threshold(), LogLevel::kWarning);
}

}  // namespace
}  // namespace wisp
