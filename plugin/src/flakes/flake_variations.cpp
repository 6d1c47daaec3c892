#include "flakes/flake_variations.h"

#include "abi/generator.h"
#include "core/rng.h"

#include <algorithm>
#include <string>

namespace snowfx::plugin::flakes {

void validate(const VariationSpread& v) {
    if (!(v.alpha >= 0 && v.alpha <= 0.5)) throw InvalidArgument("variation_alpha: expected 0..0.5, got " + std::to_string(v.alpha));
    if (!(v.beta >= 0 && v.beta <= 0.2)) throw InvalidArgument("variation_beta: expected 0..0.2, got " + std::to_string(v.beta));
    if (!(v.gamma >= 0 && v.gamma <= 1)) throw InvalidArgument("variation_gamma: expected 0..1, got " + std::to_string(v.gamma));
    if (!(v.noise >= 0 && v.noise <= 0.2)) throw InvalidArgument("variation_noise: expected 0..0.2, got " + std::to_string(v.noise));
}

GrowthParams variation(const GrowthParams& base, const VariationSpread& s, int index) {
    if (index == 0) return base;
    core::Rng rng(base.seed, core::kStreamFlakes, 0x7661726961ull + uint64_t(index));  // "varia"
    auto sym = [&] { return 2.0 * rng.uniform_double() - 1.0; };
    GrowthParams p = base;
    p.alpha = std::clamp(base.alpha + s.alpha * sym(), 1e-3, 8.0 / 3.0);
    p.beta = std::clamp(base.beta + s.beta * sym(), 0.0, 0.999);
    p.gamma = std::clamp(base.gamma * (1.0 + s.gamma * sym()), 0.0, 1.0);
    p.noise = std::clamp(base.noise + s.noise * rng.uniform_double(), 0.0, 0.999);
    p.seed = common::hash_combine(base.seed, uint64_t(index));
    return p;
}

void for_each_variation(const GrowthParams& base, const VariationSpread& spread, int count,
                        const std::function<void(int, const FlakeField&)>& use,
                        const std::function<void(const std::string&)>& warn,
                        const std::function<void(int)>& on_step) {
    validate(spread);
    for (int i = 0; i < count; ++i) {
        const FlakeField field = grow_flake(variation(base, spread, i), i == 0 ? warn : nullptr, on_step);
        use(i, field);
    }
}

}  // namespace snowfx::plugin::flakes
