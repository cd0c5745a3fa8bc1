#include "kinecal/log_tail.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string_view>
#include <vector>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"

namespace kinecal {
namespace {

constexpr std::size_t kReadBytes = std::size_t{1} << 20;
constexpr const char* kNotAppendOnly = "truncated or rotated: follow needs an append-only log";

}  // namespace

RtdeLogTail::RtdeLogTail(const std::string& path) : path_(path), parser_(path) {
  RefuseDirectory(path);
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path, 0, "", std::string("cannot open: ") + std::strerror(errno));
}

RtdeLogTail::~RtdeLogTail() {
  if (fd_ >= 0) ::close(fd_);
}

void RtdeLogTail::ReadNew(JointLog* rows) {
  struct stat opened {}, named {};
  if (::fstat(fd_, &opened) != 0) {
    throw InputError(path_, 0, "", std::string("cannot stat: ") + std::strerror(errno));
  }
  // The recorder starting a new file under the same name, or cutting this one, would lose or
  // repeat rows: refused rather than followed.
  const bool renamed = ::stat(path_.c_str(), &named) != 0 || named.st_ino != opened.st_ino ||
                       named.st_dev != opened.st_dev;
  if (renamed || static_cast<std::uint64_t>(opened.st_size) < offset_) {
    throw InputError(path_, 0, "", kNotAppendOnly);
  }
  std::vector<char>& buffer = buffer_;
  buffer.resize(kReadBytes);
  while (true) {
    const ssize_t n = ::pread(fd_, buffer.data(), buffer.size(), static_cast<off_t>(offset_));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw InputError(path_, 0, "", std::string("read failed: ") + std::strerror(errno));
    }
    if (n == 0) return;
    offset_ += static_cast<std::uint64_t>(n);
    std::string_view text(buffer.data(), static_cast<std::size_t>(n));
    for (std::size_t end = text.find('\n'); end != std::string_view::npos; end = text.find('\n')) {
      if (partial_.empty()) {
        parser_.Line(text.substr(0, end), rows);
      } else {
        partial_.append(text.data(), end);
        parser_.Line(partial_, rows);
        partial_.clear();
      }
      text.remove_prefix(end + 1);
      ++lines_;
    }
    partial_.append(text.data(), text.size());
  }
}

JointLog RtdeLogTail::Poll() {
  JointLog rows;
  ReadNew(&rows);
  rows_ += rows.size();
  return rows;
}

JointLog RtdeLogTail::Finish(UnterminatedLine last_line) {
  JointLog rows;
  ReadNew(&rows);
  if (!partial_.empty()) {
    if (last_line == UnterminatedLine::kParse) {
      parser_.Line(partial_, &rows);
    } else {
      left_out_bytes_ = partial_.size();
    }
  }
  partial_.clear();
  parser_.Finish();
  rows_ += rows.size();
  return rows;
}

}  // namespace kinecal
