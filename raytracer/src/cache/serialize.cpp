// The cache payload: a flat little binary encoding of CachedOutput. Meshes
// shared between objects/prototypes are written once (a mesh table) and stay
// shared after loading. The reader checks every count against the bytes left,
// so damaged data is an error, never a huge allocation or an overrun.
#include "cache/generator_cache.h"

#include <cstring>
#include <map>
#include <stdexcept>
#include <type_traits>

namespace snowfx::cache {
namespace {

class Writer {
public:
    std::string bytes;
    template <class T> void pod(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        bytes.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    void u64(uint64_t v) { pod(v); }
    void str(const std::string& s) { u64(s.size()); bytes.append(s); }
    template <class T> void vec(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        u64(v.size());
        if (!v.empty()) bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
};

class Reader {
public:
    explicit Reader(const std::string& b) : b_(b) {}
    template <class T> T pod() {
        T v;
        need(sizeof v, 1);
        std::memcpy(&v, b_.data() + pos_, sizeof v);
        pos_ += sizeof v;
        return v;
    }
    uint64_t u64() { return pod<uint64_t>(); }
    std::string str() {
        const uint64_t n = u64();
        need(n, 1);
        std::string s = b_.substr(pos_, n);
        pos_ += n;
        return s;
    }
    template <class T> std::vector<T> vec() {
        const uint64_t n = u64();
        need(n, sizeof(T));
        std::vector<T> v(n);
        if (n) std::memcpy(v.data(), b_.data() + pos_, n * sizeof(T));
        pos_ += n * sizeof(T);
        return v;
    }
    uint64_t count(size_t min_bytes_each) {
        const uint64_t n = u64();
        need(n, min_bytes_each);
        return n;
    }
    bool at_end() const { return pos_ == b_.size(); }

private:
    void need(uint64_t n, uint64_t each) const {
        const uint64_t left = b_.size() - pos_;
        if (each && n > left / each) throw std::runtime_error("truncated data (needs " + std::to_string(n) + " items)");
    }
    const std::string& b_;
    size_t pos_ = 0;
};

void write_mesh(Writer& w, const TriangleMesh& m) {
    w.str(m.name);
    w.vec(m.positions);
    w.vec(m.normals);
    w.vec(m.uvs);
    w.vec(m.indices);
    w.u64(m.attributes.size());
    for (const auto& a : m.attributes) {
        w.str(a.name);
        w.pod(a.components);
        w.vec(a.data);
    }
}

std::shared_ptr<const TriangleMesh> read_mesh(Reader& r) {
    auto m = std::make_shared<TriangleMesh>();
    m->name = r.str();
    m->positions = r.vec<glm::vec3>();
    m->normals = r.vec<glm::vec3>();
    m->uvs = r.vec<glm::vec2>();
    m->indices = r.vec<uint32_t>();
    const size_t nv = m->positions.size();
    if ((!m->normals.empty() && m->normals.size() != nv) || (!m->uvs.empty() && m->uvs.size() != nv) ||
        m->indices.size() % 3 != 0)
        throw std::runtime_error("mesh \"" + m->name + "\": inconsistent array sizes");
    for (uint32_t i : m->indices)
        if (i >= nv) throw std::runtime_error("mesh \"" + m->name + "\": vertex index out of range");
    const uint64_t na = r.count(8);
    for (uint64_t k = 0; k < na; ++k) {
        VertexAttribute a;
        a.name = r.str();
        a.components = r.pod<uint32_t>();
        a.data = r.vec<float>();
        if (a.data.size() != size_t(a.components) * nv)
            throw std::runtime_error("mesh \"" + m->name + "\": attribute \"" + a.name + "\" has the wrong size");
        m->attributes.push_back(std::move(a));
    }
    return m;
}

void write_placement(Writer& w, const Placement& p) {
    w.pod(p.xf);
    w.vec(p.motion);
}

Placement read_placement(Reader& r) {
    Placement p;
    p.xf = r.pod<glm::mat4>();
    p.motion = r.vec<glm::mat4>();
    return p;
}

}  // namespace

std::string serialize(const CachedOutput& out) {
    const FrameGeometry& g = out.geometry;
    // Mesh table: each distinct mesh once, in first-use order.
    std::map<const TriangleMesh*, uint64_t> index;
    std::vector<const TriangleMesh*> table;
    auto ref = [&](const std::shared_ptr<const TriangleMesh>& m) -> uint64_t {
        if (!m) return ~0ull;
        auto [it, added] = index.emplace(m.get(), table.size());
        if (added) table.push_back(m.get());
        return it->second;
    };
    for (const auto& o : g.meshes) ref(o.mesh);
    for (const auto& s : g.instances)
        for (const auto& p : s.prototypes) ref(p.mesh);

    Writer w;
    w.u64(table.size());
    for (const TriangleMesh* m : table) write_mesh(w, *m);
    w.u64(g.meshes.size());
    for (const auto& o : g.meshes) {
        w.str(o.name);
        w.u64(ref(o.mesh));
        write_placement(w, o.placement);
        w.str(o.material);
        w.pod(o.object_id);
        w.pod(uint8_t(o.visible));
    }
    w.u64(g.spheres.size());
    for (const auto& s : g.spheres) {
        w.str(s.name);
        w.vec(s.xyzr);
        w.str(s.material);
        w.pod(s.object_id);
    }
    w.u64(g.instances.size());
    for (const auto& s : g.instances) {
        w.str(s.name);
        w.u64(s.prototypes.size());
        for (const auto& p : s.prototypes) {
            w.u64(ref(p.mesh));
            w.str(p.material);
        }
        w.vec(s.prototype_ids);
        w.pod(s.motion_steps);
        w.vec(s.transforms);
        w.pod(s.object_id);
    }
    w.vec(out.mesh_sources);
    w.u64(out.stats.size());
    for (const auto& [k, v] : out.stats) {
        w.str(k);
        w.pod(v);
    }
    return std::move(w.bytes);
}

CachedOutput deserialize(const std::string& payload) {
    Reader r(payload);
    CachedOutput out;
    FrameGeometry& g = out.geometry;
    std::vector<std::shared_ptr<const TriangleMesh>> table(r.count(48));
    for (auto& m : table) m = read_mesh(r);
    auto mesh = [&](uint64_t i) -> std::shared_ptr<const TriangleMesh> {
        if (i == ~0ull) return nullptr;
        if (i >= table.size()) throw std::runtime_error("mesh reference out of range");
        return table[i];
    };
    g.meshes.resize(r.count(8 + 8 + 64 + 8 + 8 + 4 + 1));
    for (auto& o : g.meshes) {
        o.name = r.str();
        o.mesh = mesh(r.u64());
        o.placement = read_placement(r);
        o.material = r.str();
        o.object_id = r.pod<uint32_t>();
        o.visible = r.pod<uint8_t>() != 0;
    }
    g.spheres.resize(r.count(8 + 8 + 8 + 4));
    for (auto& s : g.spheres) {
        s.name = r.str();
        s.xyzr = r.vec<glm::vec4>();
        s.material = r.str();
        s.object_id = r.pod<uint32_t>();
    }
    g.instances.resize(r.count(8 + 8 + 8 + 4 + 8 + 4));
    for (auto& s : g.instances) {
        s.name = r.str();
        s.prototypes.resize(r.count(16));
        for (auto& p : s.prototypes) {
            p.mesh = mesh(r.u64());
            p.material = r.str();
        }
        s.prototype_ids = r.vec<uint32_t>();
        s.motion_steps = r.pod<uint32_t>();
        s.transforms = r.vec<glm::mat4>();
        s.object_id = r.pod<uint32_t>();
        if (s.motion_steps == 0 || s.transforms.size() != s.prototype_ids.size() * s.motion_steps)
            throw std::runtime_error("instance set \"" + s.name + "\": transform count does not match");
        for (uint32_t id : s.prototype_ids)
            if (id >= s.prototypes.size()) throw std::runtime_error("instance set \"" + s.name + "\": bad prototype id");
    }
    out.mesh_sources = r.vec<int32_t>();
    out.stats.resize(r.count(16));
    for (auto& [k, v] : out.stats) {
        k = r.str();
        v = r.pod<double>();
    }
    if (!r.at_end()) throw std::runtime_error("trailing bytes after the payload");
    return out;
}

}  // namespace snowfx::cache
