#include "media/snow_optics.h"
#include "snowfx/common/constants.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace snowfx::media {

namespace {

using common::kPi;

// Warren & Brandt 2008, imaginary index of ice (docs/snow-optics.md §2.2).
constexpr double kTableNm[] = {400, 450, 500, 550, 600, 650, 700};
constexpr double kTableK[] = {2.365e-11, 9.239e-11, 5.889e-10, 2.289e-9, 5.730e-9, 1.430e-8, 2.900e-8};

// Largest single-scattering albedo of the artist mapping (as Cycles): keeps
// walks finite in an unbounded medium when c = 1.
constexpr double kMaxAlbedo = 0.999999;

[[noreturn]] void reject(const std::string& param, const std::string& expected, double got) {
    std::ostringstream s;
    s << "snow: " << param << " must be " << expected << " (got " << got << ")";
    throw std::invalid_argument(s.str());
}

void require_finite(const std::string& param, double v) {
    if (!std::isfinite(v)) reject(param, "a finite number", v);
}

}  // namespace

double ice_imaginary_index(double lambda_nm) {
    if (!(lambda_nm >= 400.0 && lambda_nm <= 700.0))
        reject("wavelength", "in [400, 700] nm", lambda_nm);
    int i = std::min(int((lambda_nm - 400.0) / 50.0), 5);
    double t = (lambda_nm - kTableNm[i]) / 50.0;
    // k spans three decades: interpolate its logarithm.
    return std::exp((1.0 - t) * std::log(kTableK[i]) + t * std::log(kTableK[i + 1]));
}

double ice_absorption(double lambda_nm) {
    return 4.0 * kPi * ice_imaginary_index(lambda_nm) / (lambda_nm * 1e-9);
}

// Dominant wavelengths of the Rec.709 primaries against D65.
glm::dvec3 channel_wavelengths_nm() { return {612.0, 549.0, 465.0}; }

glm::dvec3 ice_absorption_rgb() {
    glm::dvec3 l = channel_wavelengths_nm();
    return {ice_absorption(l.x), ice_absorption(l.y), ice_absorption(l.z)};
}

void validate(const PhysicalSnow& p) {
    require_finite("density", p.density);
    if (p.density <= 0.0 || p.density > kIceDensity) reject("density", "in (0, 917] kg/m^3", p.density);
    require_finite("grain_radius", p.grain_radius);
    if (p.grain_radius < 0.0) reject("grain_radius", ">= 0 m (0: use ssa)", p.grain_radius);
    if (p.grain_radius == 0.0) {
        require_finite("ssa", p.ssa);
        if (p.ssa <= 0.0) reject("ssa", "> 0 m^2/kg", p.ssa);
    }
    require_finite("B", p.absorption_enhancement);
    if (p.absorption_enhancement <= 0.0) reject("B", "> 0", p.absorption_enhancement);
    require_finite("g", p.g);
    if (!(p.g > -1.0 && p.g < 1.0)) reject("g", "in (-1, 1)", p.g);
    require_finite("impurity", p.impurity);
    if (p.impurity < 0.0 || p.impurity >= 1.0) reject("impurity", "a mass fraction in [0, 1)", p.impurity);
    require_finite("impurity_mac", p.impurity_mac);
    if (p.impurity_mac < 0.0) reject("impurity_mac", ">= 0 m^2/kg", p.impurity_mac);
    require_finite("impurity_angstrom", p.impurity_angstrom);
}

void validate(const ArtistSnow& a) {
    for (int c = 0; c < 3; ++c) {
        require_finite("color", a.color[c]);
        if (!(a.color[c] > 0.0 && a.color[c] <= 1.0)) reject("color", "in (0, 1] per channel", a.color[c]);
        require_finite("mfp", a.mfp[c]);
        if (!(a.mfp[c] > 0.0)) reject("mfp", "> 0 m per channel", a.mfp[c]);
    }
    require_finite("g", a.g);
    if (!(a.g > -1.0 && a.g < 1.0)) reject("g", "in (-1, 1)", a.g);
}

void validate(const MediumCoefficients& m) {
    for (int c = 0; c < 3; ++c) {
        require_finite("sigma_t", m.sigma_t[c]);
        if (!(m.sigma_t[c] > 0.0)) reject("sigma_t", "> 0 1/m per channel", m.sigma_t[c]);
        require_finite("albedo", m.albedo[c]);
        if (!(m.albedo[c] >= 0.0 && m.albedo[c] <= 1.0)) reject("albedo", "in [0, 1] per channel", m.albedo[c]);
    }
    require_finite("g", m.g);
    if (!(m.g > -1.0 && m.g < 1.0)) reject("g", "in (-1, 1)", m.g);
}

MediumCoefficients physical_coefficients(const PhysicalSnow& p) {
    validate(p);
    double ssa = p.grain_radius > 0.0 ? 3.0 / (kIceDensity * p.grain_radius) : p.ssa;
    double sigma_t = 0.5 * p.density * ssa;
    glm::dvec3 lambda = channel_wavelengths_nm();
    glm::dvec3 gamma = ice_absorption_rgb();
    MediumCoefficients m;
    m.g = p.g;
    m.sigma_t = glm::dvec3(sigma_t);
    for (int c = 0; c < 3; ++c) {
        double sigma_ice = p.absorption_enhancement * gamma[c] * p.density / kIceDensity;
        double sigma_imp = p.density * p.impurity * p.impurity_mac *
                           std::pow(lambda[c] / 550.0, -p.impurity_angstrom);
        double one_minus_omega = (sigma_ice + sigma_imp) / sigma_t;
        // No upper clamp: blue in clean snow has 1 - omega ~ 1e-7, and the
        // walk is finite anyway (bounded geometry, bounce cap).
        m.albedo[c] = std::clamp(1.0 - one_minus_omega, 0.0, 1.0);
    }
    return m;
}

double vdh_s_from_albedo(double c) {
    return std::max(0.0, 4.20863 * c - std::sqrt(9.59217 + 41.6808 * c + 17.7126 * c * c) + 4.09712);
}

double albedo_from_vdh_s(double s) {
    // vdh_s_from_albedo decreases monotonically on [0, 1].
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 60; ++i) {
        double mid = 0.5 * (lo + hi);
        (vdh_s_from_albedo(mid) > s ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

MediumCoefficients artist_coefficients(const ArtistSnow& a) {
    validate(a);
    MediumCoefficients m;
    m.g = a.g;
    for (int c = 0; c < 3; ++c) {
        double s = vdh_s_from_albedo(a.color[c]);
        double omega = (1.0 - s * s) / (1.0 - a.g * s * s);
        m.albedo[c] = std::clamp(omega, 0.0, kMaxAlbedo);
        m.sigma_t[c] = 1.0 / a.mfp[c];
    }
    return m;
}

double facet_size_from_optical_radius(double r) { return 6.0 * r; }

double diffuse_albedo_closed_form(double omega, double g) {
    return std::exp(-4.0 * std::sqrt((1.0 - omega) / (3.0 * (1.0 - g))));
}

std::vector<std::string> snow_preset_names() { return {"fresh", "fine", "rounded", "coarse", "wet", "packed"}; }

PhysicalSnow snow_preset(const std::string& name) {
    // B = 1.6, g = 0.85: the values behind the albedo table of docs/snow-look.md.
    // Grain sizes (the glinting faces): fresh stellar crystals and plates 1-5
    // mm across with faces ~1 mm; the others by the size classes of the
    // International Classification for Seasonal Snow on the Ground (Fierz et
    // al. 2009): fine 0.2-0.5, medium 0.5-1, coarse 1-2 mm.
    PhysicalSnow p;
    if (name == "fresh") { p.density = 100; p.ssa = 60; p.grain_size = 1.0e-3; }
    else if (name == "fine") { p.density = 200; p.ssa = 40; p.grain_size = 0.5e-3; }
    else if (name == "rounded") { p.density = 300; p.ssa = 20; p.grain_size = 0.75e-3; }
    else if (name == "coarse" || name == "wet") { p.density = 450; p.ssa = 5; p.grain_size = 1.5e-3; }
    else if (name == "packed") { p.density = 450; p.ssa = 25; p.grain_size = 0.3e-3; }  // wind slab
    else {
        std::string known;
        for (auto& n : snow_preset_names()) known += (known.empty() ? "" : ", ") + n;
        throw std::invalid_argument("snow: preset must be one of " + known + " (got \"" + name + "\")");
    }
    return p;
}

void set_impurity_type(PhysicalSnow& p, const std::string& type) {
    if (type == "soot") { p.impurity_mac = 7500.0; p.impurity_angstrom = 1.0; }
    else if (type == "dust") { p.impurity_mac = 100.0; p.impurity_angstrom = 3.0; }
    else throw std::invalid_argument("snow: impurity_type must be soot or dust (got \"" + type + "\")");
}

}  // namespace snowfx::media
