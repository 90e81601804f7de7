// Block geometry and weights per term kind: pointwise, formula, XCL, continuous gyro, carry.
// docs/error-model.md §2.3, §2.6, §4.5, §4.6; see propagate_impl.hpp.
#include "eou/propagate_impl.hpp"

#include <cstdio>

namespace eou {

void Propagator::Impl::load_geometry(std::size_t first, std::size_t count) {
    const std::size_t n = well.end();
    const double lmin = mp.misalignment_min_course_length;
    const double sd = std::sin(declination), cd = std::cos(declination);
    struct Trig {
        double si, ci, sa, ca;
    };
    auto trig = [&](std::size_t k) {
        return Trig{std::sin(well.inc(k)), std::cos(well.inc(k)), std::sin(well.azi(k)),
                    std::cos(well.azi(k))};
    };
    auto tangent = [](const Trig& t, double u[3]) {
        u[0] = t.si * t.ca;
        u[1] = t.si * t.sa;
        u[2] = t.ci;
    };
    Trig t_cur = trig(first), t_next{0, 1, 0, 1};
    double u_prev[3] = {0, 0, 0}, u_cur[3], u_next[3] = {0, 0, 0};
    if (first > 0) tangent(trig(first - 1), u_prev);
    tangent(t_cur, u_cur);
    for (std::size_t j = 0; j < count; ++j) {
        const std::size_t k = first + j;
        const bool has_next = k + 1 < n;
        if (has_next) {
            t_next = trig(k + 1);
            tangent(t_next, u_next);
        }
        md[j] = well.md(k);
        dmd[j] = k > 0 ? well.md(k) - well.md(k - 1) : 0.0;
        tvd[j] = well.tvd(k);
        inc[j] = well.inc(k);
        si[j] = t_cur.si;
        ci[j] = t_cur.ci;
        sa[j] = t_cur.sa;
        ca[j] = t_cur.ca;
        sm[j] = t_cur.sa * cd - t_cur.ca * sd; // sin(AzT - declination)
        cm[j] = t_cur.ca * cd + t_cur.sa * sd; // cos(AzT - declination)
        h[0][j] = ci[j] * ca[j];
        h[1][j] = ci[j] * sa[j];
        h[2][j] = -si[j];
        l[0][j] = -sa[j];
        l[1][j] = ca[j];
        l[2][j] = 0.0;
        mis[j] = k > 0 ? std::max(1.0, std::sqrt(lmin / dmd[j])) : 1.0;
        if (k == 0) {
            for (int c = 0; c < 3; ++c) pd[c][j] = pfd[c][j] = 0.0;
            cp[j] = cpf[j] = 0.0;
        } else {
            const double d_next = has_next ? well.md(k + 1) - well.md(k) : 0.0;
            for (int c = 0; c < 3; ++c) {
                pd[c][j] = 0.5 * (u_prev[c] + u_cur[c]);
                const double fd = has_next ? -0.5 * (u_cur[c] + u_next[c]) : 0.0;
                pfd[c][j] = pd[c][j] + fd;
            }
            cp[j] = (k == 1 && full_first_interval) ? dmd[j] : 0.5 * dmd[j];
            cpf[j] = cp[j] + 0.5 * d_next;
        }
        for (int c = 0; c < 3; ++c) {
            u_prev[c] = u_cur[c];
            u_cur[c] = u_next[c];
        }
        t_cur = t_next;
    }
}

StationBlock Propagator::Impl::station_block(std::size_t count) const {
    StationBlock b;
    b.count = count;
    b.md = md.data();
    b.dmd = dmd.data();
    b.tvd = tvd.data();
    b.inc = inc.data();
    b.sin_i = si.data();
    b.cos_i = ci.data();
    b.sin_a = sa.data();
    b.cos_a = ca.data();
    b.sin_am = sm.data();
    b.cos_am = cm.data();
    for (int c = 0; c < 3; ++c) {
        b.h[c] = h[c].data();
        b.l[c] = l[c].data();
    }
    b.misalign_m = mis.data();
    return b;
}

void Propagator::Impl::eval_formula(Plan& pl, std::size_t first, std::size_t count) {
    const double pi = 3.14159265358979323846;
    for (std::size_t j = 0; j < count; ++j) {
        const std::size_t k = first + j;
        if (k == 0) {
            wd[j] = q[0][j] = q[1][j] = q[2][j] = 0.0;
            continue;
        }
        vars.md = md[j];
        vars.tvd = tvd[j];
        vars.inc = inc[j];
        vars.azt = vars.az = well.azi(k);
        vars.azm = wrap_two_pi(well.azi(k) - declination);
        vars.azg = wrap_two_pi(well.azi(k) - convergence);
        vars.md_prev = well.md(k - 1);
        vars.inc_prev = well.inc(k - 1);
        vars.azt_prev = well.azi(k - 1);
        vars.azm_prev = wrap_two_pi(well.azi(k - 1) - declination);
        vars.dmd = dmd[j];
        double d = pl.f_depth->eval();
        const bool vertical = inc[j] < vertical_limit || pi - inc[j] < vertical_limit;
        double q0, q1, q2;
        if (vertical && pl.f_north) {
            q0 = pl.f_north->eval();
            q1 = pl.f_east->eval();
            q2 = pl.f_vert->eval();
        } else {
            const double wi = pl.f_inc->eval();
            const double was = pl.f_azi->eval() * si[j];
            q0 = h[0][j] * wi + l[0][j] * was;
            q1 = h[1][j] * wi + l[1][j] * was;
            q2 = h[2][j] * wi;
        }
        if (!std::isfinite(d) || !std::isfinite(q0) || !std::isfinite(q1) || !std::isfinite(q2)) {
            if (!pl.warned) {
                warnings.push_back("term " + pl.term->code + ": formula is not finite at MD " +
                                   std::to_string(md[j]) + " m" +
                                   (vertical ? " (vertical station, no singular block)" : "") +
                                   "; its contribution there is set to 0 (docs/ipm-yaml.md §7)");
                pl.warned = true;
            }
            if (!std::isfinite(d)) d = 0;
            if (!std::isfinite(q0) || !std::isfinite(q1) || !std::isfinite(q2)) q0 = q1 = q2 = 0;
        }
        wd[j] = d;
        q[0][j] = q0;
        q[1][j] = q1;
        q[2][j] = q2;
    }
}

// XCL direct vectors (docs/error-model.md §2.6) into q (e = sigma * q, wd unused).
void Propagator::Impl::eval_xcl(const Plan& pl, std::size_t first, std::size_t count) {
    const double tau = mp.xcl_tortuosity;
    for (std::size_t j = 0; j < count; ++j) {
        const std::size_t k = first + j;
        if (k == 0) {
            q[0][j] = q[1][j] = q[2][j] = 0;
            continue;
        }
        const double dd = dmd[j];
        if (pl.kind == Kind::Xclh) {
            const double a = std::max(std::fabs(well.inc(k) - well.inc(k - 1)), tau * dd);
            for (int c = 0; c < 3; ++c) q[c][j] = dd * a * h[c][j];
        } else {
            double first_arg = 0.0;
            if (well.inc(k - 1) >= mp.xcl_prev_vertical_limit) {
                const double da = wrap_pi(well.azi(k) - well.azi(k - 1));
                const double g = mp.xcla_angle_form == XclaAngleForm::SinAbs
                                     ? std::sin(std::fabs(da))
                                     : std::fabs(da);
                first_arg = si[j] * g;
            }
            const double a = std::max(first_arg, tau * dd);
            for (int c = 0; c < 3; ++c) q[c][j] = dd * a * l[c][j];
        }
    }
}

// Continuous gyro weights (docs/error-model.md §4.5): wA_k = h_k, q = l·(h_k sinI_k).
void Propagator::Impl::eval_recurrence(Plan& pl, std::size_t first, std::size_t count) {
    const RecurrenceSpec& r = pl.term->recurrence;
    for (std::size_t j = 0; j < count; ++j) {
        const GyroClock::Step st = clock.step(first + j);
        fresh[j] = st.fresh ? 1 : 0;
        double w = 0;
        if (st.in) {
            if (st.fresh) pl.h = 0;
            // An x/y continuous gyro cannot sense a rotation about the hole axis when the hole is
            // vertical (1/sin Ī), nor a z gyro when it is horizontal (1/cos Ī): the term is
            // undefined there, not large (docs/error-model.md §4.5, §4.6).
            if (st.dt > 0 && !std::isfinite(gyro_factor(r.factor, st.ibar))) {
                char mdt[32];
                std::snprintf(mdt, sizeof mdt, "%.10g", md[j]);
                throw ModelError(
                    format_location(pl.term->where) + (pl.term->where.file.empty() ? "" : ": ") +
                    "term " + pl.term->code + " (continuous " +
                    (r.factor == GyroConfiguration::Z ? "z" : "x/y") + " gyro) runs at MD " +
                    mdt + " m, where the hole is " +
                    (r.factor == GyroConfiguration::Z ? "horizontal" : "vertical") +
                    " and the term is undefined (it divides by " +
                    (r.factor == GyroConfiguration::Z ? "cos" : "sin") +
                    " of the inclination); expected a hybrid tool that gyrocompasses there "
                    "(parameters.gyro: mode hybrid with init_inc, as models/owsg-gyro-ns-ct.yaml; "
                    "the ISCWSA JSON format cannot carry these switching parameters)");
            }
            if (pl.exact_rw) {
                // Increment variance τ_k = Δt f² (docs/error-model.md §4.8); unit weight in the section.
                const double f = gyro_factor(r.factor, st.ibar);
                pl.h = st.dt > 0 ? st.dt * f * f : 0.0;
                w = 1;
            } else {
                if (st.dt > 0) pl.h = gyro_step(r, pl.h, st.dt, st.ibar);
                w = pl.h;
            }
        } else {
            pl.h = 0;
        }
        if (pl.exact_rw) {
            cpf_tau(j) = st.in ? pl.h : 0.0;
        }
        wd[j] = 0;
        const double was = w * si[j];
        q[0][j] = l[0][j] * was;
        q[1][j] = l[1][j] * was;
        q[2][j] = 0;
    }
}

// Weights of one synthetic station (wd, wI, wA), for frozen initialisation values.
void Propagator::Impl::eval_point(Weighting w, double pmd, double ptvd, double pinc, double pazi,
                                  double& owd, double& owi, double& owa) const {
    const double inc1 = std::max(pinc, 1e-6); // wA is recovered from q·l = wA sinI
    double s_i = std::sin(inc1), c_i = std::cos(inc1), s_a = std::sin(pazi),
           c_a = std::cos(pazi), s_m = std::sin(pazi - declination),
           c_m = std::cos(pazi - declination), one = 1.0, zero = 0.0;
    double hv[3] = {c_i * c_a, c_i * s_a, -s_i}, lv[3] = {-s_a, c_a, 0.0};
    StationBlock b;
    b.count = 1;
    b.md = &pmd;
    b.dmd = &zero;
    b.tvd = &ptvd;
    b.inc = &inc1;
    b.sin_i = &s_i;
    b.cos_i = &c_i;
    b.sin_a = &s_a;
    b.cos_a = &c_a;
    b.sin_am = &s_m;
    b.cos_am = &c_m;
    for (int c = 0; c < 3; ++c) {
        b.h[c] = &hv[c];
        b.l[c] = &lv[c];
    }
    b.misalign_m = &one;
    double d = 0, q0 = 0, q1 = 0, q2 = 0;
    eval_weighting(w, b, consts, &d, &q0, &q1, &q2);
    owd = d;
    owi = q0 * hv[0] + q1 * hv[1] + q2 * hv[2];
    owa = (q0 * lv[0] + q1 * lv[1]) / s_i;
}

// Weights (wD, wI, wA) of a formula term at one synthetic station (an initialisation point), for
// a frozen carry (docs/error-model.md §4.6, docs/ipm-yaml.md §5). The previous-station variables
// keep the values of the last station evaluated; the terms a carry is meant for (gyrocompass
// weights) do not use them.
void Propagator::Impl::eval_formula_point(Plan& pl, double pmd, double ptvd, double pinc,
                                          double pazi, double& owd, double& owi, double& owa) {
    const double inc1 = std::max(pinc, 1e-6); // as eval_point: wA is taken off the vertical
    vars.md = pmd;
    vars.tvd = ptvd;
    vars.inc = inc1;
    vars.azt = vars.az = pazi;
    vars.azm = wrap_two_pi(pazi - declination);
    owd = pl.f_depth->eval();
    owi = pl.f_inc->eval();
    owa = pl.f_azi->eval();
    if (!std::isfinite(owd) || !std::isfinite(owi) || !std::isfinite(owa)) {
        char mdt[32];
        std::snprintf(mdt, sizeof mdt, "%.10g", pmd);
        throw ModelError(format_location(pl.term->where) +
                         (pl.term->where.file.empty() ? "" : ": ") + "term " + pl.term->code +
                         ": the formula is not finite at its initialisation point (MD " + mdt +
                         " m), so there is no value to carry (docs/error-model.md §4.6)");
    }
}

// carry (docs/error-model.md §4.6): freeze_above_max / init_only, replacing the active-range cut.
void Propagator::Impl::apply_carry(Plan& pl, std::size_t first, std::size_t count) {
    const ErrorTerm& t = *pl.term;
    const bool init_only = t.carry == Carry::InitOnly;
    const double lim = init_only ? *t.active_inc_min : *t.active_inc_max;
    for (std::size_t j = 0; j < count; ++j) {
        const std::size_t k = first + j;
        const bool above = init_only ? inc[j] >= lim : inc[j] > lim;
        fresh[j] = 0;
        if (above && (k == 0 || !pl.above)) {
            double xi = inc[j], xa = well.azi(k), xm = md[j], xt = tvd[j];
            if (k > 0) {
                const double i0 = well.inc(k - 1);
                const double f = std::clamp((lim - i0) / (inc[j] - i0), 0.0, 1.0);
                xi = lim;
                xa = well.azi(k - 1) + f * wrap_pi(well.azi(k) - well.azi(k - 1));
                xm = well.md(k - 1) + f * (md[j] - well.md(k - 1));
                xt = well.tvd(k - 1) + f * (tvd[j] - well.tvd(k - 1));
            }
            if (pl.kind == Kind::Formula)
                eval_formula_point(pl, xm, xt, xi, xa, pl.fwd, pl.fwi, pl.fwa);
            else
                eval_point(t.weighting, xm, xt, xi, xa, pl.fwd, pl.fwi, pl.fwa);
            fresh[j] = 1;
        }
        pl.above = above;
        if (above) {
            const double was = pl.fwa * si[j];
            wd[j] = pl.fwd;
            for (int c = 0; c < 3; ++c) q[c][j] = h[c][j] * pl.fwi + l[c][j] * was;
        } else if (init_only || (t.active_inc_min && inc[j] < *t.active_inc_min)) {
            wd[j] = q[0][j] = q[1][j] = q[2][j] = 0;
        }
    }
}

void Propagator::Impl::apply_active_range(const Plan& pl, std::size_t count) {
    const ErrorTerm& t = *pl.term;
    if (!t.active_inc_min && !t.active_inc_max) return;
    const double lo = t.active_inc_min.value_or(-1.0);
    const double hi = t.active_inc_max.value_or(10.0);
    for (std::size_t j = 0; j < count; ++j)
        if (inc[j] < lo || inc[j] > hi) wd[j] = q[0][j] = q[1][j] = q[2][j] = 0;
}

} // namespace eou
