#ifndef FWUAV_UTIL_MACHINE_H_
#define FWUAV_UTIL_MACHINE_H_

#include <iosfwd>
#include <string>

namespace fwuav {

// The CPU model of this machine: /proc/cpuinfo's first "model name" with its "cpu family" and
// "model" numbers (e.g. "AMD EPYC (family 26, model 2)": virtual machines often name only the
// brand, and the numbers tell a Zen 3 from a Zen 5), the name alone where the numbers are
// missing, or "unknown". Recorded in every run's config.json: with -march=native, bit-identity
// holds per CPU.
std::string CpuModel();

// The same, read from `cpuinfo` (the text of /proc/cpuinfo).
std::string CpuModelFrom(std::istream& cpuinfo);

// The peak resident set size of this process so far, in KiB (getrusage's ru_maxrss); 0 if unknown.
long PeakRssKib();

// fwuav's version (CMake's PROJECT_VERSION), as `fwuav --version` prints it.
const char* FwuavVersion();

// The compiler, build type and every flag this build compiled with (e.g. "GNU 12.2.0 Release:
// -O3 -DNDEBUG -Wall ... -march=native -ffp-contract=off"), for config.json.
const char* CompileFlags();

// The git commit this build was built from (captured at every build by
// cmake/build_commit.cmake), and whether tracked files differed from it; "unknown" (and not
// dirty) outside a git checkout. Recorded in every config.json as run.build.
struct BuildCommit {
  const char* commit;
  bool dirty;
};
BuildCommit FwuavBuildCommit();

}  // namespace fwuav

#endif  // FWUAV_UTIL_MACHINE_H_
