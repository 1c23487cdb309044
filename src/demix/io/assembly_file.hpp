#pragma once
// The plain-text assembly file (".dea", version 1): see docs/file-formats.md.
#include <string>

#include "demix/packing/assembly.hpp"

namespace demix {

/// Writes shortest round-trip decimals: loading gives back the same doubles.
void saveAssembly(const Assembly& a, const std::string& path);
/// Throws InputError naming the file and line on any malformed content.
Assembly loadAssembly(const std::string& path);

}  // namespace demix
