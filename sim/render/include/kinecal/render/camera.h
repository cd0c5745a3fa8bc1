// Cameras of the cell, named in the scenario's `cameras:` section:
//
//   cameras:
//     front:   {lookat_m: [0.7, 0, 0.45], distance_m: 3.4, azimuth_deg: 90, elevation_deg: -12}
//     coupler: {lookat_body: r1_coupler, distance_m: 0.5, azimuth_deg: 60, elevation_deg: -20}
//
// Each is an orbit camera in the world frame W (MuJoCo's free camera): it looks at `lookat_m`
// (or at the origin of the named body of the generated scene, wherever that body is) from
// `distance_m` away; azimuth is about +z from +x, elevation from the xy plane (negative looks
// down), so azimuth 90 looks along +y. `fovy_deg` is the vertical field of view (default 45).
// A camera named "default" always exists unless the scenario defines its own: it looks at the
// centre of the cell (midway between the bases, half the home height) from across the line
// between the bases, far enough to see both arms.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "kinecal/se3.h"
#include "kinecal/sim/scenario.h"

namespace kinecal::render {

/// One orbit camera (read with the scenario: sim::Scenario::cameras).
using CameraSpec = sim::CameraSpec;

/// What a picture needs for vision: the pinhole model of an orbit camera in OpenCV's convention.
/// Camera frame C: x right, y down, z forward (the viewing direction); pixel (u, v) = (column,
/// row from the top), the centre of the top-left pixel at (0, 0). A point p_C projects to
/// (u, v, 1)^T ~ K p_C. No lens distortion.
struct CameraModel {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  ///< intrinsics [pixels]
  Pose T_W_C;                                        ///< the camera in the world frame W
};

/// The model of `camera` looking at `lookat_W` (the camera's own lookat_W, or where its
/// lookat_body is) for width x height pictures: MuJoCo's free camera at the orbit's position
/// (lookat − distance·forward, forward = (cos el cos az, cos el sin az, sin el), up in the
/// vertical plane) with square pixels, f = (height / 2) / tan(fovy / 2), principal point at the
/// image centre.
CameraModel OrbitCameraModel(const CameraSpec& camera, const Eigen::Vector3d& lookat_W, int width,
                             int height);

/// The camera looking at the centre of the cell (see the file comment), named "default".
CameraSpec DefaultCamera(const sim::Scenario& scenario);

/// The default camera followed by the scenario's cameras in file order (a scenario camera named
/// "default" replaces the built-in one).
std::vector<CameraSpec> ScenarioCameras(const sim::Scenario& scenario);

/// The camera called `name`. Throws RenderError(kUnknownCamera) listing the available names.
const CameraSpec& FindCamera(const std::vector<CameraSpec>& cameras, const std::string& name);

}  // namespace kinecal::render
