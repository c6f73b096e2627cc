#include "util/machine.h"

#include <sys/resource.h>

#include <fstream>

#include "util/text.h"

namespace fwuav {

std::string CpuModelFrom(std::istream& cpuinfo) {
  std::string name, family, model, line;
  // The first processor's block: "cpu family" and "model" come before "model name".
  while (std::getline(cpuinfo, line) && !Trim(line).empty()) {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key(Trim(line.substr(0, colon)));
    const std::string value(Trim(line.substr(colon + 1)));
    if (key == "model name") name = value;
    if (key == "cpu family") family = value;
    if (key == "model") model = value;
  }
  if (name.empty()) return "unknown";
  if (family.empty() || model.empty()) return name;
  return name + " (family " + family + ", model " + model + ")";
}

std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  return CpuModelFrom(in);
}

long PeakRssKib() {
  rusage usage{};
  if (::getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return usage.ru_maxrss;  // KiB on Linux
}

const char* FwuavVersion() { return FWUAV_VERSION; }

const char* CompileFlags() { return FWUAV_COMPILE_FLAGS; }

}  // namespace fwuav
