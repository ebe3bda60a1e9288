#pragma once
// Progress of a run on the terminal. On a TTY: one line redrawn with '\r' at most about ten
// times a second (bar, steps done/total, steps/s, ETA, simulated time). Otherwise (a log file,
// CI): a plain line at every 10 % of the total, or every 5 s when the total is unknown.
// Quiet: nothing. Whether the stream is a TTY is decided by the caller (isatty), so tests can
// force either mode.
#include <chrono>
#include <cstddef>
#include <functional>
#include <optional>
#include <ostream>
#include <string>

namespace wisp {

class Progress {
 public:
  using Clock = std::chrono::steady_clock;
  /// Source of "now"; tests pass a fake one to control time.
  using Now = std::function<Clock::time_point()>;

  Progress(std::ostream& out, bool quiet, bool is_tty, std::optional<size_t> total,
           Now now = &Clock::now);

  /// TTY: the terminal's width in columns; the redrawn line never reaches it (a line that
  /// wrapped would scroll the screen at every redraw). Default 80.
  void set_width(size_t columns) { columns_ = columns; }
  /// TTY: what the sensors are doing ("vision: tracking, 3 loops | wifi: 41 fixes"), asked at
  /// each redraw and shown after the counts as far as the width allows.
  void set_sensor_status(std::function<std::string()> status) { sensor_status_ = std::move(status); }

  /// `done` steps finished so far (non-decreasing); `sim_time` the data time reached, seconds.
  void update(size_t done, double sim_time);
  /// Draws the final state and ends the line. Later calls do nothing.
  void finish();

 private:
  void draw_tty(bool final);
  void log_line(const char* prefix);
  // "420/1000 steps, 350.0 steps/s, ETA 2 s, t=12.3 s" (the rate only with_rate)
  std::string status(bool with_rate) const;
  double elapsed_s() const;

  std::ostream& out_;
  bool quiet_;
  bool tty_;
  std::optional<size_t> total_;
  Now now_;
  Clock::time_point start_, last_draw_;
  bool drawn_ = false;
  bool finished_ = false;
  size_t done_ = 0;
  double sim_time_ = 0;
  size_t next_decile_ = 1;  // non-TTY with a total: log when done reaches next_decile_·10 %
  size_t line_length_ = 0;  // TTY: what to blank when the redrawn line is shorter
  size_t columns_ = 80;
  std::function<std::string()> sensor_status_;
};

}  // namespace wisp
