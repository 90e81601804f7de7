// Sidetracks: see sidetrack.hpp. docs/survey-program.md §5; docs/error-model.md §1.3 (the
// minimum-curvature interpolation of the direction at the KOP); docs/clearance.md §2.3 (the
// deepest common point: each well below the KOP run as tied on there with zero covariance).
#include "eou/sidetrack.hpp"

#include "eou/error.hpp"
#include "eou/io/table.hpp"

#include <cmath>

namespace eou {

namespace {

std::string md_text(double m) { return io::number_text(m, 10) + " m"; }

// Direction at fraction f of the arc between (i1, a1) and (i2, a2): the slerp of the unit
// tangents, which is what minimum curvature assumes along the course.
void interpolate(double i1, double a1, double i2, double a2, double f, double& inc, double& azi) {
    const double t1[3] = {std::sin(i1) * std::cos(a1), std::sin(i1) * std::sin(a1), std::cos(i1)};
    const double t2[3] = {std::sin(i2) * std::cos(a2), std::sin(i2) * std::sin(a2), std::cos(i2)};
    const double beta = dogleg(i1, a1, i2, a2);
    double w1 = 1 - f, w2 = f;
    if (beta > 1e-9) {
        w1 = std::sin((1 - f) * beta) / std::sin(beta);
        w2 = std::sin(f * beta) / std::sin(beta);
    }
    double t[3];
    for (int c = 0; c < 3; ++c) t[c] = w1 * t1[c] + w2 * t2[c];
    const double h = std::hypot(t[0], t[1]);
    inc = std::atan2(h, t[2]);
    azi = h > 0 ? wrap_two_pi(std::atan2(t[1], t[0])) : a1;
}

} // namespace

SidetrackWell make_sidetrack(const Survey& parent, const WellTools& parent_tools, double kop,
                             const Survey& own, const WellTools& own_tools,
                             const SourceLocation& kop_where) {
    if (parent.size() < 2)
        throw InputError({parent.source, 0, 0, ""}, "the parent survey has no station after its tie-on");
    if (!(kop > parent.md.front() && kop <= parent.md.back()))
        throw InputError(kop_where, "kop_md = " + md_text(kop) + " is outside the parent " +
                                        parent.source + " (stations from MD " +
                                        md_text(parent.md.front()) + " to " +
                                        md_text(parent.md.back()) +
                                        "); expected a KOP below the parent's tie-on and at or "
                                        "above its last station");
    if (own.azimuth_reference != parent.azimuth_reference)
        throw InputError({own.source, 0, 0, "azimuth_reference"},
                         "the sidetrack survey's azimuths are not in the parent's reference; "
                         "expected both surveys in the same azimuth reference (true, grid or magnetic)");
    SidetrackWell w;
    Survey& s = w.survey;
    s.source = own.source;
    s.azimuth_reference = own.azimuth_reference;
    s.params = own.params;
    s.params.fill_from(parent.params);
    s.metadata = own.metadata;
    const bool time = !parent.time_s.empty() && !own.time_s.empty();
    auto add = [&](double md, double inc, double azi, double t, int line) {
        s.md.push_back(md);
        s.inc.push_back(inc);
        s.azi.push_back(azi);
        if (time) s.time_s.push_back(t);
        s.line.push_back(line);
    };
    std::size_t j = 0;
    for (; j < parent.size() && parent.md[j] < kop; ++j)
        add(parent.md[j], parent.inc[j], parent.azi[j], time ? parent.time_s[j] : 0.0, 0);
    if (parent.md[j] == kop) {
        add(kop, parent.inc[j], parent.azi[j], time ? parent.time_s[j] : 0.0, 0);
    } else {
        const double f = (kop - parent.md[j - 1]) / (parent.md[j] - parent.md[j - 1]);
        double inc = 0, azi = 0;
        interpolate(parent.inc[j - 1], parent.azi[j - 1], parent.inc[j], parent.azi[j], f, inc, azi);
        add(kop, inc, azi,
            time ? parent.time_s[j - 1] + f * (parent.time_s[j] - parent.time_s[j - 1]) : 0.0, 0);
        w.kop_interpolated = true;
    }
    w.kop_index = s.size() - 1;
    for (std::size_t k = 0; k < own.size(); ++k) {
        if (own.md[k] <= kop) {
            ++w.own_dropped;
            continue;
        }
        add(own.md[k], own.inc[k], own.azi[k], time ? own.time_s[k] : 0.0, own.line_of(k));
    }
    if (s.size() == w.kop_index + 1)
        throw InputError({own.source, 0, 0, "md"},
                         "the sidetrack survey has no station below the KOP (MD " + md_text(kop) +
                             "); expected the sidetrack's own stations below its kick-off");

    w.tools = own_tools;
    w.tools.legs.clear();
    w.tools.tie_on = parent_tools.tie_on;
    if (!parent.tvd.empty()) w.tools.tie_on.tvd = parent.tvd.front();
    w.tools.well.fill_from(parent_tools.well);
    for (const ToolLeg& l : parent_tools.legs) {
        ToolLeg cut = l;
        if (cut.to_md >= kop) {
            cut.to_md = kop;
            w.tools.legs.push_back(cut);
            break;
        }
        w.tools.legs.push_back(cut);
    }
    for (const ToolLeg& l : own_tools.legs) {
        if (!(l.to_md > kop))
            throw InputError(l.where, "this leg ends at MD " + md_text(l.to_md) +
                                          ", at or above the KOP (" + md_text(kop) +
                                          "); expected the sidetrack's legs below its kick-off "
                                          "(above it, the parent's legs measured the well)");
        w.tools.legs.push_back(l);
    }
    w.tools.program = true;
    return w;
}

namespace {

// Everything one well's run gives the pair: rows, per-source covariances at the last shared
// station, vectors at every station, and the random increments at the last shared station.
struct PairRun {
    std::vector<StationRow> rows;
    std::vector<const ErrorTerm*> terms;
    std::vector<std::size_t> legs;
    std::vector<bool> has_vec;
    std::vector<std::array<double, 6>> cov_m;  // [source] per-term covariance at m
    std::vector<std::array<double, 6>> incr_m; // [source] e*_m, e_m (random sources)
    std::vector<std::vector<std::array<double, 3>>> vec; // [source][station]
};

PairRun run_pair_well(const WellTools& t, const Survey& s, std::size_t m, const RunSettings& base) {
    RunSettings rs = base;
    rs.propagation.per_term = true;
    rs.propagation.term_vectors = true;
    WellRun run(t, s, rs);
    PairRun r;
    r.terms = run.terms();
    for (std::size_t i = 0; i < r.terms.size(); ++i) {
        r.legs.push_back(run.term_leg(i));
        r.has_vec.push_back(run.has_term_vector(i));
    }
    const std::size_t n = r.terms.size();
    r.cov_m.assign(n, {});
    r.incr_m.assign(n, {});
    r.vec.assign(n, std::vector<std::array<double, 3>>(s.size(), {0, 0, 0}));
    WellRun::Block b;
    while (run.next(b)) {
        for (std::size_t j = 0; j < b.rows.size(); ++j) {
            const std::size_t k = b.rows[j].index;
            for (std::size_t i = 0; i < n; ++i) {
                if (r.has_vec[i] && !b.raw.term_vector.empty() && b.raw.term_vector[i][0])
                    for (int c = 0; c < 3; ++c) r.vec[i][k][c] = b.raw.term_vector[i][c][j];
                if (k != m) continue;
                for (int c = 0; c < 6; ++c) r.cov_m[i][c] = b.raw.per_term[i][c][j];
                if (i < b.raw.increments.size() && b.raw.increments[i][0])
                    for (int c = 0; c < 6; ++c) r.incr_m[i][c] = b.raw.increments[i][c][j];
            }
        }
        r.rows.insert(r.rows.end(), b.rows.begin(), b.rows.end());
    }
    return r;
}

bool random_term(const ErrorTerm& t) {
    return t.propagation == Propagation::Random || t.weighting == Weighting::XCLH ||
           t.weighting == Weighting::XCLA;
}
bool xcl_term(const ErrorTerm& t) {
    return t.weighting == Weighting::XCLH || t.weighting == Weighting::XCLA;
}

void add_outer(std::array<double, 9>& m, const double* a, const double* b) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m[static_cast<std::size_t>(i * 3 + j)] += a[i] * b[j];
}
void add_cov(std::array<double, 9>& m, const std::array<double, 6>& c, double f = 1.0) {
    const double full[9] = {c[0], c[3], c[4], c[3], c[1], c[5], c[4], c[5], c[2]};
    for (int i = 0; i < 9; ++i) m[static_cast<std::size_t>(i)] += f * full[i];
}

} // namespace

SharedWellPair::SharedWellPair(const WellTools& at, const Survey& a, const WellTools& bt,
                               const Survey& b, std::size_t last_shared, const RunSettings& rs)
    : m_(last_shared) {
    if (m_ < 1 || m_ >= a.size() || m_ >= b.size())
        throw InternalError("SharedWellPair: last shared station outside the wells");
    for (std::size_t k = 0; k <= m_; ++k)
        if (a.md[k] != b.md[k] || a.inc[k] != b.inc[k] || a.azi[k] != b.azi[k])
            throw InputError({b.source, b.line_of(k), 0, "md"},
                             "station " + std::to_string(k) + " is not the same in both wells; "
                             "expected the wells to share their stations to the last shared one");
    PairRun ra = run_pair_well(at, a, m_, rs), rb = run_pair_well(bt, b, m_, rs);
    rows_a_ = std::move(ra.rows);
    rows_b_ = std::move(rb.rows);
    // The legs that measured shared stations: those up to the leg of station m.
    const std::size_t last_leg = rows_a_[m_].leg;
    if (rows_b_[m_].leg != last_leg)
        throw InputError({b.source, 0, 0, ""}, "the two wells' legs differ above their last shared "
                         "station; expected the sidetrack's legs there to be its parent's");
    for (std::size_t l = 0; l <= last_leg && l < at.legs.size(); ++l)
        if (l >= bt.legs.size() || at.legs[l].model != bt.legs[l].model)
            throw InputError(bt.legs.size() > l ? bt.legs[l].where : SourceLocation{},
                             "leg " + std::to_string(l + 1) + " is not the parent's leg; expected "
                             "the sidetrack's legs above the kick-off to be its parent's");
    if (at.tie_on.has_cov) {
        const Cov6& c = at.tie_on.cov;
        add_cov(fixed_, {c.nn, c.ee, c.vv, c.ne, c.nv, c.ev});
    }
    std::vector<std::pair<std::size_t, std::size_t>> vec_pairs; // (source in A, source in B)
    for (std::size_t i = 0; i < ra.terms.size(); ++i) {
        const ErrorTerm& t = *ra.terms[i];
        auto wide_term = [](const ErrorTerm& e) {
            return e.propagation == Propagation::Well || e.propagation == Propagation::Global;
        };
        const bool wide = wide_term(t);
        if (!wide && ra.legs[i] > last_leg) continue; // measured below the shared part only
        std::size_t j = rb.terms.size();
        for (std::size_t u = 0; u < rb.terms.size(); ++u)
            if (rb.terms[u]->code == t.code &&
                (wide ? wide_term(*rb.terms[u]) : rb.legs[u] == ra.legs[i])) {
                j = u;
                break;
            }
        if (j == rb.terms.size()) continue; // not in B (a W/G code B's tools lack)
        if (random_term(t)) {
            const auto& ia = ra.incr_m[i];
            const auto& ib = rb.incr_m[j];
            if (xcl_term(t)) { // per interval, e* = e: Σ_{k<=m} e eᵀ is shared whole
                add_cov(fixed_, ra.cov_m[i]);
                continue;
            }
            // Σ_{k<m} e eᵀ = C(m) - e*_m e*_mᵀ, then the station-m cross terms.
            add_cov(fixed_, ra.cov_m[i]);
            const double* star = ia.data();
            double neg[3] = {-star[0], -star[1], -star[2]};
            add_outer(fixed_, neg, star);
            add_outer(rr_, ia.data() + 3, ib.data() + 3);
            add_outer(rs_, ia.data() + 3, ib.data());
            add_outer(sr_, ia.data(), ib.data() + 3);
            add_outer(ss_, ia.data(), ib.data());
            continue;
        }
        if (!ra.has_vec[i] || !rb.has_vec[j])
            throw ModelError(format_location(t.where) + (t.where.file.empty() ? "" : ": ") +
                             "term " + t.code + " is shared by the two wells but its covariance is "
                             "not one error vector (a random-walk or initialisation term split by "
                             "gyro section), so their cross covariance is not computed; expected "
                             "single-vector systematic terms above the kick-off");
        vec_pairs.emplace_back(i, j);
    }
    pairs_ = vec_pairs.size();
    va_.assign(rows_a_.size() * pairs_ * 3, 0.0);
    vb_.assign(rows_b_.size() * pairs_ * 3, 0.0);
    for (std::size_t p = 0; p < pairs_; ++p) {
        for (std::size_t k = 0; k < rows_a_.size(); ++k)
            for (int c = 0; c < 3; ++c) va_[(k * pairs_ + p) * 3 + c] = ra.vec[vec_pairs[p].first][k][c];
        for (std::size_t k = 0; k < rows_b_.size(); ++k)
            for (int c = 0; c < 3; ++c) vb_[(k * pairs_ + p) * 3 + c] = rb.vec[vec_pairs[p].second][k][c];
    }
}

std::array<double, 9> SharedWellPair::cross(std::size_t p, std::size_t q) const {
    if (p < m_ || q < m_ || p >= rows_a_.size() || q >= rows_b_.size())
        throw InternalError("SharedWellPair::cross: stations above the last shared one");
    std::array<double, 9> x = fixed_;
    const auto& r = p > m_ ? (q > m_ ? rr_ : rs_) : (q > m_ ? sr_ : ss_);
    for (int i = 0; i < 9; ++i) x[static_cast<std::size_t>(i)] += r[static_cast<std::size_t>(i)];
    for (std::size_t s = 0; s < pairs_; ++s)
        add_outer(x, &va_[(p * pairs_ + s) * 3], &vb_[(q * pairs_ + s) * 3]);
    return x;
}

Cov6 SharedWellPair::relative(std::size_t p, std::size_t q) const {
    const auto x = cross(p, q);
    const Cov6& ca = rows_a_[p].cov;
    const Cov6& cb = rows_b_[q].cov;
    return {ca.nn + cb.nn - 2 * x[0], ca.ee + cb.ee - 2 * x[4], ca.vv + cb.vv - 2 * x[8],
            ca.ne + cb.ne - (x[1] + x[3]), ca.nv + cb.nv - (x[2] + x[6]),
            ca.ev + cb.ev - (x[5] + x[7])};
}

WellFromKop well_from_kop(const WellTools& tools, const Survey& s, double kop, double inc,
                          double azi, double t, const StationRow& tie) {
    WellFromKop w;
    Survey& k = w.survey;
    k.source = s.source;
    k.azimuth_reference = s.azimuth_reference;
    k.params = s.params;
    k.metadata = s.metadata;
    const bool time = !s.time_s.empty();
    auto add = [&](double md, double i, double a, double ts, int line) {
        k.md.push_back(md);
        k.inc.push_back(i);
        k.azi.push_back(a);
        if (time) k.time_s.push_back(ts);
        k.line.push_back(line);
    };
    add(kop, inc, azi, t, 0);
    for (std::size_t j = 0; j < s.size(); ++j)
        if (s.md[j] > kop) add(s.md[j], s.inc[j], s.azi[j], time ? s.time_s[j] : 0.0, s.line_of(j));
    w.tools = tools;
    w.tools.legs.clear();
    // A leg keeps the stations it measured: station k >= 1 belongs to the first leg whose
    // to_md >= MD_k, so a leg without any of the stations below the KOP is left out.
    std::size_t next = 1;
    for (const ToolLeg& l : tools.legs) {
        std::size_t n = 0;
        while (next < k.size() && k.md[next] <= l.to_md) {
            ++next;
            ++n;
        }
        if (n > 0) w.tools.legs.push_back(l);
    }
    if (w.tools.legs.empty()) w.tools.legs.push_back(tools.legs.back());
    w.tools.tie_on = TieOn{};
    w.tools.tie_on.north = tie.north;
    w.tools.tie_on.east = tie.east;
    w.tools.tie_on.tvd = tie.tvd;
    return w;
}

KickOffPair deepest_common_point(const WellTools& parent_tools, const Survey& parent,
                                 const SidetrackWell& side, const RunSettings& settings) {
    KickOffPair p;
    const Survey& b = side.survey;
    const std::size_t kb = side.kop_index;
    p.kop_md = b.md[kb];
    const WellResult full_a = run_well(parent_tools, parent, settings);
    const WellResult full_b = run_well(side.tools, b, settings);
    const StationRow& kop = full_b.rows[kb];
    const double t = b.time_s.empty() ? 0.0 : b.time_s[kb];
    const WellFromKop a0 = well_from_kop(parent_tools, parent, p.kop_md, b.inc[kb], b.azi[kb], t, kop);
    const WellFromKop b0 = well_from_kop(side.tools, b, p.kop_md, b.inc[kb], b.azi[kb], t, kop);
    if (a0.survey.size() < 2)
        throw InputError({parent.source, 0, 0, "md"},
                         "the reference has no station below the kick-off (MD " + md_text(p.kop_md) +
                             "); expected the parent to continue below its sidetrack's KOP");
    const WellResult from_a = run_well(a0.tools, a0.survey, settings);
    const WellResult from_b = run_well(b0.tools, b0.survey, settings);
    for (const WellResult* r : {&full_a, &full_b, &from_a, &from_b})
        p.warnings.insert(p.warnings.end(), r->warnings.begin(), r->warnings.end());
    // Positions of the full wells, covariances of the runs from the KOP.
    auto merge = [&](const std::vector<StationRow>& full, std::size_t first,
                     const std::vector<StationRow>& from, std::vector<StationRow>& out) {
        out.reserve(from.size());
        out.push_back(from[0]);
        const StationRow& k0 = full_b.rows[kb];
        out[0].north = k0.north;
        out[0].east = k0.east;
        out[0].tvd = k0.tvd;
        for (std::size_t j = 1; j < from.size(); ++j) {
            StationRow r = full[first + j - 1];
            if (r.md != from[j].md) throw InternalError("deepest_common_point: stations out of step");
            r.cov = from[j].cov;
            r.k_sigma = from[j].k_sigma;
            out.push_back(r);
        }
    };
    std::size_t first_a = 0;
    while (first_a < full_a.rows.size() && full_a.rows[first_a].md <= p.kop_md) ++first_a;
    merge(full_a.rows, first_a, from_a.rows, p.rows_a);
    merge(full_b.rows, kb + 1, from_b.rows, p.rows_b);
    return p;
}

} // namespace eou
