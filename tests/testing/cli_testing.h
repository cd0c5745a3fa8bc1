// Helpers for end-to-end tests of the kinecal executable.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <string>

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

/// A path in the test's temporary directory.
inline std::string Tmp(const std::string& name) { return ::testing::TempDir() + "/" + name; }

inline bool Exists(const std::string& path) { return std::ifstream(path).good(); }

}  // namespace kinecal::testing
