#pragma once
// Progress of a batch on stderr: on a terminal one bar redrawn in place
//   [##########..........]  37/120 frames  41.2 fps  ETA 0:02
// elsewhere (a log file, a cluster job's output) plain lines at every tenth of the way and at
// least every 10 s:
//   batch: 37/120 frames (30%), 41.2 frames/s, ETA 2 s
// With nothing to render (total 0, nothing done) it draws nothing: the caller says "nothing to do".
// Thread-safe: encoder threads report finished frames, the render thread prints messages.
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

namespace sl {

enum class ProgressStyle { Auto, Bar, Log, None }; // Auto: Bar on a terminal, else Log

class BatchProgress {
public:
  BatchProgress(ProgressStyle style, std::FILE *out, std::size_t total);
  void frameDone();
  void dropFrames(std::size_t n);        // frames that will not be rendered (their job failed)
  void message(const std::string &line); // one line, printed above the bar
  void finish();                         // the final bar (or line); then only messages

private:
  using Clock = std::chrono::steady_clock;
  void draw(bool force); // with mutex_ held
  std::string status() const;

  std::mutex mutex_;
  ProgressStyle style_;
  std::FILE *out_;
  std::size_t total_, done_ = 0;
  Clock::time_point start_ = Clock::now(), firstDone_{}, lastDraw_{};
  std::size_t lastTenth_ = 0;
  std::size_t lastLogged_ = std::size_t(-1); // Log: the count last printed
  bool barShown_ = false, finished_ = false;
};

// "1:05", "0:07", "2:03:10".
std::string formatDuration(double seconds);

} // namespace sl
