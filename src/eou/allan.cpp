// Allan deviation estimators, confidence intervals and noise fits. See allan.hpp for notation.
// One file above ~600 lines on purpose: the estimator kernels, the Greenhall-Riley edf, the lag-1
// noise identification and the slope fits share that notation and its index conventions.
#include "eou/allan.hpp"

#include "eou/error.hpp"
#include "eou/io/table.hpp"
#include "eou/units.hpp"

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

namespace eou::allan {

std::string_view estimator_name(Estimator e) {
    switch (e) {
    case Estimator::Adev:
        return "adev";
    case Estimator::Oadev:
        return "oadev";
    case Estimator::Mdev:
        return "mdev";
    }
    return "?";
}

std::optional<Estimator> parse_estimator(std::string_view name) {
    if (name == "adev")
        return Estimator::Adev;
    if (name == "oadev")
        return Estimator::Oadev;
    if (name == "mdev")
        return Estimator::Mdev;
    return std::nullopt;
}

namespace {

double mean_of(std::span<const double> rate) {
    // Four partial sums: the mean only has to take the magnitude out of x (a residual constant
    // rate is a straight line that the second differences cancel); 1e-8 relative is plenty.
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    std::size_t i = 0;
    for (; i + 4 <= rate.size(); i += 4) {
        s0 += rate[i];
        s1 += rate[i + 1];
        s2 += rate[i + 2];
        s3 += rate[i + 3];
    }
    for (; i < rate.size(); ++i)
        s0 += rate[i];
    return ((s0 + s1) + (s2 + s3)) / static_cast<double>(rate.size());
}

} // namespace

void rate_to_phase(std::span<const double> rate, double tau0, std::vector<double> &phase) {
    phase.resize(rate.size() + 1);
    phase[0] = 0.0;
    if (rate.empty())
        return;
    const double mean = mean_of(rate);
    double x = 0;
    for (std::size_t i = 0; i < rate.size(); ++i) {
        x += (rate[i] - mean) * tau0;
        phase[i + 1] = x;
    }
}

std::vector<double> rate_to_phase(std::span<const double> rate, double tau0) {
    std::vector<double> phase;
    rate_to_phase(rate, tau0, phase);
    return phase;
}

std::vector<double> rate_to_phase_in_place(std::vector<double> &&rate, double tau0) {
    std::vector<double> x = std::move(rate);
    if (x.empty()) {
        x.push_back(0.0);
        return x;
    }
    const double mean = mean_of(x);
    double acc = 0;
    for (double &v : x) { // x_i overwrites y_i: y_i is consumed before x_{i+1} is written
        const double y = v;
        v = acc;
        acc += (y - mean) * tau0;
    }
    x.push_back(acc);
    return x;
}

std::int64_t max_averaging_factor(std::int64_t n_phase) {
    return n_phase < 5 ? 0 : (n_phase - 1) / 4;
}

std::vector<std::int64_t> averaging_factors(TauSet set, std::int64_t n_phase) {
    std::vector<std::int64_t> out;
    const std::int64_t m_max = max_averaging_factor(n_phase);
    if (m_max < 1)
        return out;
    switch (set) {
    case TauSet::Octave:
        for (std::int64_t m = 1; m <= m_max; m *= 2)
            out.push_back(m);
        break;
    case TauSet::Decade:
        for (std::int64_t decade = 1; decade <= m_max; decade *= 10)
            for (std::int64_t k : {1, 2, 4})
                if (k * decade <= m_max)
                    out.push_back(k * decade);
        break;
    case TauSet::All:
        out.resize(static_cast<std::size_t>(m_max));
        std::iota(out.begin(), out.end(), std::int64_t{1});
        break;
    }
    return out;
}

std::int64_t term_count(Estimator e, std::int64_t n, std::int64_t m) {
    // m > n has no term for any estimator (and 2m, 3m could overflow).
    if (m < 1 || n < 1 || m > n)
        return 0;
    switch (e) {
    case Estimator::Adev:
        return (n - 1) / m - 1;
    case Estimator::Oadev:
        return n - 2 * m;
    case Estimator::Mdev:
        return n - 3 * m + 1;
    }
    return 0;
}

namespace {

// Fused ADEV/OADEV kernel: one blocked pass over the phase record computes the sum of squared
// second differences d_i(m) = x[i+2m] - 2x[i+m] + x[i] for every factor at once (terms
// i = 0 .. count-1 for OADEV, i = 0, m, 2m, ... for ADEV). Why fused: one pass per tau reads the
// record ~3 times per tau from memory (80 MB per pass at 1e7 samples), which is memory-bound;
// blocked, the regions x[b + m_k .. b + m_k + B) of all factors stay in L2 and are shared
// between octaves (2 m_k = m_{k+1}), so each cache line is fetched about once per distinct
// offset. The OADEV inner loop is written with 4-wide vector values (GCC/Clang vector
// extension) and two accumulators; the semantic width is fixed, so the result does not depend
// on the instruction set the clone runs on.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__)
#define EOU_ALLAN_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define EOU_ALLAN_CLONES
#endif

typedef double V4 __attribute__((vector_size(32)));

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
inline V4 load4(const double *p) {
    V4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

constexpr std::int64_t kBlock = 1024;

struct Lane {
    std::int64_t m;
    std::int64_t count; // terms
    double acc[8];      // OADEV vector accumulators (two V4, stored unaligned-safe)
    double tail;        // scalar remainder / ADEV accumulator
};

EOU_ALLAN_CLONES
void overlapping_block(const double *x, Lane &L, std::int64_t lo, std::int64_t hi) {
    const double *p0 = x;
    const double *p1 = x + L.m;
    const double *p2 = x + 2 * L.m;
    V4 a0 = load4(L.acc), a1 = load4(L.acc + 4);
    std::int64_t i = lo;
    for (; i + 8 <= hi; i += 8) {
        const V4 u1 = load4(p1 + i), w1 = load4(p1 + i + 4);
        const V4 d0 = (load4(p2 + i) - (u1 + u1)) + load4(p0 + i);
        const V4 d1 = (load4(p2 + i + 4) - (w1 + w1)) + load4(p0 + i + 4);
        a0 += d0 * d0;
        a1 += d1 * d1;
    }
    std::memcpy(L.acc, &a0, sizeof a0);
    std::memcpy(L.acc + 4, &a1, sizeof a1);
    double t = L.tail;
    for (; i < hi; ++i) {
        const double d = (p2[i] - 2.0 * p1[i]) + p0[i];
        t += d * d;
    }
    L.tail = t;
}

#pragma GCC diagnostic pop

void nonoverlapping_block(const double *x, Lane &L, std::int64_t lo, std::int64_t hi) {
    // Terms j with lo <= j m < hi and j < count.
    const std::int64_t m = L.m;
    std::int64_t j = (lo + m - 1) / m;
    const std::int64_t j_end = std::min(L.count, (hi + m - 1) / m);
    double t = L.tail;
    for (; j < j_end; ++j) {
        const std::int64_t i = j * m;
        const double d = (x[i + 2 * m] - 2.0 * x[i + m]) + x[i];
        t += d * d;
    }
    L.tail = t;
}

// Sums of squared second differences for each factor (same order as `factors`).
std::vector<double> fused_energy(std::span<const double> phase, std::span<const std::int64_t> ms,
                                 bool overlapping) {
    const auto n = static_cast<std::int64_t>(phase.size());
    std::vector<Lane> lanes;
    lanes.reserve(ms.size());
    std::int64_t last = 0; // one past the largest first-point index any factor needs
    for (std::int64_t m : ms) {
        const std::int64_t c = term_count(overlapping ? Estimator::Oadev : Estimator::Adev, n, m);
        lanes.push_back(Lane{m, c, {0, 0, 0, 0, 0, 0, 0, 0}, 0.0});
        last = std::max(last, overlapping ? c : (c - 1) * m + 1);
    }
    const double *x = phase.data();
    for (std::int64_t b = 0; b < last; b += kBlock) {
        const std::int64_t e = b + kBlock;
        for (Lane &L : lanes) {
            if (L.count < 1)
                continue;
            if (overlapping) {
                const std::int64_t hi = std::min(e, L.count);
                if (b < hi)
                    overlapping_block(x, L, b, hi);
            } else {
                nonoverlapping_block(x, L, b, e);
            }
        }
    }
    std::vector<double> out;
    out.reserve(lanes.size());
    for (const Lane &L : lanes) {
        const double *a = L.acc;
        out.push_back(((((a[0] + a[4]) + (a[1] + a[5])) + ((a[2] + a[6]) + (a[3] + a[7])))) +
                      L.tail);
    }
    return out;
}

// MDEV: sum over j of (sum_{i=j}^{j+m-1} d_i)^2 with d_i the second difference above; the
// inner window sum is carried along (v_{j+1} = v_j + d_{j+m} - d_j), O(N) for any m.
double modified_energy(const double *x, std::int64_t m, std::int64_t count) {
    auto d = [x, m](std::int64_t i) { return (x[i + 2 * m] - 2.0 * x[i + m]) + x[i]; };
    double v = 0;
    for (std::int64_t i = 0; i < m; ++i)
        v += d(i);
    double acc = v * v;
    for (std::int64_t j = 1; j < count; ++j) {
        v += d(j + m - 1) - d(j - 1);
        acc += v * v;
    }
    return acc;
}

} // namespace

namespace {

Point make_point(Estimator e, std::int64_t n, std::int64_t m, double tau0, double energy) {
    Point p;
    p.m = m;
    p.tau = static_cast<double>(m) * tau0;
    p.terms = term_count(e, n, m);
    const double md = static_cast<double>(m);
    const double terms = static_cast<double>(p.terms);
    // ADEV/OADEV: SP 1065 Eqs. 7 and 11, sum d^2 / (2 tau^2 terms); MDEV Eq. 14,
    // sum_j (sum_i d_i)^2 / (2 m^2 tau^2 terms).
    const double scale = e == Estimator::Mdev ? md * md : 1.0;
    p.deviation = std::sqrt(energy / (2.0 * scale * p.tau * p.tau * terms));
    return p;
}

} // namespace

Point deviation(std::span<const double> phase, double tau0, Estimator e, std::int64_t m) {
    const std::int64_t factors[1] = {m};
    auto pts = deviations(phase, tau0, e, factors);
    if (!pts.empty())
        return pts.front();
    Point p;
    p.m = m;
    p.tau = static_cast<double>(m) * tau0;
    p.terms = term_count(e, static_cast<std::int64_t>(phase.size()), m);
    return p;
}

std::vector<Point> deviations(std::span<const double> phase, double tau0, Estimator e,
                              std::span<const std::int64_t> factors) {
    const auto n = static_cast<std::int64_t>(phase.size());
    std::vector<std::int64_t> ms;
    for (std::int64_t m : factors)
        if (m >= 1 && term_count(e, n, m) >= 1)
            ms.push_back(m);
    std::vector<Point> out;
    out.reserve(ms.size());
    if (e == Estimator::Mdev) {
        for (std::int64_t m : ms)
            out.push_back(
                make_point(e, n, m, tau0, modified_energy(phase.data(), m, term_count(e, n, m))));
        return out;
    }
    const auto energy = fused_energy(phase, ms, e == Estimator::Oadev);
    for (std::size_t k = 0; k < ms.size(); ++k)
        out.push_back(make_point(e, n, ms[k], tau0, energy[k]));
    return out;
}

// ---- chi-square ------------------------------------------------------------------------------

double chi2_quantile(double p, double dof) {
    return boost::math::quantile(boost::math::chi_squared_distribution<double>(dof), p);
}

// ---- Greenhall & Riley (2004) EDF ------------------------------------------------------------

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Eq. (7): generalized autocovariance kernel of the noise with exponent alpha.
double gr_sw(double t, int alpha) {
    const double a = std::abs(t);
    auto tlog = [a](int power) { return a == 0 ? 0.0 : std::pow(a, power) * std::log(a); };
    switch (alpha) {
    case 2:
        return -a;
    case 1:
        return tlog(2);
    case 0:
        return a * a * a;
    case -1:
        return -tlog(4);
    case -2:
        return -std::pow(a, 5);
    case -3:
        return tlog(6);
    case -4:
        return std::pow(a, 7);
    }
    return 0.0;
}

// Eq. (8): kernel after the phase-averaging filter of length F (F = inf: no averaging).
double gr_sx(double t, double F, int alpha) {
    if (std::isinf(F))
        return gr_sw(t, alpha + 2);
    return F * F * (2.0 * gr_sw(t, alpha) - gr_sw(t - 1.0 / F, alpha) - gr_sw(t + 1.0 / F, alpha));
}

// Eq. (9): after the d-th difference (binomial coefficients of (1 - B)^d (1 - B^-1)^d).
double gr_sz(double t, double F, int alpha, int d) {
    static const std::array<std::array<double, 4>, 3> kCoef{{
        {2, -1, 0, 0},
        {6, -4, 1, 0},
        {20, -15, 6, -1},
    }};
    const auto &c = kCoef[static_cast<std::size_t>(d - 1)];
    double s = c[0] * gr_sx(t, F, alpha);
    for (int k = 1; k <= d; ++k)
        s += c[static_cast<std::size_t>(k)] * (gr_sx(t - k, F, alpha) + gr_sx(t + k, F, alpha));
    return s;
}

// Eq. (10).
double gr_basic_sum(double J, double M, double S, double F, int alpha, int d) {
    const double z0 = gr_sz(0, F, alpha, d);
    const double zJ = gr_sz(J / S, F, alpha, d);
    double s = z0 * z0 + (1.0 - J / M) * zJ * zJ;
    for (std::int64_t j = 1; j < static_cast<std::int64_t>(J); ++j) {
        const double z = gr_sz(static_cast<double>(j) / S, F, alpha, d);
        s += 2.0 * (1.0 - static_cast<double>(j) / M) * z * z;
    }
    return s;
}

struct A01 {
    double a0, a1;
};
constexpr A01 kNone{-1, -1};
// Greenhall & Riley Table 1 (modified variances) and Table 2 (unmodified), rows alpha = 2 .. -4,
// columns d = 1, 2, 3.
constexpr std::array<std::array<A01, 3>, 7> kTable1{{
    {{{2.0 / 3, 1.0 / 3}, {7.0 / 9, 0.5}, {22.0 / 25, 2.0 / 3}}},
    {{{0.840, 0.345}, {0.997, 0.616}, {1.141, 0.843}}},
    {{{1.079, 0.368}, {1.033, 0.607}, {1.184, 0.848}}},
    {{kNone, {1.048, 0.534}, {1.180, 0.816}}},
    {{kNone, {1.302, 0.535}, {1.175, 0.777}}},
    {{kNone, kNone, {1.194, 0.703}}},
    {{kNone, kNone, {1.489, 0.702}}},
}};
constexpr std::array<std::array<A01, 3>, 7> kTable2{{
    {{{1.5, 0.5}, {35.0 / 18, 1.0}, {231.0 / 100, 1.5}}},
    {{{78.6, 25.2}, {790.0, 410.0}, {9950.0, 6520.0}}},
    {{{2.0 / 3, 1.0 / 6}, {2.0 / 3, 1.0 / 3}, {7.0 / 9, 0.5}}},
    {{kNone, {0.852, 0.375}, {0.997, 0.617}}},
    {{kNone, {1.079, 0.368}, {1.033, 0.607}}},
    {{kNone, kNone, {1.053, 0.553}}},
    {{kNone, kNone, {1.302, 0.535}}},
}};
// Table 3 (alpha = 1, unmodified): b0, b1 per d.
constexpr std::array<A01, 3> kTable3{{{6.0, 4.0}, {15.23, 12.0}, {47.8, 40.0}}};

std::optional<double> edf_gr(int alpha, int d, double m, double N, bool overlapping,
                             bool modified) {
    if (alpha + 2 * d <= 1 || alpha > 2 || alpha < -4 || d < 1 || d > 3)
        return std::nullopt;
    const double F = modified ? 1.0 : m;
    const double S = overlapping ? m : 1.0;
    const double L = m / F + m * d;
    const double M = 1.0 + std::floor(S * (N - L) / m);
    if (M < 1)
        return std::nullopt;
    const double J = std::min(M, (d + 1) * S);
    constexpr double kJmax = 100;
    const double r = M / S;
    const auto row = static_cast<std::size_t>(2 - alpha);
    const auto col = static_cast<std::size_t>(d - 1);
    auto direct = [&](double Fp) {
        const double z0 = gr_sz(0, Fp, alpha, d);
        return z0 * z0 * M / gr_basic_sum(J, M, S, Fp, alpha, d);
    };
    auto small_r = [&](double Fp_over, double scale2) {
        const double mp = kJmax / r;
        const double Fp = std::isnan(Fp_over) ? mp : Fp_over;
        return scale2 * kJmax / gr_basic_sum(kJmax, kJmax, mp, Fp, alpha, d);
    };
    if (modified) { // case 1
        if (J <= kJmax)
            return direct(1.0);
        if (r > d + 1) {
            const A01 t = kTable1[row][col];
            if (t.a0 < 0)
                return std::nullopt;
            return 1.0 / ((t.a0 - t.a1 / r) / r);
        }
        const double z0 = gr_sz(0, 1.0, alpha, d);
        return small_r(1.0, z0 * z0);
    }
    if (alpha <= 0) { // case 2
        if (J <= kJmax)
            return direct(m * (d + 1) <= kJmax ? m : kInf);
        if (r > d + 1) {
            const A01 t = kTable2[row][col];
            if (t.a0 < 0)
                return std::nullopt;
            return 1.0 / ((t.a0 - t.a1 / r) / r);
        }
        const double z0 = gr_sz(0, kInf, alpha, d);
        return small_r(kInf, z0 * z0);
    }
    if (alpha == 1) { // case 3
        if (J <= kJmax)
            return direct(m);
        const A01 b = kTable3[col];
        const double bl = b.a0 + b.a1 * std::log(m);
        if (r > d + 1) {
            const A01 t = kTable2[row][col];
            return 1.0 / ((t.a0 - t.a1 / r) / (bl * bl * r));
        }
        return small_r(std::numeric_limits<double>::quiet_NaN(), bl * bl);
    }
    // case 4: alpha = 2, unmodified.
    const double K = std::ceil(r);
    if (K <= d)
        return std::nullopt; // too few terms for the closed form
    auto binom = [](double n, double k) {
        return std::exp(std::lgamma(n + 1) - std::lgamma(k + 1) - std::lgamma(n - k + 1));
    };
    const double a0 = binom(4.0 * d, 2.0 * d) / std::pow(binom(2.0 * d, d), 2);
    const double a1 = d / 2.0;
    return 1.0 / ((a0 - a1 / r) / M);
}

} // namespace

std::optional<double> edf_greenhall(Estimator e, int alpha, std::int64_t m, std::int64_t n_phase) {
    const bool overlapping = e != Estimator::Adev;
    const bool modified = e == Estimator::Mdev;
    return edf_gr(alpha, 2, static_cast<double>(m), static_cast<double>(n_phase), overlapping,
                  modified);
}

Interval chi2_interval(double deviation, double edf, double confidence) {
    const double p_lo = 0.5 * (1.0 - confidence);
    const double p_hi = 1.0 - p_lo;
    return {deviation * std::sqrt(edf / chi2_quantile(p_hi, edf)),
            deviation * std::sqrt(edf / chi2_quantile(p_lo, edf))};
}

double relative_error_v30(std::int64_t n_samples, std::int64_t m) {
    const double ratio = static_cast<double>(n_samples) / static_cast<double>(m);
    return ratio > 1 ? 1.0 / std::sqrt(2.0 * (ratio - 1.0)) : kInf;
}

// ---- lag-1 autocorrelation noise identification ----------------------------------------------
//
// Riley & Greenhall (2004), SP 1065 §5.6: the phase decimated by m, z_j = x[j m] minus its fitted
// line, is differenced d = 0, 1, 2 times until the lag-1 autocorrelation r1 of the series shows
// white noise (delta = r1 / (1 + r1) < 0.25); alpha = 2 - 2 d - round(2 delta).
//
// Two passes over the record whatever d turns out to be: the line's sums, then for d = 0, 1 and
// 2 at once the sums from which r1 follows (see SeriesMoments). (Testing one d at a time, a mean
// pass and a lag-1 pass each, read the record up to 7 times.)

namespace {

// Sums of a series v_0 .. v_{n-1} for its lag-1 autocorrelation about its mean, in one pass:
// u_i = v_i - v_0 (a shift by a value of the series keeps the raw sums of the order of the
// spread, so nothing cancels), S1 = sum u, S2 = sum u^2, P = sum_{i>=1} u_{i-1} u_i. With
// mu = S1 / n: sum (u_i - mu)^2 = S2 - mu S1, and sum_{i>=1} (u_{i-1} - mu)(u_i - mu)
// = P - mu (2 S1 - u_0 - u_{n-1}) + (n - 1) mu^2, u_0 = 0.
struct SeriesMoments {
    double shift = 0, s1 = 0, s2 = 0, p = 0, last = 0;
    std::size_t n = 0;

    void add(double v) {
        if (n == 0)
            shift = v;
        next(v);
    }
    void next(double v) { // add() after the first value (n >= 1)
        const double u = v - shift;
        s1 += u;
        s2 += u * u;
        p += last * u; // last = 0 before the first value
        last = u;
        ++n;
    }

    double r1() const {
        if (n == 0)
            return 0.0;
        const double nn = static_cast<double>(n), mu = s1 / nn;
        const double den = s2 - mu * s1;
        const double num = p - mu * (2.0 * s1 - last) + (nn - 1.0) * mu * mu;
        return den > 0 ? num / den : 0.0;
    }
};

// The series of z_j differenced 0, 1 and 2 times, fed one z at a time in order.
struct NoiseMoments {
    SeriesMoments d[3];
    double z_prev = 0, v1_prev = 0;
    std::size_t k = 0;

    void add(double z) {
        d[0].add(z);
        if (k >= 1) {
            const double v1 = z - z_prev;
            d[1].add(v1);
            if (k >= 2)
                d[2].add(v1 - v1_prev);
            v1_prev = v1;
        }
        z_prev = z;
        ++k;
    }
    // add() of z_j = x[j m] - (a + b j) for j in [j0, j1), from the third z on (k >= 2): the same
    // operations on the same values, with the d = 0 and d = 1 sums side by side in the two lanes
    // of a vector (each lane's arithmetic is the scalar one, so the sums are bit for bit those
    // of add()).
    void steady(const double *x, std::int64_t m, std::int64_t j0, std::int64_t j1, double a,
                double b) {
        using V2 = double __attribute__((vector_size(16)));
        const V2 shift = {d[0].shift, d[1].shift};
        V2 s1 = {d[0].s1, d[1].s1}, s2 = {d[0].s2, d[1].s2}, p = {d[0].p, d[1].p},
           last = {d[0].last, d[1].last};
        double e1 = d[2].s1, e2 = d[2].s2, ep = d[2].p, elast = d[2].last;
        const double eshift = d[2].shift;
        double zp = z_prev, v1p = v1_prev;
        for (std::int64_t j = j0; j < j1; ++j) {
            const double z = x[static_cast<std::size_t>(j * m)] - (a + b * static_cast<double>(j));
            const double v1 = z - zp;
            const V2 u = V2{z, v1} - shift;
            s1 += u;
            s2 += u * u;
            p += last * u;
            last = u;
            const double w = (v1 - v1p) - eshift;
            e1 += w;
            e2 += w * w;
            ep += elast * w;
            elast = w;
            v1p = v1;
            zp = z;
        }
        const auto n = static_cast<std::size_t>(std::max<std::int64_t>(0, j1 - j0));
        for (int i = 0; i < 2; ++i) {
            d[i].s1 = s1[i];
            d[i].s2 = s2[i];
            d[i].p = p[i];
            d[i].last = last[i];
            d[i].n += n;
        }
        d[2].s1 = e1;
        d[2].s2 = e2;
        d[2].p = ep;
        d[2].last = elast;
        d[2].n += n;
        z_prev = zp;
        v1_prev = v1p;
        k += n;
    }

    // alpha from the first d whose series looks white (d = 2 at most); `count` points z_j.
    std::optional<int> alpha(std::size_t count) const {
        constexpr int kDmax = 2;
        for (int dd = 0;; ++dd) {
            const double r1 = d[dd].r1();
            const double delta = r1 / (1.0 + r1);
            if (delta < 0.25 || dd >= kDmax) {
                const int a = static_cast<int>(-std::lround(2.0 * delta)) - 2 * dd + 2;
                return std::clamp(a, -2, 2);
            }
            if (count - static_cast<std::size_t>(dd) - 1 < 3) // too short to difference again
                return std::nullopt;
        }
    }
};

// Least-squares line through (j, x[j m]), j = 0 .. count-1, from its four sums.
struct TrendSums {
    double st = 0, sz = 0, stt = 0, stz = 0;
    void add(double t, double z) {
        st += t;
        sz += z;
        stt += t * t;
        stz += t * z;
    }
    void line(std::size_t count, double &icpt, double &slope) const {
        const double nz = static_cast<double>(count);
        slope = (nz * stz - st * sz) / (nz * stt - st * st);
        icpt = (sz - slope * st) / nz;
    }
};

} // namespace

std::optional<int> identify_noise(std::span<const double> phase, std::int64_t m) {
    const auto n = static_cast<std::int64_t>(phase.size());
    if (m < 1 || n / m < 30)
        return std::nullopt;
    const auto count = static_cast<std::size_t>((n - 1) / m + 1); // i = 0, m, 2m, ... < n
    auto x = [&](std::size_t j) {
        return phase[static_cast<std::size_t>(static_cast<std::int64_t>(j) * m)];
    };
    // Remove a linear trend (a constant rate offset) before testing: it would read as a random
    // walk at d = 0.
    TrendSums t;
    for (std::size_t j = 0; j < count; ++j)
        t.add(static_cast<double>(j), x(j));
    double icpt = 0, slope = 0;
    t.line(count, icpt, slope);
    NoiseMoments s;
    for (std::size_t j = 0; j < count; ++j)
        s.add(x(j) - (icpt + slope * static_cast<double>(j)));
    return s.alpha(count);
}

namespace {

// identify_noise() for several factors at once, with the same sums in the same order: each pass
// advances every factor through one blocked sweep over the record (a block stays in cache for
// all the factors; for m < 8 a strided pass still reads every cache line).
struct NoiseTask {
    std::int64_t m = 1;
    std::size_t count = 0; // decimated points
    int stage = 0;         // 0 trend sums; 1 moments; 2 done
    TrendSums trend;
    double icpt = 0, slope = 0;
    NoiseMoments moments;

    // Points j (decimated index) with j m in [lo, hi), j < count.
    void sweep(const double *x, std::int64_t lo, std::int64_t hi) {
        const std::int64_t j0 = (lo + m - 1) / m;
        const std::int64_t j1 =
            std::min<std::int64_t>((hi + m - 1) / m, static_cast<std::int64_t>(count));
        if (stage == 0) {
            TrendSums t = trend;
            for (std::int64_t j = j0; j < j1; ++j)
                t.add(static_cast<double>(j), x[static_cast<std::size_t>(j * m)]);
            trend = t;
            return;
        }
        NoiseMoments s = moments;
        const double a = icpt, b = slope;
        std::int64_t j = j0;
        for (; j < j1 && j < 2; ++j)
            s.add(x[static_cast<std::size_t>(j * m)] - (a + b * static_cast<double>(j)));
        s.steady(x, m, j, j1, a, b);
        moments = s;
    }

    void advance() {
        if (stage == 0)
            trend.line(count, icpt, slope);
        ++stage;
    }
};

} // namespace

std::vector<std::optional<int>> identify_noise_all(std::span<const double> phase,
                                                   std::span<const std::int64_t> factors) {
    const auto n = static_cast<std::int64_t>(phase.size());
    std::vector<std::optional<int>> out(factors.size());
    std::vector<NoiseTask> tasks;
    std::vector<std::size_t> slot;
    for (std::size_t k = 0; k < factors.size(); ++k) {
        const std::int64_t m = factors[k];
        if (m < 1 || n / m < 30)
            continue;
        NoiseTask t;
        t.m = m;
        t.count = static_cast<std::size_t>((n - 1) / m + 1);
        tasks.push_back(t);
        slot.push_back(k);
    }
    constexpr std::int64_t kBlock = 1 << 15; // 256 KB of phase: stays in L2 for all factors
    for (int pass = 0; pass < 2 && !tasks.empty(); ++pass) {
        for (std::int64_t lo = 0; lo < n; lo += kBlock) {
            const std::int64_t hi = std::min(n, lo + kBlock);
            for (NoiseTask &t : tasks)
                t.sweep(phase.data(), lo, hi);
        }
        for (NoiseTask &t : tasks)
            t.advance();
    }
    for (std::size_t k = 0; k < tasks.size(); ++k)
        out[slot[k]] = tasks[k].moments.alpha(tasks[k].count);
    return out;
}

std::vector<Row> analyse(std::span<const double> phase, double tau0, Estimator e,
                         std::span<const std::int64_t> factors, std::optional<int> alpha_override,
                         double confidence) {
    return analyse(phase, tau0, e, factors, alpha_override, confidence,
                   [](std::size_t n, const std::function<void(std::size_t)> &work) {
                       for (std::size_t i = 0; i < n; ++i)
                           work(i);
                   },
                   1);
}

std::vector<Row> analyse(std::span<const double> phase, double tau0, Estimator e,
                         std::span<const std::int64_t> factors, std::optional<int> alpha_override,
                         double confidence, const ForEach &for_each, unsigned parallelism) {
    std::vector<Row> rows;
    const auto n = static_cast<std::int64_t>(phase.size());
    // The factors with at least one term (those deviations() reports), in order.
    std::vector<std::int64_t> used;
    for (std::int64_t m : factors)
        if (m >= 1 && term_count(e, n, m) >= 1)
            used.push_back(m);
    // Work split into groups of factors of about equal cost (largest first to the least loaded
    // group): the sums of the deviations (each factor's sum is accumulated in the same order
    // whatever group it is in, so the values do not depend on the split) and the fused noise
    // identification; every group is one task of `for_each`, all of them run together.
    auto split = [&](auto cost) {
        const std::size_t groups = std::clamp<std::size_t>(parallelism, 1, used.size());
        std::vector<std::vector<std::size_t>> members(groups);
        std::vector<double> load(groups, 0.0);
        std::vector<std::size_t> order(used.size());
        for (std::size_t k = 0; k < order.size(); ++k)
            order[k] = k;
        std::stable_sort(order.begin(), order.end(),
                         [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
        for (std::size_t k : order) {
            const auto g = static_cast<std::size_t>(
                std::min_element(load.begin(), load.end()) - load.begin());
            members[g].push_back(k);
            load[g] += cost(k);
        }
        for (auto &g : members)
            std::sort(g.begin(), g.end());
        return members;
    };
    std::vector<std::vector<std::size_t>> sum_groups, noise_groups;
    if (!used.empty()) {
        sum_groups = split([&](std::size_t k) {
            const double m = static_cast<double>(used[k]);
            return e == Estimator::Adev ? static_cast<double>(n) / m : static_cast<double>(n) - m;
        });
        if (!alpha_override)
            noise_groups = split([&](std::size_t k) {
                return static_cast<double>(n) / static_cast<double>(used[k]);
            });
    }
    std::vector<Point> points(used.size());
    std::vector<std::optional<int>> identified(used.size());
    for_each(sum_groups.size() + noise_groups.size(), [&](std::size_t task) {
        const bool sums = task < sum_groups.size();
        const auto &members = sums ? sum_groups[task] : noise_groups[task - sum_groups.size()];
        std::vector<std::int64_t> ms;
        for (std::size_t k : members)
            ms.push_back(used[k]);
        if (sums) {
            const auto pts = deviations(phase, tau0, e, ms);
            for (std::size_t i = 0; i < members.size(); ++i)
                points[members[i]] = pts[i];
        } else {
            const auto alphas = identify_noise_all(phase, ms);
            for (std::size_t i = 0; i < members.size(); ++i)
                identified[members[i]] = alphas[i];
        }
    });
    for (const Point &p : points)
        if (!std::isfinite(p.deviation))
            throw NumericError("the deviation at tau = " + io::number_text(p.tau, 6) +
                               " s is not finite: the samples (or their sums over tau) exceed "
                               "the range of a double; scale the log down");
    std::optional<int> last_alpha;
    for (std::size_t k = 0; k < points.size(); ++k) {
        const Point &p = points[k];
        Row r;
        r.point = p;
        std::optional<int> alpha = alpha_override ? alpha_override : identified[k];
        // Past N/m < 30 the lag-1 test has too few points: keep the last identified type (the
        // curve's long-tau end is normally the same noise as just before it).
        if (!alpha)
            alpha = last_alpha;
        last_alpha = alpha;
        r.alpha = alpha.value_or(0);
        // MDEV distinguishes white and flicker PM; ADEV/OADEV edf needs alpha + 2d > 1 only.
        if (alpha) {
            if (auto edf = edf_greenhall(e, *alpha, p.m, n); edf && *edf > 0) {
                r.edf = *edf;
                r.chi2 = chi2_interval(p.deviation, *edf, confidence);
            }
        }
        const double rel = relative_error_v30(n - 1, p.m);
        r.v30 = {p.deviation * std::max(0.0, 1.0 - rel), p.deviation * (1.0 + rel)};
        rows.push_back(r);
    }
    return rows;
}

// ---- noise fits ------------------------------------------------------------------------------

namespace {

// Fixed-slope line through points [first, last] of (log10 tau, log10 sigma), weights 1/m (the
// variance of log sigma grows like m for an Allan curve).
SlopeFit fit_fixed_slope(const std::vector<Point> &c, std::size_t first, std::size_t last,
                         double slope, double tau_read) {
    double sw = 0, swy = 0;
    for (std::size_t k = first; k <= last; ++k) {
        const double w = 1.0 / static_cast<double>(c[k].m);
        sw += w;
        swy += w * (std::log10(c[k].deviation) - slope * std::log10(c[k].tau));
    }
    const double intercept = swy / sw;
    double ss = 0;
    for (std::size_t k = first; k <= last; ++k) {
        const double res = std::log10(c[k].deviation) - (intercept + slope * std::log10(c[k].tau));
        ss += res * res;
    }
    SlopeFit f;
    f.slope = slope;
    f.tau_read = tau_read;
    f.value = std::pow(10.0, intercept + slope * std::log10(tau_read));
    f.tau_min = c[first].tau;
    f.tau_max = c[last].tau;
    f.points = static_cast<int>(last - first + 1);
    f.rms_residual = std::sqrt(ss / static_cast<double>(f.points));
    return f;
}

// Longest run of consecutive segments whose log-log slope lies in [lo, hi], among segments
// [begin, end) (segment k joins point k and k + 1). Returns the point range.
std::optional<std::pair<std::size_t, std::size_t>> longest_run(const std::vector<double> &seg,
                                                               std::size_t begin, std::size_t end,
                                                               double lo, double hi) {
    std::optional<std::pair<std::size_t, std::size_t>> best;
    std::size_t k = begin;
    while (k < end) {
        if (!(seg[k] >= lo && seg[k] <= hi)) { // a NaN slope is outside too
            ++k;
            continue;
        }
        std::size_t j = k;
        while (j < end && seg[j] >= lo && seg[j] <= hi)
            ++j;
        if (!best || (j - k) > (best->second - best->first))
            best = std::pair{k, j};
        k = j;
    }
    return best; // points first .. second (inclusive)
}

} // namespace

namespace {

// Non-overlapping clusters behind a point: OADEV's many terms are strongly correlated at long
// tau, the number of independent second differences is about N/m - 2.
std::int64_t independent_clusters(const Point &p, Estimator e) {
    if (e == Estimator::Adev)
        return p.terms;
    return (p.terms + 2 * p.m) / p.m - 2;
}

} // namespace

NoiseParameters fit_noise(std::span<const Point> curve, Estimator e, std::int64_t min_terms) {
    NoiseParameters out;
    if (e == Estimator::Mdev)
        return out;
    std::vector<Point> c, all;
    for (const Point &p : curve) {
        if (!(p.deviation > 0 && p.tau > 0))
            continue;
        all.push_back(p);
        if (independent_clusters(p, e) >= min_terms)
            c.push_back(p);
        else if (!out.excluded_from_tau || p.tau < *out.excluded_from_tau)
            out.excluded_from_tau = p.tau;
    }
    out.excluded_points = all.size() - c.size();
    std::sort(c.begin(), c.end(), [](const Point &a, const Point &b) { return a.tau < b.tau; });
    std::sort(all.begin(), all.end(), [](const Point &a, const Point &b) { return a.tau < b.tau; });
    // The first local minimum of the whole curve, reported when the kept points do not reach it.
    for (std::size_t k = 1; k + 1 < all.size(); ++k)
        if (all[k].deviation < all[k - 1].deviation && all[k + 1].deviation >= all[k].deviation) {
            if (independent_clusters(all[k + 1], e) < min_terms) { // not confirmed by kept points
                out.excluded_minimum_tau = all[k].tau;
                out.excluded_minimum_deviation = all[k].deviation;
                out.excluded_minimum_clusters = independent_clusters(all[k], e);
            }
            break;
        }
    if (c.size() < 2)
        return out;
    std::vector<double> seg(c.size() - 1);
    for (std::size_t k = 0; k + 1 < c.size(); ++k)
        seg[k] = std::log(c[k + 1].deviation / c[k].deviation) / std::log(c[k + 1].tau / c[k].tau);
    // The flat minimum is the first local minimum: where the curve stops falling. (Not the
    // global one: past a Gauss-Markov hump, or for any bounded bias, the curve falls again as
    // tau^-1/2 and the global minimum sits at the longest tau.)
    std::size_t kmin = c.size() - 1;
    for (std::size_t k = 1; k + 1 < c.size(); ++k)
        if (c[k].deviation < c[k - 1].deviation && c[k + 1].deviation >= c[k].deviation) {
            kmin = k;
            break;
        }
    // A window of +-0.2 around the ideal slope separates -1/2 from the -1 of quantization /
    // white PM and from the 0 of the flicker floor.
    if (auto run = longest_run(seg, 0, kmin, -0.7, -0.3))
        out.random_walk = fit_fixed_slope(c, run->first, run->second, -0.5, 1.0);
    if (kmin > 0 && kmin + 1 < c.size()) {
        out.sigma_min = c[kmin].deviation;
        out.tau_at_min = c[kmin].tau;
        out.bias_instability = c[kmin].deviation / kFlickerFloorFactor;
    }
    if (kmin + 1 < c.size())
        if (auto run = longest_run(seg, kmin, seg.size(), 0.3, 0.7))
            out.rate_random_walk = fit_fixed_slope(c, run->first, run->second, 0.5, 3.0);
    return out;
}

DatasheetFigures datasheet_figures(const NoiseParameters &fit, double to_si, bool gyro) {
    auto to_deg = [](double si) { return si / units::kDeg; };
    DatasheetFigures d;
    if (fit.random_walk) {
        const double si = fit.random_walk->value * to_si;
        d.random_walk = gyro ? to_deg(si) * 60 : si * 60;
        d.random_walk_per_hz = gyro ? to_deg(si) : si;
    }
    if (fit.bias_instability) {
        const double si = *fit.bias_instability * to_si;
        d.bias_instability = gyro ? to_deg(si) * 3600 : si / (units::kStandardGravity * 1e-3);
    }
    if (fit.rate_random_walk) {
        const double si = fit.rate_random_walk->value * to_si;
        d.rate_random_walk = gyro ? to_deg(si) * 3600 * 60 : si;
    }
    return d;
}

} // namespace eou::allan
