// All parameters of the calibration pipeline, read from one YAML file (documented, with defaults,
// in docs/pipeline.md). Every key is optional; an unknown key or a bad value is an InputError
// naming the file, the line and the key.
#pragma once

#include <string>

#include "kinecal/kinematic_calibration.h"
#include "kinecal/log_merge.h"
#include "kinecal/pose_clustering.h"
#include "kinecal/solver.h"
#include "kinecal/stationary_filter.h"

namespace kinecal {

struct PipelineConfig {
  MergeOptions merge;            ///< YAML section `merge`
  StationaryOptions stationary;  ///< YAML section `stationary` (max_gap_s comes from merge)
  ClusterOptions clustering;     ///< YAML section `clustering`
  /// YAML section `solve`: min_poses (-> min_samples), min_axis_spread, min_rotation_deg.
  SolveOptions solve;
  /// Optional UR calibration.conf per robot (YAML `robot1.calibration`, `robot2.calibration`),
  /// resolved relative to the config file's directory; empty = the nominal URDF.
  std::string robot1_calibration;
  std::string robot2_calibration;
  /// YAML section `model`: `type` (rigid | kinematic), and for the kinematic model
  /// prior_sigma_length_mm, prior_sigma_angle_mrad, joint_noise_rad, floor_sigma_mm,
  /// floor_sigma_mrad, loss (none | huber | cauchy), loss_scale, estimate_robot1,
  /// estimate_robot2, max_iterations, coupler_prior {pose, sigma_mm, sigma_mrad}
  /// (docs/kinematic-calibration.md).
  CalibrationModel model = CalibrationModel::kRigid;
  KinematicCalibrationOptions kinematic;

  /// The defaults (those of the member structs, with solve.min_samples = kDefaultMinPoses).
  PipelineConfig();
};

/// Default of `solve.min_poses`: fewer averaged poses than this end the pipeline with status
/// kDegenerate.
constexpr int kDefaultMinPoses = 6;

/// Reads a pipeline config file. Throws InputError(file, line, key, what) for a file that cannot
/// be read, invalid YAML, an unknown key, a value of the wrong type or out of range.
PipelineConfig LoadPipelineConfig(const std::string& yaml_path);

/// Parses a config held in memory; `source_name` names it in errors and relative calibration
/// paths are resolved against `base_dir` (empty: as given).
PipelineConfig ParsePipelineConfig(const std::string& yaml_text, const std::string& source_name,
                                   const std::string& base_dir = "");

/// (The `pipeline:` section of a scenario is read by the scenario's reader, through the
/// internal kinecal/yaml/pipeline_config.h.)

}  // namespace kinecal
