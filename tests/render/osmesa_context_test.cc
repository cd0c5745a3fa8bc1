#include "osmesa_context.h"

#include <gtest/gtest.h>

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

TEST(OsMesaContext, TwoContextsCanTakeTurns) {
  OsMesaContext a(32, 32), b(16, 8);
  a.MakeCurrent();
  b.MakeCurrent();
  a.MakeCurrent();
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
