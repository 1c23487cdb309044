#pragma once
// Our readers take paths, as users give them: each input goes to a file of
// this process's own, then to the reader. Bad input must end in an
// InputError; anything else (a crash, a sanitizer report, another
// exception) is a bug the fuzzer reports.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "demix/core/error.hpp"

namespace demix::fuzz {

inline std::string inputFile(const char* extension, const std::uint8_t* data, std::size_t size) {
  static const std::string path = (std::filesystem::temp_directory_path() /
                                   ("demix-fuzz-" + std::to_string(getpid()) + extension)).string();
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return path;
}

template <class Read>
int readOrReject(Read&& read) {
  try {
    read();
  } catch (const InputError&) {
  }
  return 0;
}

}  // namespace demix::fuzz
