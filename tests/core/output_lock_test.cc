#include "kinecal/output_lock.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>

#include "kinecal/atomic_file.h"
#include "kinecal/input_error.h"
#include "kinecal_testing.h"

namespace kinecal {
namespace {

TEST(OutputLock, ASecondHolderIsRefusedNamingTheFirstAndTheLockIsReleased) {
  const std::string path = testing::FreshTempDir("output_lock") + "/lock";
  {
    const OutputLock first(path);
    EXPECT_EQ(ReadFile(path).rfind("pid " + std::to_string(::getpid()) + " on host ", 0), 0u);
    try {
      const OutputLock second(path);
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_NE(std::string(e.what()).find("held by pid " + std::to_string(::getpid())),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_FALSE(std::filesystem::exists(path));  // released: removed
  EXPECT_NO_THROW(OutputLock again(path));
  EXPECT_THROW(OutputLock(testing::FreshTempDir("output_lock_missing") + "/no/lock"), OutputError);
}

}  // namespace
}  // namespace kinecal
