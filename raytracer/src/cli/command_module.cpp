#include "cli/command_module.h"

#include <dlfcn.h>

#include <filesystem>
#include <stdexcept>

namespace snowfx::cli {

std::string command_module_path() {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    return (ec ? std::filesystem::path(".") : exe.parent_path()) / "snowfx_commands.so";
}

namespace {

const CommandModule& load() {
    const std::string path = command_module_path();
    auto fail = [&](const std::string& why) -> const CommandModule& {
        throw std::runtime_error("cannot load the command module " + path + ": " + why +
                                 " (rebuild or reinstall snowfx)");
    };
    // Never closed: its commands' static objects live until exit.
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) return fail(dlerror());
    auto entry = reinterpret_cast<const CommandModule* (*)()>(dlsym(handle, "snowfx_command_module"));
    if (!entry) return fail("no snowfx_command_module symbol");
    const CommandModule* m = entry();
    if (!m || m->abi != kCommandModuleAbi)
        return fail("built for another snowfx (interface " + std::to_string(m ? m->abi : 0) + ", expected " +
                    std::to_string(kCommandModuleAbi) + ")");
    return *m;
}

}  // namespace

const CommandModule& command_module() {
    static const CommandModule& m = load();  // a failed load throws again on the next call
    return m;
}

}  // namespace snowfx::cli
