// One writer per output: a command that writes into a folder (a Monte Carlo study) or a file
// made of parts (a dataset) first takes an exclusive lock on a lock file there, so that two
// processes on one --out do not both run every trial and duplicate rows.
#pragma once

#include <string>

namespace kinecal {

/// An exclusive advisory lock (flock) on the file `lock_path`, held for the object's life. The
/// file is created if missing and holds "pid P on host H" of the holder; it is removed when the
/// lock is released. Throws InputError(lock_path, ...) naming the holder if another process (or
/// another OutputLock) holds it, and OutputError if the file cannot be created.
class OutputLock {
 public:
  explicit OutputLock(const std::string& lock_path);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace kinecal
