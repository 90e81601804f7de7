// Well-to-well clearance (docs/clearance.md). Notation in clearance.hpp.
// Above ~600 lines on purpose: closest points on minimum-curvature arcs, the covariance at an
// interpolated point and the pruning bound share the well representation defined here.
//
// Covariance between stations (docs/clearance.md §3). Inserting a point i after station k
// changes, for every term, only what stations k and i contribute: e_k uses the interval k→i
// instead of k→k+1, and i adds e*_i (docs/error-model.md §2.2, §2.3). Stations before k are
// untouched. So, with a short survey W = (k−2, k−1, k, i) propagated on its own:
//   single-vector terms (S, W, G):  e(i) = e_full(k) + [e_W(i) − e_W(k)]
//   random terms:                   C(i) = C_full(k) + [C_W(i) − C_W(k)]
// (the tie-on of W and any first-station rule act on W's first stations, which appear in both
// W(i) and W(k) and cancel). Cost O(terms) per point after one O(stations × terms) pass.
// Terms with state beyond one interval (continuous gyros, carried terms, section-split or
// exact random-walk terms) use the definition instead: the survey up to k plus i, propagated.
#include "eou/clearance.hpp"
#include "eou/sidetrack.hpp"
#include "eou/weighting.hpp"

#include "eou/error.hpp"
#include "eou/survey.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace eou {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kBlock = 32;   // segments per bounding ball of the second level
constexpr double kStraight = 1e-9;   // rad: dogleg below which a segment is a straight line
constexpr double kBoundFactor = 2.0; // σ at a point between stations ≤ 2 × the station maximum

double dot(const Vec3 &a, const Vec3 &b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 sub(const Vec3 &a, const Vec3 &b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double norm(const Vec3 &a) {
    return std::sqrt(dot(a, a));
}

Vec3 tangent(double inc, double azi) {
    return {std::sin(inc) * std::cos(azi), std::sin(inc) * std::sin(azi), std::cos(inc)};
}

double quad(const Cov6 &c, const Vec3 &u) {
    return c.nn * u[0] * u[0] + c.ee * u[1] * u[1] + c.vv * u[2] * u[2] +
           2.0 * (c.ne * u[0] * u[1] + c.nv * u[0] * u[2] + c.ev * u[1] * u[2]);
}

void add_outer(Cov6 &c, const Vec3 &a, double sign) {
    c.nn += sign * a[0] * a[0];
    c.ee += sign * a[1] * a[1];
    c.vv += sign * a[2] * a[2];
    c.ne += sign * a[0] * a[1];
    c.nv += sign * a[0] * a[2];
    c.ev += sign * a[1] * a[2];
}

} // namespace

EngineOutput run_engine(const ToolModel &model, const WellGeometry &geometry,
                        const WellParameters &params, const TimeBase &time, bool detail) {
    PropagationOptions opt;
    opt.time = time;
    opt.per_term = detail;
    opt.term_vectors = detail;
    // Short surveys (one point between stations) need no 256-station work blocks.
    opt.block_size = std::max<std::size_t>(1, std::min<std::size_t>(256, geometry.md.size()));
    Propagator prop(model, geometry, params, opt);
    EngineOutput out;
    const std::size_t n = geometry.md.size(), nt = prop.terms().size();
    out.terms = prop.terms();
    out.has_vector.resize(nt);
    for (std::size_t t = 0; t < nt; ++t)
        out.has_vector[t] = prop.has_term_vector(t);
    out.total.assign(n);
    if (detail) {
        out.per_term.resize(nt);
        out.vec.resize(nt);
        for (std::size_t t = 0; t < nt; ++t) {
            if (out.has_vector[t]) {
                for (auto &c : out.vec[t])
                    c.assign(n, 0.0);
            } else {
                out.per_term[t].assign(n);
            }
        }
    }
    Propagator::Block b;
    while (prop.next(b)) {
        for (std::size_t j = 0; j < b.count; ++j) {
            const std::size_t k = b.first + j;
            out.total.nn[k] = b.total[0][j];
            out.total.ee[k] = b.total[1][j];
            out.total.vv[k] = b.total[2][j];
            out.total.ne[k] = b.total[3][j];
            out.total.nv[k] = b.total[4][j];
            out.total.ev[k] = b.total[5][j];
            if (!detail)
                continue;
            for (std::size_t t = 0; t < nt; ++t) {
                if (out.has_vector[t]) {
                    for (int c = 0; c < 3; ++c)
                        out.vec[t][c][k] = b.term_vector[t][c][j];
                } else {
                    auto &pt = out.per_term[t];
                    pt.nn[k] = b.per_term[t][0][j];
                    pt.ee[k] = b.per_term[t][1][j];
                    pt.vv[k] = b.per_term[t][2][j];
                    pt.ne[k] = b.per_term[t][3][j];
                    pt.nv[k] = b.per_term[t][4][j];
                    pt.ev[k] = b.per_term[t][5][j];
                }
            }
        }
    }
    return out;
}

struct ClearanceWell::Detail {
    EngineOutput full;
    bool local = true;               // every term local (fast insertion, file comment)
    std::vector<std::size_t> g_term; // engine index of each global code
};

ClearanceWell::ClearanceWell(std::string name, const ToolModel &model, PreparedWell well,
                             TimeBase time, Vec3 slot, double hole_diameter)
    : name_(std::move(name)), model_(&model), well_(std::move(well)), time_(std::move(time)),
      slot_(slot), hole_radius_(0.5 * hole_diameter) {
    const auto &g = well_.geometry;
    const std::size_t n = g.md.size();
    md_ = g.md;
    inc_ = g.inc;
    azi_ = g.azi;
    n_.resize(n);
    e_.resize(n);
    v_.resize(n);
    t_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        n_[k] = slot[0] + well_.positions.north[k];
        e_[k] = slot[1] + well_.positions.east[k];
        v_[k] = slot[2] + well_.positions.tvd[k];
        t_[k] = tangent(inc_[k], azi_[k]);
    }
    const double inf = std::numeric_limits<double>::infinity();
    box_ = {Vec3{inf, inf, inf}, Vec3{-inf, -inf, -inf}};
    auto grow = [&](const Vec3 &c, double r) {
        for (int a = 0; a < 3; ++a) {
            box_[0][a] = std::min(box_[0][a], c[a] - r);
            box_[1][a] = std::max(box_[1][a], c[a] + r);
        }
    };
    for (std::size_t k = 0; k < n; ++k)
        grow(position(k), 0.0);
    // Every point of the arc k→k+1 lies within half its length of the chord midpoint:
    // |x − (A+B)/2| ≤ (|x − A| + |x − B|)/2 ≤ (arc A→x + arc x→B)/2.
    const std::size_t ns = n > 0 ? n - 1 : 0;
    mid_n_.resize(ns);
    mid_e_.resize(ns);
    mid_v_.resize(ns);
    rad_.resize(ns);
    for (std::size_t k = 0; k < ns; ++k) {
        mid_n_[k] = 0.5 * (n_[k] + n_[k + 1]);
        mid_e_[k] = 0.5 * (e_[k] + e_[k + 1]);
        mid_v_[k] = 0.5 * (v_[k] + v_[k + 1]);
        rad_[k] = 0.5 * (md_[k + 1] - md_[k]) * (1.0 + 1e-12) + 1e-9;
        grow({mid_n_[k], mid_e_[k], mid_v_[k]}, rad_[k]);
    }
    for (std::size_t b0 = 0; b0 < ns; b0 += kBlock) {
        const std::size_t b1 = std::min(ns, b0 + kBlock);
        Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
        for (std::size_t k = b0; k < b1; ++k) {
            const Vec3 c{mid_n_[k], mid_e_[k], mid_v_[k]};
            for (int a = 0; a < 3; ++a) {
                lo[a] = std::min(lo[a], c[a] - rad_[k]);
                hi[a] = std::max(hi[a], c[a] + rad_[k]);
            }
        }
        const Vec3 c{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
        double r = 0;
        for (std::size_t k = b0; k < b1; ++k)
            r = std::max(r, norm(sub(c, {mid_n_[k], mid_e_[k], mid_v_[k]})) + rad_[k]);
        blk_n_.push_back(c[0]);
        blk_e_.push_back(c[1]);
        blk_v_.push_back(c[2]);
        blk_r_.push_back(r * (1.0 + 1e-12) + 1e-9);
    }
    EngineOutput eo = run_engine(model, well_.geometry, well_.params, time_, false);
    total_ = std::move(eo.total);
    for (std::size_t k = 0; k < total_.size(); ++k)
        sigma_bound_ = std::max(
            sigma_bound_, std::sqrt(std::max(0.0, total_.nn[k] + total_.ee[k] + total_.vv[k])));
    for (std::size_t b = 0; b < blk_r_.size(); ++b) {
        double m = 0;
        for (std::size_t k = b * kBlock; k <= std::min(n - 1, (b + 1) * kBlock); ++k)
            m = std::max(m, std::sqrt(std::max(0.0, total_.nn[k] + total_.ee[k] + total_.vv[k])));
        blk_s_.push_back(kBoundFactor * m);
    }
    for (std::size_t t = 0; t < eo.terms.size(); ++t)
        if (eo.terms[t]->propagation == Propagation::Global && eo.has_vector[t])
            g_codes_.push_back(eo.terms[t]->code);
}

ClearanceWell::~ClearanceWell() = default;
ClearanceWell::ClearanceWell(ClearanceWell &&) noexcept = default;
ClearanceWell &ClearanceWell::operator=(ClearanceWell &&) noexcept = default;

double ClearanceWell::distance_lower_bound(const Vec3 &c, double r) const {
    if (md_.size() == 1)
        return std::max(0.0, norm(sub(c, position(0))) - r);
    double lb = std::numeric_limits<double>::infinity();
    for (std::size_t b = 0; b < blk_r_.size(); ++b)
        lb = std::min(lb, norm(sub(c, {blk_n_[b], blk_e_[b], blk_v_[b]})) - blk_r_[b] - r);
    return std::max(0.0, lb);
}

std::vector<std::string> ClearanceWell::global_codes() const {
    return g_codes_;
}
void ClearanceWell::set_global_codes(const std::vector<std::string> &codes) {
    g_codes_ = codes;
}
double ClearanceWell::sigma_bound() const {
    return sigma_bound_;
}

void ClearanceWell::ensure_detail() const {
    if (detail_)
        return;
    auto d = std::make_unique<Detail>();
    d->full = run_engine(*model_, well_.geometry, well_.params, time_, true);
    d->local = !model_->parameters.has_gyro;
    for (std::size_t t = 0; t < d->full.terms.size(); ++t) {
        const ErrorTerm &term = *d->full.terms[t];
        const bool one_interval =
            term.carry == Carry::None && !weighting_is_recurrence(term.weighting);
        const bool summable = d->full.has_vector[t] || term.propagation == Propagation::Random;
        if (!one_interval || !summable)
            d->local = false;
    }
    for (const auto &code : g_codes_) {
        std::size_t idx = d->full.terms.size();
        for (std::size_t t = 0; t < d->full.terms.size(); ++t)
            if (d->full.terms[t]->code == code && d->full.has_vector[t])
                idx = t;
        d->g_term.push_back(idx);
    }
    detail_ = std::move(d);
}

PathPoint ClearanceWell::point_on(std::size_t k, double md) const {
    PathPoint p;
    p.segment = k;
    p.md = md;
    const double s = md_[k + 1] - md_[k];
    const double dm = md - md_[k];
    const double f = s > 0 ? dm / s : 0.0;
    const double beta = dogleg(inc_[k], azi_[k], inc_[k + 1], azi_[k + 1]);
    const Vec3 &t1 = t_[k];
    const Vec3 &t2 = t_[k + 1];
    Vec3 t;
    if (beta < kStraight) {
        for (int a = 0; a < 3; ++a)
            t[a] = (1.0 - f) * t1[a] + f * t2[a];
        const double l = norm(t);
        for (auto &x : t)
            x /= l;
    } else {
        const double sb = std::sin(beta);
        const double w1 = std::sin((1.0 - f) * beta) / sb, w2 = std::sin(f * beta) / sb;
        for (int a = 0; a < 3; ++a)
            t[a] = w1 * t1[a] + w2 * t2[a];
    }
    const double rf = ratio_factor(f * beta);
    for (int a = 0; a < 3; ++a)
        p.r[a] = position(k)[a] + 0.5 * dm * rf * (t1[a] + t[a]);
    p.inc = std::acos(std::clamp(t[2], -1.0, 1.0));
    const double h = std::hypot(t[0], t[1]);
    p.azi = h > 1e-12 ? wrap_two_pi(std::atan2(t[1], t[0])) : azi_[k];
    return p;
}

PathPoint ClearanceWell::point_at(double md) const {
    const std::size_t n = md_.size();
    PathPoint p;
    std::size_t k = 0;
    if (n == 1 || md <= md_.front()) {
        k = 0;
    } else if (md >= md_.back()) {
        k = n - 1;
    } else {
        const auto it = std::upper_bound(md_.begin(), md_.end(), md);
        const std::size_t j = static_cast<std::size_t>(it - md_.begin()) - 1;
        if (md == md_[j]) {
            k = j;
        } else {
            return point_on(j, md);
        }
    }
    p.md = md_[k];
    p.inc = inc_[k];
    p.azi = azi_[k];
    p.r = position(k);
    p.segment = k;
    p.at_station = true;
    return p;
}

Cov6 ClearanceWell::covariance_by_insertion(const PathPoint &pt) const {
    if (pt.at_station)
        return total_.at(pt.segment);
    const std::size_t k = pt.segment;
    const auto &g = well_.geometry;
    WellGeometry w;
    w.md.assign(g.md.begin(), g.md.begin() + static_cast<std::ptrdiff_t>(k + 1));
    w.inc.assign(g.inc.begin(), g.inc.begin() + static_cast<std::ptrdiff_t>(k + 1));
    w.azi.assign(g.azi.begin(), g.azi.begin() + static_cast<std::ptrdiff_t>(k + 1));
    w.tvd.assign(g.tvd.begin(), g.tvd.begin() + static_cast<std::ptrdiff_t>(k + 1));
    w.md.push_back(pt.md);
    w.inc.push_back(pt.inc);
    w.azi.push_back(pt.azi);
    w.tvd.push_back(g.tvd[k] + (pt.r[2] - v_[k]));
    if (!g.time_h.empty()) {
        w.time_h.assign(g.time_h.begin(), g.time_h.begin() + static_cast<std::ptrdiff_t>(k + 1));
        const double f = (pt.md - md_[k]) / (md_[k + 1] - md_[k]);
        w.time_h.push_back(g.time_h[k] + f * (g.time_h[k + 1] - g.time_h[k]));
    }
    EngineOutput eo = run_engine(*model_, w, well_.params, time_, false);
    return eo.total.at(k + 1);
}

Cov6 ClearanceWell::covariance(const PathPoint &pt, std::vector<Vec3> *gv) const {
    ensure_detail();
    const Detail &d = *detail_;
    const std::size_t ng = d.g_term.size();
    if (gv)
        gv->assign(ng, Vec3{0, 0, 0});
    auto station_g = [&](const EngineOutput &eo, std::size_t k, std::vector<Vec3> &out) {
        for (std::size_t g = 0; g < ng; ++g) {
            const std::size_t t = d.g_term[g];
            if (t < eo.vec.size() && eo.has_vector[t])
                out[g] = {eo.vec[t][0][k], eo.vec[t][1][k], eo.vec[t][2][k]};
        }
    };
    if (pt.at_station) {
        if (gv)
            station_g(d.full, pt.segment, *gv);
        return total_.at(pt.segment);
    }
    const std::size_t k = pt.segment;
    const std::size_t start = d.local ? (k >= 2 ? k - 2 : 0) : 0;
    const auto &g = well_.geometry;
    WellGeometry w;
    for (std::size_t j = start; j <= k; ++j) {
        w.md.push_back(g.md[j]);
        w.inc.push_back(g.inc[j]);
        w.azi.push_back(g.azi[j]);
        w.tvd.push_back(g.tvd[j]);
        if (!g.time_h.empty())
            w.time_h.push_back(g.time_h[j]);
    }
    w.md.push_back(pt.md);
    w.inc.push_back(pt.inc);
    w.azi.push_back(pt.azi);
    w.tvd.push_back(g.tvd[k] + (pt.r[2] - v_[k]));
    if (!g.time_h.empty()) {
        const double f = (pt.md - md_[k]) / (md_[k + 1] - md_[k]);
        w.time_h.push_back(g.time_h[k] + f * (g.time_h[k + 1] - g.time_h[k]));
    }
    const EngineOutput mini = run_engine(*model_, w, well_.params, time_, true);
    const std::size_t j = k - start, i = j + 1;
    if (start == 0) { // W is the whole survey up to the point: the definition itself
        if (gv)
            station_g(mini, i, *gv);
        return mini.total.at(i);
    }
    Cov6 c = total_.at(k);
    for (std::size_t t = 0; t < d.full.terms.size(); ++t) {
        if (d.full.has_vector[t]) {
            const Vec3 ek{d.full.vec[t][0][k], d.full.vec[t][1][k], d.full.vec[t][2][k]};
            Vec3 ei;
            for (int a = 0; a < 3; ++a)
                ei[a] = ek[a] + (mini.vec[t][a][i] - mini.vec[t][a][j]);
            add_outer(c, ei, 1.0);
            add_outer(c, ek, -1.0);
        } else {
            const Cov6 ci = mini.per_term[t].at(i), cj = mini.per_term[t].at(j);
            c.nn += ci.nn - cj.nn;
            c.ee += ci.ee - cj.ee;
            c.vv += ci.vv - cj.vv;
            c.ne += ci.ne - cj.ne;
            c.nv += ci.nv - cj.nv;
            c.ev += ci.ev - cj.ev;
        }
    }
    if (gv) {
        for (std::size_t gi = 0; gi < ng; ++gi) {
            const std::size_t t = d.g_term[gi];
            if (t >= d.full.terms.size())
                continue;
            for (int a = 0; a < 3; ++a)
                (*gv)[gi][a] = d.full.vec[t][a][k] + (mini.vec[t][a][i] - mini.vec[t][a][j]);
        }
    }
    return c;
}

namespace {

// MD of the point of segment [A, B] (tangents t1, t2, dogleg beta, length s from md0) closest to p.
double closest_on_segment(const Vec3 &p, const Vec3 &A, const Vec3 &B, const Vec3 &t1,
                          const Vec3 &t2, double beta, double md0, double s) {
    if (beta < kStraight) {
        const Vec3 ab = sub(B, A);
        const double l2 = dot(ab, ab);
        const double t = l2 > 0 ? std::clamp(dot(sub(p, A), ab) / l2, 0.0, 1.0) : 0.0;
        return md0 + t * s;
    }
    // Circle: r(θ) = c + R(−cosθ n1 + sinθ t1), θ ∈ [0, β], c = A + R n1.
    const double R = s / beta, sb = std::sin(beta), cb = std::cos(beta);
    Vec3 n1;
    for (int a = 0; a < 3; ++a)
        n1[a] = (t2[a] - t1[a] * cb) / sb;
    Vec3 q;
    for (int a = 0; a < 3; ++a)
        q[a] = p[a] - (A[a] + R * n1[a]);
    // |p − r(θ)|² = |q|² + R² − 2R(a cosθ + b sinθ): maximise a cosθ + b sinθ.
    const double a = -dot(q, n1), b = dot(q, t1);
    double th = std::atan2(b, a);
    if (th < 0 || th > beta) {
        const double f0 = a, fb = a * cb + b * sb;
        th = f0 >= fb ? 0.0 : beta;
    }
    return md0 + std::min(s, th * R);
}

// MDs on the segment where g·(r − p) = 0 (at most two).
int plane_on_segment(const Vec3 &p, const Vec3 &g, const Vec3 &A, const Vec3 &B, const Vec3 &t1,
                     const Vec3 &t2, double beta, double md0, double s, double out[2]) {
    if (beta < kStraight) {
        const double ga = dot(g, sub(A, p)), gb = dot(g, sub(B, p));
        if (ga == 0 && gb == 0) {
            out[0] = md0;
            return 1;
        }
        if ((ga > 0 && gb > 0) || (ga < 0 && gb < 0))
            return 0;
        out[0] = md0 + s * (ga / (ga - gb));
        return 1;
    }
    const double R = s / beta, sb = std::sin(beta), cb = std::cos(beta);
    Vec3 n1, c;
    for (int a = 0; a < 3; ++a) {
        n1[a] = (t2[a] - t1[a] * cb) / sb;
        c[a] = A[a] + R * n1[a];
    }
    // g·(c − p) + R(−cosθ g·n1 + sinθ g·t1) = 0  ⇔  α cosθ + γ sinθ = δ.
    const double al = -R * dot(g, n1), ga = R * dot(g, t1), de = -dot(g, sub(c, p));
    const double rho = std::hypot(al, ga);
    if (rho == 0 || std::abs(de) > rho)
        return 0;
    const double phi = std::atan2(ga, al), w = std::acos(std::clamp(de / rho, -1.0, 1.0));
    int m = 0;
    for (double th : {phi - w, phi + w}) {
        for (double cand : {th, th + 2 * kPi, th - 2 * kPi}) {
            if (cand >= -1e-12 && cand <= beta + 1e-12) {
                out[m++] = md0 + std::clamp(cand, 0.0, beta) * R;
                break;
            }
        }
        if (m == 2)
            break;
    }
    return m;
}

} // namespace

ClearanceWell::Closest ClearanceWell::closest(const Vec3 &p, std::size_t hint) const {
    Closest best;
    const std::size_t n = md_.size();
    if (n == 1) {
        best.pt = point_at(md_[0]);
        best.distance = norm(sub(best.pt.r, p));
        best.found = true;
        return best;
    }
    double dbest = std::numeric_limits<double>::infinity();
    std::size_t kbest = 0;
    double mbest = 0;
    auto try_segment = [&](std::size_t k) {
        const double beta = dogleg(inc_[k], azi_[k], inc_[k + 1], azi_[k + 1]);
        const double m = closest_on_segment(p, position(k), position(k + 1), t_[k], t_[k + 1], beta,
                                            md_[k], md_[k + 1] - md_[k]);
        const PathPoint q = point_on(k, m);
        const double d = norm(sub(q.r, p));
        if (d < dbest) {
            dbest = d;
            kbest = k;
            mbest = m;
        }
    };
    try_segment(std::min(hint, n - 2));
    for (std::size_t b = 0; b < blk_r_.size(); ++b) {
        const double db = norm(sub(p, {blk_n_[b], blk_e_[b], blk_v_[b]})) - blk_r_[b];
        if (db >= dbest)
            continue;
        const std::size_t k1 = std::min(n - 1, (b + 1) * kBlock);
        for (std::size_t k = b * kBlock; k < k1; ++k) {
            const double ds = norm(sub(p, {mid_n_[k], mid_e_[k], mid_v_[k]})) - rad_[k];
            if (ds < dbest)
                try_segment(k);
        }
    }
    if (mbest <= md_[kbest])
        best.pt = point_at(md_[kbest]);
    else if (mbest >= md_[kbest + 1])
        best.pt = point_at(md_[kbest + 1]);
    else
        best.pt = point_on(kbest, mbest);
    best.distance = norm(sub(best.pt.r, p));
    best.found = true;
    return best;
}

ClearanceWell::Closest ClearanceWell::closest_in_plane(const Vec3 &p, const Vec3 &g,
                                                       std::size_t hint) const {
    Closest best;
    const std::size_t n = md_.size();
    if (n == 1) {
        best.pt = point_at(md_[0]);
        best.distance = norm(sub(best.pt.r, p));
        best.found = std::abs(dot(g, sub(best.pt.r, p))) < 1e-9;
        return best;
    }
    double dbest = std::numeric_limits<double>::infinity();
    std::size_t kbest = 0;
    double mbest = 0;
    auto try_segment = [&](std::size_t k) {
        const double beta = dogleg(inc_[k], azi_[k], inc_[k + 1], azi_[k + 1]);
        double ms[2];
        const int cnt = plane_on_segment(p, g, position(k), position(k + 1), t_[k], t_[k + 1], beta,
                                         md_[k], md_[k + 1] - md_[k], ms);
        for (int i = 0; i < cnt; ++i) {
            const double d = norm(sub(point_on(k, ms[i]).r, p));
            if (d < dbest) {
                dbest = d;
                kbest = k;
                mbest = ms[i];
            }
        }
    };
    try_segment(std::min(hint, n - 2));
    for (std::size_t b = 0; b < blk_r_.size(); ++b) {
        const Vec3 c{blk_n_[b], blk_e_[b], blk_v_[b]};
        if (norm(sub(p, c)) - blk_r_[b] >= dbest)
            continue;
        if (std::abs(dot(g, sub(c, p))) > blk_r_[b])
            continue;
        const std::size_t k1 = std::min(n - 1, (b + 1) * kBlock);
        for (std::size_t k = b * kBlock; k < k1; ++k) {
            const Vec3 m{mid_n_[k], mid_e_[k], mid_v_[k]};
            if (norm(sub(p, m)) - rad_[k] >= dbest)
                continue;
            if (std::abs(dot(g, sub(m, p))) > rad_[k])
                continue;
            try_segment(k);
        }
    }
    if (!std::isfinite(dbest))
        return best;
    if (mbest <= md_[kbest])
        best.pt = point_at(md_[kbest]);
    else if (mbest >= md_[kbest + 1])
        best.pt = point_at(md_[kbest + 1]);
    else
        best.pt = point_on(kbest, mbest);
    best.distance = norm(sub(best.pt.r, p));
    best.found = true;
    return best;
}

ClearanceWell::Block ClearanceWell::block(std::size_t b) const {
    Block k;
    k.c = {blk_n_[b], blk_e_[b], blk_v_[b]};
    k.r = blk_r_[b];
    k.sigma = blk_s_[b];
    k.first = b * kBlock;
    k.last = std::min(md_.size() - 1, (b + 1) * kBlock);
    return k;
}

bool ClearanceWell::arc_within(std::size_t k, const Vec3 &p, double dist) const {
    if (norm(sub(p, {mid_n_[k], mid_e_[k], mid_v_[k]})) - rad_[k] >= dist)
        return false;
    const double beta = dogleg(inc_[k], azi_[k], inc_[k + 1], azi_[k + 1]);
    const double m = closest_on_segment(p, position(k), position(k + 1), t_[k], t_[k + 1], beta,
                                        md_[k], md_[k + 1] - md_[k]);
    return norm(sub(point_on(k, m).r, p)) < dist;
}

std::vector<PathPoint> reference_points(const ClearanceWell &ref, double step) {
    std::vector<PathPoint> pts;
    const std::size_t n = ref.size();
    for (std::size_t k = 0; k < n; ++k) {
        pts.push_back(ref.point_at(ref.md(k)));
        if (step > 0 && k + 1 < n) {
            const double m0 = ref.md(0);
            double j = std::floor((ref.md(k) - m0) / step) + 1;
            for (;; j += 1) {
                const double m = m0 + j * step;
                if (m >= ref.md(k + 1) - 1e-9)
                    break;
                if (m <= ref.md(k) + 1e-9)
                    continue;
                pts.push_back(ref.point_on(k, m));
            }
        }
    }
    return pts;
}

void separation_rule(ClearanceRow &row, const ClearanceOptions &o) {
    const double spread = o.k * std::sqrt(row.sigma_s * row.sigma_s + o.sigma_pa * o.sigma_pa);
    if (!(spread > 0))
        throw NumericError("clearance: k·√(σ_S² + σ_pa²) is 0; give --sigma-pa > 0 and --k > 0");
    row.masd = spread + row.calc_hole + o.surface_margin;
    row.sf = (row.distance - row.calc_hole - o.surface_margin) / spread;
    row.separation = row.distance - row.masd;
}

double sf_lower_bound(const ClearanceWell &ref, const ClearanceWell &off,
                      const ClearanceOptions &o) {
    const auto &a = ref.box();
    const auto &b = off.box();
    double d2 = 0;
    for (int x = 0; x < 3; ++x) {
        const double gap = std::max({0.0, a[0][x] - b[1][x], b[0][x] - a[1][x]});
        d2 += gap * gap;
    }
    // σ_S ≤ PCR_ref + PCR_off for either combination (C_rel is the covariance of a difference),
    // and PCR ≤ √trace(C); kBoundFactor covers points between stations (docs/clearance.md §7).
    const double s = kBoundFactor * (ref.sigma_bound() + off.sigma_bound());
    const double num = std::sqrt(d2) - ref.hole_radius() - off.hole_radius() - o.surface_margin;
    const double den = o.k * (num >= 0 ? std::sqrt(s * s + o.sigma_pa * o.sigma_pa) : o.sigma_pa);
    return num / den;
}

namespace {

// True when every reference point provably has SF ≥ the cutoff. For a reference point with
// σ_p = √trace C (exact, its covariance is known) and an offset block with σ bound σ_b, the
// SF of any pair is ≥ the cutoff when D ≥ D* = cutoff·k·√((σ_p + σ_b)² + σ_pa²) + R + R + S_m
// (σ_S ≤ PCR_ref + PCR_off ≤ σ_p + σ_b; SF grows with D). The scan's offset point is a path
// point, so its distance is ≥ the 3-D distance to the path. Checked per block of 64 reference
// points against each offset block (balls), then per point and arc.
bool all_beyond_cutoff(const ClearanceWell &ref, const std::vector<PathPoint> &points,
                       const std::vector<Cov6> &ref_cov, const ClearanceWell &off,
                       const ClearanceOptions &o) {
    const double fixed = ref.hole_radius() + off.hole_radius() + o.surface_margin;
    auto dstar = [&](double s) {
        // Margin for rounding: a pair at exactly D* is evaluated rather than pruned.
        return (o.sf_cutoff * o.k * std::sqrt(s * s + o.sigma_pa * o.sigma_pa) + fixed) *
                   (1.0 + 1e-9) +
               1e-9;
    };
    std::vector<double> sig(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Cov6 &c = ref_cov[i];
        sig[i] = std::sqrt(std::max(0.0, c.nn + c.ee + c.vv));
    }
    std::vector<ClearanceWell::Block> blocks(off.blocks());
    for (std::size_t b = 0; b < blocks.size(); ++b)
        blocks[b] = off.block(b);
    if (off.size() == 1) {
        for (std::size_t i = 0; i < points.size(); ++i)
            if (norm(sub(points[i].r, off.position(0))) < dstar(sig[i] + off.sigma_bound()))
                return false;
        return true;
    }
    constexpr std::size_t kPts = 64;
    for (std::size_t b0 = 0; b0 < points.size(); b0 += kPts) {
        const std::size_t b1 = std::min(points.size(), b0 + kPts);
        const double inf = std::numeric_limits<double>::infinity();
        Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
        double smax = 0;
        for (std::size_t i = b0; i < b1; ++i) {
            smax = std::max(smax, sig[i]);
            for (int a = 0; a < 3; ++a) {
                lo[a] = std::min(lo[a], points[i].r[a]);
                hi[a] = std::max(hi[a], points[i].r[a]);
            }
        }
        const Vec3 c{0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
        double r = 0;
        for (std::size_t i = b0; i < b1; ++i)
            r = std::max(r, norm(sub(points[i].r, c)));
        r = r * (1.0 + 1e-12) + 1e-9;
        for (const auto &ob : blocks) {
            if (norm(sub(c, ob.c)) - r - ob.r >= dstar(smax + ob.sigma))
                continue;
            for (std::size_t i = b0; i < b1; ++i) {
                const double d = dstar(sig[i] + ob.sigma);
                if (norm(sub(points[i].r, ob.c)) - ob.r >= d)
                    continue;
                for (std::size_t k = ob.first; k < ob.last; ++k)
                    if (off.arc_within(k, points[i].r, d))
                        return false;
            }
        }
    }
    return true;
}

} // namespace

OffsetScan::OffsetScan(const ClearanceWell &off, const std::vector<std::string> &ref_codes,
                       double ref_radius, const ClearanceOptions &o)
    : off_(&off), o_(o), ref_radius_(ref_radius) {
    // Shared global terms: the same code in both wells, each one vector per station.
    const auto oc = off.global_codes();
    if (o.correlated)
        for (std::size_t i = 0; i < ref_codes.size(); ++i)
            for (std::size_t j = 0; j < oc.size(); ++j)
                if (ref_codes[i] == oc[j])
                    shared_.emplace_back(i, j);
}

bool OffsetScan::evaluate(const PathPoint &p, const Cov6 &ref_cov, const std::vector<Vec3> *ref_g,
                          ClearanceRow &row) {
    const ClearanceWell &off = *off_;
    const ClearanceOptions &o = o_;
    ClearanceWell::Closest c;
    if (o.scan == ScanMode::ThreeD)
        c = off.closest(p.r, hint_);
    else if (o.scan == ScanMode::Horizontal)
        c = off.closest_in_plane(p.r, {0, 0, 1}, hint_);
    else
        c = off.closest_in_plane(p.r, tangent(p.inc, p.azi), hint_);
    if (!c.found)
        return false;
    hint_ = c.pt.segment;
    row = ClearanceRow{};
    row.ref_md = p.md;
    row.ref_north = p.r[0];
    row.ref_east = p.r[1];
    row.ref_tvd = p.r[2];
    row.offset_md = c.pt.md;
    row.offset_north = c.pt.r[0];
    row.offset_east = c.pt.r[1];
    row.offset_tvd = c.pt.r[2];
    const Vec3 dr = sub(c.pt.r, p.r);
    row.distance = norm(dr);
    Vec3 u;
    if (row.distance > 1e-9) {
        for (int a = 0; a < 3; ++a)
            u[a] = dr[a] / row.distance;
    } else {
        // Coincident centres: any direction is as good; take the horizontal normal to the
        // reference path (north for a vertical reference) so the row stays finite.
        const double h = std::hypot(std::sin(p.azi), std::cos(p.azi));
        u = p.inc > 1e-9 ? Vec3{-std::sin(p.azi) / h, std::cos(p.azi) / h, 0.0}
                         : Vec3{1.0, 0.0, 0.0};
    }
    const double hb = std::hypot(dr[0], dr[1]);
    row.bearing = hb > 1e-9 ? wrap_two_pi(std::atan2(dr[1], dr[0])) : 0.0;
    const Cov6 co = off.covariance(c.pt, shared_.empty() ? nullptr : &og_);
    const double vr = std::max(0.0, quad(ref_cov, u));
    const double vo = std::max(0.0, quad(co, u));
    row.ref_pcr = std::sqrt(vr);
    row.offset_pcr = std::sqrt(vo);
    double s2 = vr + vo;
    for (const auto &[gi, gj] : shared_)
        s2 -= 2.0 * dot(u, (*ref_g)[gi]) * dot(u, og_[gj]);
    row.sigma_s = std::sqrt(std::max(0.0, s2));
    row.calc_hole = ref_radius_ + off.hole_radius();
    separation_rule(row, o);
    return true;
}

ClearancePair evaluate_pair(const ClearanceWell &ref, const std::vector<PathPoint> &points,
                            const std::vector<Cov6> &ref_cov,
                            const std::vector<std::vector<Vec3>> &ref_g, const ClearanceWell &off,
                            const ClearanceOptions &o) {
    ClearancePair pair;
    pair.sf_lower_bound = sf_lower_bound(ref, off, o);
    if (o.sf_cutoff > 0 && o.prune) {
        if (pair.sf_lower_bound >= o.sf_cutoff || all_beyond_cutoff(ref, points, ref_cov, off, o)) {
            pair.pruned = true;
            pair.beyond_cutoff = true;
            return pair;
        }
    }
    OffsetScan scan(off, ref.global_codes(), ref.hole_radius(), o);
    pair.rows.reserve(points.size());
    double min_sf = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < points.size(); ++i) {
        ClearanceRow row;
        if (!scan.evaluate(points[i], ref_cov[i], &ref_g[i], row)) {
            ++pair.no_point;
            continue;
        }
        if (row.sf < min_sf) {
            min_sf = row.sf;
            pair.min_row = pair.rows.size();
        }
        pair.rows.push_back(row);
    }
    if (o.sf_cutoff > 0 && min_sf >= o.sf_cutoff) { // same summary as a pruned pair
        pair.rows.clear();
        pair.min_row = 0;
        pair.no_point = 0;
        pair.beyond_cutoff = true;
    }
    return pair;
}

std::vector<ClearanceRow> station_pair_rows(const std::vector<StationRow> &ra, std::size_t first_a,
                                            const std::vector<StationRow> &rb, std::size_t first_b,
                                            const Vec3 &slot, double radius_a, double radius_b,
                                            const StationSigma &sigma2, const ClearanceOptions &o) {
    auto pos = [&](const StationRow &r) {
        return Vec3{slot[0] + r.north, slot[1] + r.east, slot[2] + r.tvd};
    };
    auto dist2 = [&](const Vec3 &p, std::size_t q) {
        const Vec3 d = sub(pos(rb[q]), p);
        return dot(d, d);
    };
    std::vector<ClearanceRow> rows;
    if (first_a >= ra.size() || first_b >= rb.size())
        return rows;
    rows.reserve(ra.size() - first_a);
    std::size_t q = first_b;
    for (std::size_t pi = first_a; pi < ra.size(); ++pi) {
        const StationRow &a = ra[pi];
        const Vec3 p = pos(a);
        // Walk from the previous q to the nearest local minimum of the distance.
        double best = dist2(p, q);
        for (bool moved = true; moved;) {
            moved = false;
            if (q + 1 < rb.size() && dist2(p, q + 1) < best) {
                best = dist2(p, ++q);
                moved = true;
            } else if (q > first_b && dist2(p, q - 1) < best) {
                best = dist2(p, --q);
                moved = true;
            }
        }
        const StationRow &b = rb[q];
        const Vec3 r = pos(b);
        ClearanceRow row;
        row.ref_md = a.md;
        row.ref_north = p[0];
        row.ref_east = p[1];
        row.ref_tvd = p[2];
        row.offset_md = b.md;
        row.offset_north = r[0];
        row.offset_east = r[1];
        row.offset_tvd = r[2];
        const Vec3 dr = sub(r, p);
        row.distance = norm(dr);
        Vec3 u;
        if (row.distance > 1e-9) {
            for (int c = 0; c < 3; ++c)
                u[c] = dr[c] / row.distance;
        } else { // as evaluate_pair: the horizontal normal to A's path (north when vertical)
            u = a.inc > 1e-9 ? Vec3{-std::sin(a.azi), std::cos(a.azi), 0.0} : Vec3{1.0, 0.0, 0.0};
        }
        const double hb = std::hypot(dr[0], dr[1]);
        row.bearing = hb > 1e-9 ? wrap_two_pi(std::atan2(dr[1], dr[0])) : 0.0;
        const double va = std::max(0.0, quad(a.cov, u));
        const double vb = std::max(0.0, quad(b.cov, u));
        row.ref_pcr = std::sqrt(va);
        row.offset_pcr = std::sqrt(vb);
        const double s2 = sigma2 ? sigma2(pi, q, u) : va + vb;
        row.sigma_s = std::sqrt(std::max(0.0, s2));
        row.calc_hole = radius_a + radius_b;
        separation_rule(row, o);
        rows.push_back(row);
    }
    return rows;
}

std::vector<ClearanceRow> shared_pair_rows(const SharedWellPair &pair, const Vec3 &slot,
                                           double radius_a, double radius_b, bool shared,
                                           const ClearanceOptions &o) {
    const std::size_t m = pair.last_shared();
    StationSigma sigma2;
    if (shared)
        sigma2 = [&pair](std::size_t p, std::size_t q, const Vec3 &u) {
            return quad(pair.relative(p, q), u);
        };
    return station_pair_rows(pair.rows_a(), m, pair.rows_b(), m, slot, radius_a, radius_b, sigma2,
                             o);
}

SidetrackPairRows sidetrack_pair_rows(const WellTools &parent_tools, const Survey &parent,
                                      const SidetrackWell &side, const RunSettings &settings,
                                      const Vec3 &slot, double radius_a, double radius_b,
                                      PairSigma mode, const SourceLocation &kop_where,
                                      const ClearanceOptions &o) {
    SidetrackPairRows out;
    if (mode == PairSigma::DeepestCommonPoint) {
        KickOffPair kp = deepest_common_point(parent_tools, parent, side, settings);
        out.warnings = std::move(kp.warnings);
        // Each well below the KOP is an independent well tied on at the KOP with zero
        // covariance, so with one tool each the rule runs as for any offset: the closest point
        // interpolated along the offset and its covariance there (evaluate_pair, §3-§4).
        const Survey &b = side.survey;
        const std::size_t kb = side.kop_index;
        const double t = b.time_s.empty() ? 0.0 : b.time_s[kb];
        const StationRow &kop = kp.rows_b.front(); // the KOP, positions of the full wells
        const WellFromKop a0 = well_from_kop(parent_tools, parent, kp.kop_md, b.inc[kb],
                                             b.azi[kb], t, kop);
        const WellFromKop b0 = well_from_kop(side.tools, b, kp.kop_md, b.inc[kb], b.azi[kb], t,
                                             kop);
        if (a0.tools.legs.size() == 1 && b0.tools.legs.size() == 1) {
            auto well = [&](const WellFromKop &w, const WellTools &tools, double radius) {
                Survey s = w.survey;
                s.params.fill_from(tools.well);
                const ToolModel &m = *w.tools.legs.front().model;
                PreparedWell pw = prepare_well(m, s, settings.cli, settings.method);
                // Station 0 (the KOP) at the KOP of the full wells: the positions are relative
                // to it in north/east, and the survey's own TVD rule gave it a TVD already.
                const Vec3 at_kop{slot[0] + kop.north - pw.positions.north.front(),
                                  slot[1] + kop.east - pw.positions.east.front(),
                                  slot[2] + kop.tvd - pw.positions.tvd.front()};
                return ClearanceWell(s.source, m, std::move(pw), settings.propagation.time,
                                     at_kop, 2 * radius);
            };
            const ClearanceWell wa = well(a0, parent_tools, radius_a);
            const ClearanceWell wb = well(b0, side.tools, radius_b);
            ClearanceOptions oi = o;
            oi.correlated = false; // σ_S² = PCR_A² + PCR_B² of the runs from the KOP
            const std::vector<PathPoint> points = reference_points(wa, oi.step);
            std::vector<Cov6> ref_cov(points.size());
            const std::vector<std::vector<Vec3>> ref_g(points.size());
            for (std::size_t i = 0; i < points.size(); ++i) ref_cov[i] = wa.covariance(points[i]);
            ClearancePair pair = evaluate_pair(wa, points, ref_cov, ref_g, wb, oi);
            out.rows = std::move(pair.rows);
            out.interpolated = true;
        } else {
            out.rows =
                station_pair_rows(kp.rows_a, 0, kp.rows_b, 0, slot, radius_a, radius_b, {}, o);
        }
        out.path_a = std::move(kp.rows_a);
        out.path_b = std::move(kp.rows_b);
    } else {
        const std::size_t m = side.kop_interpolated ? side.kop_index - 1 : side.kop_index;
        if (side.kop_index == 0 || m < 1)
            throw InputError(kop_where,
                             "the kick-off is above the parent's first station below its tie-on; "
                             "expected a KOP at or below it");
        const SharedWellPair pair(parent_tools, parent, side.tools, side.survey, m, settings);
        out.rows = shared_pair_rows(pair, slot, radius_a, radius_b, mode == PairSigma::Shared, o);
        out.path_a = pair.rows_a();
        out.path_b.assign(pair.rows_b().begin() + static_cast<std::ptrdiff_t>(m),
                          pair.rows_b().end());
    }
    for (std::size_t i = 0; i < out.rows.size(); ++i)
        if (out.rows[i].sf < out.rows[out.min_row].sf) out.min_row = i;
    return out;
}

} // namespace eou
