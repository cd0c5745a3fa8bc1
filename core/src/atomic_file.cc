#include "kinecal/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "kinecal/input_error.h"

namespace kinecal {
namespace {

constexpr mode_t kOutputMode = 0644;  // rw-r--r--, as an ordinary output file

// Writes all of `content` to `fd`; false (errno set) on failure.
bool WriteAll(int fd, const std::string& content) {
  const char* p = content.data();
  std::size_t left = content.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::string& content) {
  // A unique temporary name beside the target (same file system, so rename is atomic), so that
  // two writers of one path never write into each other's temporary file.
  std::string pattern = path + kTemporarySuffix;
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw InputError(path, 0, "", std::string("cannot write: ") + std::strerror(errno));
  const std::string tmp(name.data());
  std::string error;  // the first failure's reason
  if (!WriteAll(fd, content) || ::fchmod(fd, kOutputMode) != 0) error = std::strerror(errno);
  if (::close(fd) != 0 && error.empty()) error = std::strerror(errno);
  if (!error.empty()) {
    std::remove(tmp.c_str());
    throw InputError(path, 0, "", "write failed: " + error);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string err = std::strerror(errno);
    std::remove(tmp.c_str());
    throw InputError(path, 0, "", "cannot rename temporary file: " + err);
  }
}

bool IsTemporaryName(const std::string& file_name) {
  const std::string prefix(kTemporarySuffix, std::strlen(kTemporarySuffix) - 6);  // ".tmp-"
  const std::size_t n = file_name.size();
  return n > prefix.size() + 6 && file_name.compare(n - 6 - prefix.size(), prefix.size(), prefix) == 0;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace kinecal
