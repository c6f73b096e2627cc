#ifndef FWUAV_CLI_PROGRESS_LINE_H_
#define FWUAV_CLI_PROGRESS_LINE_H_

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>

namespace fwuav {

// A progress line of a long run on stderr: on a terminal it is rewritten in place at every
// call; otherwise (a log file, MPI ranks) a new line every 10 % of `total` and at the end.
class ProgressLine {
 public:
  explicit ProgressLine(bool tty) : tty_(tty), start_(std::chrono::steady_clock::now()) {}

  double ElapsedSeconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  // Seconds still to go at the pace so far, `done` of `total` being done (0 before the first).
  double EtaSeconds(int done, int total) const {
    return done > 0 ? ElapsedSeconds() / done * (total - done) : 0.0;
  }

  // Prints the printf-formatted line for `done` of `total` if it is due (see above).
  void Report(int done, int total, const char* format, ...) const
      __attribute__((format(printf, 4, 5))) {
    if (!tty_ && done % std::max(1, total / 10) != 0 && done != total) return;
    if (tty_) std::fputc('\r', stderr);
    va_list args;
    va_start(args, format);
    std::vfprintf(stderr, format, args);
    va_end(args);
    std::fputs(tty_ && done != total ? "   " : "\n", stderr);
  }

 private:
  bool tty_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace fwuav

#endif  // FWUAV_CLI_PROGRESS_LINE_H_
