#include "kinecal/atomic_file.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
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

OutputError::OutputError(const std::string& path, const std::string& reason)
    : std::runtime_error(path + ": " + reason), path_(path) {}

namespace {

// Writes `content` to a new temporary file beside `path` and returns its name; throws
// OutputError (and leaves nothing) on failure.
std::string WriteTemporary(const std::string& path, const std::string& content) {
  // A unique temporary name beside the target (same file system, so rename is atomic), so that
  // two writers of one path never write into each other's temporary file.
  std::string pattern = path + kTemporarySuffix;
  std::vector<char> name(pattern.begin(), pattern.end());
  name.push_back('\0');
  const int fd = ::mkstemp(name.data());
  if (fd < 0) throw OutputError(path, std::string("cannot write: ") + std::strerror(errno));
  const std::string tmp(name.data());
  std::string error;  // the first failure's reason
  if (!WriteAll(fd, content) || ::fchmod(fd, kOutputMode) != 0) error = std::strerror(errno);
  if (::close(fd) != 0 && error.empty()) error = std::strerror(errno);
  if (!error.empty()) {
    std::remove(tmp.c_str());
    throw OutputError(path, "cannot write: " + error);
  }
  return tmp;
}

}  // namespace

void WriteFilesAtomic(const std::vector<std::pair<std::string, std::string>>& files) {
  std::vector<std::string> temporaries;
  try {
    for (const auto& [path, content] : files) temporaries.push_back(WriteTemporary(path, content));
  } catch (const OutputError&) {
    for (const std::string& tmp : temporaries) std::remove(tmp.c_str());
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string& path = files[i].first;
    if (std::rename(temporaries[i].c_str(), path.c_str()) != 0) {
      const std::string err = std::strerror(errno);
      for (std::size_t j = i; j < files.size(); ++j) std::remove(temporaries[j].c_str());
      throw OutputError(path, "cannot rename the temporary file " + temporaries[i] + " to it: " + err);
    }
  }
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  WriteFilesAtomic({{path, content}});
}

void CheckRoomFor(const std::string& path, std::uintmax_t bytes) {
  rlimit limit{};
  if (::getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY &&
      bytes > limit.rlim_cur) {
    throw OutputError(path, "cannot write: " + std::string(std::strerror(EFBIG)) + " (needs about " +
                                std::to_string(bytes) + " bytes, the limit is " +
                                std::to_string(limit.rlim_cur) + ")");
  }
  std::string dir = std::filesystem::path(path).parent_path().string();
  if (dir.empty()) dir = ".";
  struct statvfs fs {};
  if (::statvfs(dir.c_str(), &fs) != 0) return;  // the write itself will say why
  const std::uintmax_t free_bytes = static_cast<std::uintmax_t>(fs.f_bavail) * fs.f_frsize;
  if (bytes > free_bytes) {
    throw OutputError(path, "cannot write: " + std::string(std::strerror(ENOSPC)) + " (needs about " +
                                std::to_string(bytes) + " bytes, " + std::to_string(free_bytes) +
                                " free)");
  }
}

void CreateOutputDirectory(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(dir, "cannot create directory: " + ec.message());
  if (!std::filesystem::is_directory(dir, ec)) {
    throw OutputError(dir, "cannot create directory: " + std::string(std::strerror(ENOTDIR)));
  }
}

bool IsTemporaryName(const std::string& file_name) {
  const std::string prefix(kTemporarySuffix, std::strlen(kTemporarySuffix) - 6);  // ".tmp-"
  const std::size_t n = file_name.size();
  return n > prefix.size() + 6 && file_name.compare(n - 6 - prefix.size(), prefix.size(), prefix) == 0;
}

void RefuseDirectory(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, 0, "", "is a directory, not a file");
  }
}

std::string ReadFile(const std::string& path) {
  RefuseDirectory(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "", std::string("cannot open: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace kinecal
