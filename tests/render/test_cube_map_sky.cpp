// The Preetham "sky" light (a cube map, cube_map.h) in a render: a
// Lambertian plane under the sky alone shows a/π · E, with E = ∫ L cos θ dω
// over the upper hemisphere integrated from the cube map's own lookups. Light
// sampling and BSDF-sampled rays escaping to the sky are weighted by MIS with
// the light's pdf: an inconsistent sample()/pdf() pair would bias the mean.
#include "render_fixture.h"
#include "snowfx/common/constants.h"

#include "render/lights/cube_map.h"
#include "render/lights/light_sky.h"

#include <cmath>

using namespace snowfx;
using namespace snowfx::test;

TEST(CubeMapSky, LambertianPlaneUnderThePreethamSky) {
    const double a = 0.7;
    TestScene t = plane_scene(a);
    t.light("sky").set("model", std::string("preetham"));  // no sun light: the sun at 45° towards +z

    // The light's cube map (light_sky.cpp: 6 × 64², default parameters).
    const render::PreethamSky sky(glm::normalize(glm::vec3(0, 1, 1)), 3.0f, 1.0f, glm::vec3(0));
    const render::CubeMap map(64, 4, sky);
    // E per channel: midpoint rule on 8×8 sub-points per texel in face
    // coordinates, dω = da db / (1 + a² + b²)^{3/2}.
    const int m = 64 * 8;
    const double h = 2.0 / m;
    glm::dvec3 E(0);
    for (int f = 0; f < 6; ++f)
        for (int j = 0; j < m; ++j)
            for (int i = 0; i < m; ++i) {
                const double u = -1 + h * (i + 0.5), v = -1 + h * (j + 0.5);
                const glm::vec3 d = render::CubeMap::direction(f, float(u), float(v));
                if (d.y <= 0) continue;
                E += glm::dvec3(map.radiance(d)) * double(d.y) * (h * h / std::pow(1 + u * u + v * v, 1.5));
            }

    const render::Film film = t.render(64);
    for (int c = 0; c < 3; ++c) {
        const ImageStat s = image_stat(film, c);
        ASSERT_GT(s.se, 0);
        EXPECT_NEAR(s.mean, a / snowfx::common::kPi * E[c], 4 * s.se) << "channel " << c << ": E " << E[c];
    }
    EXPECT_EQ(film.nan_samples, 0u);
}
