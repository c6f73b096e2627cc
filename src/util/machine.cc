#include "util/machine.h"

#include <sys/resource.h>

#include <fstream>

#include "util/text.h"

namespace fwuav {

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon != std::string::npos) return std::string(Trim(line.substr(colon + 1)));
  }
  return "unknown";
}

long PeakRssKib() {
  rusage usage{};
  if (::getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return usage.ru_maxrss;  // KiB on Linux
}

const char* FwuavVersion() { return FWUAV_VERSION; }

const char* CompileFlags() { return FWUAV_COMPILE_FLAGS; }

}  // namespace fwuav
