// `mpirun -np 2 kinecal montecarlo ...` (built with -DKINECAL_WITH_MPI=ON): two ranks write one
// study, the same as a single process.
#include <gtest/gtest.h>

#include "../study/study_testing.h"
#include "cli_testing.h"
#include "kinecal/atomic_file.h"
#include "kinecal/study/trial_table.h"

namespace kinecal::testing {
namespace {

std::string WithoutWallTime(const std::string& dir) {
  std::string out;
  for (const study::TrialRow& r :
       study::ReadTrialsCsv(dir + "/results.csv", study::CsvHeader({"pipeline.solve.min_poses"}), 1)) {
    out += study::CsvLineWithoutWallTime(r);
  }
  return out;
}

TEST(CliMontecarloMpi, TwoRanksWriteTheSingleProcessStudy) {
  const std::string dir = FreshDir("cli_mpi");
  const std::string scenario = ShortPaperScenario(dir);
  const std::string args = " montecarlo " + scenario +
                           " --trials 2 --jobs 1 --no-plots --quiet --sweep pipeline.solve.min_poses=6,50";
  RunResult r = RunCli(args + " --out " + dir + "/single");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Run as root in containers: Open MPI refuses without these.
  const std::string mpirun = std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") +
                             KINECAL_MPIEXEC + " --oversubscribe -np 2 " + KINECAL_CLI;
  const std::string cmd = mpirun + args + " --out " + dir + "/mpi 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) out.append(buf, n);
  const int status = pclose(pipe);
  ASSERT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 0) << out;
  EXPECT_NE(out.find("merged 2 ranks"), std::string::npos) << out;
  EXPECT_EQ(WithoutWallTime(dir + "/mpi"), WithoutWallTime(dir + "/single"));
  EXPECT_EQ(ReadFile(dir + "/mpi/summary.json"), ReadFile(dir + "/single/summary.json"));
}

}  // namespace
}  // namespace kinecal::testing
