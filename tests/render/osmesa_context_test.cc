#include "osmesa_context.h"

#include <gtest/gtest.h>

#include <string>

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

}  // namespace
}  // namespace kinecal::render
