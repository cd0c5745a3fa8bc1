// Errors of the offscreen renderer: the C error models of OSMesa (NULL handles) and MuJoCo's
// renderer (mju_error, a silent fallback to the window buffer) become one typed exception here.
#pragma once

#include <stdexcept>
#include <string>

namespace kinecal::render {

/// Why rendering is impossible. The CLI maps kUnknownCamera to "bad input" and the rest to
/// "failure"; all carry a message that names what to install or change.
enum class RenderErrorKind {
  kNoOsMesa,       ///< kinecal was built without OSMesa, or no OSMesa context can be created
  kContext,        ///< the GL context, MuJoCo's render context or its offscreen buffer failed
  kUnknownCamera,  ///< a camera name that the scenario does not define
  kModel,          ///< MuJoCo rejected the decorated scene, or a body it needs is missing
};

/// A failure of the renderer with its kind.
class RenderError : public std::runtime_error {
 public:
  RenderError(RenderErrorKind kind, const std::string& what)
      : std::runtime_error(what), kind_(kind) {}
  RenderErrorKind kind() const { return kind_; }

 private:
  RenderErrorKind kind_;
};

}  // namespace kinecal::render
