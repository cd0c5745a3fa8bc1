// Writing output files so that a reader never sees a half-written file: the content goes to a
// temporary name in the same directory, is flushed, and is renamed over the target.
//
// The rule for output of every command: output that cannot be written (a missing parent, a file
// where a folder is needed, no permission, a full disk, any I/O error while writing) is an
// OutputError, exit code 1, with a message naming the path and the operating system's reason;
// bad input stays InputError, exit code 2.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace kinecal {

/// What WriteFileAtomic (and base::h5::WriteFileAtomic) append to the target's path for the
/// mkstemp pattern of its temporary file.
constexpr const char* kTemporarySuffix = ".tmp-XXXXXX";

/// Whether `file_name` (no folder) is such a temporary file: it ends in ".tmp-" and six
/// characters. A run killed while writing leaves one; nothing else is named so.
bool IsTemporaryName(const std::string& file_name);

/// Output that cannot be written. what() is "PATH: REASON" (e.g. "out/a.csv: cannot write: No
/// space left on device"); the CLI prints it and exits with 1.
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& path, const std::string& reason);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Writes `content` to `path` atomically. Throws OutputError (naming the path and the reason) on
/// failure; nothing is left under `path` nor under a temporary name then.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Writes several files (path, content) so that either all of them are written or none: all go
/// to temporaries first, which are renamed once every one was written. Throws OutputError naming
/// the first path that cannot be written; no temporary is left then.
void WriteFilesAtomic(const std::vector<std::pair<std::string, std::string>>& files);

/// Throws OutputError naming `path` (the reason: no space left on device, or file too large)
/// unless a file of `bytes` fits there: in the free space of its file system and in this
/// process's file size limit (RLIMIT_FSIZE). For writers that cannot fail cleanly half way.
void CheckRoomFor(const std::string& path, std::uintmax_t bytes);

/// Creates the output directory `dir` and its parents (nothing if it exists). Throws OutputError
/// naming `dir` if it cannot be created or is not a directory.
void CreateOutputDirectory(const std::string& dir);

/// Throws InputError ("PATH: is a directory, not a file") if `path` names a directory: read as a
/// file it would look empty.
void RefuseDirectory(const std::string& path);

/// Reads a whole file; throws InputError naming the path if it cannot be read (saying so when the
/// path is a directory).
std::string ReadFile(const std::string& path);

}  // namespace kinecal
