// The accumulation heightfield over x-z: a regular grid of nodes holding the
// ground height and the snow depth on top of it.
//
// Snow depth is stored as an integer number of quanta (1 nm) per node. Integer
// depth makes every transfer (deposit, repose, wind drift) conserve mass
// exactly and makes parallel deposits order-independent (integer atomic adds
// commute), so the result is bit-identical whatever the thread count.
// Each node owns a cell of area dx^2, so the snow volume is
// sum(depth) * dx^2.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace snowfx::plugin::accumulation {

class Heightfield {
public:
    static constexpr double kQuantum = 1e-9;       // metres of depth per snow quantum
    static constexpr int32_t kHitUnit = 4096;       // whiteness accumulator units per hit

    Heightfield() = default;
    // nx, nz >= 2 nodes; node (i, j) sits at (x0 + i dx, z0 + j dx).
    Heightfield(int nx, int nz, double x0, double z0, double dx);

    int nx() const { return nx_; }
    int nz() const { return nz_; }
    double x0() const { return x0_; }
    double z0() const { return z0_; }
    double dx() const { return dx_; }
    double cell_area() const { return dx_ * dx_; }
    double x1() const { return x0_ + (nx_ - 1) * dx_; }
    double z1() const { return z0_ + (nz_ - 1) * dx_; }
    size_t size() const { return size_t(nx_) * size_t(nz_); }
    size_t index(int i, int j) const { return size_t(j) * size_t(nx_) + size_t(i); }
    bool contains(double x, double z) const { return x >= x0_ && x <= x1() && z >= z0_ && z <= z1(); }

    std::vector<float>& ground() { return ground_; }
    const std::vector<float>& ground() const { return ground_; }
    std::vector<int64_t>& snow() { return snow_; }           // quanta per node
    const std::vector<int64_t>& snow() const { return snow_; }
    const std::vector<float>& top() const { return top_; }   // ground + snow, metres
    const std::vector<int32_t>& hits() const { return hits_; }

    double depth(size_t k) const { return double(snow_[k]) * kQuantum; }
    double surface(size_t k) const { return double(ground_[k]) + depth(k); }
    // Bilinear surface height (ground + snow) at a point, clamped to the grid.
    float surface_at(float x, float z) const { return surface_at(x, z, top_.data()); }
    // The same over another copy of top() on this grid (an earlier surface).
    float surface_at(float x, float z, const float* top) const;
    // Fraction of "white" at a node: hits / hits_to_white, capped at 1.
    float whiteness(size_t k, double hits_to_white) const;

    // Splats `quanta` of depth bilinearly onto the 4 nodes around (x, z); the
    // integer parts sum to exactly `quanta`. Thread-safe (atomic adds). Does
    // not update top(): call refresh_top_around() once all deposits are in.
    void deposit(double x, double z, int64_t quanta) { splat(x, z, quanta, snow_.data()); }
    // The same split into another per-node array (e.g. a queue of snow to settle).
    void splat(double x, double z, int64_t quanta, int64_t* nodes) const;
    // Adds one hit to the whiteness accumulator, splatted bilinearly. Thread-safe.
    void add_hit(double x, double z);
    void refresh_top_around(double x, double z);  // benign concurrent identical writes
    void refresh_top_at(size_t k) { top_[k] = float(surface(k)); }
    void refresh_top();                            // whole grid, parallel rows
    void refresh_top_row(int j);

    // Moves snow between neighbours, exactly (integer quanta): node (i, j)
    // sends out_x[k] to (i + sx, j) and out_z[k] to (i, j + sz), sx, sz = +-1;
    // flows off the grid must be 0. Refreshes top(). Parallel over rows.
    void transfer(const std::vector<int64_t>& out_x, const std::vector<int64_t>& out_z, int sx, int sz);

    int64_t total_snow() const;                   // quanta
    double snow_volume() const { return double(total_snow()) * kQuantum * cell_area(); }
    float max_top() const;
    float min_top() const;

private:
    void corners(double x, double z, size_t k[4], double w[4]) const;
    int nx_ = 0, nz_ = 0;
    double x0_ = 0, z0_ = 0, dx_ = 1;
    std::vector<float> ground_;
    std::vector<int64_t> snow_;
    std::vector<float> top_;
    std::vector<int32_t> hits_;
};

// Splits `total` integer units over weights w[0..3] (summing to 1) so the parts
// are non-negative and sum exactly to `total`.
void split_units(int64_t total, const double w[4], int64_t parts[4]);

}  // namespace snowfx::plugin::accumulation
