// Writing output files so that a reader never sees a half-written file: the content goes to a
// temporary name in the same directory, is flushed, and is renamed over the target.
#pragma once

#include <string>

namespace kinecal {

/// Writes `content` to `path` atomically. Throws InputError (naming the path) on failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Reads a whole file; throws InputError naming the path if it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace kinecal
