// Random-walk subsurface scattering in a homogeneous medium bounded by any
// geometry: the walk only asks "how far to the boundary along this ray?"
// (WalkBoundary), so it runs against Embree objects in the renderer and
// against analytic shapes in tests.
//
// One walk carries all three channels (chromatic coefficients): distances
// are sampled from a hero channel picked uniformly, and each channel's
// weight is f_c / ((1/3) sum_k p_k) — one-sample MIS with the balance
// heuristic over channels. Per-channel path-pdf ratios are kept in log space
// (a walk may scatter 10^5 times), so weights never overflow.
//
// The boundary is index-matched: a walk that reaches it exits unchanged
// (through the front or, for thin geometry, through the back — wherever the
// boundary is). Two modes (WalkMode):
//   fast (default): after `similarity_after` = 9 Henyey–Greenstein events
//     the walk continues in the similarity-reduced isotropic medium
//     (sigma_s* = sigma_s (1 - g)), which has the same diffusion limit and
//     is ~1/(1-g) times cheaper, but is not exact: the half-space
//     reflectance moves by up to 0.4 % for g <= 0.89 (+0.37 % at g = 0.89,
//     omega = 0.99) and by +3.8 % at g = 0.95 (docs/random-walk.md);
//   exact: Henyey–Greenstein throughout.
// A walk still inside after `max_bounces` events is stopped:
// it counts as capped and the weight it still carried is reported as the
// (upper bound of the) energy it lost. Russian roulette on low weights keeps
// absorbing walks short without bias.
//
// The boundary may also report an opaque surface inside or against the
// medium (the host snow lies on): the walk reflects off it as off a
// Lambertian surface of the reported reflectance and carries on inside.
#pragma once

#include "media/rng.h"
#include "media/snow_optics.h"

#include <glm/glm.hpp>
#include <cstdint>

namespace snowfx::media {

struct BoundaryHit {
    bool hit = false;
    double t = 0.0;             // distance along the ray
    glm::dvec3 point{0.0};
    glm::dvec3 normal{0.0};     // geometric normal, pointing out of the medium
    // An opaque surface, not an exit: the walk reflects diffusely back into
    // the medium (about -normal) with this reflectance per channel.
    bool opaque = false;
    glm::dvec3 reflectance{0.0};
};

// Distance to the medium's boundary. The first query of a walk starts on
// the surface at the entry point: implementations must ignore the
// self-intersection there (a tnear epsilon at their own scale).
class WalkBoundary {
public:
    virtual ~WalkBoundary() = default;
    // Nearest boundary crossing with t in (0, t_max]; hit = false if none.
    virtual BoundaryHit intersect(const glm::dvec3& origin, const glm::dvec3& dir, double t_max) const = 0;
    // A lower bound of the distance from p (inside) to the boundary, at most
    // r_max; 0 when unknown (media/safe_ball.h skips queries inside it).
    virtual double distance(const glm::dvec3& /*p*/, double /*r_max*/) const { return 0.0; }
};

struct WalkSettings {
    int max_bounces = 4096;      // scattering events before a walk is capped (>= 1024)
    int similarity_after = 9;    // HG events before the isotropic switch; < 0: never
    double roulette_below = 0.05;  // Russian roulette when the largest channel weight drops below
};

enum class WalkMode { Fast, Exact };

// The settings of a mode, its cap given in similarity-reduced events: an
// exact walk may take max_bounces / (1 - g) HG events, the same depth of
// transport (HG events are ~(1 - g) times as long in transport terms).
WalkSettings walk_settings(WalkMode mode, int max_bounces, double g);

struct WalkResult {
    bool exited = false;         // reached the boundary (point/direction/normal valid)
    bool capped = false;         // stopped by max_bounces
    glm::dvec3 point{0.0};       // exit point on the boundary
    glm::dvec3 direction{0.0};   // exit direction (index-matched: unchanged)
    glm::dvec3 normal{0.0};      // outward geometric normal at the exit
    glm::dvec3 weight{0.0};      // per-channel throughput of the exiting walk
    glm::dvec3 capped_weight{0.0};  // throughput still carried when capped (lost energy bound)
    int bounces = 0;             // scattering events (reflections off opaque surfaces included)
    int contacts = 0;            // reflections off opaque surfaces
    double length = 0.0;         // path length inside, m
};

// Walk from `entry` (on the boundary) along `dir` (into the medium).
WalkResult random_walk(const MediumCoefficients& medium, const WalkSettings& settings,
                       const glm::dvec3& entry, const glm::dvec3& dir,
                       const WalkBoundary& boundary, Rng& rng);

// What a renderer reports about its walks: counts and the measured cap loss.
struct WalkStats {
    uint64_t walks = 0, exited = 0, capped = 0, bounces = 0, contacts = 0;
    double length = 0.0;
    glm::dvec3 exit_weight{0.0};    // sum of exiting weights
    glm::dvec3 capped_weight{0.0};  // sum of weights lost at the cap

    void add(const WalkResult& r);
    void merge(const WalkStats& o);
    double mean_bounces() const { return walks ? double(bounces) / double(walks) : 0.0; }
    double capped_fraction() const { return walks ? double(capped) / double(walks) : 0.0; }
    // Energy lost at the cap as a fraction of the energy that came out.
    glm::dvec3 cap_loss_fraction() const;
};

}  // namespace snowfx::media
