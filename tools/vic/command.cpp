#include "command.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace vic::cli {
namespace {

// A function-local static, so registrars in other files may run in any order during static init.
std::vector<CommandInfo>& registry() {
  static std::vector<CommandInfo> commands;
  return commands;
}

}  // namespace

int exit_code(vic_status status) {
  switch (status) {
    case VIC_OK: return kExitOk;
    case VIC_ERROR_BAD_INPUT:
    case VIC_ERROR_IO:
    case VIC_ERROR_INVALID_ARGUMENT: return kExitBadInput;
    case VIC_ERROR_NOT_OBSERVABLE:
    case VIC_ERROR_DIVERGED:
    case VIC_ERROR_NOT_IMPLEMENTED:
    case VIC_ERROR_OUT_OF_MEMORY:
    case VIC_ERROR_INTERNAL: return kExitEstimateFailed;
  }
  return kExitEstimateFailed;
}

std::vector<CommandInfo> registered_commands() {
  std::vector<CommandInfo> commands = registry();
  std::sort(commands.begin(), commands.end(),
            [](const CommandInfo& a, const CommandInfo& b) { return a.name < b.name; });
  return commands;
}

Registrar::Registrar(std::string name, std::string description, std::function<std::unique_ptr<Command>()> make) {
  registry().push_back(CommandInfo{std::move(name), std::move(description), std::move(make)});
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StatusError(VIC_ERROR_IO, path + ": cannot open (" + std::strerror(errno) + ")");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw StatusError(VIC_ERROR_IO, path + ": cannot read");
  return text.str();
}

}  // namespace vic::cli
