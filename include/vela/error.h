// vela/error.h — the one exception type vela throws for bad input or misuse.
#pragma once

#include <stdexcept>
#include <string>

namespace vela {

// Thrown for malformed files, invalid arguments and unsupported requests.
// what() is a complete, human-readable message: "FILE:LINE: what is wrong"
// (or "FILE: byte OFFSET: ..." for binary files).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vela
