// The CLI's subcommand registry. Each cmd_*.cpp defines a Command and registers it with a static
// Registrar, so adding a subcommand never edits main.cpp. main lists the commands sorted by name.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vic/vic.hpp"

namespace vic::cli {

// Exit codes of the conventions ("Command line").
enum ExitCode : int {
  kExitOk = 0,
  kExitEstimateFailed = 1,  // diverged, not observable, not implemented
  kExitBadInput = 2,        // bad input, i/o, invalid argument, usage errors
  kExitQualityGate = 3,     // a quality gate given on the command line failed
};

// The exit code of a failed library call.
int exit_code(vic_status status);

class Command {
 public:
  virtual ~Command() = default;
  // Declares the arguments on `app`, the subcommand (already named and described).
  virtual void configure(CLI::App& app) = 0;
  // Runs after a successful parse and returns the exit code; library failures throw vic::StatusError.
  virtual int run() = 0;
};

struct CommandInfo {
  std::string name;
  std::string description;
  std::function<std::unique_ptr<Command>()> make;
};

// Every registered command, sorted by name.
std::vector<CommandInfo> registered_commands();

class Registrar {
 public:
  Registrar(std::string name, std::string description, std::function<std::unique_ptr<Command>()> make);
};

// Reads a whole text file; throws vic::StatusError(VIC_ERROR_IO, "PATH: reason") if it cannot.
std::string read_text_file(const std::string& path);

}  // namespace vic::cli
