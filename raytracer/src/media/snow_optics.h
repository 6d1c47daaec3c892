// Snow optics: from a description of snow (physical, artist or preset) to
// the coefficients of the scattering medium the random walk uses.
//
//   physical  density rho [kg/m^3], specific surface area SSA [m^2/kg] (or
//             optical grain radius r = 3 / (rho_ice SSA)), absorption
//             enhancement B, optional impurity (mass fraction with a mass
//             absorption cross-section and Angstrom exponent):
//               sigma_t   = rho SSA / 2                       (grey)
//               sigma_ice = B gamma_ice(lambda) rho / rho_ice  (= sigma_t 2 B gamma / (rho_ice SSA))
//               sigma_imp = rho f MAC (lambda / 550 nm)^-AAE
//               1 - omega = (sigma_ice + sigma_imp) / sigma_t
//             gamma_ice = 4 pi k / lambda, k from Warren & Brandt 2008,
//             evaluated at the dominant wavelengths of the Rec.709 primaries.
//   artist    target diffuse albedo c and mean free path d per channel, g:
//             van de Hulst similarity / d'Eon inversion (Hitchhiker's Guide
//             Eq. 53.7), accurate to ~5e-4 for an index-matched half-space.
//   presets   fresh, fine, rounded, coarse (alias wet), packed: physical
//             parameters (docs/snow-optics.md §2.5; packed = wind slab).
//
// Bad parameters throw std::invalid_argument naming the parameter.
#pragma once

#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace snowfx::media {

constexpr double kIceDensity = 917.0;  // kg/m^3
constexpr double kIceIor = 1.31;

// Coefficients of a homogeneous medium, per Rec.709 channel.
struct MediumCoefficients {
    glm::dvec3 sigma_t{1.0};  // extinction, 1/m
    glm::dvec3 albedo{1.0};   // single-scattering albedo omega
    double g = 0.0;           // Henyey–Greenstein asymmetry (all channels)

    glm::dvec3 sigma_s() const { return sigma_t * albedo; }
    glm::dvec3 sigma_a() const { return sigma_t * (1.0 - albedo); }
};

struct PhysicalSnow {
    double density = 100.0;               // rho_snow, kg/m^3
    double ssa = 60.0;                    // m^2/kg (ignored when grain_radius > 0)
    double grain_radius = 0.0;            // optical radius, m; 0: from ssa
    double absorption_enhancement = 1.6;  // B
    double g = 0.85;
    double impurity = 0.0;                // mass fraction, kg/kg (1e-7 = 100 ppb)
    double impurity_mac = 7500.0;         // m^2/kg at 550 nm (soot ~7.5 m^2/g)
    double impurity_angstrom = 1.0;       // absorption Angstrom exponent
    // Geometric size of a grain (its largest extent), m; 0: unknown. Not an
    // optical parameter: it sizes the facets that glint (material_snow.cpp).
    double grain_size = 0.0;
};

// Size of a grain's flat faces when only the optical radius is known: a
// rounded grain's extent is about three optical diameters.
double facet_size_from_optical_radius(double r);

struct ArtistSnow {
    glm::dvec3 color{0.95};  // target diffuse albedo, each in (0, 1]
    glm::dvec3 mfp{1e-3};    // mean free path d = 1 / sigma_t, m
    double g = 0.85;
};

// Throws std::invalid_argument("snow: <param> must be ... (got ...)").
void validate(const PhysicalSnow& p);
void validate(const ArtistSnow& a);
void validate(const MediumCoefficients& m);  // sigma_t > 0, albedo in [0, 1], g in (-1, 1)

MediumCoefficients physical_coefficients(const PhysicalSnow& p);
MediumCoefficients artist_coefficients(const ArtistSnow& a);

// Preset names and their physical parameters; unknown names throw, listing the known ones.
std::vector<std::string> snow_preset_names();
PhysicalSnow snow_preset(const std::string& name);

// Impurity presets: "soot" (MAC 7.5 m^2/g, AAE 1) and "dust" (MAC 0.1 m^2/g, AAE 3).
void set_impurity_type(PhysicalSnow& p, const std::string& type);

// Ice optics.
double ice_imaginary_index(double lambda_nm);  // k, log-linear in the table, 400..700 nm
double ice_absorption(double lambda_nm);       // gamma_ice = 4 pi k / lambda, 1/m
glm::dvec3 channel_wavelengths_nm();           // 612, 549, 465 nm (R, G, B)
glm::dvec3 ice_absorption_rgb();               // gamma_ice at the channel wavelengths

// Index-matched half-space, white-sky albedo approximations.
double diffuse_albedo_closed_form(double omega, double g);  // exp(-4 sqrt((1-w)/(3(1-g))))
double vdh_s_from_albedo(double c);                         // d'Eon Eq. 53.7
double albedo_from_vdh_s(double s);                         // its inverse (bisection)

}  // namespace snowfx::media
