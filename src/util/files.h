#ifndef FWUAV_UTIL_FILES_H_
#define FWUAV_UTIL_FILES_H_

#include <stdexcept>
#include <string>

namespace fwuav {

// A file that cannot be read. what(): "cannot read 'PATH': REASON" (one line).
class ReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The whole content of the file at `path`, bytes as they are. Throws ReadError if it is missing,
// a directory or unreadable; callers that read user input turn that into their InputError.
std::string ReadFile(const std::string& path);

}  // namespace fwuav

#endif  // FWUAV_UTIL_FILES_H_
