// What a picture shows, for vision (markerless camera-to-robot pose estimation): the depth of
// every pixel, which part of the cell it shows (segmentation), and where the arms' joints and
// flanges are in it (keypoints). CellRenderer::RenderLabelled draws them; the conventions are
// those of CameraModel (OpenCV pinhole: camera frame x right, y down, z forward; pixel (u, v) =
// (column, row from the top), the top-left pixel's centre at (0, 0)).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kinecal/render/camera.h"
#include "kinecal/render/image.h"

namespace kinecal::render {

/// The camera z [m] of a value of MuJoCo 2.2's depth buffer (0 at the near plane, 1 at the far
/// plane: OpenGL's perspective projection, not reversed): z = n f / (f - b (f - n)).
double LinearDepth(double buffer, double znear_m, double zfar_m);

/// The resolution of a depth image at camera z: how far apart the depths of two adjacent values
/// of a 24-bit depth buffer (or of the float32 it is read into) are there.
double DepthStep(double z_m, double znear_m, double zfar_m);

/// Segment id of the pixels that show no part of a robot or the coupler (floor, sky).
inline constexpr std::uint16_t kBackgroundSegment = 0;

/// A picture with its labels, all width x height, row-major, rows top-down.
struct LabelledPicture {
  Image rgb;  ///< exactly the picture Render draws
  /// Camera z [m] of the surface each pixel shows (its distance along the optical axis, not
  /// along the ray); 0 where nothing was drawn (the sky).
  std::vector<float> depth_m;
  /// Index into CellRenderer::SegmentNames() of the part each pixel shows; kBackgroundSegment
  /// for the floor and the sky.
  std::vector<std::uint16_t> segment;
  int width = 0, height = 0;
  double znear_m = 0.0, zfar_m = 0.0;  ///< the clip planes the picture was drawn with
};

/// A point of the cell that a vision model learns to find: a joint origin (on its axis) or a
/// flange or base frame origin, at the current joint values.
struct Keypoint {
  std::string name;         ///< e.g. "robot1/elbow_joint", "robot2/flange", "robot1/base"
  Eigen::Vector3d p_W;      ///< in the world frame [m]
  /// Radius of a sphere about the point that holds every shape of its arm enclosing it (within
  /// whose bounding sphere it lies: the joint housings, the flange and coupler half): a surface
  /// of those is seen at most this far in front of the point, so the depth test calls it
  /// occluded only behind something else.
  double margin_m = 0.0;
  /// The segments of its link and of the parts of those enclosing shapes: what its pixel shows
  /// when it is visible.
  std::vector<std::uint16_t> segments;
};

/// COCO's visibility flags.
enum KeypointVisibility : std::uint8_t {
  kOutsidePicture = 0,  ///< behind the camera or its pixel is outside the picture
  kOccluded = 1,        ///< in the picture, behind another surface
  kVisible = 2,
};

/// Where a keypoint is in one picture.
struct KeypointView {
  double u = 0.0, v = 0.0;  ///< pixel coordinates (K p_C)
  double z = 0.0;           ///< camera z [m]
  KeypointVisibility visibility = kOutsidePicture;
};

/// The pixel (column, row) that shows the point at (u, v): the nearest pixel centre. False when
/// it is outside a width x height picture.
bool PixelAt(double u, double v, int width, int height, int* column, int* row);

/// Projects `k` with `camera` and tests its depth against `depth_m` (width x height, rows
/// top-down): visible when the surface at its pixel is no more than k.margin_m in front of it
/// (or nothing was drawn there) and, given a segmentation `segment` (the same size; nullptr:
/// none), that pixel shows one of k.segments; occluded otherwise; outside when the point is not
/// in front of the camera or its pixel is not in the picture. (The segment test catches what
/// the depth alone cannot: the other arm's flange right behind the coupler, within the margin.)
/// Throws std::invalid_argument if depth_m or segment is not width x height.
KeypointView ViewKeypoint(const CameraModel& camera, const Keypoint& k,
                          const std::vector<float>& depth_m, int width, int height,
                          const std::vector<std::uint16_t>* segment = nullptr);

}  // namespace kinecal::render
