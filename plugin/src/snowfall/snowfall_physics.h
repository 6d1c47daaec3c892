// What falls in a snowfall of a given rate: how many flakes per m³, how large,
// of which kind and how fast (docs/snowfall.md gives the sources and checks).
//
// Sizes. Gunn and Marshall (1958) measured that snowflakes, sorted by the
// diameter Dm of the drop each melts into, follow N(Dm) = N0·exp(−Λ·Dm) with
//   Λ = 2.55 R^−0.48 mm⁻¹  and  N0 = 3800 R^−0.87 m⁻³ mm⁻¹
// for a water-equivalent rate R in mm/h. We keep their Λ and take N0 from the
// water flux itself, R = ∫ N(Dm)·(π/6)Dm³·v dDm, with each kind's own fall
// speed v: for dry aggregates this gives Gunn and Marshall's N0 within a few
// per cent (their flakes fell at ~1 m/s), and it keeps R exact for the slower
// single crystals and for wet snow.
// A flake of melted diameter Dm has the maximum dimension D (what is drawn):
//   dry aggregate: Holroyd's (1971) density 0.17/D g/cm³ (D in mm), so
//                  Dm³ = 0.17·D², D = (Dm³/0.17)^½;
//   single crystal: the crystal prototype's own ice volume V at diameter D_p
//                  (geometric similarity): Dm = D·(0.917·6V/(π·D_p³))^⅓;
//   wet aggregate: as dry, but wet flakes stick into larger, fewer ones: the
//                  melted sizes are `wet_growth` times larger (Λ/k) at the
//                  same water flux (an assumption, documented as such).
// Speeds (Locatelli and Hobbs 1974, D in mm, v in m/s):
//   dry aggregates of unrimed dendrites   v = 0.8·D^0.16;
//   wet / heavy aggregates: their densely rimed aggregates, v = 0.79·D^0.27;
//   single unrimed plane dendrites fall at a size-independent ~0.3 m/s.
// Each flake's speed scatters about its law by a log-normal factor of mean 1
// (the measurements scatter by ±20–40 % at one size), kept within [½, 2].
//
// Visibility (snowfall_generator.cpp). Koschmieder: a black object at distance
// V keeps 2 % contrast when 2σ·V = 3.912, σ the geometric extinction per metre
// of the flakes as drawn (number density × mean cross-section along a
// horizontal line of sight) and 2 the extinction efficiency of flakes ≫ λ.
#pragma once

#include <cstdint>
#include <string_view>

namespace snowfx::plugin::snowfall {

enum class FlakeKind : uint8_t { Crystal = 0, Aggregate = 1, Wet = 2 };
// The "flake_type" parameter: which kinds fall.
enum class FlakeMix { Crystals, Aggregates, Mixed, Wet };
FlakeMix parse_flake_mix(const std::string_view& name);  // "crystals|aggregates|mixed|wet"; throws InvalidArgument

struct PhysicsSettings {
    double rate = 1.0;            // mm/h water equivalent
    FlakeMix mix = FlakeMix::Mixed;
    double crystal_fraction = 0.3;  // mixed: share of the flakes (by number) that are single crystals
    double wet_growth = 1.6;      // wet: melted diameters this many times the dry ones
    double min_diameter = 0.5e-3;   // m: smaller flakes are not drawn (they carry ~1 % of the light)
    double max_diameter = 25e-3;    // m: the exponential tail is cut here
    double speed_scatter = 0.2;   // log-normal σ of a flake's speed about its law
    double crystal_melted_ratio = 0.15;  // Dm / D of a single crystal (from its prototype's ice volume)
};
void validate(const PhysicsSettings& s);  // throws InvalidArgument naming the parameter

// Gunn and Marshall's slope Λ (1/mm, by melted diameter) at rate R (mm/h).
double gunn_marshall_lambda(double rate);
// Their intercept N0 (m⁻³ mm⁻¹), for comparison with the flux-derived one.
double gunn_marshall_n0(double rate);

// Maximum dimension D (mm) of a flake of kind k and melted diameter Dm (mm), and back.
double flake_diameter(FlakeKind k, double melted_mm, double crystal_melted_ratio);
double melted_diameter(FlakeKind k, double diameter_mm, double crystal_melted_ratio);
// The fall speed law (m/s) of kind k at maximum dimension D (mm), without scatter.
double fall_speed_law(FlakeKind k, double diameter_mm);

// The snowfall of one rate: distribution parameters per kind and the
// number of flakes per m³ above the size cut.
class SnowfallPhysics {
public:
    explicit SnowfallPhysics(const PhysicsSettings& s);
    const PhysicsSettings& settings() const { return s_; }
    // Share of the flakes of each kind (sums to 1).
    double kind_fraction(FlakeKind k) const { return fraction_[int(k)]; }
    // Λ (1/mm) of kind k's melted diameters.
    double lambda(FlakeKind k) const;
    // Melted-diameter cut (mm) of kind k: D in [min_diameter, max_diameter].
    double melted_min(FlakeKind k) const;
    double melted_max(FlakeKind k) const;
    // N0 (m⁻³ mm⁻¹ of all kinds together) that carries the rate.
    double n0() const { return n0_; }
    // Drawn flakes per m³ (all kinds, D within the cut).
    double number_density() const { return density_; }
    // Snow in the air: kg of water per m³, over all sizes (the rate over the
    // mass-weighted fall speed).
    double water_content() const { return water_; }
    // Mean fall speed of the drawn flakes (m/s).
    double mean_fall_speed() const { return mean_speed_; }

    // A flake from three uniform numbers: its kind, maximum dimension (m) and
    // fall speed (m/s, scatter included).
    struct Flake { FlakeKind kind; double diameter; double fall_speed; };
    Flake sample(double u_kind, double u_size, double u_speed_a, double u_speed_b) const;

private:
    PhysicsSettings s_;
    double fraction_[3] = {0, 0, 0};
    double n0_ = 0, density_ = 0, mean_speed_ = 0, water_ = 0;
};

}  // namespace snowfx::plugin::snowfall
