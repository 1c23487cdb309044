#include "demix/core/file_write.hpp"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "demix/core/error.hpp"

namespace demix {

namespace fs = std::filesystem;

namespace {
std::string cause(const fs::path& file, int err) {
  if (err == 0) {  // a stream that lost errno: ask the file system
    struct statvfs v{};
    const fs::path dir = file.has_parent_path() ? file.parent_path() : fs::path(".");
    if (::statvfs(dir.c_str(), &v) == 0 && v.f_bavail == 0) err = ENOSPC;
  }
  switch (err) {
    case ENOSPC: return "no space left on the device (the disk is full)";
    case EDQUOT: return "the disk quota is exceeded";
    case EIO: return "an input/output error (a failing disk or a lost network file system)";
    case EROFS: return "the file system is read-only";
    case EACCES:
    case EPERM: return "permission denied";
    case 0: return "the write failed";
    default: return std::strerror(err);
  }
}
}  // namespace

void throwWriteError(const fs::path& file, int err) {
  throw FileError(file.string() + ": cannot write: " + cause(file, err));
}

void checkWritten(std::ofstream& out, const fs::path& file) {
  if (!out) throwWriteError(file, errno);
}

TextFile::TextFile(fs::path file) : file_(std::move(file)), out_(file_) { checkWritten(out_, file_); }

void TextFile::write(const std::string& text) {
  out_ << text;
  checkWritten(out_, file_);
}

void TextFile::close() {
  out_.close();
  checkWritten(out_, file_);
}

void writeFileAtomically(const fs::path& file, std::span<const char> bytes) {
  const fs::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throwWriteError(tmp, errno);
  int err = 0;
  for (std::size_t done = 0; done < bytes.size() && !err;) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) err = n < 0 ? errno : ENOSPC;
    else done += std::size_t(n);
  }
  if (!err && ::fsync(fd) != 0) err = errno;  // on the disk before it replaces the old one
  if (::close(fd) != 0 && !err) err = errno;
  std::error_code ec;
  if (!err) {
    fs::rename(tmp, file, ec);
    if (!ec) return;
    err = ec.value();
  }
  fs::remove(tmp, ec);
  throwWriteError(file, err);
}

}  // namespace demix
