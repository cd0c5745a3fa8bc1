#include "kinecal/render/labels.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace kinecal::render {
namespace {

// One value of a 24-bit depth buffer (float32 carries the same 24-bit mantissa near 1).
constexpr double kDepthBufferResolution = 1.0 / 16777216.0;

}  // namespace

double LinearDepth(double buffer, double znear_m, double zfar_m) {
  return znear_m * zfar_m / (zfar_m - buffer * (zfar_m - znear_m));
}

double DepthStep(double z_m, double znear_m, double zfar_m) {
  // d z / d buffer of LinearDepth, written in z.
  return z_m * z_m * (zfar_m - znear_m) / (znear_m * zfar_m) * kDepthBufferResolution;
}

bool PixelAt(double u, double v, int width, int height, int* column, int* row) {
  if (!std::isfinite(u) || !std::isfinite(v)) return false;
  const double c = std::floor(u + 0.5), r = std::floor(v + 0.5);
  if (c < 0 || r < 0 || c >= width || r >= height) return false;
  *column = static_cast<int>(c);
  *row = static_cast<int>(r);
  return true;
}

KeypointView ViewKeypoint(const CameraModel& camera, const Keypoint& k,
                          const std::vector<float>& depth_m, int width, int height,
                          const std::vector<std::uint16_t>* segment) {
  const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  for (const std::size_t size : {depth_m.size(), segment ? segment->size() : pixels}) {
    if (size != pixels) {
      throw std::invalid_argument("ViewKeypoint: an image has " + std::to_string(size) +
                                  " pixels, not " + std::to_string(width) + "x" +
                                  std::to_string(height));
    }
  }
  const Eigen::Vector3d p_C = camera.T_W_C.inverse() * k.p_W;
  KeypointView view;
  view.z = p_C.z();
  if (p_C.z() <= 0.0) {
    view.u = view.v = 0.0;
    return view;  // kOutsidePicture: behind the camera, no projection
  }
  const Eigen::Vector3d uvw = camera.K * p_C;
  view.u = uvw.x() / uvw.z();
  view.v = uvw.y() / uvw.z();
  int column = 0, row = 0;
  if (!PixelAt(view.u, view.v, width, height, &column, &row)) return view;
  const std::size_t at = static_cast<std::size_t>(row) * width + column;
  const float seen = depth_m[at];
  const bool nothing_in_front = seen <= 0.0f || seen >= view.z - k.margin_m;
  const bool own_part =
      segment == nullptr ||
      std::find(k.segments.begin(), k.segments.end(), (*segment)[at]) != k.segments.end();
  view.visibility = nothing_in_front && own_part ? kVisible : kOccluded;
  return view;
}

}  // namespace kinecal::render
