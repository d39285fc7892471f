#pragma once
// Error types thrown at the library's API and initialisation boundaries.
//
// Programs map them to exit codes: UsageError -> 2 (a bad parameter value or
// option), every other pbpr::Error -> 1 (input data or runtime failure).

#include <stdexcept>
#include <string>

namespace pbpr {

/// Any failure the library reports: input data, GL, files.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A parameter value the caller chose is invalid (unknown backend name, a
/// negative size, an output extension that does not fit).
class UsageError : public Error {
 public:
  using Error::Error;
};

/// No GL context could be created; the message lists every backend tried.
class ContextError : public Error {
 public:
  using Error::Error;
};

/// A GL call failed (only raised when GL error checks are on) or a GL object
/// could not be created (shader compile/link, incomplete framebuffer).
class GlError : public Error {
 public:
  using Error::Error;
};

}  // namespace pbpr
