// taskff: the project's one program (cli.h: its subcommands and exit codes).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "src/cli/cli.h"
#include "src/experiments/experiment.h"
#include "src/io/text.h"
#include "taskff_version.h"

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

// SIGINT and SIGTERM: the first asks the run to stop after its task, with its checkpoint
// (exit 130 or 143); a second stops at once (the last checkpoint, written by rename, is
// whole). Only async-signal-safe calls here.
void OnSignal(int signal) {
  if (taskff::StopRequested() != 0) {
    constexpr char kNow[] = "\ntaskff: stopped at once (the last checkpoint is kept)\n";
    [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, kNow, sizeof kNow - 1);
    _exit(128 + signal);
  }
  taskff::RequestStop(signal);
  constexpr char kSoon[] =
      "\ntaskff: stopping after the current task (a second signal stops at once)\n";
  [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, kSoon, sizeof kSoon - 1);
}

void InstallSignalHandlers() {
  struct sigaction action = {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  for (const int signal : {SIGINT, SIGTERM}) sigaction(signal, &action, nullptr);
}

// An unknown subcommand named, with the closest known one (CLI11 would only say that a
// subcommand is required); false if argv[1] is a known one or a flag.
bool RefuseUnknownSubcommand(int argc, char** argv, const std::vector<CLI::App*>& subcommands) {
  if (argc < 2 || argv[1][0] == '-') return false;
  const auto known = [&](const CLI::App* s) { return s->get_name() == argv[1]; };
  if (std::any_of(subcommands.begin(), subcommands.end(), known)) return false;
  std::string names;
  std::vector<std::string> all;
  for (const CLI::App* s : subcommands) {
    names += (names.empty() ? "" : ", ") + s->get_name();
    all.push_back(s->get_name());
  }
  const std::string hint = taskff::Suggestion(argv[1], all);
  std::cerr << "taskff: unknown subcommand '" << argv[1] << "' ("
            << (hint.rfind("did", 0) == 0 ? hint + "; " : "") << "known: " << names << ")\n";
  return true;
}

// A flag the parsed subcommand does not have, with the closest one it has.
void SuggestFlags(int argc, char** argv, const std::vector<CLI::App*>& subcommands) {
  for (const CLI::App* s : subcommands) {
    if (!s->parsed()) continue;
    std::vector<std::string> flags;
    for (const CLI::Option* o : s->get_options())
      for (const std::string& l : o->get_lnames()) flags.push_back("--" + l);
    for (int i = 2; i < argc; ++i) {
      const std::string a = argv[i];
      const std::string flag = a.substr(0, a.find('='));
      if (a.rfind("--", 0) != 0 || std::find(flags.begin(), flags.end(), flag) != flags.end())
        continue;
      std::cerr << "taskff " << s->get_name() << ": '" << a
                << "': " << taskff::Suggestion(flag, flags) << "\n";
    }
  }
}

// The parsed subcommand's run, its refusals as exit codes (docs/cli.md).
int RunParsed(const std::vector<std::unique_ptr<cli::Command>>& commands,
              const std::vector<CLI::App*>& subcommands) {
  try {
    for (std::size_t i = 0; i < commands.size(); ++i)
      if (subcommands[i]->parsed()) return commands[i]->Run();
  } catch (const taskff::RunInterrupted& e) {
    std::cerr << "taskff: " << e.what() << "\n";
    return 128 + (taskff::StopRequested() != 0 ? taskff::StopRequested() : SIGINT);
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"taskff: task-level learning of feedforward control on a MuJoCo flexible arm"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("taskff ") + TASKFF_VERSION);
  std::vector<std::unique_ptr<cli::Command>> commands;
  for (auto make : {cli::SimulateCommand, cli::RunCommand, cli::CompareCommand, cli::SweepCommand,
                    cli::CollectCommand, cli::EvalCommand, cli::ReportCommand, cli::RenderCommand,
                    cli::ListCommand, cli::BenchCommand})
    commands.push_back(make());
  std::vector<CLI::App*> subcommands;
  for (const auto& c : commands) subcommands.push_back(c->Add(app));
  if (RefuseUnknownSubcommand(argc, argv, subcommands)) return cli::kExitBadInput;
  for (int i = 1; i < argc; ++i) {  // every name taskff writes is JSON, which is UTF-8
    if (!taskff::IsValidUtf8(argv[i])) {
      std::cerr << "taskff: argument " << i << " is not valid UTF-8\n";
      return cli::kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ExtrasError& e) {  // a flag no subcommand has: suggest the closest
    const int code = app.exit(e);
    SuggestFlags(argc, argv, subcommands);
    return code == 0 ? cli::kExitOk : cli::kExitBadInput;
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? cli::kExitOk : cli::kExitBadInput;
  }
  InstallSignalHandlers();
  return RunParsed(commands, subcommands);
}
