#include "demix/core/error.hpp"

#include <fmt/format.h>

namespace demix {

InputError InputError::at(const std::string& file, long line, const std::string& key, const std::string& expected) {
  std::string where = line > 0 ? fmt::format("{}:{}", file, line) : file;
  if (!key.empty()) where += fmt::format(": key '{}'", key);
  return InputError(fmt::format("{}: {}", where, expected));
}

}  // namespace demix
