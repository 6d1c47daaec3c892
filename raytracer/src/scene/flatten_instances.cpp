#include "scene/geometry.h"

namespace snowfx {

MeshObject flatten_instances(const InstanceSet& is, std::string name, uint32_t object_id) {
    auto m = std::make_shared<TriangleMesh>();
    size_t nv = 0, ni = 0;
    for (uint32_t p : is.prototype_ids) nv += is.prototypes[p].mesh->positions.size(), ni += is.prototypes[p].mesh->indices.size();
    m->positions.reserve(nv);
    m->indices.reserve(ni);
    for (size_t i = 0; i < is.prototype_ids.size(); ++i) {
        const TriangleMesh& p = *is.prototypes[is.prototype_ids[i]].mesh;
        const glm::mat4& xf = is.transforms[i * is.motion_steps];
        const uint32_t base = uint32_t(m->positions.size());
        for (const glm::vec3& v : p.positions) m->positions.push_back(glm::vec3(xf * glm::vec4(v, 1)));
        for (uint32_t k : p.indices) m->indices.push_back(base + k);
    }
    MeshObject mo;
    mo.name = std::move(name);
    mo.mesh = m;
    mo.object_id = object_id;
    return mo;
}

}  // namespace snowfx
