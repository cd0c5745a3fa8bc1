// Shared test helpers: pose matchers and seeded synthetic data.
#pragma once

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>

#include "kinecal/se3.h"

namespace kinecal::testing {

/// Paths to shipped data and to ../shared.
inline std::string SourcePath(const std::string& rel) { return std::string(KINECAL_SOURCE_DIR) + "/" + rel; }
inline std::string SharedPath(const std::string& rel) { return std::string(KINECAL_SHARED_DIR) + "/" + rel; }

/// Skips the calling test, saying why, when the real datasets are not at
/// KINECAL_SHARED_DIR/datasets (a clone outside the workspace: configure with
/// -DKINECAL_SHARED_DIR=/path/to/shared). Where they are, the test runs with all its assertions.
#define KINECAL_REQUIRE_SHARED_DATASETS()                                                       \
  if (!std::filesystem::is_directory(::kinecal::testing::SharedPath("datasets")))               \
  GTEST_SKIP() << "real datasets not found at " << ::kinecal::testing::SharedPath("datasets") \
               << " (configure with -DKINECAL_SHARED_DIR=/path/to/shared)"

/// The text of the shipped scenario scenarios/<file> with its "../models" paths made absolute, to
/// be changed by a test and written elsewhere.
inline std::string ScenarioTextWithAbsoluteModels(const std::string& file) {
  std::ifstream in(SourcePath("scenarios/" + file));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string models = SourcePath("models");
  for (std::size_t at = text.find("../models"); at != std::string::npos; at = text.find("../models", at)) {
    text.replace(at, 9, models);
  }
  return text;
}

/// The shipped UR-10 URDF with ROS's `base_link` above `base` as UR's descriptions put it:
/// base_link the root, base its child rotated by Rz(pi) (x and y flipped), the arm below base.
inline std::string Ur10UrdfWithBaseLink() {
  std::ifstream in(SourcePath("models/ur10/ur10.urdf"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t end = text.rfind("</robot>");
  text.insert(end,
              "  <link name=\"base_link\"/>\n"
              "  <joint name=\"base_link-base_fixed_joint\" type=\"fixed\">\n"
              "    <parent link=\"base_link\"/><child link=\"base\"/>\n"
              "    <origin xyz=\"0 0 0\" rpy=\"0 0 3.141592653589793\"/>\n"
              "  </joint>\n");
  return text;
}

/// The 1-based line of the first occurrence of `needle` in `text`; 0 if there is none.
inline int LineOf(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  if (at == std::string::npos) return 0;
  return static_cast<int>(std::count(text.begin(), text.begin() + at, '\n')) + 1;
}

/// An empty directory ::testing::TempDir()/name (removed first if it exists).
inline std::string FreshTempDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Limits every file the calling process (and what it execs) writes to `max_file_bytes`
/// (RLIMIT_FSIZE, SIGXFSZ ignored): a write past the limit fails with EFBIG ("File too large") as
/// a write to a full disk fails with ENOSPC, without a small file system to mount. For a child
/// process only.
inline void LimitFileSize(std::size_t max_file_bytes) {
  const rlimit limit{static_cast<rlim_t>(max_file_bytes), static_cast<rlim_t>(max_file_bytes)};
  ::setrlimit(RLIMIT_FSIZE, &limit);
  std::signal(SIGXFSZ, SIG_IGN);  // kept across exec
}

/// Runs `body` in a child process under LimitFileSize(max_file_bytes); returns the value it
/// returns (its exit status), or -1 if it did not exit normally.
inline int InChildWithFileSizeLimit(std::size_t max_file_bytes, const std::function<int()>& body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    LimitFileSize(max_file_bytes);
    int code = 100;
    try {
      code = body();
    } catch (...) {
      code = 101;
    }
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// gtest predicate: poses agree within rot_tol [rad] and trans_tol [m].
inline ::testing::AssertionResult PoseNear(const Pose& a, const Pose& b, double rot_tol,
                                           double trans_tol) {
  const PoseError e = PoseDistance(a, b);
  if (e.rotation_rad <= rot_tol && e.translation_m <= trans_tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "poses differ by " << e.rotation_rad << " rad (tol "
                                       << rot_tol << ") and " << e.translation_m << " m (tol "
                                       << trans_tol << ")\n a =\n"
                                       << a.matrix() << "\n b =\n"
                                       << b.matrix();
}

/// A random rotation, uniform on SO(3), from a seeded engine.
inline Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

inline Pose RandomPose(std::mt19937_64& rng, double max_translation) {
  std::uniform_real_distribution<double> u(-max_translation, max_translation);
  return Pose(RandomRotation(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)));
}

/// T_parent_child read back from the first `ros2 run tf2_ros static_transform_publisher --x X
/// ... --qw W ...` line in `text` (ros_output.h): its --x --y --z --qx --qy --qz --qw values.
inline Pose PoseFromStaticTransformCommand(const std::string& text) {
  const std::size_t at = text.find("ros2 run tf2_ros static_transform_publisher");
  EXPECT_NE(at, std::string::npos) << text;
  if (at == std::string::npos) return Pose::Identity();
  std::istringstream words(text.substr(at, text.find('\n', at) - at));
  std::map<std::string, double> v;
  std::string word, value;
  while (words >> word) {
    if (word.rfind("--", 0) == 0 && word.find("frame-id") == std::string::npos && words >> value) {
      v[word] = std::stod(value);
    }
  }
  const Eigen::Quaterniond q(v["--qw"], v["--qx"], v["--qy"], v["--qz"]);
  EXPECT_NEAR(q.norm(), 1.0, 1e-9) << text;
  EXPECT_GE(q.w(), 0.0) << text;
  return Pose::FromQuaternion(q, Eigen::Vector3d(v["--x"], v["--y"], v["--z"]));
}

}  // namespace kinecal::testing
