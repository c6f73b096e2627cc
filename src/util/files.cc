#include "util/files.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "util/one_line.h"

namespace fwuav {

std::string ReadFile(const std::string& path) {
  // Appended, not "'" + OneLine(path): GCC 12 flags that form with a -Wrestrict false positive.
  std::string quoted(1, '\'');
  quoted += OneLine(path);
  quoted += '\'';
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ReadError("cannot read " + quoted + ": is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReadError("cannot read " + quoted + ": " + std::strerror(errno));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ReadError("cannot read " + quoted);
  return text;
}

}  // namespace fwuav
