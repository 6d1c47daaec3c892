// A render does not depend on where the object is: a thick slab, a mesh
// sphere and a sphere point of index-matched snow (isotropic, omega = 0.99)
// and of a Lambertian material, under a uniform sky, seen straight at a face
// / pole that lies in the plane x = 0, y = 0 or z = 0, a hair off it (1e-6 m)
// or 10 km from the origin (every coordinate), static, instanced and moving.
// Each pixel value is the exact one within 3 standard errors: the half-space
// value (Chandrasekhar's H-function; the walk's diffusion length, 0.6 mm, is
// far below the objects' 1 m radii) and the albedo. Before the walk's first
// ray ignored its entry triangle, a face exactly in a coordinate plane made
// every walk leave at once (Embree's robust intersector reports the face a
// ray starts in at t = -0: the slab at y = 0 rendered 0.610, -24.6 SE), 10
// km away the walk's steps (0.1 mm) were rounded to the float resolution of
// the world (1 mm: +10 to -17000 SE), and shadow rays from a mesh sphere's
// facets around its point at x = 0 found their facet again (the Lambertian
// sphere -3.9 SE).
#include "render/render_fixture.h"

#include "scene/primitives.h"

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include <cstdio>

using namespace snowfx;
using namespace snowfx::test;

namespace {

constexpr double kHalfSpacePixel = 0.752721;  // omega = 0.99, isotropic, looking straight down
constexpr double kAlbedo = 0.5;

enum class Shape { Slab, MeshSphere, SpherePoint };
enum class Kind { Static, Instanced, Moving };

std::shared_ptr<TriangleMesh> shape_mesh(Shape s, int axis) {
    const std::string kind = s == Shape::Slab ? "box" : "sphere";
    ParamSet p = default_params(*primitive_params(kind));
    if (s == Shape::Slab) {
        glm::dvec3 size(4.0);
        size[axis] = 1.0;  // 1 m thick along the axis: optical depth 1e4
        p.set("size", size);
    } else {
        p.set("radius", 1.0);
        p.set("segments", int64_t(128));
        p.set("rings", int64_t(64));
    }
    return std::make_shared<TriangleMesh>(make_primitive(kind, p));
}

struct Case {
    Shape shape;
    Kind kind;
    int axis;
    double face;    // coordinate of the face / pole along the axis
    double others;  // the other coordinates of the object's centre
};

std::string label(const Case& c, bool snow) {
    const char* shapes[] = {"slab", "mesh sphere", "sphere point"};
    const char* kinds[] = {"static", "instanced", "moving"};
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s %s %s, face in plane %c = %g, other coordinates %g", snow ? "snow" : "diffuse",
                  kinds[int(c.kind)], shapes[int(c.shape)], "xyz"[c.axis], c.face, c.others);
    return buf;
}

ImageStat render_case(const Case& c, bool snow) {
    TestScene t(8, 8);
    const double half = c.shape == Shape::Slab ? 0.5 : 1.0;
    glm::dvec3 centre(c.others), dir(0.0), up(0.0);
    centre[c.axis] = c.face - half;
    dir[c.axis] = 1;
    up[(c.axis + 1) % 3] = 1;
    glm::dvec3 face = centre + half * dir;
    face[c.axis] = c.face;
    t.scene.camera.position = face + 1.5 * dir;
    t.scene.camera.look_at = face;
    t.scene.camera.up = up;
    t.scene.camera.fov = 0.02;  // every pixel within 0.6 deg of the axis
    t.scene.render.max_depth = 8;
    ParamSet& m = t.material("object", snow ? "snow" : "diffuse");
    if (snow) {
        m.set("mode", std::string("coefficients"));
        m.set("sigma_t", glm::dvec3(1e4));
        m.set("albedo", glm::dvec3(0.99));
        m.set("g", 0.0);
        m.set("specular", 0.0);
    } else {
        m.set("color", constant_texture(glm::dvec3(kAlbedo)));
    }
    t.light("sky");
    const glm::vec3 cf(centre);
    if (c.shape == Shape::SpherePoint) {
        SphereSet s;
        s.name = "object";
        s.material = "object";
        s.object_id = 1;
        s.xyzr = {glm::vec4(cf, 1.0f)};
        t.geometry.spheres.push_back(s);
    } else {
        const auto mesh = shape_mesh(c.shape, c.axis);
        const glm::mat4 xf = glm::translate(glm::mat4(1), cf);
        if (c.kind == Kind::Instanced) {
            InstanceSet is;
            is.name = "object";
            is.prototypes = {{mesh, "object"}};
            is.prototype_ids = {0};
            is.transforms = {xf};
            is.object_id = 1;
            t.geometry.instances.push_back(is);
        } else {
            t.mesh(mesh, "object", xf);
            if (c.kind == Kind::Moving) t.geometry.meshes.back().placement.motion = {xf, xf};
        }
    }
    return image_stat(t.render(128, 11), 0);
}

// Every material, kind, plane and place for one shape; the worst deviation in standard errors.
double check_every_placement(Shape s) {
    double worst = 0;
    for (bool snow : {true, false})
        for (Kind k : {Kind::Static, Kind::Instanced, Kind::Moving}) {
            if (s == Shape::SpherePoint && k != Kind::Static) continue;
            for (int axis = 0; axis < 3; ++axis)
                for (double face : {0.0, 1e-6, 1e4}) {
                    const Case c{s, k, axis, face, face == 1e4 ? 1e4 : 0.0};
                    const double exact = snow ? kHalfSpacePixel : kAlbedo;
                    const ImageStat st = render_case(c, snow);
                    EXPECT_LT(st.se, 0.01) << label(c, snow);
                    EXPECT_NEAR(st.mean, exact, 3 * st.se + 1e-6)
                        << label(c, snow) << ": " << (st.mean - exact) / std::max(st.se, 1e-12) << " SE off";
                    worst = std::max(worst, std::abs(st.mean - exact) / std::max(st.se, 1e-12));
                }
        }
    return worst;
}

}  // namespace

TEST(WalkPlacement, SlabPixelIsExactInEveryCoordinatePlaneAndFarAway) {
    RecordProperty("worst_deviation_se", std::to_string(check_every_placement(Shape::Slab)));
}

TEST(WalkPlacement, MeshSpherePixelIsExactInEveryCoordinatePlaneAndFarAway) {
    RecordProperty("worst_deviation_se", std::to_string(check_every_placement(Shape::MeshSphere)));
}

TEST(WalkPlacement, SpherePointPixelIsExactInEveryCoordinatePlaneAndFarAway) {
    RecordProperty("worst_deviation_se", std::to_string(check_every_placement(Shape::SpherePoint)));
}
