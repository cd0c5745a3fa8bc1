// Running another program (gnuplot, ffmpeg) without a shell: the arguments are passed to the
// program as they are, so no text read from a file or the command line is ever parsed as a
// shell command.
#pragma once

#include <string>
#include <vector>

namespace kinecal {

/// The executable `name`: itself when it contains a '/', else the first match on PATH (an empty
/// PATH entry is the current directory). False when it is not found or not executable.
bool FindExecutable(const std::string& name, std::string* path);

/// Where a program runs and where its output goes.
struct ProgramOptions {
  std::string working_dir;  ///< empty: the caller's
  std::string output_path;  ///< stdout and stderr appended to this file; empty: inherited
};

/// Runs args[0] (a path, or a name searched on PATH) with args[1..] and waits for it. Returns
/// its exit status; -1 if it could not be started, or did not exit normally (a signal).
int RunProgram(const std::vector<std::string>& args, const ProgramOptions& options = {});

/// `word` as one word of a POSIX shell command line that a person may copy and paste (the
/// `regenerate` command a dataset records): unchanged when it holds only letters, digits and
/// `_ - . / , + = : @ %`, else single-quoted with each quote as '\''. kinecal itself never runs
/// such a line.
std::string ShellWord(const std::string& word);

}  // namespace kinecal
