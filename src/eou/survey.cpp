// docs/error-model.md §1.3 minimum curvature / balanced tangential, §1.4 wrapping.
#include "eou/survey.hpp"

#include "eou/io/table.hpp"
#include "eou/units.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace eou {

namespace {
// Doglegs from here to π take the chord form below (about 171.9 deg; every realistic course is
// far below, so ordinary surveys keep the classic RF computation bit for bit).
constexpr double kNearReversal = 3.0;
// |t1 + t2| below this: the two tangents are opposite to the last bits of a double, the
// direction of the chord is rounding noise, and the course is refused.
constexpr double kReversalFloor = 1e-14;

std::string metres(double v) { return io::number_text(v, 10); }
} // namespace

void WellParameters::fill_from(const WellParameters& lower) {
    auto fill = [](std::optional<double>& a, const std::optional<double>& b) {
        if (!a && b) a = b;
    };
    fill(latitude, lower.latitude);
    fill(gravity, lower.gravity);
    fill(btotal, lower.btotal);
    fill(dip, lower.dip);
    fill(declination, lower.declination);
    fill(convergence, lower.convergence);
    fill(vertical_inc_limit, lower.vertical_inc_limit);
    fill(longitude, lower.longitude);
    fill(altitude, lower.altitude);
    fill(survey_year, lower.survey_year);
    if (!magnetic_model) magnetic_model = lower.magnetic_model;
    if (!crs) crs = lower.crs;
    if (!allow_extrapolation) allow_extrapolation = lower.allow_extrapolation;
}

double wrap_pi(double x) {
    const double two_pi = 2.0 * units::kPi;
    return x - two_pi * std::floor((x + units::kPi) / two_pi);
}

double wrap_two_pi(double x) {
    const double two_pi = 2.0 * units::kPi;
    const double turns = x / two_pi;
    if (x > 0 && turns < 1.0) return x; // the usual case, as below with floor() = 0 (not -0.0,
                                        // which the general path returns as +0.0)
    double r = x - two_pi * std::floor(turns);
    return r >= two_pi ? 0.0 : r;
}

double azimuth_offset_to_true(const Survey& survey, const WellParameters& params) {
    switch (survey.azimuth_reference) {
    case AzimuthReference::True: return 0.0;
    case AzimuthReference::Grid:
        if (!params.convergence)
            throw InputError({survey.source, 0, 0, "convergence"},
                             "the survey azimuths are grid-referenced but no convergence is "
                             "given; expected --convergence DEG or '# convergence_deg: ...'");
        return *params.convergence;
    case AzimuthReference::Magnetic:
        if (!params.declination)
            throw InputError({survey.source, 0, 0, "declination"},
                             "the survey azimuths are magnetic but no declination is given; "
                             "expected --declination DEG or '# declination_deg: ...'");
        return *params.declination;
    }
    return 0.0;
}

std::vector<double> true_azimuths(const Survey& survey, const WellParameters& params) {
    const double offset = azimuth_offset_to_true(survey, params);
    std::vector<double> out(survey.size());
    for (std::size_t k = 0; k < out.size(); ++k)
        out[k] = offset == 0.0 ? survey.azi[k] : wrap_two_pi(survey.azi[k] + offset);
    return out;
}

double dogleg(double inc1, double azi1, double inc2, double azi2) {
    const double si = std::sin(0.5 * (inc2 - inc1));
    const double sa = std::sin(0.5 * (azi2 - azi1));
    double s = si * si + std::sin(inc1) * std::sin(inc2) * sa * sa;
    if (s > 1.0) s = 1.0;
    if (s < 0.0) s = 0.0;
    return 2.0 * std::asin(std::sqrt(s));
}

double ratio_factor(double beta) {
    if (beta < 1e-4) {
        const double b2 = beta * beta;
        return 1.0 + b2 / 12.0 + b2 * b2 / 120.0;
    }
    return 2.0 / beta * std::tan(0.5 * beta);
}

void PositionIntegrator::add(double md, double inc, double azi_true, double& north,
                             double& east, double& tvd) {
    const double un1 = std::sin(inc) * std::cos(azi_true);
    const double ue1 = std::sin(inc) * std::sin(azi_true);
    const double uv1 = std::cos(inc);
    if (!first_) {
        double rf = 1.0;
        double sn = un_ + un1, se = ue_ + ue1, sv = uv_ + uv1; // t1 + t2
        if (method_ == PositionMethod::MinimumCurvature) {
            const double beta = dogleg(inc_, azi_, inc, azi_true);
            if (beta < kNearReversal) {
                rf = ratio_factor(beta);
            } else {
                // Near a reversal the haversine dogleg loses its digits (asin near 1) and
                // RF = (2/β)·tan(β/2) grows without bound while |t1 + t2| = 2·cos(β/2) shrinks:
                // the product is the chord, computed here without either factor. The dogleg
                // from the two tangents, β = 2·atan2(|t2 − t1|, |t2 + t1|), is exact to π, and
                // the chord is (L/β)·2·sin(β/2) along (t1 + t2)/|t1 + t2| (docs/error-model.md
                // §1.3).
                const double dn = un1 - un_, de = ue1 - ue_, dv = uv1 - uv_;
                const double plus = std::sqrt(sn * sn + se * se + sv * sv);
                const double minus = std::sqrt(dn * dn + de * de + dv * dv);
                if (!(plus > kReversalFloor))
                    throw InputError({"", 0, 0, "azi"},
                                     "the course from MD " + metres(md_) + " m to " + metres(md) +
                                         " m reverses the hole direction (dogleg 180 deg): its "
                                         "minimum-curvature path is undefined; expected stations "
                                         "between them or a dogleg below 180 deg");
                const double b = 2.0 * std::atan2(minus, plus);
                const double chord_per_length = 2.0 * std::sin(0.5 * b) / b;
                // half * (t1 + t2) must equal chord_per_length * L * (t1 + t2)/|t1 + t2|.
                rf = 2.0 * chord_per_length / plus;
            }
        }
        const double half = 0.5 * (md - md_) * rf;
        north_ = north_ + half * sn;
        east_ = east_ + half * se;
        tvd_ = tvd_ + half * sv;
    }
    first_ = false;
    md_ = md;
    inc_ = inc;
    azi_ = azi_true;
    un_ = un1;
    ue_ = ue1;
    uv_ = uv1;
    north = north_;
    east = east_;
    tvd = tvd_;
}

Positions compute_positions(const std::vector<double>& md, const std::vector<double>& inc,
                            const std::vector<double>& azi_true, PositionMethod method,
                            double tvd0) {
    const std::size_t n = md.size();
    Positions p;
    p.north.resize(n);
    p.east.resize(n);
    p.tvd.resize(n);
    PositionIntegrator integ(method, tvd0);
    for (std::size_t k = 0; k < n; ++k)
        integ.add(md[k], inc[k], azi_true[k], p.north[k], p.east[k], p.tvd[k]);
    return p;
}

} // namespace eou
