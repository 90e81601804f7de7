// Inclinometer logs, the mathematics (docs/inclinometer.md; notation in inclinometer.hpp).
#include "eou/inclinometer.hpp"

#include "eou/huge_pages.hpp"
#include "eou/units.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>
#include <sstream>

namespace eou {

namespace {

constexpr std::size_t kMaxErrors = 20;

std::string fmt(double v) {
    std::ostringstream o;
    o.precision(6);
    o << v;
    return o.str();
}

// The readings' arrays as the desurvey needs them: all of one length (else Error, a caller's
// mistake), every value finite (else an InputError at the row's line, collected, and false:
// the caller throws them with those found before, as nothing can be computed from them).
bool check_readings(const std::vector<double>& depth, const std::vector<int>& line,
                    std::initializer_list<std::pair<const char*, const std::vector<double>*>> columns,
                    const std::string& source, std::vector<InputError>& errors) {
    const std::size_t n = depth.size();
    bool same = line.size() == n;
    for (const auto& [name, c] : columns) same = same && c->size() == n;
    if (!same) {
        std::string sizes = "depth " + std::to_string(n) + ", line " + std::to_string(line.size());
        for (const auto& [name, c] : columns) sizes += std::string(", ") + name + " " + std::to_string(c->size());
        throw Error(source + ": the readings' columns differ in length (" + sizes + "); expected one value per row in each");
    }
    const auto all_finite = [](const std::vector<double>& v) {
        bool ok = true;
        for (double x : v) ok &= std::isfinite(x);
        return ok;
    };
    bool finite = all_finite(depth);
    for (const auto& [name, c] : columns) finite = finite && all_finite(*c);
    if (finite) return true;
    for (std::size_t k = 0; k < n; ++k) {
        bool row = std::isfinite(depth[k]);
        for (const auto& [name, c] : columns) row = row && std::isfinite((*c)[k]);
        if (row) continue;
        if (!std::isfinite(depth[k]) && errors.size() < kMaxErrors)
            errors.emplace_back(SourceLocation{source, line[k], 0, "depth"}, "depth is not a finite number");
        for (const auto& [name, c] : columns)
            if (!std::isfinite((*c)[k]) && errors.size() < kMaxErrors)
                errors.emplace_back(SourceLocation{source, line[k], 0, name},
                                    std::string("column '") + name + "' is not a finite number");
    }
    return false;
}

// Sorts the rows by depth when they are not in order (inclinometer software often lists
// bottom-up; the sort is stable), then reports repeated and negative depths.
void sort_and_check_depths(std::vector<double>& depth, std::vector<int>& line,
                           std::initializer_list<std::vector<double>*> columns,
                           const std::string& source, std::vector<InputError>& errors) {
    const std::size_t n = depth.size();
    if (!std::is_sorted(depth.begin(), depth.end())) {
        std::vector<std::size_t> order(n);
        std::iota(order.begin(), order.end(), std::size_t{0});
        std::stable_sort(order.begin(), order.end(),
                         [&depth](std::size_t a, std::size_t b) { return depth[a] < depth[b]; });
        const auto permute = [&order, n](auto& v) {
            auto sorted = v;
            for (std::size_t k = 0; k < n; ++k) sorted[k] = v[order[k]];
            v.swap(sorted);
        };
        permute(depth);
        permute(line);
        for (std::vector<double>* c : columns) permute(*c);
    }
    for (std::size_t k = 1; k < n; ++k)
        if (!(depth[k] > depth[k - 1]) && errors.size() < kMaxErrors)
            errors.emplace_back(SourceLocation{source, line[k], 0, "depth"},
                                "depth " + std::to_string(depth[k]) + " repeats line " +
                                    std::to_string(line[k - 1]) + "; depths must be distinct");
    for (std::size_t k = 0; k < n; ++k)
        if (depth[k] < 0 && errors.size() < kMaxErrors)
            errors.emplace_back(SourceLocation{source, line[k], 0, "depth"},
                                "depth " + std::to_string(depth[k]) + " is negative; must be >= 0");
}

// The A axis's azimuth as its cosine and sine (computed once per log).
struct AxisAzimuth {
    double c, s;
    explicit AxisAzimuth(double a_az) : c(std::cos(a_az)), s(std::sin(a_az)) {}
};

// Horizontal direction vector (sin-components along A and B) -> NEV inc/azi.
void direction(double sa, double sb, const AxisAzimuth& a, double& inc, double& azi) {
    const double n = sa * a.c - sb * a.s;
    const double e = sa * a.s + sb * a.c;
    const double s = std::min(1.0, std::hypot(n, e));
    inc = std::asin(s);
    azi = s == 0 ? 0.0 : wrap_two_pi(std::atan2(e, n));
}

// hypot(x, y) > 1, decided without hypot for the usual short vector: x² + y² is within a few
// ulps of the true square, so below 0.999999 the length is certainly below 1. NaN goes to
// hypot, which is +inf when the other component is infinite.
bool longer_than_one(double x, double y) {
    return !(x * x + y * y < 0.999999) && std::hypot(x, y) > 1.0;
}

// The direction vector v_k = (da_k - da_{k-1}, db_k - db_{k-1}) / L_k of interval k; returns L_k.
double interval(const std::vector<double>& depth, const std::vector<double>& da,
                const std::vector<double>& db, std::size_t k, double& va, double& vb) {
    const double L = depth[k] - depth[k - 1];
    va = (da[k] - da[k - 1]) / L;
    vb = (db[k] - db[k - 1]) / L;
    return L;
}

// A cumulative-displacement profile: depth (m, ascending), da/db the displacement along A and B
// (m) at each depth, any common reference (only differences enter), and each depth's source
// line and flag.
struct Profile {
    std::vector<double> depth, da, db;
    std::vector<int> line;
    std::vector<ReadingFlag> flag;
    void reserve(std::size_t n) {
        reserve_huge(depth, n);
        reserve_huge(da, n);
        reserve_huge(db, n);
        reserve_huge(line, n);
        reserve_huge(flag, n);
    }
    void push(double d, double a, double b, int l, ReadingFlag f) {
        depth.push_back(d);
        da.push_back(a);
        db.push_back(b);
        line.push_back(l);
        flag.push_back(f);
    }
};

// Stations of a profile: a station takes the mean of its two adjacent interval vectors (the end
// stations their only one). An interval longer than its length is an error (collected with
// `errors`, which are then thrown). Fills the survey's md, inc, azi and line and the log's
// profile and flags, taking the profile's arrays.
void stations_from_profile(Profile&& p, double a_az, const std::string& source, InclinometerLog& log,
                           std::vector<InputError>& errors) {
    const std::size_t n = p.depth.size();
    Survey& s = log.survey;
    const AxisAzimuth axis(a_az);
    s.inc.clear();
    s.azi.clear();
    reserve_huge(s.inc, n);
    reserve_huge(s.azi, n);
    double va = 0, vb = 0; // interval k
    double na = 0, nb = 0; // interval k + 1
    for (std::size_t k = 0; k < n; ++k) {
        if (k + 1 < n) {
            const double L = interval(p.depth, p.da, p.db, k + 1, na, nb);
            if (longer_than_one(na, nb) && errors.size() < kMaxErrors)
                errors.emplace_back(SourceLocation{source, p.line[k + 1], 0, ""},
                                    "displacement change " + fmt(std::hypot(na, nb) * L) +
                                        " m exceeds the interval length " + fmt(L) + " m");
        }
        double sa, sb;
        if (k == 0) sa = na, sb = nb;
        else if (k == n - 1) sa = va, sb = vb;
        else sa = 0.5 * (va + na), sb = 0.5 * (vb + nb);
        double inc, azi;
        direction(sa, sb, axis, inc, azi);
        s.inc.push_back(inc);
        s.azi.push_back(azi);
        va = na, vb = nb;
    }
    throw_if_errors(errors);
    s.md = std::move(p.depth);
    s.line = std::move(p.line);
    log.disp_a = std::move(p.da);
    log.disp_b = std::move(p.db);
    log.flags = std::move(p.flag);
    log.a_axis_azimuth = a_az;
}

} // namespace

const char* reading_flag_name(ReadingFlag f) {
    switch (f) {
    case ReadingFlag::None: return "";
    case ReadingFlag::ChecksumA: return "checksum-A";
    case ReadingFlag::ChecksumB: return "checksum-B";
    case ReadingFlag::ChecksumAB: return "checksum-A+B";
    case ReadingFlag::Gap: return "gap";
    }
    return "";
}

void check_probe_options(const ProbeOptions& o) {
    if (!(o.probe_constant > 0) || !std::isfinite(o.probe_constant))
        throw Error("--probe-constant must be a finite number > 0");
    if (!std::isfinite(o.a_axis_azimuth)) throw Error("--a-axis-azimuth must be a finite angle");
    if (!(o.checksum_limit > 0) || !std::isfinite(o.checksum_limit))
        throw Error("--checksum-limit must be a finite number > 0 (a multiple of sigma)");
    if (o.wheel_base && (!(*o.wheel_base > 0) || !std::isfinite(*o.wheel_base)))
        throw Error("--wheel-base must be a finite length > 0 (m)");
}

InclinometerLog desurvey_displacement(DisplacementReadings&& r, double a_axis_azimuth,
                                      std::vector<InputError> errors) {
    if (!std::isfinite(a_axis_azimuth)) throw Error("--a-axis-azimuth must be a finite angle");
    if (!check_readings(r.depth, r.line, {{"A", &r.a}, {"B", &r.b}}, r.source, errors)) throw_if_errors(errors);
    sort_and_check_depths(r.depth, r.line, {&r.a, &r.b}, r.source, errors);
    const std::size_t n = r.depth.size();
    if (errors.empty() && n < 2)
        errors.emplace_back(SourceLocation{r.source, r.header_line, 0, ""},
                            "a displacement log needs at least 2 depths; found " + std::to_string(n));
    InclinometerLog log;
    log.format = LogFormat::Displacement;
    // The profile is the rows in metres: the arrays are converted in place and taken.
    for (std::size_t k = 0; k < n; ++k) {
        r.depth[k] *= r.depth_factor;
        r.a[k] *= r.a_factor;
        r.b[k] *= r.b_factor;
    }
    Profile p;
    p.depth = std::move(r.depth);
    p.da = std::move(r.a);
    p.db = std::move(r.b);
    p.line = std::move(r.line);
    p.flag.assign(n, ReadingFlag::None);
    stations_from_profile(std::move(p), a_axis_azimuth, r.source, log, errors);
    // The arrays were the reader's, sized from an estimate of the rows: not kept much larger.
    for (std::vector<double>* v : {&log.survey.md, &log.disp_a, &log.disp_b})
        if (v->capacity() > v->size() + v->size() / 4 + 64) v->shrink_to_fit();
    if (log.survey.line.capacity() > n + n / 4 + 64) log.survey.line.shrink_to_fit();
    return log;
}

InclinometerLog desurvey_a0a180(ProbeReadings&& r, const ProbeOptions& o, std::vector<InputError> errors) {
    check_probe_options(o);
    if (!check_readings(r.depth, r.line, {{"A0", &r.a0}, {"A180", &r.a180}, {"B0", &r.b0}, {"B180", &r.b180}},
                        r.source, errors))
        throw_if_errors(errors);
    sort_and_check_depths(r.depth, r.line, {&r.a0, &r.a180, &r.b0, &r.b180}, r.source, errors);
    const std::string& name = r.source;
    const std::size_t n = r.depth.size();
    if (errors.empty() && n == 0)
        errors.emplace_back(SourceLocation{name, r.header_line, 0, ""}, "no readings");
    InclinometerLog log;
    log.format = LogFormat::A0A180;
    const double* const a0 = r.a0.data();
    const double* const a180 = r.a180.data();
    const double* const b0 = r.b0.data();
    const double* const b180 = r.b180.data();
    const double dfac = r.depth_factor;
    // The sine of the tilt along A and B of reading k.
    const auto tilt = [&](std::size_t k, double& sa, double& sb) {
        if (o.probe_units == ProbeUnits::SinG) {
            sa = (a0[k] - a180[k]) / (2.0 * o.probe_constant);
            sb = (b0[k] - b180[k]) / (2.0 * o.probe_constant);
        } else {
            sa = std::sin(0.5 * (a0[k] - a180[k]) * units::kDeg);
            sb = std::sin(0.5 * (b0[k] - b180[k]) * units::kDeg);
        }
    };
    // Checksum statistics per axis. The checksum c = A0 + A180 of two decimal readings carries
    // their rounding to binary, up to about eps·(|A0| + |A180|); a spread within that bound is
    // the arithmetic's, not the probe's. A log whose checksums are equal as written has σ = 0
    // (nothing flagged), and no reading is flagged by less than that bound. The mean is a
    // compensated (Neumaier) sum, so its own rounding stays within the bound at any length.
    struct Axis {
        double sum = 0, carry = 0, scale = 0, ss = 0;
        ChecksumStats stats;
        double noise = 0; // rounding bound of a checksum and the mean, probe units
        void add(double r0, double r180) {
            const double c = r0 + r180, t = sum + c;
            carry += std::abs(sum) >= std::abs(c) ? (sum - t) + c : (c - t) + sum;
            sum = t;
            scale = std::max(scale, std::abs(r0) + std::abs(r180));
        }
        void mean(std::size_t count) {
            stats.count = count;
            stats.mean = (sum + carry) / static_cast<double>(count);
            noise = 4 * std::numeric_limits<double>::epsilon() * (scale + std::abs(stats.mean));
        }
        void spread(double r0, double r180) {
            const double d = r0 + r180 - stats.mean;
            ss += d * d;
        }
        void sigma() {
            const double sd = stats.count > 1 ? std::sqrt(ss / static_cast<double>(stats.count - 1)) : 0.0;
            stats.sigma = sd > noise ? sd : 0.0;
        }
    };
    Axis ca, cb;
    for (std::size_t k = 0; k < n; ++k) {
        double sa, sb;
        tilt(k, sa, sb);
        if (longer_than_one(sa, sb) && errors.size() < kMaxErrors)
            errors.emplace_back(SourceLocation{name, r.line[k], 0, ""},
                                "reading gives sin(tilt) = " + fmt(std::hypot(sa, sb)) +
                                    " > 1; check --probe-constant (" + fmt(o.probe_constant) + ")");
        ca.add(a0[k], a180[k]);
        cb.add(b0[k], b180[k]);
    }
    throw_if_errors(errors);
    ca.mean(n);
    cb.mean(n);
    for (std::size_t k = 0; k < n; ++k) {
        ca.spread(a0[k], a180[k]);
        cb.spread(b0[k], b180[k]);
    }
    ca.sigma();
    cb.sigma();
    log.checksum_a = ca.stats;
    log.checksum_b = cb.stats;
    const auto beyond = [&](const Axis& a, double c) {
        const double dev = std::abs(c - a.stats.mean);
        return a.stats.sigma > 0 && dev > o.checksum_limit * a.stats.sigma && dev > a.noise;
    };
    // Each reading is one probe interval of length L (the wheel base): with the depth at the top
    // wheels (the cable-mark convention) reading k covers [d_k, d_k + L], with the depth at the
    // bottom wheels [d_k - L, d_k]. The profile is accumulated from the top of the first
    // interval (0 there) and desurveyed exactly as a displacement log of the same depths.
    const std::vector<double>& depth = r.depth;
    double L = 0;
    if (o.wheel_base) {
        L = *o.wheel_base;
    } else if (n >= 2) {
        L = std::numeric_limits<double>::infinity();
        for (std::size_t k = 1; k < n; ++k) L = std::min(L, (depth[k] - depth[k - 1]) * dfac);
    } else {
        throw InputError({name, r.line.front(), 0, ""},
                         "one reading: the interval length is unknown; give --wheel-base (e.g. 0.5)");
    }
    if (!(L > 0) || !std::isfinite(L)) throw Error("--wheel-base must be > 0");
    const double tol = 1e-6 * L;
    const double offset = o.reading_depth == ReadingDepth::TopWheel ? 0.0 : L;
    Profile p;
    p.reserve(n + 1);
    std::vector<std::string> gap_warnings; // after the checksum warnings
    double sa = 0, sb = 0; // the tilt of reading k - 1, then k
    for (std::size_t k = 0; k < n; ++k) {
        const double start = depth[k] * dfac - offset;
        const int line = r.line[k];
        if (k == 0) {
            p.push(start, 0.0, 0.0, line, ReadingFlag::None);
        } else if (start < p.depth.back() - tol) {
            if (errors.size() < kMaxErrors)
                errors.emplace_back(SourceLocation{name, line, 0, "depth"},
                                    "reading " + fmt(depth[k]) + " is " +
                                        fmt((depth[k] - depth[k - 1]) * dfac) +
                                        " m below the previous one, less than the wheel base " +
                                        fmt(L) + " m: the probe intervals would overlap");
            tilt(k, sa, sb);
            continue;
        } else if (start > p.depth.back() + tol) {
            // A missing reading: the gap is bridged along the tilt of the reading above it.
            const double gap = start - p.depth.back();
            p.push(start, p.da.back() + gap * sa, p.db.back() + gap * sb, line, ReadingFlag::Gap);
            gap_warnings.push_back(format_location({name, line, 0, ""}) + ": " + fmt(gap) +
                                   " m between this reading's interval and the one above "
                                   "(wheel base " + fmt(L) + " m); bridged along the tilt above");
        }
        tilt(k, sa, sb);
        const bool fa = beyond(ca, a0[k] + a180[k]);
        const bool fb = beyond(cb, b0[k] + b180[k]);
        ReadingFlag flag = ReadingFlag::None;
        if (fa || fb) [[unlikely]] {
            flag = fa && fb ? ReadingFlag::ChecksumAB : fa ? ReadingFlag::ChecksumA : ReadingFlag::ChecksumB;
            ++log.flagged;
            log.warnings.push_back(format_location({name, line, 0, ""}) + ": checksum " +
                                   (fa ? "A0+A180 = " + fmt(a0[k] + a180[k]) : "B0+B180 = " + fmt(b0[k] + b180[k])) +
                                   " deviates more than " + fmt(o.checksum_limit) + " sigma from the log mean; reading kept and flagged");
        }
        p.push(p.depth.back() + L, p.da.back() + L * sa, p.db.back() + L * sb, line, flag);
    }
    log.warnings.insert(log.warnings.end(), std::make_move_iterator(gap_warnings.begin()),
                        std::make_move_iterator(gap_warnings.end()));
    throw_if_errors(errors);
    stations_from_profile(std::move(p), o.a_axis_azimuth, name, log, errors);
    return log;
}

IntervalDirections interval_directions(const InclinometerLog& log) {
    const std::vector<double>& md = log.survey.md;
    const std::size_t n = std::min({md.size(), log.disp_a.size(), log.disp_b.size()});
    const AxisAzimuth axis(log.a_axis_azimuth);
    IntervalDirections d;
    d.inc.assign(n, 0.0);
    d.azi.assign(n, 0.0);
    for (std::size_t k = 1; k < n; ++k) {
        double va, vb;
        interval(md, log.disp_a, log.disp_b, k, va, vb);
        direction(va, vb, axis, d.inc[k], d.azi[k]);
    }
    return d;
}

LoggedDisplacement logged_displacement(const InclinometerLog& log) {
    const std::size_t n = std::min(log.disp_a.size(), log.disp_b.size());
    const AxisAzimuth axis(log.a_axis_azimuth);
    LoggedDisplacement d;
    d.north.resize(n);
    d.east.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        d.north[k] = log.disp_a[k] * axis.c - log.disp_b[k] * axis.s;
        d.east[k] = log.disp_a[k] * axis.s + log.disp_b[k] * axis.c;
    }
    return d;
}

} // namespace eou
