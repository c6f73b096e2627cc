#ifndef FWUAV_UTIL_ERRORS_H_
#define FWUAV_UTIL_ERRORS_H_

#include <stdexcept>
#include <string>

#include "util/one_line.h"

namespace fwuav {

// Bad input: something a user typed or supplied (an option, a configuration key or value, a
// scenario or checkpoint file, an action from Python). what() is one line naming the key and
// value. The CLI exits 2 on it; the Python package raises ValueError. Every other exception
// is a failure of the run (exit 1): std::logic_error (and a std::invalid_argument that is not an
// InputError) is an internal invariant failure, reported as "internal error".
class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& message) : std::invalid_argument(OneLine(message)) {}
};

}  // namespace fwuav

#endif  // FWUAV_UTIL_ERRORS_H_
