#include "cli/command.h"

#include <algorithm>

namespace snowfx::cli {

namespace {
std::vector<Command>& registry() {
    static std::vector<Command> r;  // function-local: safe during static initialisation
    return r;
}
}  // namespace

void register_command(Command c) {
    auto& r = registry();
    auto at = std::lower_bound(r.begin(), r.end(), c.name, [](const Command& a, const std::string& n) { return a.name < n; });
    r.insert(at, std::move(c));
}

const std::vector<Command>& commands() { return registry(); }

}  // namespace snowfx::cli
