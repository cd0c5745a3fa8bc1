// Running the kinecal executable from a test: exit code and combined stdout + stderr.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace kinecal::testing {

struct CliResult {
  int exit_code = -1;
  std::string output;  ///< stdout and stderr
};

/// Runs `kinecal ARGS` (KINECAL_CLI is the built executable) through the shell.
inline CliResult RunKinecalCli(const std::string& args) {
  const std::string cmd = std::string(KINECAL_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  CliResult r;
  if (pipe == nullptr) return r;
  std::array<char, 4096> buf;
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace kinecal::testing
