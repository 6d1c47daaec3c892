// Level of detail of particle snowfall (FrameGeometry::media), seen from one
// camera. Each instance of a particle medium's instance set is drawn
//   - as itself (its prototype mesh) while its bounding sphere spans at least
//     disc_pixels pixels on screen, so near flakes show their shape;
//   - else as one oriented disc with the same cross-section (the prototype's
//     disc, scaled; moving with the instance over the shutter), up to
//   - the haze distance: the distance at which the mean particle's bounding
//     diameter spans medium_pixels. Beyond it, within the particle box, and
//     everywhere in the medium box outside the particle box, the particles
//     are a homogeneous medium (HazeDesc): the same discs, number_density of
//     them per m³, placed independently. Where flakes are placed
//     independently and uniformly (as the snowfall generator places them),
//     its transmittance exp(−n⟨A|n·ω|⟩L) is the expected transmittance of
//     the discs, so the two paths agree on average at the switch.
// Pixel footprints use the image centre's angle per pixel (fine for the
// fields of view cameras use).
#pragma once

#include "scene/geometry.h"

#include <string>
#include <vector>

namespace snowfx::render {

struct ParticleView {
    glm::vec3 eye{0.0f};     // camera position at shutter open
    float pixel_angle = 0;   // radians per pixel at the image centre
};

// One particle medium beyond the haze distance: the region is medium_min..max
// minus (particle_min..max ∩ the ball of radius `radius` about `centre`).
struct HazeDesc {
    std::string name;
    glm::vec3 medium_min{0.0f}, medium_max{0.0f}, particle_min{0.0f}, particle_max{0.0f};
    glm::vec3 centre{0.0f};
    float radius = 0;                  // m; +inf: every particle in the box is drawn
    double number_density = 0;         // per m³
    // Particles of the snowfall, as discs at shutter open: unit normal, area
    // (m²) and material name each (every instance, or an even subset).
    std::vector<glm::vec4> discs;      // xyz normal, w area
    std::vector<std::string> materials;  // per distinct material
    std::vector<uint16_t> material_of;   // per disc: index into materials
    uint32_t object_id = 0;
};

struct LodFrame {
    FrameGeometry geometry;          // the frame, split instance sets replaced, discs added
    std::vector<HazeDesc> hazes;
    // What went where, for messages and tests.
    size_t instances_kept = 0, instances_as_discs = 0, instances_in_haze = 0;
};

// Bounding radius (from the origin) of a prototype mesh.
float prototype_radius(const TriangleMesh& m);

LodFrame apply_particle_lod(const FrameGeometry& in, const ParticleView& view);

}  // namespace snowfx::render
