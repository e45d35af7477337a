// The `vic` command line: the registered subcommands over vic.hpp, CLI11 for parsing, the exit code
// from the library's status and its message on one stderr line "vic: <message>".
#include <CLI/CLI.hpp>
#include <algorithm>
#include <exception>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "command.hpp"
#include "vic/vic.hpp"

namespace {

void print_error(std::string message) {
  std::replace(message.begin(), message.end(), '\n', ' ');
  std::cerr << "vic: " << message << std::endl;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vic::cli;
  CLI::App app{"vic: camera-IMU calibration (extrinsics, time shift, IMU intrinsics, uncertainty)", "vic"};
  app.set_version_flag("--version", "vic " + vic::version_string());
  app.require_subcommand(1);

  std::vector<std::pair<CLI::App*, std::unique_ptr<Command>>> commands;
  for (const CommandInfo& info : registered_commands()) {
    CLI::App* sub = app.add_subcommand(info.name, info.description);
    std::unique_ptr<Command> command = info.make();
    command->configure(*sub);
    commands.emplace_back(sub, std::move(command));
  }

  // CLI11 would report a mistyped command as a missing one; name it instead.
  const auto is_command = [&](const char* word) {
    return std::any_of(commands.begin(), commands.end(), [&](const auto& entry) { return entry.first->check_name(word); });
  };
  if (argc > 1 && argv[1][0] != '-' && !is_command(argv[1])) {
    print_error(std::string("unknown command '") + argv[1] + "' (see vic --help)");
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    print_error(std::string(e.what()) + " (see vic --help)");
    return kExitBadInput;
  }

  for (auto& [sub, command] : commands) {
    if (!sub->parsed()) continue;
    try {
      return command->run();
    } catch (const vic::StatusError& e) {
      print_error(e.what());
      return exit_code(e.status());
    } catch (const std::exception& e) {
      print_error(std::string("internal error: ") + e.what());
      return kExitEstimateFailed;
    }
  }
  return kExitBadInput;  // unreachable: require_subcommand(1) rejected a missing subcommand
}
