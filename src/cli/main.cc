// taskff: the project's one program (cli.h: its subcommands and exit codes).
#include <algorithm>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "src/cli/cli.h"
#include "src/io/text.h"

namespace cli = taskff::cli;

namespace {

// The layers name a bad setting, grid or seed list as "set '…'", "grid '…'" or "seeds '…'"
// (what taskff.load_scene and the scene files call them); here they came from the flag of
// that name.
std::string AsFlags(const std::string& message) {
  for (const char* flag : {"set '", "grid '", "seeds '"})
    if (message.rfind(flag, 0) == 0) return "--" + message;
  return message;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"taskff: task-level learning of feedforward control on a MuJoCo flexible arm"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("taskff ") + TASKFF_VERSION);
  std::vector<std::unique_ptr<cli::Command>> commands;
  for (auto make : {cli::SimulateCommand, cli::RunCommand, cli::CompareCommand, cli::SweepCommand,
                    cli::CollectCommand, cli::EvalCommand, cli::ReportCommand, cli::RenderCommand})
    commands.push_back(make());
  std::vector<CLI::App*> subcommands;
  for (const auto& c : commands) subcommands.push_back(c->Add(app));
  if (argc >= 2 && argv[1][0] != '-') {  // CLI11 would only say that a subcommand is required
    const auto known = [&](const CLI::App* s) { return s->get_name() == argv[1]; };
    if (std::none_of(subcommands.begin(), subcommands.end(), known)) {
      std::string names;
      for (const CLI::App* s : subcommands) names += (names.empty() ? "" : ", ") + s->get_name();
      std::cerr << "taskff: unknown subcommand '" << argv[1] << "' (known: " << names << ")\n";
      return cli::kExitBadInput;
    }
  }
  for (int i = 1; i < argc; ++i) {  // every name taskff writes is JSON, which is UTF-8
    if (!taskff::IsValidUtf8(argv[i])) {
      std::cerr << "taskff: argument " << i << " is not valid UTF-8\n";
      return cli::kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? cli::kExitOk : cli::kExitBadInput;
  }
  try {
    for (std::size_t i = 0; i < commands.size(); ++i)
      if (subcommands[i]->parsed()) return commands[i]->Run();
  } catch (const std::invalid_argument& e) {
    std::cerr << "taskff: " << AsFlags(e.what()) << "\n";
    return cli::kExitBadInput;
  } catch (const std::runtime_error& e) {  // model files, output files, busy folders
    std::cerr << "taskff: " << e.what() << "\n";
    return cli::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "taskff: internal error: " << e.what() << "\n";
    return cli::kExitInternal;
  }
  return cli::kExitInternal;
}
