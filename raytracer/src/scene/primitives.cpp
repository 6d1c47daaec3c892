#include "scene/primitives.h"

#include "snowfx/common/hash.h"
#include "snowfx/common/perlin.h"

#include <glm/gtc/constants.hpp>
#include <functional>
#include <map>
#include <stdexcept>

namespace snowfx {

namespace {

constexpr double kInf = 1e300;
using T = ParamType;
using R = ParamRow;

const std::map<std::string, ParamTable>& tables() {
    static const std::map<std::string, ParamTable> t = {
        {"plane",
         {R::number("width", T::Float, 10, 1e-6, kInf, "m", "Extent along X."),
          R::number("depth", T::Float, 10, 1e-6, kInf, "m", "Extent along Z."),
          R::number("segments", T::Int, 1, 1, 4096, "", "Subdivisions along each side.")}},
        {"box", {R::bounded_vec3("size", T::Vec3, {1, 1, 1}, 1e-6, kInf, "m", "Edge lengths along X, Y, Z.")}},
        {"sphere",
         {R::number("radius", T::Float, 0.5, 1e-6, kInf, "m", "Radius."),
          R::number("segments", T::Int, 64, 3, 4096, "", "Divisions around Y."),
          R::number("rings", T::Int, 32, 2, 4096, "", "Divisions from pole to pole.")}},
        {"cylinder",
         {R::number("radius", T::Float, 0.5, 1e-6, kInf, "m", "Radius of the bottom."),
          R::number("height", T::Float, 1, 1e-6, kInf, "m", "Height along Y."),
          R::number("top_scale", T::Float, 1, 0, 1e6, "", "Top radius / bottom radius (0: cone)."),
          R::number("segments", T::Int, 48, 3, 4096, "", "Divisions around Y."),
          R::number("caps", T::Bool, 1, 0, 1, "", "Close the ends."),
          R::number("smooth", T::Bool, 1, 0, 1, "", "Smooth side normals (false: faceted, for prisms).")}},
        {"terrain",
         {R::number("width", T::Float, 20, 1e-6, kInf, "m", "Extent along X."),
          R::number("depth", T::Float, 20, 1e-6, kInf, "m", "Extent along Z."),
          R::number("resolution", T::Int, 128, 1, 8192, "", "Grid cells along each side."),
          R::number("height", T::Float, 1, 0, kInf, "m", "Height amplitude of the fBm."),
          R::number("frequency", T::Float, 0.15, 1e-9, kInf, "1/m", "Base frequency of the height noise."),
          R::number("octaves", T::Int, 5, 1, 16, "", "Octaves of the height noise."),
          R::number("lacunarity", T::Float, 2, 1, 8, "", "Frequency ratio between octaves."),
          R::number("gain", T::Float, 0.5, 0, 1, "", "Amplitude ratio between octaves."),
          R::number("seed", T::Int, 1, 0, 9e15, "", "Noise seed."),
          R::bounded_vec3("color_a", T::Color, {0.16, 0.13, 0.1}, 0, 1, "", "Colour where the colour noise is low."),
          R::bounded_vec3("color_b", T::Color, {0.3, 0.27, 0.2}, 0, 1, "", "Colour where the colour noise is high."),
          R::number("color_frequency", T::Float, 0.4, 1e-9, kInf, "1/m", "Frequency of the colour noise."),
          R::number("color_octaves", T::Int, 3, 1, 16, "", "Octaves of the colour noise.")}},
    };
    return t;
}

void add_quad(TriangleMesh& m, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
    m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
}

TriangleMesh make_grid(double width, double depth, int n, const std::function<double(double, double)>& height) {
    TriangleMesh m;
    uint32_t row = uint32_t(n + 1);
    std::vector<double> h(size_t(row) * row);
    for (uint32_t j = 0; j <= uint32_t(n); ++j)
        for (uint32_t i = 0; i <= uint32_t(n); ++i) {
            double x = (double(i) / n - 0.5) * width, z = (double(j) / n - 0.5) * depth;
            h[j * row + i] = height ? height(x, z) : 0.0;
            m.positions.emplace_back(x, h[j * row + i], z);
            m.uvs.emplace_back(float(i) / n, float(j) / n);
        }
    double dx = width / n, dz = depth / n;
    for (uint32_t j = 0; j <= uint32_t(n); ++j)
        for (uint32_t i = 0; i <= uint32_t(n); ++i) {
            // Central differences (one-sided at the border).
            uint32_t i0 = i ? i - 1 : i, i1 = i < uint32_t(n) ? i + 1 : i;
            uint32_t j0 = j ? j - 1 : j, j1 = j < uint32_t(n) ? j + 1 : j;
            double gx = (h[j * row + i1] - h[j * row + i0]) / ((i1 - i0) * dx);
            double gz = (h[j1 * row + i] - h[j0 * row + i]) / ((j1 - j0) * dz);
            m.normals.push_back(glm::normalize(glm::vec3(float(-gx), 1.0f, float(-gz))));
        }
    // Counter-clockwise seen from +Y.
    for (uint32_t j = 0; j < uint32_t(n); ++j)
        for (uint32_t i = 0; i < uint32_t(n); ++i) {
            uint32_t a = j * row + i;
            add_quad(m, a, a + row, a + row + 1, a + 1);
        }
    return m;
}

TriangleMesh make_box(glm::dvec3 size) {
    TriangleMesh m;
    glm::vec3 h = glm::vec3(size) * 0.5f;
    for (int axis = 0; axis < 3; ++axis)
        for (int sign = -1; sign <= 1; sign += 2) {
            glm::vec3 n(0);
            n[axis] = float(sign);
            glm::vec3 u(0), v(0);
            u[(axis + 1) % 3] = 1;
            v[(axis + 2) % 3] = 1;
            if (sign < 0) std::swap(u, v);  // keep u x v = n
            uint32_t base = uint32_t(m.positions.size());
            const float cu[4] = {-1, 1, 1, -1}, cv[4] = {-1, -1, 1, 1};
            for (int k = 0; k < 4; ++k) {
                m.positions.push_back((n + u * cu[k] + v * cv[k]) * h);
                m.normals.push_back(n);
                m.uvs.emplace_back(0.5f * (cu[k] + 1), 0.5f * (cv[k] + 1));
            }
            add_quad(m, base, base + 1, base + 2, base + 3);
        }
    return m;
}

TriangleMesh make_sphere(double r, int segments, int rings) {
    TriangleMesh m;
    const double pi = glm::pi<double>();
    for (int j = 0; j <= rings; ++j) {
        double theta = pi * j / rings;
        for (int i = 0; i <= segments; ++i) {
            double phi = 2 * pi * i / segments;
            glm::vec3 n(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                        float(-std::sin(theta) * std::sin(phi)));
            m.positions.push_back(n * float(r));
            m.normals.push_back(n);
            m.uvs.emplace_back(float(i) / segments, 1.0f - float(j) / rings);
        }
    }
    uint32_t row = uint32_t(segments + 1);
    for (uint32_t j = 0; j < uint32_t(rings); ++j)
        for (uint32_t i = 0; i < uint32_t(segments); ++i) {
            uint32_t a = j * row + i, b = a + row;
            if (j != 0) m.indices.insert(m.indices.end(), {a, b, a + 1});
            if (j + 1 != uint32_t(rings)) m.indices.insert(m.indices.end(), {a + 1, b, b + 1});
        }
    return m;
}

TriangleMesh make_cylinder(double r, double height, double top_scale, int segments, bool caps, bool smooth) {
    TriangleMesh m;
    const double pi = glm::pi<double>();
    float y0 = float(-height / 2), y1 = float(height / 2), rt = float(r * top_scale);
    // Side normal tilts outward-up when the top is narrower.
    float slope = float((r - r * top_scale) / height);
    auto ring_dir = [&](double a) { return glm::vec3(float(std::cos(a)), 0.0f, float(-std::sin(a))); };
    auto side_normal = [&](glm::vec3 d) { return glm::normalize(glm::vec3(d.x, slope, d.z)); };
    if (smooth) {
        for (int i = 0; i <= segments; ++i) {
            glm::vec3 d = ring_dir(2 * pi * i / segments);
            m.positions.push_back(d * float(r) + glm::vec3(0, y0, 0));
            m.positions.push_back(d * rt + glm::vec3(0, y1, 0));
            m.normals.push_back(side_normal(d));
            m.normals.push_back(side_normal(d));
            m.uvs.emplace_back(float(i) / segments, 0.0f);
            m.uvs.emplace_back(float(i) / segments, 1.0f);
        }
        for (uint32_t i = 0; i < uint32_t(segments); ++i) add_quad(m, 2 * i, 2 * i + 2, 2 * i + 3, 2 * i + 1);
    } else {
        for (int i = 0; i < segments; ++i) {
            glm::vec3 d0 = ring_dir(2 * pi * i / segments), d1 = ring_dir(2 * pi * (i + 1) / segments);
            glm::vec3 n = side_normal(glm::normalize(d0 + d1));
            uint32_t base = uint32_t(m.positions.size());
            m.positions.insert(m.positions.end(), {d0 * float(r) + glm::vec3(0, y0, 0), d1 * float(r) + glm::vec3(0, y0, 0),
                                                   d1 * rt + glm::vec3(0, y1, 0), d0 * rt + glm::vec3(0, y1, 0)});
            for (int k = 0; k < 4; ++k) m.normals.push_back(n);
            m.uvs.insert(m.uvs.end(), {{float(i) / segments, 0}, {float(i + 1) / segments, 0},
                                       {float(i + 1) / segments, 1}, {float(i) / segments, 1}});
            add_quad(m, base, base + 1, base + 2, base + 3);
        }
    }
    if (caps) {
        for (int top = 0; top < 2; ++top) {
            float rr = top ? rt : float(r);
            if (rr <= 0) continue;  // a cone has no top cap
            glm::vec3 n(0, top ? 1.0f : -1.0f, 0);
            uint32_t centre = uint32_t(m.positions.size());
            m.positions.emplace_back(0, top ? y1 : y0, 0);
            m.normals.push_back(n);
            m.uvs.emplace_back(0.5f, 0.5f);
            for (int i = 0; i < segments; ++i) {
                glm::vec3 d = ring_dir(2 * pi * i / segments);
                m.positions.push_back(d * rr + glm::vec3(0, top ? y1 : y0, 0));
                m.normals.push_back(n);
                m.uvs.emplace_back(0.5f + 0.5f * d.x, 0.5f + 0.5f * d.z);
            }
            for (uint32_t i = 0; i < uint32_t(segments); ++i) {
                uint32_t a = centre + 1 + i, b = centre + 1 + (i + 1) % uint32_t(segments);
                if (top) m.indices.insert(m.indices.end(), {centre, a, b});
                else m.indices.insert(m.indices.end(), {centre, b, a});
            }
        }
    }
    return m;
}

TriangleMesh make_terrain(const ParamSet& p) {
    const common::Perlin<double> height_noise(uint64_t(p.get_int("seed")));
    // The colour uses its own permutation and octaves (not correlated with altitude).
    const common::Perlin<double> color_noise(uint64_t(p.get_int("seed")) * common::kSplitMixGamma + 0x632BE59BD9B4E019ull);
    double amp = p.get_float("height"), f = p.get_float("frequency"), lac = p.get_float("lacunarity"),
           gain = p.get_float("gain");
    int oct = int(p.get_int("octaves"));
    TriangleMesh m = make_grid(p.get_float("width"), p.get_float("depth"), int(p.get_int("resolution")),
                               [&](double x, double z) { return amp * height_noise.fbm(x * f, 0.5, z * f, oct, lac, gain); });
    glm::dvec3 ca = p.get_vec3("color_a"), cb = p.get_vec3("color_b");
    double cf = p.get_float("color_frequency");
    int coct = int(p.get_int("color_octaves"));
    VertexAttribute color{"color", 3, {}};
    color.data.reserve(m.positions.size() * 3);
    for (auto& v : m.positions) {
        double t = glm::clamp(0.5 + 0.9 * color_noise.fbm(v.x * cf, 0.25, v.z * cf, coct), 0.0, 1.0);
        glm::dvec3 c = glm::mix(ca, cb, t);
        color.data.insert(color.data.end(), {float(c.x), float(c.y), float(c.z)});
    }
    m.attributes.push_back(std::move(color));
    return m;
}

}  // namespace

std::vector<std::string> primitive_kinds() {
    std::vector<std::string> k;
    for (auto& [name, t] : tables()) k.push_back(name);
    return k;
}

const ParamTable* primitive_params(const std::string& kind) {
    auto it = tables().find(kind);
    return it == tables().end() ? nullptr : &it->second;
}

PrimitiveSize primitive_size(const std::string& kind, const ParamSet& p) {
    PrimitiveSize s;  // floats per vertex: position 3, normal 3, uv 2 (+ terrain colour 3)
    auto grid = [&](double n) { s.vertices = (n + 1) * (n + 1), s.triangles = 2 * n * n; };
    if (kind == "plane") grid(double(p.get_int("segments")));
    else if (kind == "terrain") grid(double(p.get_int("resolution"))), s.floats_per_vertex = 11;
    else if (kind == "sphere") {
        const double seg = double(p.get_int("segments")), rings = double(p.get_int("rings"));
        s.vertices = (seg + 1) * (rings + 1), s.triangles = 2 * seg * rings;
    } else if (kind == "cylinder") {
        const double seg = double(p.get_int("segments"));
        s.vertices = 6 * (seg + 1) + 2, s.triangles = 4 * seg;
    } else s.vertices = 24, s.triangles = 12;  // box
    return s;
}

TriangleMesh make_primitive(const std::string& kind, const ParamSet& p) {
    TriangleMesh m;
    if (kind == "plane")
        m = make_grid(p.get_float("width"), p.get_float("depth"), int(p.get_int("segments")), nullptr);
    else if (kind == "box") m = make_box(p.get_vec3("size"));
    else if (kind == "sphere") m = make_sphere(p.get_float("radius"), int(p.get_int("segments")), int(p.get_int("rings")));
    else if (kind == "cylinder")
        m = make_cylinder(p.get_float("radius"), p.get_float("height"), p.get_float("top_scale"),
                          int(p.get_int("segments")), p.get_bool("caps"), p.get_bool("smooth"));
    else if (kind == "terrain") m = make_terrain(p);
    else throw std::invalid_argument("make_primitive: unknown kind \"" + kind + "\"");
    m.name = kind;
    return m;
}

}  // namespace snowfx
