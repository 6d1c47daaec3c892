#include "abi/output_store.h"

#include <memory>

namespace snowfx::plugin {
namespace {

template <class T>
const T* ptr_or_null(const std::vector<T>& v) { return v.empty() ? nullptr : v.data(); }

void check_mesh(const OutMesh& m) {
    const size_t n = m.positions.size();
    if (!m.normals.empty() && m.normals.size() != n)
        throw std::logic_error("output mesh '" + m.name + "': normals count differs from positions");
    if (!m.uvs.empty() && m.uvs.size() != n)
        throw std::logic_error("output mesh '" + m.name + "': uvs count differs from positions");
    if (m.indices.size() % 3 != 0) throw std::logic_error("output mesh '" + m.name + "': indices not a multiple of 3");
    for (uint32_t i : m.indices)
        if (i >= n) throw std::logic_error("output mesh '" + m.name + "': index out of range");
    for (const auto& a : m.attributes)
        if (a.data.size() != n * a.components)
            throw std::logic_error("output mesh '" + m.name + "': attribute '" + a.name + "' has the wrong length");
}

void view_meshes(const std::vector<OutMesh>& src, std::vector<snowfx_mesh_out>& dst,
                 std::vector<std::vector<snowfx_attribute>>& attrs) {
    dst.resize(src.size());
    attrs.resize(src.size());
    for (size_t i = 0; i < src.size(); ++i) {
        const OutMesh& m = src[i];
        check_mesh(m);
        for (const auto& a : m.attributes)
            attrs[i].push_back({sizeof(snowfx_attribute), a.name.c_str(), a.components, ptr_or_null(a.data)});
        snowfx_mesh_out& o = dst[i];
        o = {};
        o.struct_size = sizeof(snowfx_mesh_out);
        o.name = m.name.c_str();
        o.material = m.material.c_str();
        o.source_object = m.source_object;
        o.vertex_count = static_cast<uint32_t>(m.positions.size());
        o.positions = m.positions.empty() ? nullptr : &m.positions[0].x;
        o.normals = m.normals.empty() ? nullptr : &m.normals[0].x;
        o.uvs = m.uvs.empty() ? nullptr : &m.uvs[0].x;
        o.triangle_count = static_cast<uint32_t>(m.indices.size() / 3);
        o.indices = ptr_or_null(m.indices);
        o.attribute_count = static_cast<uint32_t>(attrs[i].size());
        o.attributes = ptr_or_null(attrs[i]);
    }
}

}  // namespace

snowfx_result* make_result(Output&& out) {
    auto r = std::make_unique<snowfx_result>();
    r->data = std::move(out);
    const Output& d = r->data;
    view_meshes(d.meshes, r->meshes, r->mesh_attributes);
    view_meshes(d.prototypes, r->prototypes, r->prototype_attributes);
    for (const auto& p : d.points)
        r->points.push_back({sizeof(snowfx_points_out), p.name.c_str(), p.material.c_str(),
                             static_cast<uint32_t>(p.xyzr.size()), p.xyzr.empty() ? nullptr : &p.xyzr[0].x});
    for (const auto& in : d.instances) {
        if (in.motion_steps == 0 || in.transforms.size() != in.prototype_ids.size() * in.motion_steps * 12)
            throw std::logic_error("output instances '" + in.name + "': transforms have the wrong length");
        for (uint32_t id : in.prototype_ids)
            if (id >= d.prototypes.size())
                throw std::logic_error("output instances '" + in.name + "': prototype id out of range");
        r->instances.push_back({sizeof(snowfx_instances_out), in.name.c_str(),
                                static_cast<uint32_t>(in.prototype_ids.size()), in.motion_steps,
                                ptr_or_null(in.prototype_ids), ptr_or_null(in.transforms)});
    }
    for (const auto& im : d.images) {
        if (im.pixels.size() != size_t(im.width) * im.height * im.channels)
            throw std::logic_error("output image '" + im.name + "': pixel count differs from its size");
        r->images.push_back({sizeof(snowfx_image_out), im.name.c_str(), im.width, im.height, im.channels,
                             ptr_or_null(im.pixels)});
    }
    for (const auto& s : d.stats)
        r->stats.push_back({sizeof(snowfx_stat), s.name.c_str(), s.value, s.unit.c_str()});
    for (const auto& m : d.media) {
        if (m.instances >= d.instances.size())
            throw std::logic_error("output medium '" + m.name + "': instance set index out of range");
        if (m.prototype_discs.size() != 4 * d.prototypes.size())
            throw std::logic_error("output medium '" + m.name + "': expected 4 disc floats per prototype");
        snowfx_particle_medium_out o{};
        o.struct_size = sizeof o;
        o.name = m.name.c_str();
        o.instances = m.instances;
        for (int k = 0; k < 3; ++k) {
            o.particle_min[k] = m.particle_min[k];
            o.particle_max[k] = m.particle_max[k];
            o.medium_min[k] = m.medium_min[k];
            o.medium_max[k] = m.medium_max[k];
        }
        o.number_density = m.number_density;
        o.prototype_discs = ptr_or_null(m.prototype_discs);
        o.disc_pixels = m.disc_pixels;
        o.medium_pixels = m.medium_pixels;
        r->media.push_back(o);
    }

    snowfx_output& v = r->view;
    v.struct_size = sizeof(snowfx_output);
    v.mesh_count = static_cast<uint32_t>(r->meshes.size());
    v.meshes = ptr_or_null(r->meshes);
    v.points_count = static_cast<uint32_t>(r->points.size());
    v.points = ptr_or_null(r->points);
    v.prototype_count = static_cast<uint32_t>(r->prototypes.size());
    v.prototypes = ptr_or_null(r->prototypes);
    v.instances_count = static_cast<uint32_t>(r->instances.size());
    v.instances = ptr_or_null(r->instances);
    v.image_count = static_cast<uint32_t>(r->images.size());
    v.images = ptr_or_null(r->images);
    v.stat_count = static_cast<uint32_t>(r->stats.size());
    v.stats = ptr_or_null(r->stats);
    v.medium_count = static_cast<uint32_t>(r->media.size());
    v.media = ptr_or_null(r->media);
    return r.release();
}

}  // namespace snowfx::plugin
