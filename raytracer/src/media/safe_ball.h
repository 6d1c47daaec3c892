// Free flights without boundary queries. A walk deep inside the medium asks
// the boundary "do I cross you within t?" at every event, and the answer is
// almost always no. A ball around the walk that holds no boundary answers it
// for free: a step that starts in the ball and ends in it (the ball is
// convex) cannot cross the boundary. SafeBallBoundary wraps a boundary that
// knows a lower bound of its distance (WalkBoundary::distance) and skips the
// ray queries of the steps inside the last such ball.
//
// The walk is unchanged: the same random numbers give the same events, the
// same exit and the same weight (a skipped query is one whose answer was
// known); only the number of ray queries drops. The walk's mean square
// displacement after n events is 2 n l^2 (exponential steps of mean l), so a
// ball of radius R serves about R^2 / (2 l^2) events: deep walks, the long
// and costly ones, need a query every few hundred events.
//
// When balls are small (near the surface, in thin snow) a distance query is
// wasted work: after one that did not contain the step, the next ones wait
// 1, 2, 4 ... 16 steps (reset by a useful ball).
#pragma once

#include "media/random_walk.h"

#include <cstdint>

namespace snowfx::media {

struct SafeBallCounts {
    uint64_t skipped = 0;           // steps answered by a ball
    uint64_t distance_queries = 0;  // balls asked for
    uint64_t ray_queries = 0;       // steps passed to the boundary
};

class SafeBallBoundary : public WalkBoundary {
public:
    // reach: the largest ball radius asked for (bounds the cost of a
    // distance query); a few tens of transport mean free paths.
    SafeBallBoundary(const WalkBoundary& inner, double reach) : inner_(inner), reach_(reach) {}

    BoundaryHit intersect(const glm::dvec3& origin, const glm::dvec3& dir, double t_max) const override;
    double distance(const glm::dvec3& p, double r_max) const override { return inner_.distance(p, r_max); }
    const SafeBallCounts& counts() const { return counts_; }

private:
    const WalkBoundary& inner_;
    double reach_;
    mutable glm::dvec3 centre_{0.0};
    mutable double radius2_ = -1.0;  // < 0: no ball
    mutable bool started_ = false;
    mutable int wait_ = 0, backoff_ = 1;
    mutable SafeBallCounts counts_;
};

// The reach for a medium: 64 transport mean free paths of its most
// transparent channel (balls that large serve ~2000 events; larger ones
// would only make the distance queries slower).
double safe_ball_reach(const MediumCoefficients& medium);

}  // namespace snowfx::media
