// Writing output files so that a reader never sees a half-written file: the content goes to a
// temporary name in the same directory, is flushed, and is renamed over the target.
#pragma once

#include <string>

namespace kinecal {

/// What WriteFileAtomic (and study::h5::WriteFileAtomic) append to the target's path for the
/// mkstemp pattern of its temporary file.
constexpr const char* kTemporarySuffix = ".tmp-XXXXXX";

/// Whether `file_name` (no folder) is such a temporary file: it ends in ".tmp-" and six
/// characters. A run killed while writing leaves one; nothing else is named so.
bool IsTemporaryName(const std::string& file_name);

/// Writes `content` to `path` atomically. Throws InputError (naming the path) on failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

/// Reads a whole file; throws InputError naming the path if it cannot be read.
std::string ReadFile(const std::string& path);

}  // namespace kinecal
