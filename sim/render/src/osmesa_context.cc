#include "osmesa_context.h"

#include <GL/osmesa.h>

#include <string>

#include "kinecal/render/render_error.h"

namespace kinecal::render {
namespace {

constexpr int kDepthBits = 24;
constexpr int kStencilBits = 8;
constexpr int kAccumBits = 0;
constexpr int kBytesPerPixel = 4;  // OSMESA_RGBA, GL_UNSIGNED_BYTE

}  // namespace

// Mesa keeps a few hundred bytes of per-process state (dispatch tables, the llvmpipe screen)
// until exit and never frees them, even after OSMesaDestroyContext. Under LeakSanitizer that
// would fail every program that renders; suppress leaks allocated inside libOSMesa only.
#if defined(__SANITIZE_ADDRESS__)
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
#endif

void OsMesaContext::Deleter::operator()(void* context) const {
  OSMesaDestroyContext(static_cast<OSMesaContext>(context));
}

OsMesaContext::OsMesaContext(int width, int height)
    : buffer_(static_cast<std::size_t>(width) * height * kBytesPerPixel),
      width_(width),
      height_(height) {
  OSMesaContext ctx =
      OSMesaCreateContextExt(OSMESA_RGBA, kDepthBits, kStencilBits, kAccumBits, nullptr);
  if (ctx == nullptr) {
    throw RenderError(RenderErrorKind::kNoOsMesa,
                      "OSMesa could not create a GL context (is Mesa's libosmesa6 installed and "
                      "working? offscreen rendering needs it)");
  }
  context_.reset(ctx);
  MakeCurrent();
}

OsMesaContext::~OsMesaContext() = default;

void OsMesaContext::MakeCurrent() {
  if (OSMesaMakeCurrent(static_cast<OSMesaContext>(context_.get()), buffer_.data(),
                        GL_UNSIGNED_BYTE, width_, height_) != GL_TRUE) {
    throw RenderError(RenderErrorKind::kContext,
                      "OSMesa could not make a " + std::to_string(width_) + "x" +
                          std::to_string(height_) + " context current");
  }
}

const char* OsMesaContext::RendererName() {
  const GLubyte* name = glGetString(GL_RENDERER);
  return name ? reinterpret_cast<const char*>(name) : "unknown";
}

}  // namespace kinecal::render
