// Subcommands of the snowfx command. Each cmd_*.cpp registers itself:
//   static const snowfx::cli::CommandRegistrar reg({"render", "summary", usage_text, &run});
#pragma once

#include <string>
#include <vector>

namespace snowfx::cli {

// Exit codes (documented in the README and `snowfx --help`).
enum ExitCode : int {
    kExitOk = 0,
    kExitFailed = 1,        // statistical test failed / a requested frame failed
    kExitUsage = 2,         // bad command line
    kExitInput = 3,         // scene or input file invalid or missing
    kExitOutput = 4,        // an output could not be written
    kExitRuntime = 5,       // plugin / render error
    // 128 + N after signal N, once the partial frame is flushed.
};

struct Command {
    std::string name;
    std::string summary;  // one line for `snowfx --help`
    std::string usage;    // full text for `snowfx NAME --help`
    int (*run)(const std::vector<std::string>& args);  // args exclude the command name
};

void register_command(Command c);
const std::vector<Command>& commands();  // sorted by name

struct CommandRegistrar {
    explicit CommandRegistrar(Command c) { register_command(std::move(c)); }
};

}  // namespace snowfx::cli
