// Tests of the HDF5 helpers shared by results.h5 and the training datasets.
#include "h5.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "kinecal/atomic_file.h"

namespace kinecal::base::h5 {
namespace {

std::string TempPath(const std::string& name) {
  return ::testing::TempDir() + "h5_test_" + std::to_string(::getpid()) + "_" + name;
}

// The number of temporary files (kinecal::IsTemporaryName) beside `path`.
int Temporaries(const std::string& path) {
  const std::filesystem::path p(path);
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(p.parent_path())) {
    const std::string name = e.path().filename().string();
    if (name.rfind(p.filename().string(), 0) == 0 && IsTemporaryName(name)) ++n;
  }
  return n;
}

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void WriteSample(const std::string& path) {
  Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, "create");
  Handle g(CreateGroup(file.get(), "g"), H5Gclose, "group");
  WriteAttribute(g.get(), "text", "gr\xc3\xbc\xc3\x9f dich");
}

TEST(H5, StringAttributesRoundTrip) {
  const std::string path = TempPath("attr.h5");
  WriteSample(path);
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open");
  Handle g(H5Gopen2(file.get(), "g", H5P_DEFAULT), H5Gclose, "open g");
  std::string value;
  ASSERT_TRUE(ReadAttribute(g.get(), "text", &value));
  EXPECT_EQ(value, "gr\xc3\xbc\xc3\x9f dich");
  EXPECT_FALSE(ReadAttribute(g.get(), "missing", &value));
  std::remove(path.c_str());
}

TEST(H5, UntimedObjectsGiveTheSameBytes) {
  const std::string a = TempPath("a.h5"), b = TempPath("b.h5");
  WriteSample(a);
  sleep(1);  // object time stamps have a resolution of one second
  WriteSample(b);
  EXPECT_EQ(Bytes(a), Bytes(b));
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(H5, WriteFileAtomicLeavesNoFileWhenTheWriterFails) {
  const std::string path = TempPath("atomic.h5");
  EXPECT_THROW(WriteFileAtomic(path,
                               [](hid_t file) {
                                 WriteAttribute(file, "a", "1");
                                 Check(-1, "the writer");
                               }),
               std::runtime_error);
  EXPECT_FALSE(std::ifstream(path).good());
  EXPECT_EQ(Temporaries(path), 0);
  WriteFileAtomic(path, [](hid_t file) { WriteAttribute(file, "a", "1"); });
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open");
  std::string value;
  EXPECT_TRUE(ReadAttribute(f.get(), "a", &value));
  EXPECT_EQ(value, "1");
  EXPECT_EQ(Temporaries(path), 0);
  std::remove(path.c_str());
}

// A symlink planted where a temporary file or the result goes: the file it points to is never
// written, and the result is a new regular file.
TEST(H5, WriteFileAtomicNeverWritesThroughASymlink) {
  const std::string path = TempPath("symlink.h5"), victim = TempPath("victim");
  { std::ofstream(victim) << "keep"; }
  for (const std::string& link : {path + ".tmp", path + ".tmp-000000", path}) {
    std::remove(link.c_str());
    ASSERT_EQ(::symlink(victim.c_str(), link.c_str()), 0) << link;
  }
  WriteFileAtomic(path, [](hid_t file) { WriteAttribute(file, "a", "1"); });
  EXPECT_EQ(Bytes(victim), "keep");
  struct stat st {};
  ASSERT_EQ(::lstat(path.c_str(), &st), 0);
  EXPECT_TRUE(S_ISREG(st.st_mode));
  EXPECT_EQ(Bytes(path).substr(1, 3), "HDF");
  for (const std::string& f : {path, path + ".tmp", path + ".tmp-000000", victim}) {
    std::remove(f.c_str());
  }
}

TEST(H5, NegativeIdsAndStatusesThrowNamingTheStep) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  try {
    Handle h(H5Fopen("/nonexistent/x.h5", H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "opening x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    // With the operating system's reason from HDF5's error stack.
    EXPECT_STREQ(e.what(), "HDF5: opening x failed: No such file or directory");
  }
  EXPECT_THROW(Check(-1, "writing"), std::runtime_error);
  EXPECT_NO_THROW(Check(0, "writing"));
}

}  // namespace
}  // namespace kinecal::base::h5
