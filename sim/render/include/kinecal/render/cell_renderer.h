// Offscreen pictures of the simulated cell through MuJoCo's renderer in an OSMesa context: no GPU
// and no display needed (Mesa's llvmpipe rasterises on the CPU). Only this library touches
// OpenGL; a simulation that takes no pictures never creates a context.
//
// What is drawn: both arms with the URDF visual shapes (UR light grey with light blue joint
// caps), the coupler halves, a checkered floor at z = 0, and the base frames M_i and flange frames
// E_i as axes (x red, y green, z blue). Kinematics come from the generated MJCF scene, so the
// picture shows the TRUE robots of the cell at the given joint values.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kinecal/render/camera.h"
#include "kinecal/render/image.h"
#include "kinecal/render/labels.h"
#include "kinecal/sim/scenario.h"
#include "kinecal/sim/simulate.h"

namespace kinecal::render {

class OsMesaContext;  // src/osmesa_context.h

/// Settings fixed for the lifetime of a renderer (they size the GL buffers).
struct RenderOptions {
  int width = 640;           ///< pixels
  int height = 480;          ///< pixels
  int samples = 4;           ///< multisampling (anti-aliasing) of the offscreen buffer; 0 = off
  bool draw_frames = true;   ///< base and flange axes
  double base_axis_m = 0.35;    ///< axis length at the bases M_i
  double flange_axis_m = 0.10;  ///< axis length at the flanges E_i
};

/// Throws std::invalid_argument naming the size when width or height is outside
/// 1..CellRenderer::kMaxImageSide.
void CheckImageSize(const RenderOptions& options);

/// Text drawn in the top-left corner; empty fields are left out.
struct Overlay {
  std::string session;  ///< e.g. "calibration"
  int pose = -1;        ///< target index; < 0: none
  double time_s = -1.0; ///< simulated time; < 0: none
  std::string camera;   ///< camera name; empty: none
};

/// The text line of an overlay ("calibration  pose 3  t 7.250 s  [front]").
std::string OverlayText(const Overlay& overlay);

/// Checks, before anything is simulated or drawn, that every camera of `cameras` that tracks a
/// body names a body of the scene `cell` describes; throws InputError at the camera's line of
/// `scenario`, field `cameras.NAME.lookat_body`, otherwise. (Render and Camera would throw
/// RenderError only when the camera is first used.)
void CheckTrackedBodies(const sim::Scenario& scenario, const sim::CellModels& cell,
                        const std::vector<CameraSpec>& cameras);

/// A cell's scene as CellRenderer draws it: the decorated MuJoCo model of the true cell (floor,
/// sky, lights), its kinematics and the URDF visual shapes. Built without OpenGL, so on any
/// thread while a renderer draws something else; handed to a renderer by CellRenderer::Load.
class CellScene {
 public:
  /// Throws RenderError(kModel) when the scene cannot be decorated, std::invalid_argument for
  /// an image size outside 1..CellRenderer::kMaxImageSide.
  CellScene(const sim::Scenario& scenario, const sim::CellModels& cell,
            const RenderOptions& options);
  ~CellScene();
  CellScene(CellScene&&) noexcept;
  CellScene& operator=(CellScene&&) noexcept;
  /// The options it was built for. Throws std::logic_error after the scene was moved.
  const RenderOptions& options() const;

 private:
  friend class CellRenderer;
  struct Data;
  std::unique_ptr<Data> data_;
};

/// Renders one cell. Owns its OSMesa context, MuJoCo's render context and a render-only copy of
/// the scene; not thread-safe (one thread at a time may use a renderer; several renderers in one
/// thread are fine, each makes its context current before it draws).
class CellRenderer {
 public:
  /// Builds the renderer for the cell of `scenario` (sim::DescribeCell, or the sim::Cell that
  /// sim::BuildCell made): cell.mjcf for the kinematics, cell.truth and the scenario's URDF files
  /// for the visual shapes.
  /// Throws RenderError: kNoOsMesa / kContext when no GL context or offscreen buffer of the asked
  /// size can be made (the message says which), kModel when the scene cannot be decorated.
  /// Throws std::invalid_argument for a size outside 1..kMaxImageSide.
  CellRenderer(const sim::Scenario& scenario, const sim::CellModels& cell,
               const RenderOptions& options);
  /// The same from a scene built beforehand (with its options).
  explicit CellRenderer(CellScene scene);
  ~CellRenderer();
  CellRenderer(const CellRenderer&) = delete;
  CellRenderer& operator=(const CellRenderer&) = delete;

  /// Replaces the cell (e.g. another episode of a dataset: other bases, coupler, deviations)
  /// with the same image options, keeping the GL context and the shaders llvmpipe compiled for
  /// it, and MuJoCo's render context (uploaded textures, plane grids, offscreen buffers) when
  /// the new scene needs the same one, which every cell of the decorated kind does: much cheaper
  /// than a new renderer. The pictures are those a new renderer would draw. Returns whether the
  /// render context was kept. Throws like the constructor; after a throw the renderer must not
  /// be used (only destroyed or loaded again).
  bool Load(const sim::Scenario& scenario, const sim::CellModels& cell);
  /// The same with a scene built beforehand (e.g. on another thread): only the OpenGL part
  /// happens here. Throws std::invalid_argument if the scene was built for other options.
  bool Load(CellScene scene);

  /// Largest accepted width or height.
  static constexpr int kMaxImageSide = 4096;

  /// Puts the arms at joint values q1, q2 [rad] (forward kinematics only, no physics).
  /// Throws std::invalid_argument if a vector has the wrong size.
  void SetJointPositions(const Eigen::VectorXd& q1, const Eigen::VectorXd& q2);

  /// The picture from `camera` at the current joint values, with `overlay` text if non-empty.
  /// Throws RenderError(kModel) if the camera tracks a body the scene does not have.
  Image Render(const CameraSpec& camera, const Overlay& overlay = {});

  /// Which pixels show the arms or the coupler (non-black) and which do not (black): the same
  /// view without floor, axes, lights or overlay, through MuJoCo's segmentation rendering.
  Image RenderSilhouette(const CameraSpec& camera);

  /// The picture Render draws (without overlay) with its depth image and which part each pixel
  /// shows (segment ids of SegmentNames()). Both come from a second pass of the same geometry in MuJoCo's
  /// segmentation rendering (every shape in a colour that encodes it, no sky): its depth buffer
  /// linearised with the scene's clip planes (the model's znear and zfar times its extent).
  /// Throws RenderError(kContext) when the renderer draws with multisampling (samples > 0:
  /// segment colours would be blended), RenderError(kModel) like Render.
  LabelledPicture RenderLabelled(const CameraSpec& camera);

  /// The names of the segment ids of RenderLabelled, indexed by id: "background" (0), then each
  /// link of robot 1 with a visual shape ("robot1/base", "robot1/shoulder_link", ...), the same
  /// for robot 2, and "coupler" (both halves). The same for every cell of the same URDFs.
  const std::vector<std::string>& SegmentNames() const;

  /// The keypoints of both arms at the current joint values, robot 1's then robot 2's: for each
  /// its base frame origin ("robotN/base"), the origin of every joint on its axis
  /// ("robotN/<joint name>", MuJoCo's joint anchor) and the flange frame origin
  /// ("robotN/flange"). Points of the URDF may coincide (a UR's shoulder pan and lift joint
  /// origins, its last joint and the flange).
  std::vector<Keypoint> Keypoints() const;

  /// The names Keypoints() returns, in its order (the same at every joint value).
  std::vector<std::string> KeypointNames() const;

  /// Robot i's (0 or 1) base frame M in the world frame as drawn (its root link body).
  Pose BasePose(int robot) const;

  /// The pinhole model of the pictures `camera` draws at the current joint values (a camera
  /// tracking a body moves with it): OrbitCameraModel at this renderer's image size. Throws
  /// RenderError(kModel) like Render.
  CameraModel Camera(const CameraSpec& camera) const;

  const RenderOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<OsMesaContext> gl_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace kinecal::render
