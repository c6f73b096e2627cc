#ifndef FWUAV_FUZZ_FUZZ_UTIL_H_
#define FWUAV_FUZZ_FUZZ_UTIL_H_

// Shared by the libFuzzer harnesses: reporting a finding, and a reusable in-memory file.

#include <sys/mman.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>
#include <typeinfo>

namespace fwuav::fuzz {

// A finding: prints what went wrong and aborts, which libFuzzer reports as a crash (and saves the
// input as crash-<sha1>).
[[noreturn]] inline void Finding(const std::string& what) {
  std::fprintf(stderr, "\n==fwuav-fuzz== FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// For `catch (const std::exception& e)`: an exception of a type the API promises not to throw.
[[noreturn]] inline void UnexpectedException(const char* call, const std::exception& e) {
  Finding(std::string(call) + " threw " + typeid(e).name() +
          " (not the documented error type): " + e.what());
}

// FWUAV_FUZZ_KNOWN_ISSUES=1 in the environment tolerates the findings already reported and not
// yet fixed (each harness lists its own), so that a long run can look past them for new ones.
// Off by default: fuzz/run_fuzzers.sh and CI fail on them.
inline bool TolerateKnownIssues() {
  static const bool tolerate = [] {
    const char* value = std::getenv("FWUAV_FUZZ_KNOWN_ISSUES");
    return value != nullptr && std::string_view(value) == "1";
  }();
  return tolerate;
}

// Error messages are documented as one line (with a fixed prefix). Known issue: a message that
// quotes a user-supplied key containing a newline is not one line.
inline void CheckMessage(const char* call, std::string_view message, std::string_view prefix) {
  if (message.substr(0, prefix.size()) != prefix) {
    Finding(std::string(call) + ": error message does not start with '" + std::string(prefix) +
            "': " + std::string(message));
  }
  if (TolerateKnownIssues()) return;
  if (message.find('\n') != std::string_view::npos ||
      message.find('\r') != std::string_view::npos) {
    Finding(std::string(call) + ": error message is not one line: " + std::string(message));
  }
}

// A file in memory (memfd) that callers needing a path can open as /proc/self/fd/N; created once
// per process and rewritten for every input, so a fuzzing run touches no disk.
class MemFile {
 public:
  explicit MemFile(const char* name) {
    fd_ = ::memfd_create(name, MFD_CLOEXEC);
    if (fd_ < 0) {
      std::perror("memfd_create");
      std::abort();
    }
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  MemFile(const MemFile&) = delete;
  MemFile& operator=(const MemFile&) = delete;

  const std::string& path() const { return path_; }

  void Write(std::string_view content) {
    if (::ftruncate(fd_, 0) != 0) {
      std::perror("ftruncate");
      std::abort();
    }
    std::size_t done = 0;
    while (done < content.size()) {
      const ssize_t n =
          ::pwrite(fd_, content.data() + done, content.size() - done, static_cast<off_t>(done));
      if (n <= 0) {
        std::perror("pwrite");
        std::abort();
      }
      done += static_cast<std::size_t>(n);
    }
  }

 private:
  int fd_ = -1;
  std::string path_;
};

}  // namespace fwuav::fuzz

#endif  // FWUAV_FUZZ_FUZZ_UTIL_H_
