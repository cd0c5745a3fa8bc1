#include "osmesa_context.h"

#include <GL/gl.h>
#include <gtest/gtest.h>

#include <array>
#include <string>

#include "kinecal/render/render_error.h"

namespace kinecal::render {
namespace {

TEST(OsMesaContext, MakesASoftwareContextHeadless) {
  OsMesaContext context(64, 48);
  const std::string name = OsMesaContext::RendererName();
  EXPECT_FALSE(name.empty());
  EXPECT_NE(name, "unknown");
  context.MakeCurrent();  // idempotent
}

// The colour of the pixel at (0, 0) of the current context's buffer.
std::array<unsigned char, 4> FirstPixel() {
  std::array<unsigned char, 4> rgba{};
  glReadPixels(0, 0, 1, 1, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  return rgba;
}

// Each context keeps its own buffer and size when the other was current in between: what one
// clears to is not what the other reads back.
TEST(OsMesaContext, TwoContextsCanTakeTurns) {
  OsMesaContext a(32, 32), b(16, 8);
  a.MakeCurrent();
  glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  b.MakeCurrent();
  glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  GLint viewport[4] = {0, 0, 0, 0};
  glGetIntegerv(GL_VIEWPORT, viewport);
  EXPECT_EQ(viewport[2], 16);
  EXPECT_EQ(viewport[3], 8);
  EXPECT_EQ(FirstPixel(), (std::array<unsigned char, 4>{0, 0, 255, 255}));
  a.MakeCurrent();
  glGetIntegerv(GL_VIEWPORT, viewport);
  EXPECT_EQ(viewport[2], 32);
  EXPECT_EQ(viewport[3], 32);
  EXPECT_EQ(FirstPixel(), (std::array<unsigned char, 4>{255, 0, 0, 255}));
  EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
}

// OSMesa's GL_FALSE becomes a typed error that names the size.
TEST(OsMesaContext, ImpossibleSizeIsAContextError) {
  try {
    OsMesaContext context(0, 8);
    FAIL() << "expected RenderError";
  } catch (const RenderError& e) {
    EXPECT_EQ(e.kind(), RenderErrorKind::kContext);
    EXPECT_NE(std::string(e.what()).find("0x8"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kinecal::render
