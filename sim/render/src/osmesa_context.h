// The OSMesa (off-screen Mesa) GL context behind CellRenderer: a software context with its own
// RGBA colour buffer. OSMesa's C error model (NULL handles, GL_FALSE) becomes RenderError here.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

namespace kinecal::render {

/// An OSMesa context with a width x height RGBA buffer. Owns the context (OSMesaDestroyContext
/// through a unique_ptr deleter).
class OsMesaContext {
 public:
  /// Creates the context (RGBA, 24-bit depth, 8-bit stencil) and makes it current. Throws
  /// RenderError(kNoOsMesa) if OSMesa cannot create a context, (kContext) if it cannot be made
  /// current at this size.
  OsMesaContext(int width, int height);
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  /// Makes this context current in the calling thread. Throws RenderError(kContext) on failure.
  void MakeCurrent();

  /// The GL_RENDERER string of the current context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  static const char* RendererName();

 private:
  struct Deleter {
    void operator()(void* context) const;
  };
  std::unique_ptr<void, Deleter> context_;
  std::vector<std::uint8_t> buffer_;
  int width_, height_;
};

}  // namespace kinecal::render
