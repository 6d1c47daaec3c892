// The snowfx command: `snowfx COMMAND [options]`. Commands register
// themselves (cli/command.h); this file only dispatches and prints help.
// The executable's own commands come first; the rest are in the command
// module, loaded only when one of them is asked for (command_module.h).
#include "cli/command.h"
#include "cli/command_module.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

using snowfx::cli::Command;
using snowfx::cli::commands;

namespace {

const Command* find_in(const std::vector<Command>& list, const std::string& name) {
    for (auto& c : list)
        if (c.name == name) return &c;
    return nullptr;
}

// Throws std::runtime_error when the name needs the module and it cannot be loaded.
const Command* find(const std::string& name) {
    if (const Command* c = find_in(commands(), name)) return c;
    return find_in(snowfx::cli::command_module().commands(), name);
}

std::vector<Command> all_commands() {
    std::vector<Command> all = commands();
    for (const Command& c : snowfx::cli::command_module().commands())
        if (!find_in(all, c.name)) all.push_back(c);
    std::sort(all.begin(), all.end(), [](const Command& a, const Command& b) { return a.name < b.name; });
    return all;
}

void print_help(FILE* out) {
    std::fprintf(out,
                 "snowfx: production snow for offline rendering (a snow generator plugin and its path tracer)\n\n"
                 "usage: snowfx COMMAND [options]\n"
                 "       snowfx help COMMAND    (or snowfx COMMAND --help)\n\ncommands:\n");
    for (auto& c : all_commands()) std::fprintf(out, "  %-14s %s\n", c.name.c_str(), c.summary.c_str());
    std::fprintf(out,
                 "\nexit codes:\n"
                 "  0  success\n"
                 "  1  a requested frame failed / a statistical check failed\n"
                 "  2  bad command line\n"
                 "  3  scene or input file invalid or missing\n"
                 "  4  an output could not be written\n"
                 "  5  plugin or render error\n"
                 "  128+N  stopped by signal N (SIGINT 130, SIGTERM 143, SIGUSR1 138) after flushing the partial frame\n");
}

int help_for(const std::string& name) {
    const auto* c = find(name);
    if (!c) {
        std::fprintf(stderr, "snowfx: unknown command \"%s\" (see: snowfx --help)\n", name.c_str());
        return snowfx::cli::kExitUsage;
    }
    std::fputs(c->usage.c_str(), stdout);
    if (!c->usage.empty() && c->usage.back() != '\n') std::fputc('\n', stdout);
    return snowfx::cli::kExitOk;
}

int dispatch(const std::vector<std::string>& args) {
    if (args.empty()) {
        print_help(stderr);
        return snowfx::cli::kExitUsage;
    }
    const std::string& first = args[0];
    if (first == "--help" || first == "-h") {
        print_help(stdout);
        return snowfx::cli::kExitOk;
    }
    if (first == "--version") {
        std::printf("snowfx 0.1.0\n");
        return snowfx::cli::kExitOk;
    }
    if (first == "help") {
        if (args.size() == 1) {
            print_help(stdout);
            return snowfx::cli::kExitOk;
        }
        return help_for(args[1]);
    }
    const auto* c = find(first);
    if (!c) {
        std::fprintf(stderr, "snowfx: unknown command \"%s\" (see: snowfx --help)\n", first.c_str());
        return snowfx::cli::kExitUsage;
    }
    std::vector<std::string> rest(args.begin() + 1, args.end());
    for (auto& a : rest)
        if (a == "--help" || a == "-h") return help_for(first);
    return c->run(rest);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return dispatch(std::vector<std::string>(argv + 1, argv + argc));
    } catch (const std::exception& e) {  // the command module could not be loaded
        std::fflush(stdout);
        std::fprintf(stderr, "snowfx: error: %s\n", e.what());
        return snowfx::cli::kExitRuntime;
    }
}
