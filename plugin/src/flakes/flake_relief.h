// A grown flake expanded to the full hexagonal grid with what the mesh and
// the image need per cell: s, ice, distance to the outline and age.
//
// Relief (the crystal's half-thickness profile, 0..1 of the nominal):
//   h = 0.35 + 0.45·√(d / d_max) + 0.20·age
// d = lattice distance from the cell to the nearest non-ice cell (a ridge along
// each arm, height ∝ √distance-to-outline as on real dendrites), age = 1 for
// the oldest ice and 0 for the newest: from s − 1 (vapour accumulated since
// the cell froze) when γ > 0, else from the freeze step. The outline keeps
// 0.35 so the side walls never vanish.
#pragma once

#include "flakes/flake_growth.h"

#include <cstdint>
#include <string>
#include <vector>

namespace snowfx::plugin::flakes {

enum class ReliefSource { Auto, Age, Freeze };
ReliefSource parse_relief_source(const std::string& name);  // "auto|age|freeze"; throws InvalidArgument

class FlakeRaster {
public:
    FlakeRaster(const FlakeField& f, ReliefSource source = ReliefSource::Auto);
    int extent() const { return L_; }  // cells q, r in [-L, L]
    bool in_grid(int q, int r) const { return q >= -L_ && q <= L_ && r >= -L_ && r <= L_; }
    double s(int q, int r) const { return in_grid(q, r) ? s_[idx(q, r)] : beta_; }
    bool ice(int q, int r) const { return s(q, r) >= 1.0; }
    // Relative half-thickness in [0.35, 1] on ice, 0 elsewhere.
    float relief(int q, int r) const { return in_grid(q, r) ? relief_[idx(q, r)] : 0.0f; }
    float distance(int q, int r) const { return in_grid(q, r) ? dist_[idx(q, r)] : 0.0f; }
    // Holes: non-ice components not connected to the far field. Fills (turns
    // to ice, at the relief of their rim) every hole of fewer than `cells`
    // cells; returns how many holes were filled. Used when a hole-riddled plate
    // cannot meet a mesh triangle budget otherwise.
    int fill_holes_smaller_than(int cells);
    int hole_count() const;

private:
    int idx(int q, int r) const { return (q + L_) * n_ + (r + L_); }
    int L_ = 0, n_ = 0;
    double beta_ = 0;
    std::vector<double> s_;
    std::vector<float> relief_, dist_;
};

}  // namespace snowfx::plugin::flakes
