// See tolerance.hpp.
#include "eou/tolerance.hpp"

#include "eou/error.hpp"
#include "eou/survey.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace eou {

namespace {

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

[[noreturn]] void fail(std::string_view spec, const std::string& what) {
    throw Error("tolerance '" + std::string(spec) + "': " + what +
                "; expected AXIS=LIMIT with AXIS one of h, n, e, tvd and LIMIT an absolute "
                "length (5cm, 0.05m, 2in, 50mm, 0.2ft) or depth-proportional (1:75, 0.5%)");
}

// Parses a leading non-negative decimal number; returns the rest in `rest`.
bool leading_number(std::string_view s, double& value, std::string_view& rest) {
    std::size_t i = 0;
    while (i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.' ||
                            s[i] == 'e' || s[i] == 'E' ||
                            ((s[i] == '+' || s[i] == '-') && i > 0 &&
                             (s[i - 1] == 'e' || s[i - 1] == 'E'))))
        ++i;
    // A trailing 'e' belongs to no exponent ("5e" is not a number).
    while (i > 0 && (s[i - 1] == 'e' || s[i - 1] == 'E')) --i;
    if (i == 0) return false;
    const auto r = std::from_chars(s.data(), s.data() + i, value);
    if (r.ec != std::errc() || r.ptr != s.data() + i) return false;
    rest = s.substr(i);
    return true;
}

std::string g(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

} // namespace

std::string_view axis_name(ToleranceAxis a) {
    switch (a) {
    case ToleranceAxis::Horizontal: return "h";
    case ToleranceAxis::North: return "n";
    case ToleranceAxis::East: return "e";
    case ToleranceAxis::Tvd: return "tvd";
    }
    return "?";
}

Tolerance parse_tolerance(std::string_view spec_in) {
    const std::string_view spec = trim(spec_in);
    const auto eq = spec.find('=');
    if (eq == std::string_view::npos) fail(spec, "no '='");
    std::string axis;
    for (char c : trim(spec.substr(0, eq)))
        axis.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
    const std::string_view limit = trim(spec.substr(eq + 1));
    Tolerance t;
    t.text = std::string(spec);
    if (axis == "h") t.axis = ToleranceAxis::Horizontal;
    else if (axis == "n") t.axis = ToleranceAxis::North;
    else if (axis == "e") t.axis = ToleranceAxis::East;
    else if (axis == "tvd" || axis == "v") t.axis = ToleranceAxis::Tvd;
    else fail(spec, "unknown axis '" + axis + "'");
    if (limit.empty()) fail(spec, "no limit after '='");

    if (const auto colon = limit.find(':'); colon != std::string_view::npos) {
        double a = 0, b = 0;
        std::string_view ra, rb;
        if (!leading_number(trim(limit.substr(0, colon)), a, ra) || !trim(ra).empty() ||
            !leading_number(trim(limit.substr(colon + 1)), b, rb) || !trim(rb).empty())
            fail(spec, "ratio '" + std::string(limit) + "' is not of the form 1:N");
        if (!(a > 0) || !(b > 0) || !std::isfinite(a) || !std::isfinite(b))
            fail(spec, "ratio '" + std::string(limit) + "' must have both parts > 0");
        t.proportional = true;
        t.fraction = a / b;
        return t;
    }
    double v = 0;
    std::string_view rest;
    if (!leading_number(limit, v, rest)) fail(spec, "limit '" + std::string(limit) + "' is not a number");
    rest = trim(rest);
    if (!std::isfinite(v) || !(v > 0)) fail(spec, "limit must be > 0");
    if (rest == "%") {
        t.proportional = true;
        t.fraction = v / 100.0;
        return t;
    }
    double metres = 0;
    if (rest == "m") metres = 1.0;
    else if (rest == "cm") metres = 0.01;
    else if (rest == "mm") metres = 0.001;
    else if (rest == "in") metres = 0.0254;       // exact
    else if (rest == "ft") metres = 0.3048;       // exact (international foot)
    else if (rest.empty()) fail(spec, "limit '" + std::string(limit) + "' has no unit");
    else fail(spec, "unknown unit '" + std::string(rest) + "' (m, cm, mm, in, ft, %, or 1:N)");
    t.absolute_m = v * metres;
    return t;
}

double limit_at(const Tolerance& t, double md_m) {
    return t.proportional ? t.fraction * md_m : t.absolute_m;
}

double utilisation(const Tolerance& t, double md_m, double value_m) {
    const double lim = limit_at(t, md_m);
    if (lim > 0) return value_m / lim;
    return value_m > 0 ? std::numeric_limits<double>::infinity() : 0.0;
}

std::string_view policy_name(TolerancePolicy p) {
    return p == TolerancePolicy::AsBuilt ? "as-built" : "capability";
}

std::string policy_description(const ToleranceRule& r) {
    return policy_description(r, vertical_design());
}

std::string policy_description(const ToleranceRule& r, const DesignReference& d) {
    const bool axis = r.metric == HorizontalMetric::Axis;
    const bool vertical = d.md.empty() && d.head_north == 0 && d.head_east == 0;
    if (r.policy == TolerancePolicy::AsBuilt)
        return std::string("as-built (measured deviation from ") +
               (vertical ? std::string("a vertical design") : "the design (" + d.label + ")") +
               " plus K sigma): " +
               (axis ? "h: max(|north| + K*sigma_n, |east| + K*sigma_e)" : "h: offset + K*horiz_major") +
               "; n/e: |offset| + K*sigma; tvd: K*sigma_v";
    return std::string("capability (K sigma of the instrument only; the measured deviation is not "
                       "judged): ") +
           (axis ? "h: max(K*sigma_n, K*sigma_e)" : "h: K*horiz_major") + "; n, e, tvd: K*sigma";
}

DesignReference vertical_design(double head_north, double head_east) {
    DesignReference d;
    d.head_north = head_north;
    d.head_east = head_east;
    d.label = "vertical below the design head";
    if (head_north != 0 || head_east != 0)
        d.label += "; measured head at north " + g(head_north) + " m, east " + g(head_east) +
                   " m from it";
    return d;
}

DesignReference design_trajectory(const std::vector<double>& md, const std::vector<double>& inc,
                                  const std::vector<double>& azi_true, std::string label,
                                  double head_north, double head_east) {
    if (md.empty()) throw InputError({label, 0, 0, ""}, "the design trajectory has no station");
    DesignReference d = vertical_design(head_north, head_east);
    d.md = md;
    d.inc = inc;
    d.azi = azi_true;
    const Positions p = compute_positions(md, inc, azi_true, PositionMethod::MinimumCurvature);
    d.north = p.north;
    d.east = p.east;
    d.label = "design trajectory " + label;
    if (head_north != 0 || head_east != 0)
        d.label += "; measured head at north " + g(head_north) + " m, east " +
                   g(head_east) + " m from the design head";
    return d;
}

void DesignReference::position_at(double m, double& n, double& e) const {
    n = 0;
    e = 0;
    if (md.empty()) return;
    // Station k-1 at or above m (the first station when m is above the design).
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(md.begin(), md.end(), m) - md.begin());
    const std::size_t a = k == 0 ? 0 : k - 1;
    const double s = m - md[a]; // along-hole distance from station a (< 0 above the design)
    const double ta[3] = {std::sin(inc[a]) * std::cos(azi[a]), std::sin(inc[a]) * std::sin(azi[a]),
                          std::cos(inc[a])};
    if (k == 0 || k == md.size()) { // straight along station a's direction
        n = north[a] + s * ta[0];
        e = east[a] + s * ta[1];
        return;
    }
    // Minimum curvature inside interval a -> k (docs/error-model.md §1.3): the direction turns
    // uniformly with the arc; over the partial arc of length s, dogleg beta_s = beta * s / L.
    const double len = md[k] - md[a];
    const double beta = dogleg(inc[a], azi[a], inc[k], azi[k]);
    const double tk[3] = {std::sin(inc[k]) * std::cos(azi[k]), std::sin(inc[k]) * std::sin(azi[k]),
                          std::cos(inc[k])};
    const double f = s / len, bs = beta * f;
    double ts[3];
    if (beta < 1e-9) {
        for (int i = 0; i < 3; ++i) ts[i] = ta[i] + f * (tk[i] - ta[i]);
    } else {
        const double wa = std::sin(beta - bs) / std::sin(beta), wk = std::sin(bs) / std::sin(beta);
        for (int i = 0; i < 3; ++i) ts[i] = wa * ta[i] + wk * tk[i];
    }
    const double rf = ratio_factor(bs);
    n = north[a] + 0.5 * s * (ta[0] + ts[0]) * rf;
    e = east[a] + 0.5 * s * (ta[1] + ts[1]) * rf;
}

double tolerance_value(const Tolerance& t, const ToleranceRule& rule, const StationRow& r) {
    return tolerance_value(t, rule, r, r.north, r.east);
}

double tolerance_value(const Tolerance& t, const ToleranceRule& rule, const StationRow& r,
                       double dn, double de) {
    const StationUncertainty& u = r.k_sigma;
    if (rule.policy == TolerancePolicy::Capability) {
        switch (t.axis) {
        case ToleranceAxis::Horizontal:
            return rule.metric == HorizontalMetric::SemiMajor ? u.horizontal.major
                                                              : std::max(u.sigma_n, u.sigma_e);
        case ToleranceAxis::North: return u.sigma_n;
        case ToleranceAxis::East: return u.sigma_e;
        case ToleranceAxis::Tvd: return u.sigma_v;
        }
        return 0.0;
    }
    switch (t.axis) {
    case ToleranceAxis::Horizontal:
        return rule.metric == HorizontalMetric::SemiMajor
                   ? std::hypot(dn, de) + u.horizontal.major
                   : std::max(std::abs(dn) + u.sigma_n, std::abs(de) + u.sigma_e);
    case ToleranceAxis::North: return std::abs(dn) + u.sigma_n;
    case ToleranceAxis::East: return std::abs(de) + u.sigma_e;
    case ToleranceAxis::Tvd: return u.sigma_v;
    }
    return 0.0;
}

ToleranceCheck::ToleranceCheck(std::vector<Tolerance> tolerances, ToleranceRule rule,
                               DesignReference design)
    : tolerances_(std::move(tolerances)), rule_(rule), design_(std::move(design)),
      outcomes_(tolerances_.size()) {}

void ToleranceCheck::add(const StationRow& r) {
    double dn = 0, de = 0;
    design_.position_at(r.md, dn, de);
    dn = design_.head_north + r.north - dn;
    de = design_.head_east + r.east - de;
    for (std::size_t i = 0; i < tolerances_.size(); ++i) {
        const double v = tolerance_value(tolerances_[i], rule_, r, dn, de);
        const double u = utilisation(tolerances_[i], r.md, v);
        Outcome& o = outcomes_[i];
        if (!any_ || u > o.worst) {
            o.worst = u;
            o.worst_md = r.md;
        }
        if (u > 1.0 && !o.first_exceeded_md) {
            o.first_exceeded_md = r.md;
            o.first_exceeded_station = r.index;
            o.first_exceeded_value = v;
        }
    }
    if (r.validity) {
        if (outside_++ == 0) first_outside_md_ = r.md;
        outside_flags_ |= r.validity;
    }
    any_ = true;
}

std::size_t ToleranceCheck::worst_tolerance() const {
    std::size_t w = std::string::npos;
    for (std::size_t i = 0; i < outcomes_.size(); ++i)
        if (w == std::string::npos || outcomes_[i].worst > outcomes_[w].worst) w = i;
    return w;
}

double ToleranceCheck::worst() const {
    const std::size_t w = worst_tolerance();
    return w == std::string::npos ? 0.0 : outcomes_[w].worst;
}

std::optional<double> ToleranceCheck::first_exceeded_md() const {
    std::optional<double> md;
    std::size_t station = 0;
    for (const auto& o : outcomes_)
        if (o.first_exceeded_md && (!md || o.first_exceeded_station < station)) {
            md = o.first_exceeded_md;
            station = o.first_exceeded_station;
        }
    return md;
}

} // namespace eou
