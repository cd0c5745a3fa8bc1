#include "kinecal/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "kinecal/input_error.h"
#include "kinecal_testing.h"

namespace kinecal {
namespace {

namespace fs = std::filesystem;

TEST(AtomicFileTest, WritesReadsBackAndReplacesWithoutLeavingTemporaries) {
  const std::string dir = testing::FreshTempDir("atomic_file_replace");
  const std::string path = dir + "/out.txt";
  const std::string binary("a\0b\nc", 5);
  WriteFileAtomic(path, binary);
  EXPECT_EQ(ReadFile(path), binary);
  WriteFileAtomic(path, "second");
  EXPECT_EQ(ReadFile(path), "second");
  WriteFileAtomic(path, "");
  EXPECT_EQ(ReadFile(path), "");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "out.txt");
  }
  EXPECT_EQ(entries, 1);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST(AtomicFileTest, AFailedWriteIsAnOutputErrorNamingThePathAndReasonAndLeavesNothing) {
  const std::string dir = testing::FreshTempDir("atomic_file_fail");
  const std::string path = dir + "/no_such_dir/out.txt";
  try {
    WriteFileAtomic(path, "x");
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(std::string(e.what()), path + ": cannot write: No such file or directory");
  }
  EXPECT_TRUE(fs::is_empty(dir));
  // The target is a directory: the rename fails and the temporary file is removed.
  fs::create_directories(dir + "/target");
  EXPECT_THROW(WriteFileAtomic(dir + "/target", "x"), OutputError);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "target");
  }
  EXPECT_EQ(entries, 1);
}

TEST(AtomicFileTest, TemporaryNamesAreThoseOfTheMkstempPattern) {
  EXPECT_TRUE(IsTemporaryName("results.h5.tmp-a1B2c3"));
  EXPECT_TRUE(IsTemporaryName("x.tmp-XXXXXX"));
  for (const char* other : {"results.h5", "results.h5.tmp", "x.tmp-abc", "x.tmp-abcdefg", ".tmp-abcdef",
                            "episode_000001.h5", "tmp-abcdef"}) {
    EXPECT_FALSE(IsTemporaryName(other)) << other;
  }
}

TEST(AtomicFileTest, ASymlinkAtTheTargetIsReplacedNotFollowed) {
  const std::string dir = testing::FreshTempDir("atomic_file_symlink");
  const std::string victim = dir + "/victim", path = dir + "/out.txt";
  WriteFileAtomic(victim, "keep");
  fs::create_symlink(victim, path);
  WriteFileAtomic(path, "new");
  EXPECT_EQ(ReadFile(victim), "keep");
  EXPECT_FALSE(fs::is_symlink(path));
  EXPECT_EQ(ReadFile(path), "new");
}

// In a child process whose files may not grow beyond 16 bytes (as on a full disk), writes
// `files`; 0 if WriteFilesAtomic threw OutputError saying `expected`.
int WriteFilesWithSizeLimit(const std::vector<std::pair<std::string, std::string>>& files,
                            const std::string& expected) {
  return testing::InChildWithFileSizeLimit(16, [&] {
    try {
      WriteFilesAtomic(files);
    } catch (const OutputError& e) {
      return std::string(e.what()) == expected ? 0 : 2;
    }
    return 1;
  });
}

TEST(AtomicFileTest, SeveralFilesAreWrittenAllOrNone) {
  const std::string dir = testing::FreshTempDir("atomic_file_several");
  WriteFilesAtomic({{dir + "/a", "first"}, {dir + "/b", "second"}});
  EXPECT_EQ(ReadFile(dir + "/a"), "first");
  EXPECT_EQ(ReadFile(dir + "/b"), "second");
  // The second file does not fit: neither is replaced, no temporary is left.
  EXPECT_EQ(WriteFilesWithSizeLimit({{dir + "/a", "new"}, {dir + "/b", std::string(100, 'x')}},
                                    dir + "/b: cannot write: File too large"),
            0);
  EXPECT_EQ(ReadFile(dir + "/a"), "first");
  EXPECT_EQ(ReadFile(dir + "/b"), "second");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    (void)e;
  }
  EXPECT_EQ(entries, 2);
}

TEST(AtomicFileTest, AnOutputDirectoryIsCreatedOrTheReasonGiven) {
  const std::string dir = testing::FreshTempDir("atomic_file_dir");
  CreateOutputDirectory(dir + "/a/b");
  EXPECT_TRUE(fs::is_directory(dir + "/a/b"));
  CreateOutputDirectory(dir + "/a/b");  // exists: nothing to do
  WriteFileAtomic(dir + "/file", "x");
  try {
    CreateOutputDirectory(dir + "/file");
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), dir + "/file: cannot create directory: Not a directory");
  }
  EXPECT_THROW(CreateOutputDirectory(dir + "/file/sub"), OutputError);
}

// A directory read as a file looked empty ("empty file: no header row").
TEST(AtomicFileTest, ReadingADirectorySaysItIsOne) {
  const std::string dir = testing::FreshTempDir("atomic_file_read_dir");
  try {
    ReadFile(dir);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir + ": is a directory, not a file");
  }
}

TEST(AtomicFileTest, ReadingAMissingFileNamesIt) {
  const std::string path = testing::FreshTempDir("atomic_file_missing") + "/absent.csv";
  try {
    ReadFile(path);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kinecal
