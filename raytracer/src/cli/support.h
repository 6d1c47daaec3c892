// Shared pieces of the snowfx subcommands: usage errors, option parsing,
// loading a scene with the renderer's and the plugins' parameter tables,
// and mapping exceptions to the documented exit codes.
#pragma once

#include "cli/command.h"
#include "host/plugin_host.h"
#include "scene/overrides.h"
#include "scene/scene.h"

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace snowfx::cli {

// A bad command line (exit code 2).
struct UsageError : std::runtime_error { using std::runtime_error::runtime_error; };

// Walks argv-style arguments: flags with values, -D overrides, positionals.
class ArgReader {
public:
    ArgReader(const std::string& command, const std::vector<std::string>& args) : command_(command), args_(args) {}
    bool done() const { return i_ >= args_.size(); }
    // The next argument; advances.
    std::string next() { return args_[i_++]; }
    // The value after an option (`--spp 64`, or `--spp=64` split by the caller).
    std::string value(const std::string& option);
    int int_value(const std::string& option, long long lo, long long hi);
    [[noreturn]] void fail(const std::string& what) const;

private:
    std::string command_;
    const std::vector<std::string>& args_;
    size_t i_ = 0;
};

// Loads a scene file with -D overrides; generator schemas come from `plugins`.
Scene load_cli_scene(const std::string& file, const std::vector<Override>& overrides, host::PluginRegistry& plugins);

// Runs `body`, turning exceptions into a one-line "snowfx CMD: error: ..."
// on stderr and the exit code of their kind.
int run_reporting_errors(const std::string& command, const std::function<int()>& body);

// "-D path=value" or "-Dpath=value" handling: returns true when `arg` was one.
bool take_override(ArgReader& r, const std::string& arg, std::vector<Override>& out);

bool is_help(const std::string& arg);

}  // namespace snowfx::cli
