// A full disk on demand, for the fault-injection tests (LD_PRELOAD):
// writes to files whose path contains DEMIX_FULL_DISK_MATCH (default: any
// file) succeed until DEMIX_FULL_DISK_AFTER bytes have been written to such
// files in all, then fail with ENOSPC, as a disk that has just filled up.
// DEMIX_FULL_DISK_ERRNO=EIO fails them with EIO instead; DEMIX_FULL_DISK_STALL=1
// stalls them instead, for ever (a process to kill in the middle of a write).
#include <dlfcn.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <sys/stat.h>
#include <sys/types.h>
#include <sys/uio.h>
#include <unistd.h>

namespace {

long long allowed = -1;  // bytes still accepted; -1: not set up
const char* match = nullptr;
int failure = ENOSPC;
int stall = 0;

void setUp() {
  if (allowed != -1) return;
  const char* after = getenv("DEMIX_FULL_DISK_AFTER");
  allowed = after ? atoll(after) : -2;  // -2: no limit
  match = getenv("DEMIX_FULL_DISK_MATCH");
  const char* e = getenv("DEMIX_FULL_DISK_ERRNO");
  if (e && strcmp(e, "EIO") == 0) failure = EIO;
  const char* st = getenv("DEMIX_FULL_DISK_STALL");
  stall = st && strcmp(st, "1") == 0;
}

// Whether fd is a regular file whose path matches.
int watched(int fd) {
  struct stat st;
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return 0;
  if (!match || !*match) return 1;
  char link[64], path[4096];
  snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return 0;
  path[n] = '\0';
  return strstr(path, match) != nullptr;
}

// How many of `count` bytes may go to fd now (-1: fail the call).
ssize_t grant(int fd, size_t count) {
  setUp();
  if (allowed == -2 || count == 0 || !watched(fd)) return ssize_t(count);
  if (allowed <= 0) {
    while (stall) pause();
    errno = failure;
    return -1;
  }
  const size_t n = size_t(allowed) < count ? size_t(allowed) : count;
  allowed -= static_cast<long long>(n);
  return ssize_t(n);
}

template <class F>
F next(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

ssize_t realWrite(int fd, const void* buf, size_t count) {
  static const auto real = next<ssize_t (*)(int, const void*, size_t)>("write");
  return real(fd, buf, count);
}

}  // namespace

extern "C" {

ssize_t write(int fd, const void* buf, size_t count) {
  const ssize_t n = grant(fd, count);
  return n < 0 ? -1 : realWrite(fd, buf, size_t(n));
}

ssize_t pwrite(int fd, const void* buf, size_t count, off_t offset) {
  static const auto real = next<ssize_t (*)(int, const void*, size_t, off_t)>("pwrite");
  const ssize_t n = grant(fd, count);
  return n < 0 ? -1 : real(fd, buf, size_t(n), offset);
}

ssize_t pwrite64(int fd, const void* buf, size_t count, off_t offset) { return pwrite(fd, buf, count, offset); }

ssize_t writev(int fd, const struct iovec* iov, int n) {
  static const auto real = next<ssize_t (*)(int, const struct iovec*, int)>("writev");
  size_t total = 0;
  for (int k = 0; k < n; ++k) total += iov[k].iov_len;
  const ssize_t granted = grant(fd, total);
  if (granted < 0) return -1;
  if (size_t(granted) == total) return real(fd, iov, n);
  // Part of it: the first iovecs that fit, then a short write.
  size_t done = 0;
  for (int k = 0; k < n && done < size_t(granted); ++k) {
    const size_t len = iov[k].iov_len < size_t(granted) - done ? iov[k].iov_len : size_t(granted) - done;
    const ssize_t w = realWrite(fd, iov[k].iov_base, len);
    if (w < 0) return done ? ssize_t(done) : -1;
    done += size_t(w);
  }
  return ssize_t(done);
}

}  // extern "C"
