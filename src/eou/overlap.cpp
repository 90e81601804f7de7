// Column overlap: see overlap.hpp for the notation.
#include "eou/overlap.hpp"

#include "eou/error.hpp"
#include "eou/run.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace eou {

namespace {

double upper_tail(double z) {
    return 0.5 * std::erfc(z / std::sqrt(2.0));
} // Q(z) = 1 − Φ(z)
double lower_tail(double z) {
    return 0.5 * std::erfc(-z / std::sqrt(2.0));
} // Φ(z)

// Adaptive Simpson on [a, b]; absolute tolerance eps.
template <class F>
double simpson_step(const F &f, double a, double b, double fa, double fm, double fb, double whole,
                    double eps, int depth) {
    const double m = 0.5 * (a + b);
    const double lm = 0.5 * (a + m), rm = 0.5 * (m + b);
    const double flm = f(lm), frm = f(rm);
    const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    const double diff = left + right - whole;
    if (depth <= 0 || std::fabs(diff) <= 15.0 * eps)
        return left + right + diff / 15.0;
    return simpson_step(f, a, m, fa, flm, fm, left, 0.5 * eps, depth - 1) +
           simpson_step(f, m, b, fm, frm, fb, right, 0.5 * eps, depth - 1);
}

template <class F> double integrate(const F &f, double a, double b, double eps) {
    // A fixed first subdivision so that narrow features (a sharp step of the inner Φ) are seen.
    constexpr int kPanels = 32;
    const double h = (b - a) / kPanels;
    double sum = 0;
    for (int i = 0; i < kPanels; ++i) {
        const double x0 = a + i * h, x1 = x0 + h, xm = 0.5 * (x0 + x1);
        const double f0 = f(x0), fm = f(xm), f1 = f(x1);
        sum +=
            simpson_step(f, x0, x1, f0, fm, f1, h / 6.0 * (f0 + 4.0 * fm + f1), eps / kPanels, 40);
    }
    return sum;
}

} // namespace

double chord_width(double distance, double diameter) {
    const double r = 0.5 * diameter;
    const double half = 0.5 * distance;
    if (!(half < r))
        return 0.0;
    return 2.0 * std::sqrt(r * r - half * half);
}

double max_centre_distance(double diameter, double min_overlap) {
    const double r = 0.5 * diameter, h = 0.5 * min_overlap;
    return 2.0 * std::sqrt(std::max(r * r - h * h, 0.0));
}

double probability_outside_disc(double mean_n, double mean_e, const Cov2 &c, double radius) {
    const double R = radius;
    // Principal frame: lambda_small <= lambda_large, x1 along the small-variance axis.
    const double half_sum = 0.5 * (c.nn + c.ee);
    const double rad = std::hypot(0.5 * (c.nn - c.ee), c.ne);
    const double l_large = std::max(half_sum + rad, 0.0);
    const double l_small = std::max(half_sum - rad, 0.0);
    const double phi = 0.5 * std::atan2(2.0 * c.ne, c.nn - c.ee); // azimuth of the large axis
    const double cl = std::cos(phi), sl = std::sin(phi);
    const double m2 = cl * mean_n + sl * mean_e;  // along the large axis
    const double m1 = -sl * mean_n + cl * mean_e; // along the small axis
    const double s2 = std::sqrt(l_large), s1 = std::sqrt(l_small);
    const double tiny = 1e-12 * R;

    // Inner probability along x2 outside [-c, c], c = half chord at x1.
    auto inner_out = [&](double half_chord) {
        if (s2 <= tiny)
            return std::fabs(m2) > half_chord ? 1.0 : 0.0;
        return upper_tail((half_chord - m2) / s2) + lower_tail((-half_chord - m2) / s2);
    };
    if (s1 <= tiny) {
        if (std::fabs(m1) >= R)
            return 1.0;
        return inner_out(std::sqrt(R * R - m1 * m1));
    }
    const double outside_strip = lower_tail((-R - m1) / s1) + upper_tail((R - m1) / s1);
    const double lo = std::max(-R, m1 - 12.0 * s1), hi = std::min(R, m1 + 12.0 * s1);
    if (!(lo < hi))
        return std::min(1.0, outside_strip);
    const double ta = std::asin(std::clamp(lo / R, -1.0, 1.0));
    const double tb = std::asin(std::clamp(hi / R, -1.0, 1.0));
    const double norm = 1.0 / (s1 * std::sqrt(2.0 * 3.14159265358979323846));
    auto g = [&](double t) {
        const double x1 = R * std::sin(t), ch = R * std::cos(t);
        const double z = (x1 - m1) / s1;
        return norm * std::exp(-0.5 * z * z) * ch * inner_out(ch);
    };
    const double p = outside_strip + integrate(g, ta, tb, 1e-13);
    return std::clamp(p, 0.0, 1.0);
}

OverlapColumn make_overlap_column(const WellTools &tools, const Survey &survey,
                                  const RunSettings &settings, std::string name,
                                  double head_north, double head_east,
                                  std::vector<std::string> *warnings) {
    OverlapColumn col;
    col.name = std::move(name);
    col.head_north = head_north;
    col.head_east = head_east;
    RunSettings rs = settings;
    rs.propagation.term_vectors = true;
    rs.ellipsoid = false;
    // Chunk by chunk over the survey in memory: no whole-survey geometry or positions.
    if (survey.size() == 0)
        throw InputError({survey.source, 0, 0, ""}, "the survey has no stations");
    SurveyStations stations(survey);
    WellRun run(tools, stations, rs);
    const std::size_t n = survey.size();
    col.md.resize(n);
    col.north.resize(n);
    col.east.resize(n);
    col.total.resize(n);
    std::vector<std::size_t> g_index; // term index of each carried G term
    for (std::size_t t = 0; t < run.terms().size(); ++t) {
        const ErrorTerm &term = *run.terms()[t];
        if (term.propagation != Propagation::Global)
            continue;
        if (run.has_term_vector(t)) {
            g_index.push_back(t);
            col.global_codes.push_back(term.code);
        } else {
            col.global_not_cancelled.push_back(term.code);
        }
    }
    col.global_n.assign(g_index.size(), std::vector<double>(n, 0.0));
    col.global_e.assign(g_index.size(), std::vector<double>(n, 0.0));
    WellRun::Block b;
    while (run.next(b)) {
        for (std::size_t j = 0; j < b.rows.size(); ++j) {
            const StationRow &r = b.rows[j];
            const std::size_t k = r.index;
            col.md[k] = r.md;
            col.north[k] = head_north + r.north;
            col.east[k] = head_east + r.east;
            col.total[k] = {r.cov.nn, r.cov.ee, r.cov.ne};
            for (std::size_t g = 0; g < g_index.size(); ++g) {
                col.global_n[g][k] = b.raw.term_vector[g_index[g]][0][j];
                col.global_e[g][k] = b.raw.term_vector[g_index[g]][1][j];
            }
        }
    }
    if (warnings)
        warnings->insert(warnings->end(), run.warnings().begin(), run.warnings().end());
    return col;
}

Cov2 relative_covariance(const OverlapColumn &a, std::size_t ia, const OverlapColumn &b,
                         std::size_t ib) {
    Cov2 c{a.total[ia].nn + b.total[ib].nn, a.total[ia].ee + b.total[ib].ee,
           a.total[ia].ne + b.total[ib].ne};
    for (std::size_t ga = 0; ga < a.global_codes.size(); ++ga) {
        const auto it = std::find(b.global_codes.begin(), b.global_codes.end(), a.global_codes[ga]);
        if (it == b.global_codes.end())
            continue;
        const std::size_t gb = static_cast<std::size_t>(it - b.global_codes.begin());
        const double an = a.global_n[ga][ia], ae = a.global_e[ga][ia];
        const double bn = b.global_n[gb][ib], be = b.global_e[gb][ib];
        // Written as C_A + C_B − (e_A e_Bᵀ + e_B e_Aᵀ) = … + (e_A − e_B)(e_A − e_B)ᵀ − e_A e_Aᵀ −
        // e_B e_Bᵀ.
        c.nn -= 2.0 * an * bn;
        c.ee -= 2.0 * ae * be;
        c.ne -= an * be + bn * ae;
    }
    // Round-off can leave −1e-20 on a cancelled diagonal; a covariance is never negative there.
    c.nn = std::max(c.nn, 0.0);
    c.ee = std::max(c.ee, 0.0);
    return c;
}

OverlapPairResult check_overlap_pair(const OverlapColumn &a, std::size_t a_index,
                                     const OverlapColumn &b, std::size_t b_index,
                                     const OverlapOptions &o) {
    OverlapPairResult res;
    res.a = a_index;
    res.b = b_index;
    const double planned = std::hypot(b.head_north - a.head_north, b.head_east - a.head_east);
    res.never_overlaps = !(planned < o.diameter);
    const double d_max = max_centre_distance(o.diameter, o.min_overlap);
    const double limit = 1.0 - o.confidence;
    constexpr double kMdMatch = 1e-3; // m: stations closer than 1 mm are the same depth
    std::size_t i = 0, j = 0;
    res.min_overlap_seen = o.diameter;
    while (i < a.md.size() && j < b.md.size()) {
        if (a.md[i] < b.md[j] - kMdMatch) {
            ++i;
            continue;
        }
        if (b.md[j] < a.md[i] - kMdMatch) {
            ++j;
            continue;
        }
        OverlapRow r;
        r.md = a.md[i];
        r.planned_distance = planned;
        const double dn = b.north[j] - a.north[i], de = b.east[j] - a.east[i];
        r.distance = std::hypot(dn, de);
        r.planned_overlap = chord_width(planned, o.diameter);
        r.overlap = chord_width(r.distance, o.diameter);
        r.rel = relative_covariance(a, i, b, j);
        double var_d;
        if (r.distance > 0) {
            const double un = dn / r.distance, ue = de / r.distance;
            var_d = un * un * r.rel.nn + ue * ue * r.rel.ee + 2.0 * un * ue * r.rel.ne;
        } else {
            var_d = 0.5 * (r.rel.nn + r.rel.ee);
        }
        const double sd = std::sqrt(std::max(var_d, 0.0));
        r.sigma_distance = o.sigma * sd;
        if (r.overlap > 0)
            r.sigma_overlap = o.sigma * (r.distance / r.overlap) * sd;
        r.p_below = probability_outside_disc(dn, de, r.rel, d_max);
        if (r.p_below > limit && !res.first_fail)
            res.first_fail = res.rows.size();
        res.max_p_below = std::max(res.max_p_below, r.p_below);
        res.min_overlap_seen = std::min(res.min_overlap_seen, r.overlap);
        res.rows.push_back(r);
        ++i;
        ++j;
    }
    if (res.rows.empty())
        throw InputError({b.name, 0, 0, "md"},
                         "no measured depth in common with " + a.name +
                             "; the overlap check needs stations at the same depths (within 1 mm)");
    res.pass = !res.first_fail;
    return res;
}

} // namespace eou
