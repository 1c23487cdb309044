#include "demix/core/error.hpp"

namespace demix {

InputError InputError::at(const std::string& file, long line, const std::string& key,
                          const std::string& expected) {
  std::string m = file;
  if (line > 0) m += ":" + std::to_string(line);
  if (!key.empty()) m += ": key '" + key + "'";
  m += ": " + expected;
  return InputError(m);
}

}  // namespace demix
