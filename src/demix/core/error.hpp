#pragma once
// Two tiers of errors: InputError for anything a user can get wrong (always
// on, names the file/line/key), DEMIX_ASSERT for internal invariants.
#include <cassert>
#include <stdexcept>
#include <string>

namespace demix {

/// Bad user input: a file, a key, a value. `what()` is the full message.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}

  /// "<file>:<line>: key '<key>': <what was expected>"; line <= 0 omits it.
  static InputError at(const std::string& file, long line, const std::string& key,
                       const std::string& expected);
};

/// A file demix writes could not be written (disk full, permissions):
/// not the user's input, not an instability of the run.
class FileError : public std::runtime_error {
 public:
  explicit FileError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace demix

#define DEMIX_ASSERT(cond) assert(cond)
