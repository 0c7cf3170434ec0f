#pragma once
// Exception types. Each says what went wrong in words a user can act on.
#include <stdexcept>
#include <string>

namespace afloc {

/// Base of every error the project throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Bad input: a case file, a command-line argument, a parameter out of range.
class InputError : public Error {
 public:
  using Error::Error;
};

/// A numerical failure (NaN, divergence, unstable step): the run stops with this diagnosis.
class NumericalFailure : public Error {
 public:
  using Error::Error;
};

/// A failed read or write of a file the run needs (disk full, permission denied, a folder that
/// vanished): not the input's fault, and not the numerics'. Exit code 5 (docs/architecture.md).
class IoError : public Error {
 public:
  using Error::Error;
};

}  // namespace afloc
