// The avalanche projection: a grain pile's free surface stands no steeper
// than the material's angle of repose, whatever the pile's initial shape.
//
// Why a projection and not friction alone: spheres with sliding friction
// pile at 22-26° whatever μ (Zhou et al. 1999); snow's steeper repose comes
// from its irregular, sintering grains, which PBD spheres stand in for by
// cohesion and by not rotating. Such spheres hold far steeper slopes once
// packed (a 68° cone stood at 64°, a column stood: docs/grains.md), and a
// per-grain surface-slope failure rule ended wherever the slide's run-out
// put it, 6-25° apart between initial shapes. So the angle is imposed on the
// surface, as the sandpile cellular automata do (Bak, Tang & Wiesenfeld,
// Phys. Rev. Lett. 59, 1987: a column higher than its neighbour by more than
// a critical step topples grains onto it; with the critical step tan θr
// times the cell width the automaton's piles stand at θr, the continuum
// limit of Hadeler & Kuttler, Granular Matter 2, 1999) and as the
// accumulation's stabiliser does on its heightfield (docs/cover.md): the
// repose angle is the static limit, reached by construction.
//
// The surface: a height map over square columns of `cell` (about two grain
// diameters) across the up direction. A column's height is its floor (the
// host under its top grain) plus the volume of its resting grains (slower
// than `rest_speed`: a grain falling through the air is not the surface)
// spread over the column at a packing of 0.6: continuous in steps of one
// grain's share, where the top grain's height comes in layers of a
// diameter. A column that holds no resting grain has the host's surface
// under its centre (a distance-field march down from the neighbours' tops).
// Or (Height::surface, what the solver uses) a column's height is the top of
// a grain dropped onto it, averaged over nine spots across it: the grain
// tops' surface, whose moved grains rest looser than 0.6 (the mass heights
// read a projected flank at 42-44° where its tops stand at 26-38°).
// Each pass, every column steeper than tan θr, by more than one grain's
// share, against a column up to `baseline` away along one of its eight
// directions (a longer baseline resolves slopes finer than one grain per
// column) moves its top grain down its path of steepest descent (column to
// column, to the most steeply falling neighbour, to the flank's foot): to
// the nearest column on it that takes the grain without becoming over-steep
// itself (as a rolling grain stops at the first place that holds it, so
// the flank is built up from the foot at the angle and no material is
// carried past it), else the next such, else the path's lowest column, so
// an over-steep column is never left because one destination was too high.
// The grain is dropped at the lowest of nine spots across the destination
// (it comes to touch the highest grain under it, or the host), so it
// overlaps nothing. A grain touching the host
// is not moved (the host holds it). Passes run until no column is
// over-steep (converged), or no over-steep column can move (not converged),
// or max_passes: every move lowers a grain by half a radius, so they end. The grains keep their count (mass is conserved); the solver's
// contacts then settle them. Decisions of a pass are taken from the heights
// at its start and applied in column order, on one thread: the result does
// not depend on the thread count.
#pragma once

#include "grains/host_collision.h"

#include <glm/glm.hpp>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::grains {

struct AvalancheSettings {
    float tan_angle = 0;   // tan θr > 0
    float cell = 0;        // m > 0: the height map's column width
    float rest_speed = 0;  // m/s: grains at least this fast are not the surface
    int max_passes = 512;
    int baseline = 1;      // >= 1: a slope is measured to each column up to this many away along each direction
    // A column's height: its resting grains' volume over the floor at the
    // bulk packing (mass), or where a grain dropped onto it comes to rest,
    // averaged over nine spots across it (surface: what a look at the
    // grain tops sees, loose deposits included).
    enum class Height { mass, surface } height = Height::mass;
    // > 0: a dropped grain rolls on from where it first touched into the
    // lowest pocket within this distance across up (m; about a radius) and
    // inside the column the stop rule chose, so it rests on three grains or
    // the host where the stop rule put it, packed, not balanced on one or two
    // (which the settle then slumps). It rolls from each of the nine spots
    // and takes the lowest pocket that holds it (three grains under it, or
    // the host), else the lowest spot. 0: it stays where it first touched
    // the lowest of the nine spots.
    float pocket_reach = 0;
};

// One grain move: where the grain was dropped, and the centre across up of
// the column the stop rule chose for it (its component along up is zero),
// so a caller can check the grain came to rest inside that column.
struct AvalancheMove {
    uint32_t grain = 0;
    glm::vec3 dropped{0.0f};
    glm::vec3 column{0.0f};
};

struct AvalancheResult {
    size_t moved = 0;                 // grain moves made
    int passes = 0;                   // passes run (the last one found nothing, unless max_passes ran out)
    bool converged = false;           // no column over-steep at the end
    std::vector<uint32_t> moved_ids;  // grains moved (sorted, unique)
    std::vector<uint32_t> disturbed;  // grains in the columns around every source and destination (sorted, unique)
    std::vector<AvalancheMove> moves; // every move, in the order made
};

// Projects the surface of the grains (positions x, radii r, velocities v;
// x is changed in place) to no steeper than tan_angle. host may be null (no
// floor: empty columns are not neighbours). up: unit vector against gravity.
AvalancheResult avalanche_surface(std::vector<glm::vec3>& x, const std::vector<float>& r,
                                  const std::vector<glm::vec3>& v, const HostSdf* host, const glm::vec3& up,
                                  const AvalancheSettings& settings);

// The steepest column-to-column slope (tan) of the same height map, for
// tests and surveys; 0 when there is no pair of columns.
float steepest_surface_slope(const std::vector<glm::vec3>& x, const std::vector<float>& r,
                             const std::vector<glm::vec3>& v, const HostSdf* host, const glm::vec3& up,
                             const AvalancheSettings& settings);

// The same height map's occupied columns, for surveys: each column's
// centre across up lifted to its height (world coordinates).
std::vector<glm::vec3> surface_columns(const std::vector<glm::vec3>& x, const std::vector<float>& r,
                                       const std::vector<glm::vec3>& v, const HostSdf* host, const glm::vec3& up,
                                       const AvalancheSettings& settings);

}  // namespace snowfx::plugin::grains
