#include "batch/batch_progress.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <unistd.h>

namespace sl {

std::string formatDuration(double seconds) {
  const long s = std::lround(std::max(seconds, 0.0));
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

BatchProgress::BatchProgress(ProgressStyle style, std::FILE *out, std::size_t total)
    : style_(style), out_(out), total_(total), lastDraw_(start_) {
  if (style_ == ProgressStyle::Auto)
    style_ = ::isatty(::fileno(out)) ? ProgressStyle::Bar : ProgressStyle::Log;
  std::lock_guard lock(mutex_);
  if (style_ == ProgressStyle::Bar) draw(true);
}

void BatchProgress::frameDone() {
  std::lock_guard lock(mutex_);
  if (done_++ == 0) firstDone_ = Clock::now();
  draw(false);
}

void BatchProgress::dropFrames(std::size_t n) {
  std::lock_guard lock(mutex_);
  total_ -= std::min(n, total_ - std::min(total_, done_));
  draw(false);
}

void BatchProgress::message(const std::string &line) {
  std::lock_guard lock(mutex_);
  if (style_ == ProgressStyle::None) return;
  if (barShown_) std::fputs("\r\033[K", out_); // clear the bar, print, draw it again below
  std::fprintf(out_, "%s\n", line.c_str());
  barShown_ = false;
  if (style_ == ProgressStyle::Bar) draw(true);
  std::fflush(out_);
}

void BatchProgress::finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  draw(true);
  if (barShown_) std::fputs("\n", out_);
  barShown_ = false;
  finished_ = true;
  std::fflush(out_);
}

// Frames per second since the first frame finished (start-up and shader compilation excluded),
// and the time left at that rate.
std::string BatchProgress::status() const {
  const double since = std::chrono::duration<double>(Clock::now() - firstDone_).count();
  const double rate = done_ >= 2 && since > 0 ? double(done_ - 1) / since : 0.0;
  const std::string eta = rate > 0 ? formatDuration(double(total_ - done_) / rate) : "-:--";
  if (style_ == ProgressStyle::Bar) {
    constexpr std::size_t kWidth = 24;
    const std::size_t filled = total_ ? kWidth * done_ / total_ : kWidth;
    return fmt::format("[{}{}] {}/{} frames  {:.1f} fps  ETA {}", std::string(filled, '#'),
                       std::string(kWidth - filled, '.'), done_, total_, rate, eta);
  }
  return fmt::format("batch: {}/{} frames ({}%), {:.1f} frames/s, ETA {}", done_, total_,
                     total_ ? 100 * done_ / total_ : 100, rate, eta);
}

void BatchProgress::draw(bool force) {
  if (style_ == ProgressStyle::None || finished_) return;
  if (total_ == 0 && done_ == 0) return; // nothing to do (or left): no "0/0 frames ... ETA -:--"
  const Clock::time_point now = Clock::now();
  if (style_ == ProgressStyle::Bar) {
    if (!force && done_ != total_ && now - lastDraw_ < std::chrono::milliseconds(100)) return;
    std::fprintf(out_, "\r\033[K%s", status().c_str());
    barShown_ = true;
  } else {
    const std::size_t tenth = total_ ? 10 * done_ / total_ : 10;
    const bool due = force || tenth != lastTenth_ || now - lastDraw_ >= std::chrono::seconds(10);
    if (!due || done_ == lastLogged_) return;
    std::fprintf(out_, "%s\n", status().c_str());
    lastTenth_ = tenth;
    lastLogged_ = done_;
  }
  lastDraw_ = now;
  std::fflush(out_);
}

} // namespace sl
