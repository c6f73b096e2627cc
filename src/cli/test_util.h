#ifndef FWUAV_CLI_TEST_UTIL_H_
#define FWUAV_CLI_TEST_UTIL_H_

// Helpers shared by the end-to-end tests that run the real fwuav binary.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fwuav::testing {

namespace fs = std::filesystem;

inline std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  return cells;
}

// Every row of a CSV file, header included.
inline std::vector<std::vector<std::string>> ReadCsv(const fs::path& p) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line)) rows.push_back(SplitCsvLine(line));
  return rows;
}

struct RunResult {
  int status;  // exit status, -1 if killed by a signal
  std::string out, err;
};

// Runs `fwuav ARGS` with no standard input; its stdout and stderr go through files in `dir`.
inline RunResult RunFwuav(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout", err = dir / "stderr";
  const std::string cmd = std::string(FWUAV_BINARY) + " " + args + " >" + out.string() + " 2>" +
                          err.string() + " </dev/null";
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, Slurp(out), Slurp(err)};
}

// A fresh temporary folder named after the running test, removed at the end.
inline fs::path FreshTestDir(const std::string& prefix, const std::string& test_name) {
  const fs::path dir =
      fs::temp_directory_path() / (prefix + "_" + test_name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

}  // namespace fwuav::testing

#endif  // FWUAV_CLI_TEST_UTIL_H_
