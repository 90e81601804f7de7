// Column overlap: see overlap.hpp for the notation.
#include "eou/overlap.hpp"

#include "eou/error.hpp"
#include "eou/run.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>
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
    SurveyStations stations(survey); // refuses an empty survey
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

namespace {

constexpr double kMdMatch = 1e-3; // m: stations closer than 1 mm are the same depth

// The row of stations ia of a and ib of b (a common depth); p_below from `p_given` when set.
OverlapRow pair_row(const OverlapColumn &a, std::size_t i, const OverlapColumn &b, std::size_t j,
                    double planned, const OverlapOptions &o, double d_max, const double *p_given) {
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
    r.p_below = p_given ? *p_given : probability_outside_disc(dn, de, r.rel, d_max);
    return r;
}

OverlapPairResult start_pair(const OverlapColumn &a, std::size_t a_index, const OverlapColumn &b,
                             std::size_t b_index, const OverlapOptions &o) {
    OverlapPairResult res;
    res.a = a_index;
    res.b = b_index;
    res.planned_distance = std::hypot(b.head_north - a.head_north, b.head_east - a.head_east);
    res.never_overlaps = !(res.planned_distance < o.diameter);
    res.min_overlap_seen = o.diameter;
    return res;
}

void fold(OverlapPairResult &res, const OverlapRow &r, const OverlapOptions &o) {
    if (r.p_below > 1.0 - o.confidence && !res.first_fail) {
        res.first_fail = res.row_count;
        res.first_fail_row = r;
    }
    res.max_p_below = std::max(res.max_p_below, r.p_below);
    res.min_overlap_seen = std::min(res.min_overlap_seen, r.overlap);
    ++res.row_count;
}

void finish_pair(OverlapPairResult &res, const OverlapColumn &a, const OverlapColumn &b) {
    if (res.row_count == 0)
        throw InputError({b.name, 0, 0, "md"},
                         "no measured depth in common with " + a.name +
                             "; the overlap check needs stations at the same depths (within 1 mm)");
    res.pass = !res.first_fail;
}

// A column as its WellRun's blocks come: `col` holds the current block's stations (what
// make_overlap_column stores for them, block-relative indices), `at` the next one to use.
class ColumnBlocks {
public:
    explicit ColumnBlocks(const OverlapColumnInput &in)
        : settings_(in.settings), stations_(*in.survey) { // refuses an empty survey
        settings_.propagation.term_vectors = true;
        settings_.ellipsoid = false;
        run_.emplace(*in.tools, stations_, settings_);
        col.name = in.name;
        col.head_north = in.head_north;
        col.head_east = in.head_east;
        for (std::size_t t = 0; t < run_->terms().size(); ++t) {
            const ErrorTerm &term = *run_->terms()[t];
            if (term.propagation != Propagation::Global)
                continue;
            if (run_->has_term_vector(t)) {
                g_index_.push_back(t);
                col.global_codes.push_back(term.code);
            } else {
                col.global_not_cancelled.push_back(term.code);
            }
        }
        col.global_n.resize(g_index_.size());
        col.global_e.resize(g_index_.size());
    }
    // The next station at `at`, reading the next block when this one is used up; false at the end.
    bool ready() {
        while (at == col.md.size()) {
            if (ended_ || !run_->next(b_)) {
                ended_ = true;
                return false;
            }
            const std::size_t n = b_.rows.size();
            col.md.resize(n);
            col.north.resize(n);
            col.east.resize(n);
            col.total.resize(n);
            for (std::size_t j = 0; j < n; ++j) {
                const StationRow &r = b_.rows[j];
                col.md[j] = r.md;
                col.north[j] = col.head_north + r.north;
                col.east[j] = col.head_east + r.east;
                col.total[j] = {r.cov.nn, r.cov.ee, r.cov.ne};
            }
            for (std::size_t g = 0; g < g_index_.size(); ++g) {
                const double *gn = b_.raw.term_vector[g_index_[g]][0];
                const double *ge = b_.raw.term_vector[g_index_[g]][1];
                col.global_n[g].assign(gn, gn + n);
                col.global_e[g].assign(ge, ge + n);
            }
            at = 0;
        }
        return true;
    }
    // Runs to the end (the warnings and errors of the stations past the last common depth).
    void drain() {
        at = col.md.size();
        while (ready())
            at = col.md.size();
    }
    const std::vector<std::string> &warnings() const { return run_->warnings(); }

    OverlapColumn col;
    std::size_t at = 0;

private:
    RunSettings settings_;
    SurveyStations stations_;
    std::optional<WellRun> run_;
    WellRun::Block b_;
    std::vector<std::size_t> g_index_;
    bool ended_ = false;
};

} // namespace

OverlapPairResult check_overlap_pair(const OverlapColumn &a, std::size_t a_index,
                                     const OverlapColumn &b, std::size_t b_index,
                                     const OverlapOptions &o) {
    OverlapPairResult res = start_pair(a, a_index, b, b_index, o);
    const double d_max = max_centre_distance(o.diameter, o.min_overlap);
    std::size_t i = 0, j = 0;
    while (i < a.md.size() && j < b.md.size()) {
        if (a.md[i] < b.md[j] - kMdMatch) {
            ++i;
            continue;
        }
        if (b.md[j] < a.md[i] - kMdMatch) {
            ++j;
            continue;
        }
        const OverlapRow r = pair_row(a, i, b, j, res.planned_distance, o, d_max, nullptr);
        fold(res, r, o);
        res.rows.push_back(r);
        ++i;
        ++j;
    }
    finish_pair(res, a, b);
    return res;
}

OverlapPairResult stream_overlap_pair(const OverlapColumnInput &ain, std::size_t a_index,
                                      const OverlapColumnInput &bin, std::size_t b_index,
                                      const OverlapOptions &o,
                                      const std::function<void(const OverlapRow &)> &row,
                                      std::vector<double> &p_below,
                                      std::vector<std::string> *warnings_a,
                                      std::vector<std::string> *warnings_b,
                                      std::vector<std::string> *not_cancelled_a) {
    ColumnBlocks a(ain);
    ColumnBlocks b(bin);
    if (not_cancelled_a)
        *not_cancelled_a = a.col.global_not_cancelled;
    OverlapPairResult res = start_pair(a.col, a_index, b.col, b_index, o);
    const double d_max = max_centre_distance(o.diameter, o.min_overlap);
    const bool given = !p_below.empty();
    if (!given)
        p_below.reserve(std::min(ain.survey->size(), bin.survey->size()));
    while (a.ready() && b.ready()) {
        const std::size_t i = a.at, j = b.at;
        if (a.col.md[i] < b.col.md[j] - kMdMatch) {
            ++a.at;
            continue;
        }
        if (b.col.md[j] < a.col.md[i] - kMdMatch) {
            ++b.at;
            continue;
        }
        const double *p = nullptr;
        if (given) {
            if (res.row_count >= p_below.size())
                throw InternalError("stream_overlap_pair: more rows than the first pass gave");
            p = &p_below[res.row_count];
        }
        const OverlapRow r = pair_row(a.col, i, b.col, j, res.planned_distance, o, d_max, p);
        if (!given)
            p_below.push_back(r.p_below);
        fold(res, r, o);
        if (row)
            row(r);
        ++a.at;
        ++b.at;
    }
    a.drain();
    b.drain();
    if (warnings_a)
        *warnings_a = a.warnings();
    if (warnings_b)
        *warnings_b = b.warnings();
    finish_pair(res, a.col, b.col);
    return res;
}

} // namespace eou
