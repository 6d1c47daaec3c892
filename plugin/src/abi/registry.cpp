// The generator registry. Generators register from static initialisers in
// their own libraries, so the list lives in a function-local static (no
// initialisation-order dependence) and is kept sorted by id.
#include "abi/generator.h"

#include <algorithm>

namespace snowfx::plugin {
namespace {
std::vector<Generator>& registry() {
    static std::vector<Generator> list;
    return list;
}
}  // namespace

void register_generator(Generator g) {
    auto& list = registry();
    if (find_generator(g.id)) throw std::logic_error("generator '" + g.id + "' registered twice");
    auto pos = std::lower_bound(list.begin(), list.end(), g.id,
                                [](const Generator& a, const std::string& id) { return a.id < id; });
    list.insert(pos, std::move(g));
}

const std::vector<Generator>& generators() { return registry(); }

const Generator* find_generator(const std::string& id) {
    for (const auto& g : registry())
        if (g.id == id) return &g;
    return nullptr;
}

}  // namespace snowfx::plugin
