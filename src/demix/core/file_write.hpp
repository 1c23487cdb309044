#pragma once
// The one way demix reports a file it cannot write: the file, and the cause
// in words (a full disk, an I/O error), as a FileError; and the one way it
// writes a file whole (checkpoints): beside it, synced, then renamed over
// it, so that the file is the old one or the new one, never half of each.
#include <fmt/core.h>

#include <filesystem>
#include <fstream>
#include <span>
#include <string>
#include <utility>

namespace demix {

/// Throws FileError: "FILE: cannot write: no space left on the device (the disk is full)".
/// `err` is the errno of the failed call (0: not known; the free space decides).
[[noreturn]] void throwWriteError(const std::filesystem::path& file, int err);

/// Throws as throwWriteError if `out` failed (after a write or a flush).
void checkWritten(std::ofstream& out, const std::filesystem::path& file);

/// A text file written piece by piece (tables, CSV rows): a piece that
/// cannot be written is a FileError naming the file and the cause.
class TextFile {
 public:
  explicit TextFile(std::filesystem::path file);
  template <class... T>
  void print(fmt::format_string<T...> format, T&&... args) {
    write(fmt::format(format, std::forward<T>(args)...));
  }
  void write(const std::string& text);
  void close();
  const std::filesystem::path& path() const { return file_; }

 private:
  std::filesystem::path file_;
  std::ofstream out_;
};

/// `bytes` into FILE.tmp, synced to the disk, renamed over FILE. On a
/// failure the .tmp is removed, FILE is as it was, and FileError says why.
void writeFileAtomically(const std::filesystem::path& file, std::span<const char> bytes);

}  // namespace demix
