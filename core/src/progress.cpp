#include "progress.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "outputs/number_format.hpp"

namespace wisp {
namespace {

constexpr std::chrono::milliseconds kTtyRedraw{100};  // about ten redraws a second
constexpr std::chrono::seconds kLogEvery{5};           // non-TTY, total unknown
constexpr size_t kBarWidth = 24;

std::string duration_text(double seconds) {
  if (!std::isfinite(seconds)) return "?";
  const long s = std::lround(seconds);
  if (s < 60) return std::to_string(s) + " s";
  if (s < 3600) return std::to_string(s / 60) + " min " + std::to_string(s % 60) + " s";
  return std::to_string(s / 3600) + " h " + std::to_string(s % 3600 / 60) + " min";
}

// Characters, not bytes: a status may hold a λ or a ±.
size_t utf8_length(const std::string& s) {
  size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

std::string utf8_prefix(const std::string& s, size_t characters) {
  size_t n = 0, i = 0;
  for (; i < s.size(); ++i) {
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) {
      if (n == characters) break;
      ++n;
    }
  }
  return s.substr(0, i);
}

}  // namespace

Progress::Progress(std::ostream& out, bool quiet, bool is_tty, std::optional<size_t> total,
                   Now now)
    : out_(out), quiet_(quiet), tty_(is_tty), total_(total), now_(std::move(now)) {
  start_ = last_draw_ = now_();
}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(now_() - start_).count();
}

std::string Progress::status(bool with_rate) const {
  std::ostringstream s;
  const double elapsed = elapsed_s();
  const double rate = elapsed > 0 ? static_cast<double>(done_) / elapsed : 0;
  s << done_;
  if (total_) s << "/" << *total_;
  s << " steps";
  if (with_rate) s << ", " << format_fixed(rate, 1) << " steps/s";
  if (total_ && !finished_) {
    const double remaining = static_cast<double>(*total_ - std::min(done_, *total_));
    s << ", ETA " << (rate > 0 ? duration_text(remaining / rate) : std::string("?"));
  }
  if (finished_) s << ", " << format_fixed(elapsed, 1) << " s";
  s << ", t=" << format_fixed(sim_time_, 1) << " s";
  return s.str();
}

void Progress::draw_tty(bool final) {
  std::string bar, percent;
  if (total_ && *total_ > 0) {
    const double fraction = std::min(1.0, static_cast<double>(done_) / static_cast<double>(*total_));
    const size_t filled = static_cast<size_t>(fraction * kBarWidth);
    bar = "[" + std::string(filled, '#') + std::string(kBarWidth - filled, '.') + "] ";
    percent = format_fixed(100 * fraction, 0) + "% ";
  }
  const std::string sensors = sensor_status_ ? sensor_status_() : std::string();
  const std::string tail = sensors.empty() ? "" : " | " + sensors;
  // One column short of the width: a line that fills it wraps on some terminals. What gives
  // way first is the bar, then the rate, then the end of the sensors' state.
  const size_t limit = columns_ > 1 ? columns_ - 1 : 1;
  std::string line = bar + percent + status(true) + tail;
  if (utf8_length(line) > limit) line = percent + status(true) + tail;
  if (utf8_length(line) > limit) line = percent + status(false) + tail;
  if (utf8_length(line) > limit) line = utf8_prefix(line, limit);
  const size_t length = utf8_length(line);
  if (length < line_length_) line += std::string(line_length_ - length, ' ');
  line_length_ = length;
  out_ << '\r' << line;
  if (final) out_ << '\n';
  out_.flush();
  last_draw_ = now_();
  drawn_ = true;
}

void Progress::log_line(const char* prefix) {
  out_ << prefix;
  if (total_ && *total_ > 0 && !finished_)
    out_ << format_fixed(100.0 * static_cast<double>(std::min(done_, *total_)) /
                             static_cast<double>(*total_), 0)
         << "% ";
  out_ << status(true) << '\n';
  out_.flush();
  last_draw_ = now_();
}

void Progress::update(size_t done, double sim_time) {
  if (quiet_ || finished_) return;
  done_ = done;
  sim_time_ = sim_time;
  const auto since_draw = now_() - last_draw_;
  if (tty_) {
    if (!drawn_ || since_draw >= kTtyRedraw) draw_tty(false);
    return;
  }
  if (total_ && *total_ > 0) {
    // One line per 10 % boundary crossed (a single big jump logs once).
    bool crossed = false;
    while (next_decile_ <= 10 && done_ * 10 >= next_decile_ * *total_) {
      ++next_decile_;
      crossed = true;
    }
    if (crossed) log_line("progress: ");
  } else if (!total_ && since_draw >= kLogEvery) {
    log_line("progress: ");
  }
}

void Progress::finish() {
  if (quiet_ || finished_) return;
  finished_ = true;
  if (tty_) draw_tty(true);
  else log_line("done: ");
}

}  // namespace wisp
