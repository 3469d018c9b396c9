// Error types of the host toolchain.
//
// Two kinds, because the CLI maps them to different exit codes and a user
// must be able to tell "your file is wrong" (InputError, exit 2) from "the
// tool could not do it" (RuntimeFailure, exit 1). Messages are one line and
// start with the file (and line, when known) they are about.
#pragma once

#include <stdexcept>
#include <string>

namespace hycol {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class RuntimeFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace hycol
