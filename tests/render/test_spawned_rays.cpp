// Rays leaving a surface neither re-hit their own face nor miss a
// neighbouring one, whatever the coordinates. Cubes and spheres (meshes and
// sphere points) are placed with a face / pole in each coordinate plane
// (x = 0, y = 0, z = 0), a hair off it (±1e-6), at a generic place and far
// from the origin (1e4 m), and turned by random rotations at the scales of
// a grain, an object and a building; static, instanced and moving (the walk
// scene of a static mesh being its own). From hits
// found by rays arriving from outside:
//   - rays spawned outward escape (closest hit and occlusion);
//   - rays spawned inward reach the far side (not their own triangle) at the
//     distance an exact double-precision intersection gives;
//   - the walk tracer's first ray from the entry point does the same.
#include "render/geometry/embree_scene.h"
#include "render_fixture.h"
#include "snowfx/common/constants.h"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cstdio>
#include <random>

using namespace snowfx;
using namespace snowfx::render;

namespace {

enum class Shape { Cube, MeshSphere, SpherePoint };
constexpr int kSegments = 128;  // of the mesh sphere: facets of 2.8 deg
enum class Kind { Static, Instanced, Moving };
const char* name(Shape s) { return s == Shape::Cube ? "cube" : s == Shape::MeshSphere ? "mesh sphere" : "sphere point"; }
const char* name(Kind k) { return k == Kind::Static ? "static" : k == Kind::Instanced ? "instanced" : "moving"; }

// Unit cube [-0.5, 0.5]^3 with outward winding.
std::shared_ptr<TriangleMesh> cube() {
    auto m = std::make_shared<TriangleMesh>();
    for (int i = 0; i < 8; ++i) m->positions.push_back({i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f});
    const uint32_t f[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (auto& q : f) m->indices.insert(m->indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
    return m;
}

struct Pose {
    glm::vec3 centre{0.0f};
    glm::mat3 rotation{1.0f};
    float scale = 1;
    glm::dvec3 probe{0, 1, 0};  // world direction of the face / pole the rays arrive at
    std::string label;
};

// A unit-size shape whose +axis face (pole) lies at coordinate `face`, its
// other centre coordinates at `others`.
Pose axis_aligned(int axis, double face, double others) {
    Pose p;
    glm::dvec3 c(others);
    c[axis] = face - 0.5;
    p.centre = glm::vec3(c);
    p.probe = glm::dvec3(0);
    p.probe[axis] = 1;
    char buf[96];
    std::snprintf(buf, sizeof buf, "face in plane %c = %g, other coordinates %g", "xyz"[axis], face, others);
    p.label = buf;
    return p;
}

Pose rotated(std::mt19937_64& rng, float scale, double far) {
    std::normal_distribution<double> N;
    Pose p;
    glm::dvec3 axis(N(rng), N(rng), N(rng));
    const glm::dmat4 r = glm::rotate(glm::dmat4(1), 6.283 * std::uniform_real_distribution<double>(0, 1)(rng), glm::normalize(axis));
    p.rotation = glm::mat3(glm::dmat3(r));
    p.scale = scale;
    p.centre = glm::vec3(glm::dvec3(far) + double(scale) * glm::dvec3(0.13, -0.21, 0.07));
    p.probe = glm::normalize(glm::dvec3(N(rng), N(rng), N(rng)));
    char buf[96];
    std::snprintf(buf, sizeof buf, "rotated, size %g m, %g m from the origin", scale, far);
    p.label = buf;
    return p;
}

glm::mat4 transform(const Pose& p) {
    glm::mat4 xf(p.rotation * p.scale);
    xf[3] = glm::vec4(p.centre, 1);
    return xf;
}

// The frame geometry and the shape's world triangles in double (as the renderer holds them).
struct Scene {
    FrameGeometry g;
    std::vector<glm::dvec3> tri;  // 3 per triangle
    glm::dvec3 centre{0.0};
    double radius = 0.5;          // spheres
    double r_min = 0, r_max = 0;  // mesh sphere: of its vertices as placed (a float world rounds them)
};

Scene build(Shape s, Kind k, const Pose& p) {
    Scene sc;
    const glm::mat4 xf = transform(p);
    sc.centre = glm::dvec3(p.centre);
    sc.radius = 0.5 * p.scale;
    if (s == Shape::SpherePoint) {
        SphereSet ss;
        ss.name = "shape";
        ss.xyzr = {glm::vec4(p.centre, 0.5f * p.scale)};
        sc.g.spheres.push_back(ss);
        return sc;
    }
    auto mesh = s == Shape::Cube ? cube() : test::uv_sphere(0.5f, kSegments);
    for (uint32_t i : mesh->indices) {
        const glm::vec3 v = mesh->positions[i];
        // Static meshes are baked to float world positions; the others transformed exactly.
        sc.tri.push_back(k == Kind::Static ? glm::dvec3(glm::vec3(xf * glm::vec4(v, 1)))
                                           : glm::dvec3(glm::dmat4(xf) * glm::dvec4(v, 1)));
    }
    sc.r_min = 1e300;
    for (const glm::dvec3& v : sc.tri) {
        sc.r_min = std::min(sc.r_min, glm::length(v - sc.centre));
        sc.r_max = std::max(sc.r_max, glm::length(v - sc.centre));
    }
    if (k == Kind::Instanced) {
        InstanceSet is;
        is.name = "shape";
        is.prototypes = {{mesh, ""}};
        is.prototype_ids = {0};
        is.transforms = {xf};
        sc.g.instances.push_back(is);
    } else {
        MeshObject mo;
        mo.name = "shape";
        mo.mesh = mesh;
        if (k == Kind::Static) mo.placement.xf = xf;
        else mo.placement.motion = {xf, xf};
        sc.g.meshes.push_back(mo);
    }
    return sc;
}

// Where o + t d (d unit) leaves the shape, not on triangle `skip`: [t_lo, t_hi] and |cos| there.
// Cube: exact, in double. Mesh sphere: between the sphere through its farthest vertex and the
// one inside its facets (as far in as its nearest vertex, less a facet's sagitta). Sphere point:
// exact.
bool exact_exit(const Scene& sc, Shape s, const glm::dvec3& o, const glm::dvec3& d, uint32_t skip, double* t_lo,
                double* t_hi, double* cos_exit) {
    if (s != Shape::Cube) {
        const double r = s == Shape::MeshSphere ? sc.r_max : sc.radius;
        auto far_root = [&](double R, double* t) {
            const glm::dvec3 oc = o - sc.centre;
            const double b = glm::dot(oc, d), c = glm::dot(oc, oc) - R * R, disc = b * b - c;
            if (disc < 0) return false;
            *t = -b + std::sqrt(disc);
            return *t > 0;
        };
        if (!far_root(r, t_hi)) return false;
        *cos_exit = std::abs(glm::dot(glm::normalize(o + *t_hi * d - sc.centre), d));
        *t_lo = *t_hi;
        if (s == Shape::MeshSphere && !far_root(sc.r_min * std::cos(1.5 * snowfx::common::kPi / kSegments), t_lo)) *t_lo = 0;
        return true;
    }
    bool found = false;
    for (uint32_t k = 0; 3 * k < sc.tri.size(); ++k) {
        if (k == skip) continue;
        const glm::dvec3 a = sc.tri[3 * k], e1 = sc.tri[3 * k + 1] - a, e2 = sc.tri[3 * k + 2] - a;
        const glm::dvec3 pv = glm::cross(d, e2);
        const double det = glm::dot(e1, pv);
        if (det == 0) continue;
        const glm::dvec3 tv = o - a;
        const double u = glm::dot(tv, pv) / det;
        const glm::dvec3 qv = glm::cross(tv, e1);
        const double v = glm::dot(d, qv) / det, tt = glm::dot(e2, qv) / det;
        if (u < -1e-12 || v < -1e-12 || u + v > 1 + 1e-12 || tt <= 0) continue;
        if (!found || tt < *t_lo) {
            *t_lo = *t_hi = tt;
            *cos_exit = std::abs(glm::dot(glm::normalize(glm::cross(e1, e2)), d));
            found = true;
        }
    }
    return found;
}

struct Failures {
    int hits = 0, escape = 0, occluded = 0, inward = 0, walk = 0;
    std::string first;  // what the first failure saw
    int total() const { return escape + occluded + inward + walk; }
};

Failures probe(Shape s, Kind k, const Pose& p, int n, uint64_t seed) {
    const Scene sc = build(s, k, p);
    const RenderGeometry geo(sc.g, [](const std::string&, const std::string&) { return 0; }, [](int) { return true; });
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> U(0, 1);
    auto frame = [](const glm::dvec3& n, glm::dvec3* a, glm::dvec3* b) {
        *a = glm::normalize(glm::cross(n, std::abs(n.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0)));
        *b = glm::cross(n, *a);
    };
    // Directions around n down to grazing (cos 1e-3).
    auto hemisphere = [&](const glm::dvec3& n) {
        const double z = std::max(1e-3, U(rng)), phi = 6.283185307179586 * U(rng), r = std::sqrt(1 - z * z);
        glm::dvec3 a, b;
        frame(n, &a, &b);
        return z * n + r * (std::cos(phi) * a + std::sin(phi) * b);
    };
    // The face / pole along the probe direction, in the shape's own frame.
    const glm::dmat3 rot(p.rotation);
    const glm::dvec3 local_probe = glm::transpose(rot) * p.probe;
    glm::dvec3 t1, t2;
    frame(local_probe, &t1, &t2);
    const double scale = p.scale;
    const double coords = glm::length(glm::dvec3(p.centre)) + scale;  // magnitude of the coordinates
    Failures f;
    auto fail = [&](int* counter, const char* what, double got, double want, double tol) {
        if (f.total() == 0) {
            char buf[200];
            std::snprintf(buf, sizeof buf, "%s: got %.9g, exact %.9g (tolerance %.3g)", what, got, want, tol);
            f.first = buf;
        }
        ++*counter;
    };
    for (int i = 0; i < n; ++i) {
        // Half the rays within a few facets of the face's centre / the pole, where a face in a
        // coordinate plane has its smallest coordinates.
        const double spread = i % 2 ? 1.0 : 0.03;
        glm::dvec3 local;
        if (s == Shape::Cube) {
            // On the face the probe points at most: its largest component's axis.
            int a = 0;
            for (int c = 1; c < 3; ++c)
                if (std::abs(local_probe[c]) > std::abs(local_probe[a])) a = c;
            local = glm::dvec3(0);
            local[a] = local_probe[a] > 0 ? 0.5 : -0.5;
            local[(a + 1) % 3] = spread * 0.45 * (2 * U(rng) - 1);
            local[(a + 2) % 3] = spread * 0.45 * (2 * U(rng) - 1);
        } else {
            local = 0.5 * glm::normalize(local_probe + spread * 0.6 * ((2 * U(rng) - 1) * t1 + (2 * U(rng) - 1) * t2));
        }
        const glm::dvec3 target = glm::dvec3(p.centre) + scale * (rot * local);
        Ray cam;
        cam.o = glm::vec3(target + 2 * scale * glm::normalize(rot * local));
        cam.d = glm::vec3(glm::normalize(target - glm::dvec3(cam.o)));
        cam.time = 0.5f;
        SurfaceHit h;
        if (!geo.intersect(cam, &h)) continue;
        ++f.hits;
        const uint32_t self = s == Shape::SpherePoint ? ~0u : h.prim_id;
        // Outward: nothing else in the scene.
        const glm::vec3 wo(hemisphere(glm::dvec3(h.ng)));
        SurfaceHit h2;
        if (geo.intersect(spawn_ray(h, wo), &h2)) fail(&f.escape, "outward ray hit", h2.t, 0, 0);
        if (geo.occluded(spawn_ray(h, wo))) fail(&f.occluded, "outward shadow ray occluded", 0, 0, 0);
        // Inward, in the scene: the far side.
        const glm::dvec3 wi = glm::normalize(glm::dvec3(glm::vec3(hemisphere(-glm::dvec3(h.ng)))));
        const Ray in = spawn_ray(h, glm::vec3(wi));
        double t_lo = 0, t_hi = 0, cos_exit = 1;
        const glm::dvec3 din = glm::normalize(glm::dvec3(in.d));
        if (!exact_exit(sc, s, glm::dvec3(in.o), din, self, &t_lo, &t_hi, &cos_exit)) continue;
        double tol = 32 * 6e-8 * coords * (1 + 1 / std::max(cos_exit, 1e-6));
        if (!geo.intersect(in, &h2)) fail(&f.inward, "inward ray missed", -1, t_hi, tol);
        else if ((s != Shape::SpherePoint && h2.prim_id == self) || h2.t < t_lo - tol || h2.t > t_hi + tol)
            fail(&f.inward, h2.prim_id == self ? "inward ray re-hit its triangle" : "inward ray", h2.t, t_hi, tol);
        // The walk's first ray from the entry point.
        SurfaceHit entry = h;
        if (glm::dot(entry.ng, cam.d) > 0) entry.ng = -entry.ng, entry.ns = -entry.ns;  // outward, as the integrator gives it
        const auto tracer = geo.object_tracer(entry);
        if (!tracer) {
            fail(&f.walk, "no walk tracer", 0, 0, 0);
            continue;
        }
        const glm::dvec3 start = tracer->entry_point();
        if (!exact_exit(sc, s, start, wi, self, &t_lo, &t_hi, &cos_exit)) continue;
        tol = 32 * 6e-8 * scale * (1 + 1 / std::max(cos_exit, 1e-6));  // the walk runs in the object's frame
        double t = 0;
        if (!tracer->intersect(start, wi, 1e30, true, &h2, &t)) fail(&f.walk, "walk ray missed", -1, t_hi, tol);
        else if ((s != Shape::SpherePoint && h2.prim_id == self) || t < t_lo - tol || t > t_hi + tol)
            fail(&f.walk, h2.prim_id == self ? "walk ray re-hit its triangle" : "walk ray", t, t_hi, tol);
    }
    return f;
}

}  // namespace

TEST(SpawnedRays, NeitherReHitTheirFaceNorMissTheFarSideAnywhere) {
    std::vector<Pose> placements;
    for (int axis = 0; axis < 3; ++axis)
        for (double face : {0.0, 1e-6, -1e-6, 0.37, 1e4})
            for (double others : {0.0, 1e4}) placements.push_back(axis_aligned(axis, face, others));
    std::mt19937_64 rng(5);
    // A grain near and 10 m from the origin (at 1e4 m a float cannot hold a 1 mm grain), an
    // object and a building near and far.
    const std::pair<float, double> sizes[] = {{1e-3f, 0.0}, {1e-3f, 10.0}, {1.0f, 0.0}, {1.0f, 1e4}, {100.0f, 0.0}, {100.0f, 1e4}};
    for (auto [scale, far] : sizes) placements.push_back(rotated(rng, scale, far));
    int configs = 0;
    for (Shape s : {Shape::Cube, Shape::MeshSphere, Shape::SpherePoint})
        for (Kind k : {Kind::Static, Kind::Instanced, Kind::Moving}) {
            if (s == Shape::SpherePoint && k != Kind::Static) continue;
            for (const Pose& p : placements) {
                const Failures f = probe(s, k, p, 300, uint64_t(++configs));
                EXPECT_GT(f.hits, 250) << name(s) << " " << name(k) << ", " << p.label;
                EXPECT_EQ(f.total(), 0) << name(s) << " " << name(k) << ", " << p.label << ": " << f.escape
                                        << " escapes, " << f.occluded << " occlusions, " << f.inward << " inward, "
                                        << f.walk << " walk rays failed of " << f.hits << "; first: " << f.first;
            }
        }
}
