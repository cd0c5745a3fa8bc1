#include "kinecal/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <string>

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

TEST(AtomicFileTest, AFailedWriteNamesThePathAndLeavesNothing) {
  const std::string dir = testing::FreshTempDir("atomic_file_fail");
  const std::string path = dir + "/no_such_dir/out.txt";
  try {
    WriteFileAtomic(path, "x");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir));
  // The target is a directory: the rename fails and the temporary file is removed.
  fs::create_directories(dir + "/target");
  EXPECT_THROW(WriteFileAtomic(dir + "/target", "x"), InputError);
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
