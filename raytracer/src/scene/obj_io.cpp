// Wavefront OBJ import (v, vn, vt, f with v, v/t, v//n, v/t/n and negative
// indices; polygons as fans; o, g, s, usemtl, mtllib, l, p ignored) and export.
#include "scene/mesh_io.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <unordered_map>

namespace snowfx {

namespace {

struct Line {
    const char* p;
    const char* end;
    size_t number;
    const std::string& file;

    [[noreturn]] void fail(const std::string& what) const {
        throw InputError(file + ": line " + std::to_string(number) + ": " + what);
    }
    void skip_space() {
        while (p < end && (*p == ' ' || *p == '\t' || *p == '\r')) ++p;
    }
    bool done() {
        skip_space();
        return p >= end;
    }
    std::string token() const {
        const char* e = p;
        while (e < end && *e != ' ' && *e != '\t' && *e != '\r') ++e;
        return std::string(p, e);
    }
    double number_token() {
        skip_space();
        if (p >= end) fail("expected a number, got the end of the line");
        double v;
        auto r = std::from_chars(p, end, v);
        if (r.ec != std::errc() || (r.ptr < end && *r.ptr != ' ' && *r.ptr != '\t' && *r.ptr != '\r'))
            fail("expected a number, got \"" + token() + "\"");
        p = r.ptr;
        return v;
    }
};

struct Corner { int64_t v = 0, t = 0, n = 0; };  // 1-based after resolving; 0 = absent

struct CornerHash {
    size_t operator()(const Corner& c) const {
        return std::hash<int64_t>()(c.v * 0x9E3779B97F4A7C15ll ^ c.t * 0xC2B2AE3D27D4EB4Fll ^ c.n);
    }
};
bool operator==(const Corner& a, const Corner& b) { return a.v == b.v && a.t == b.t && a.n == b.n; }

}  // namespace

TriangleMesh parse_obj(std::string_view data, const std::string& name) {
    std::vector<glm::vec3> v, vn;
    std::vector<glm::vec2> vt;
    TriangleMesh m;
    std::unordered_map<Corner, uint32_t, CornerHash> vertex_of;
    bool any_t = false, any_n = false;
    std::vector<Corner> corners;  // one face
    std::vector<Corner> face_corners;  // all faces' corners, resolved after reading
    std::vector<uint32_t> face_sizes;
    size_t pos = 0, line_no = 0;
    while (pos < data.size()) {
        size_t e = data.find('\n', pos);
        if (e == std::string_view::npos) e = data.size();
        Line L{data.data() + pos, data.data() + e, ++line_no, name};
        pos = e + 1;
        L.skip_space();
        if (L.p >= L.end || *L.p == '#') continue;
        std::string key = L.token();
        L.p += key.size();
        if (key == "v") {
            glm::vec3 q;
            for (int k = 0; k < 3; ++k) q[k] = float(L.number_token());
            if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
                L.fail("vertex coordinate is not a finite number (NaN or infinite)");
            v.push_back(q);  // an optional w or colour is ignored
        } else if (key == "vn") {
            glm::vec3 q;
            for (int k = 0; k < 3; ++k) q[k] = float(L.number_token());
            if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
                L.fail("normal is not a finite number (NaN or infinite)");
            vn.push_back(q);
        } else if (key == "vt") {
            glm::vec2 q;
            q.x = float(L.number_token());
            q.y = L.done() ? 0.0f : float(L.number_token());
            vt.push_back(q);
        } else if (key == "f") {
            uint32_t count = 0;
            while (!L.done()) {
                Corner c;
                int64_t* fields[3] = {&c.v, &c.t, &c.n};
                const size_t counts[3] = {v.size(), vt.size(), vn.size()};
                const char* names[3] = {"vertex", "texture coordinate", "normal"};
                for (int f = 0; f < 3; ++f) {
                    if (f > 0) {
                        if (L.p >= L.end || *L.p != '/') break;
                        ++L.p;
                    }
                    if (f > 0 && (L.p >= L.end || *L.p == '/' || *L.p == ' ' || *L.p == '\t' || *L.p == '\r')) continue;
                    int64_t idx;
                    auto r = std::from_chars(L.p, L.end, idx);
                    if (r.ec != std::errc() || idx == 0) L.fail("bad face corner \"" + L.token() + "\"");
                    L.p = r.ptr;
                    // Negative indices count back from the latest element.
                    int64_t resolved = idx < 0 ? int64_t(counts[f]) + idx + 1 : idx;
                    if (resolved < 1 || resolved > int64_t(counts[f]))
                        L.fail(std::string(names[f]) + " index " + std::to_string(idx) + " out of range (" +
                               std::to_string(counts[f]) + " defined so far)");
                    *fields[f] = resolved;
                }
                if (L.p < L.end && *L.p != ' ' && *L.p != '\t' && *L.p != '\r') L.fail("bad face corner \"" + L.token() + "\"");
                any_t = any_t || c.t != 0;
                any_n = any_n || c.n != 0;
                face_corners.push_back(c);
                ++count;
            }
            if (count < 3) L.fail("a face needs at least 3 vertices, got " + std::to_string(count));
            face_sizes.push_back(count);
        }
        // Other statements (o, g, s, usemtl, mtllib, l, p, vp ...) carry nothing we render.
    }
    // One output vertex per distinct (v, vt, vn) corner.
    size_t at = 0;
    for (uint32_t size : face_sizes) {
        uint32_t first = 0, prev = 0;
        for (uint32_t k = 0; k < size; ++k) {
            const Corner& c = face_corners[at++];
            auto [it, inserted] = vertex_of.try_emplace(c, uint32_t(m.positions.size()));
            if (inserted) {
                m.positions.push_back(v[size_t(c.v - 1)]);
                if (any_n) m.normals.push_back(c.n ? vn[size_t(c.n - 1)] : glm::vec3(0));
                if (any_t) m.uvs.push_back(c.t ? vt[size_t(c.t - 1)] : glm::vec2(0));
            }
            if (k == 0) first = it->second;
            else if (k >= 2) m.indices.insert(m.indices.end(), {first, prev, it->second});
            prev = it->second;
        }
    }
    if (face_sizes.empty() && !v.empty()) m.positions = v;  // a point cloud: keep the vertices
    return m;
}

std::string format_obj(const TriangleMesh& m) {
    size_t n = m.positions.size();
    bool normals = m.normals.size() == n && n > 0, uvs = m.uvs.size() == n && n > 0;
    std::string out = "# written by snowfx\n";
    out.reserve(n * 80 + m.indices.size() * 12);
    char buf[128];
    for (auto& p : m.positions) {
        std::snprintf(buf, sizeof buf, "v %.9g %.9g %.9g\n", p.x, p.y, p.z);
        out += buf;
    }
    if (uvs)
        for (auto& t : m.uvs) {
            std::snprintf(buf, sizeof buf, "vt %.9g %.9g\n", t.x, t.y);
            out += buf;
        }
    if (normals)
        for (auto& q : m.normals) {
            std::snprintf(buf, sizeof buf, "vn %.9g %.9g %.9g\n", q.x, q.y, q.z);
            out += buf;
        }
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        out += 'f';
        for (int k = 0; k < 3; ++k) {
            uint32_t i = m.indices[t * 3 + size_t(k)] + 1;
            if (uvs && normals) std::snprintf(buf, sizeof buf, " %u/%u/%u", i, i, i);
            else if (uvs) std::snprintf(buf, sizeof buf, " %u/%u", i, i);
            else if (normals) std::snprintf(buf, sizeof buf, " %u//%u", i, i);
            else std::snprintf(buf, sizeof buf, " %u", i);
            out += buf;
        }
        out += '\n';
    }
    return out;
}

}  // namespace snowfx
