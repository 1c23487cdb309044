#pragma once
// The plain-text assembly file (".dea", version 1): see docs/file-formats.md.
#include <functional>
#include <string>

#include "demix/packing/assembly.hpp"

namespace demix {

/// Writes shortest round-trip decimals: loading gives back the same doubles.
void saveAssembly(const Assembly& a, const std::string& path);
/// Throws InputError naming the file and line on any malformed content.
/// Counts are checked against the file's size, and spheres against each
/// other (see checkOverlaps).
Assembly loadAssembly(const std::string& path);
/// InputError for two spheres at one centre or overlapping by more than half
/// their radii sum, a warning past 5 %; `where(i)` names sphere i (file:line).
void checkOverlaps(const Assembly& a, const std::function<std::string(std::size_t)>& where);

}  // namespace demix
