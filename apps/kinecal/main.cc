#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "commands.h"

int main(int argc, char** argv) {
  using namespace kinecal::cli;
  CLI::App app{"kinecal: base-frame calibration of coupled robots (Gaspar et al. 2018)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("kinecal ") + KINECAL_VERSION);
  std::vector<std::pair<CLI::App*, RunFn>> commands;
  auto add = [&](RunFn fn) { commands.emplace_back(app.get_subcommands({}).back(), std::move(fn)); };
  add(AddSolveCommand(app));
  add(AddFkCommand(app));
  add(AddCalibrateCommand(app));
  add(AddAdviseCommand(app));
#ifdef KINECAL_HAVE_SIM
  add(AddSimulateCommand(app));
  add(AddRunCommand(app));
  add(AddInitCommand(app));
  add(AddMontecarloCommand(app));
  add(AddMergeCommand(app));
  add(AddRenderCommand(app));
  add(AddDatasetCommand(app));
  add(AddDeviationsCommand(app));
  add(AddEnoughDataCommand(app));
  add(AddTimingStudyCommand(app));
#endif
  // An unknown first word: CLI11 would only say "A subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const auto& command : commands) {
      known = known || command.first->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + command.first->get_name();
    }
    if (!known) {
      std::cerr << "kinecal: unknown subcommand '" << argv[1] << "'; one of: " << names
                << " (kinecal --help)\n";
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  for (auto& [sub, run] : commands) {
    if (sub->parsed()) return RunMappingErrors(run);
  }
  return kExitFailure;
}
