#include "render/materials/material_registry.h"

#include <map>

namespace snowfx::render {
namespace {
std::map<std::string, MaterialType>& registry() {
    static std::map<std::string, MaterialType> r;
    return r;
}
}  // namespace

ParamTable common_material_params() {
    constexpr double kInf = 1e300;  // no upper bound
    return {ParamRow::bounded_vec3("emission", ParamType::Color, 0.0, 0, kInf, "",
                                   "radiance emitted by the front side (linear Rec.709); non-zero makes the mesh an area "
                                   "light sampled by next-event estimation (static, moving and instanced meshes; "
                                   "emissive sphere points emit when hit but are not sampled)"),
            ParamRow::real("emission_strength", 1, 0, kInf, "", "multiplier of emission")};
}

MaterialRegistrar::MaterialRegistrar(std::string name, ParamTable params, MaterialFactory create) {
    for (auto& p : common_material_params()) params.push_back(p);
    MaterialFactory wrapped = [create](const ParamSet& ps, const MaterialContext& ctx) {
        auto m = create(ps, ctx);
        if (m && ps.has("emission"))
            m->set_emission(glm::vec3(ps.get_vec3("emission")) *
                            float(ps.has("emission_strength") ? ps.get_float("emission_strength") : 1.0));
        return m;
    };
    registry()[name] = MaterialType{name, std::move(params), std::move(wrapped)};
}

const MaterialType* find_material_type(const std::string& name) {
    auto it = registry().find(name);
    return it == registry().end() ? nullptr : &it->second;
}

std::vector<std::string> registered_material_types() {
    std::vector<std::string> v;
    for (auto& [k, _] : registry()) v.push_back(k);
    return v;
}

}  // namespace snowfx::render
