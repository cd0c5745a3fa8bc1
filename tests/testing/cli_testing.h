// Helpers for end-to-end tests of the kinecal executable.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "kinecal_testing.h"

namespace kinecal::testing {

struct RunResult {
  int exit_code;
  std::string output;  // stdout and stderr
};

/// Runs `kinecal ARGS` (the built executable) and captures its exit code and output.
inline RunResult RunCli(const std::string& args) {
  const std::string cmd = std::string(KINECAL_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// Runs `kinecal ARGS` as RunCli under LimitFileSize(max_file_bytes): as on a full disk.
inline RunResult RunCliWithFileSizeLimit(const std::string& args, std::size_t max_file_bytes) {
  const std::string cmd = std::string(KINECAL_CLI) + " " + args + " 2>&1";
  int fds[2];
  if (::pipe(fds) != 0) return {-1, "pipe failed"};
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(fds[0]);
    ::dup2(fds[1], STDOUT_FILENO);
    ::close(fds[1]);
    LimitFileSize(max_file_bytes);
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[1]);
  std::string out;
  std::array<char, 4096> buf;
  ssize_t n;
  while ((n = ::read(fds[0], buf.data(), buf.size())) > 0) out.append(buf.data(), n);
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

/// A path in the tests' temporary directory, private to the running test: its name starts with
/// the test's (`Suite.Test.name`), since ctest runs the tests of one file in parallel processes
/// that share the directory (two tests writing "ros.txt" at once failed each other).
inline std::string Tmp(const std::string& name) {
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string prefix =
      test ? std::string(test->test_suite_name()) + "." + test->name() + "." : std::string();
  for (char& c : prefix) {
    if (c == '/') c = '_';  // parameterised tests: "Suite/Instance.Test/0"
  }
  return ::testing::TempDir() + "/" + prefix + name;
}

inline bool Exists(const std::string& path) { return std::ifstream(path).good(); }

}  // namespace kinecal::testing
