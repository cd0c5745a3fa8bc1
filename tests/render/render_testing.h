// Helpers for the render tests: the paper scenario's cell and a small renderer of it.
#pragma once

#include <memory>
#include <string>

#include "kinecal/render/cell_renderer.h"
#include "kinecal/sim/simulate.h"
#include "kinecal_testing.h"

namespace kinecal::render::testing {

/// Size of the test pictures and of the committed references in tests/render/data.
inline constexpr int kTestWidth = 160;
inline constexpr int kTestHeight = 120;

inline std::string PaperScenarioPath() {
  return kinecal::testing::SourcePath("scenarios/paper_ur10_pair.yaml");
}
inline std::string DataPath(const std::string& name) {
  return kinecal::testing::SourcePath("tests/render/data/" + name);
}

/// The paper scenario, its built cell (at the home pose) and a renderer of it.
struct PaperCell {
  sim::Scenario scenario = sim::LoadScenario(PaperScenarioPath());
  sim::Cell cell = sim::BuildCell(scenario);
  std::unique_ptr<CellRenderer> renderer;

  explicit PaperCell(int width = kTestWidth, int height = kTestHeight) {
    RenderOptions o;
    o.width = width;
    o.height = height;
    renderer = std::make_unique<CellRenderer>(scenario, cell, o);
    renderer->SetJointPositions(cell.home.q1, cell.home.q2);
  }
};

}  // namespace kinecal::render::testing
