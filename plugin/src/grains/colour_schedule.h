// The order of a Gauss–Seidel sweep over grains that runs in parallel and
// still gives the same result whatever the thread count.
//
// The grid cells of a SpatialHash are at least as wide as the neighbour
// reach, so a grain's neighbours lie in the 27 cells around its own. Give
// each cell the colour of its coordinates' parities (8 colours): two
// different cells of one colour are two cells apart along some axis, so no
// grain of one is a neighbour of a grain of the other (a grain in the cell
// between them may neighbour both: their tasks then write different slots
// of its list, pbd_gauss_seidel.cpp). A sweep visits the colours in a
// fixed order; within a colour, each cell (a "run" of grains, in increasing
// index; runs ordered by their first grain) is one sequential task, and the
// tasks run in parallel: a task moves
// only its own grains and reads only its own grains and those of cells of
// other colours, which nothing moves meanwhile.
//
// In the hash's sparse mode a bucket may hold several cells; a run is then
// the bucket's grains of one colour (cells of one colour never neighbour
// each other, so one task may hold several).
#pragma once

#include "grains/spatial_hash.h"

#include <glm/glm.hpp>
#include <array>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::grains {

struct ColourSchedule {
    std::vector<uint32_t> grains;     // grouped by run, runs grouped by colour
    std::vector<uint32_t> run_start;  // run k is grains[run_start[k] .. run_start[k + 1])
    std::array<uint32_t, 9> colour_runs{};  // the runs of colour c: [colour_runs[c], colour_runs[c + 1])
};

// The schedule of the grains with include[i] != 0 (every grain when null),
// from `hash` as built from `positions` (the same vector, unchanged since).
void build_colour_schedule(const SpatialHash& hash, const std::vector<glm::vec3>& positions, const uint8_t* include,
                           ColourSchedule& out);

}  // namespace snowfx::plugin::grains
