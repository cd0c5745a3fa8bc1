#include "kinecal/output_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"

namespace kinecal {
namespace {

constexpr int kMaxAttempts = 10;  // the file replaced between open and flock: try again

std::string Holder(int fd) {
  char text[256] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  std::string s(text, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!s.empty() && (s.back() == '\n' || s.back() == '\0')) s.pop_back();
  return s.empty() ? "another process" : s;
}

}  // namespace

OutputLock::OutputLock(const std::string& lock_path) : path_(lock_path) {
  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw OutputError(path_, std::string("cannot create the lock file: ") + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const std::string holder = Holder(fd);
      ::close(fd);
      throw InputError(path_, 0, "",
                       "held by " + holder + ": another kinecal writes into the same --out; wait "
                       "for it to finish or use another --out");
    }
    // A holder that released and removed the file after our open: lock the new file instead.
    struct stat opened {}, named {};
    if (::fstat(fd, &opened) != 0 || ::stat(path_.c_str(), &named) != 0 ||
        opened.st_ino != named.st_ino || opened.st_dev != named.st_dev) {
      ::close(fd);
      continue;
    }
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    const std::string me = "pid " + std::to_string(::getpid()) + " on host " + host + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
      const std::string reason = std::strerror(errno);
      ::close(fd);
      throw OutputError(path_, "cannot write the lock file: " + reason);
    }
    fd_ = fd;
    return;
  }
  throw OutputError(path_, "cannot lock: the lock file keeps being replaced");
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still held: a waiting process sees the file replaced
  ::close(fd_);
}

}  // namespace kinecal
