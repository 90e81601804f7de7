// docs/error-model.md §2.2–§2.7; see propagate.hpp for the notation and propagate_impl.hpp for
// how the engine is split. This file: the block loop, the streaming window and the public API.
#include "eou/propagate.hpp"

#include "eou/propagate_impl.hpp"

#include <cstdio>

namespace eou {

// Streaming: appends stations; keeps station cursor - 1 (the previous station of the
// next block) and drops the ones before it.
void Propagator::Impl::push(const WellGeometry& more) {
    if (complete) throw InternalError("Propagator::push after finish or on a whole well");
    check_lengths(more);
    if (more.time_h.empty() != own.time_h.empty())
        throw InternalError("streamed stations differ in having time stamps");
    const std::size_t keep_from = cursor > 0 ? cursor - 1 : 0;
    const std::size_t drop = keep_from > well.base ? keep_from - well.base : 0;
    for (auto* v : {&own.md, &own.inc, &own.azi, &own.tvd, &own.time_h}) {
        if (v->empty()) continue;
        v->erase(v->begin(), v->begin() + static_cast<long>(drop));
    }
    well.base += drop;
    auto append = [](std::vector<double>& dst, const std::vector<double>& src) {
        dst.insert(dst.end(), src.begin(), src.end());
    };
    append(own.md, more.md);
    append(own.inc, more.inc);
    append(own.azi, more.azi);
    append(own.tvd, more.tvd);
    append(own.time_h, more.time_h);
}

void Propagator::Impl::compute(std::size_t first, std::size_t count) {
    load_geometry(first, count);
    for (auto& v : total) std::fill(v.begin(), v.begin() + static_cast<long>(count), 0.0);
    const StationBlock sb = station_block(count);

    for (std::size_t t = 0; t < plans.size(); ++t) {
        Plan& pl = plans[t];
        switch (pl.kind) {
        case Kind::Pointwise:
            eval_weighting(pl.term->weighting, sb, consts, wd.data(), q[0].data(),
                           q[1].data(), q[2].data());
            break;
        case Kind::Formula: eval_formula(pl, first, count); break;
        case Kind::Xclh:
        case Kind::Xcla: eval_xcl(pl, first, count); break;
        case Kind::Recurrence: eval_recurrence(pl, first, count); break;
        }
        if ((pl.kind == Kind::Pointwise || pl.kind == Kind::Formula) &&
            pl.term->carry != Carry::None)
            apply_carry(pl, first, count);
        else
            apply_active_range(pl, count);
        if (first + count > options.measured_count) {
            for (std::size_t j = options.measured_count > first ? options.measured_count - first : 0;
                 j < count; ++j) {
                wd[j] = q[0][j] = q[1][j] = q[2][j] = 0;
                tau[j] = 0;
            }
        }
        double* out[kComponents];
        if (options.per_term)
            for (int c = 0; c < kComponents; ++c) out[c] = per_term[t * kComponents + c].data();
        double* vec[3] = {nullptr, nullptr, nullptr};
        const bool want_vec = options.term_vectors && single_vector(pl);
        if (want_vec)
            for (int c = 0; c < 3; ++c) vec[c] = term_vec[t * 3 + c].data();
        double* incr[6] = {nullptr, nullptr, nullptr, nullptr, nullptr, nullptr};
        const bool want_incr = options.term_vectors && random_vectors(pl);
        if (want_incr)
            for (int c = 0; c < 6; ++c) incr[c] = incr_vec[t * 6 + static_cast<std::size_t>(c)].data();
        accumulate(pl, count, options.per_term ? out : nullptr, want_vec ? vec : nullptr,
                   want_incr ? incr : nullptr);
    }
}

void Propagator::Impl::expose(Block& block, std::size_t first, std::size_t count) {
    block.first = first;
    block.count = count;
    for (int c = 0; c < kComponents; ++c) block.total[c] = total[c].data();
    block.per_term.clear();
    if (options.per_term) {
        block.per_term.resize(plans.size());
        for (std::size_t t = 0; t < plans.size(); ++t)
            for (int c = 0; c < kComponents; ++c)
                block.per_term[t][c] = per_term[t * kComponents + c].data();
    }
    block.term_vector.clear();
    if (options.term_vectors) {
        block.term_vector.resize(plans.size(), {nullptr, nullptr, nullptr});
        for (std::size_t t = 0; t < plans.size(); ++t)
            if (single_vector(plans[t]))
                for (int c = 0; c < 3; ++c) block.term_vector[t][c] = term_vec[t * 3 + c].data();
        block.increments.assign(plans.size(), {nullptr, nullptr, nullptr, nullptr, nullptr, nullptr});
        for (std::size_t t = 0; t < plans.size(); ++t)
            if (random_vectors(plans[t]))
                for (int c = 0; c < 6; ++c)
                    block.increments[t][c] = incr_vec[t * 6 + static_cast<std::size_t>(c)].data();
    }
}

bool Propagator::Impl::next(Block& block) {
    // Station k needs station k + 1 (the F_k term), so a streaming window that may still
    // grow holds its last station back.
    const std::size_t avail = well.end();
    const std::size_t n = complete ? avail : (avail > 0 ? avail - 1 : 0);
    if (newest_given && cursor < n) {
        // Yielded by next_newest() without its successor: computed again, now with it, to
        // carry the running sums past it (its own row is the same, see next_newest()).
        compute(cursor, 1);
        ++cursor;
        newest_given = false;
    }
    if (cursor >= n) return false;
    const std::size_t first = cursor;
    const std::size_t count = std::min(options.block_size, n - first);
    compute(first, count);
    expose(block, first, count);
    cursor += count;
    return true;
}

// docs/error-model.md §2.3, §2.5: the covariance at station K uses e_k of the stations k < K
// (P_k + F_k: stations k - 1, k, k + 1, all <= K) and e*_K = σ P_K w_K (stations K - 1, K).
// Every weight at K -- pointwise, formula, XCL (§2.6), continuous gyro clock and sections
// (§4.5, §4.6), carry crossings, the singular vectors of §2.4 (which use D_K - D_{K-1} in
// e*_K) -- reads stations K - 1 and K only; F_K (station K + 1) enters only the running sums
// carried to stations beyond K. So the newest station's row is final when it arrives: it is
// computed with the running state saved, the state restored, and next() computes it again
// once its successor is known (same row, now also advancing the sums).
bool Propagator::Impl::next_newest(Block& block) {
    if (complete) return next(block);
    const std::size_t avail = well.end();
    if (newest_given || avail == 0 || cursor + 1 != avail) return false;
    save_state();
    const std::size_t nwarn = warnings.size();
    compute(cursor, 1);
    restore_state();
    warnings.resize(nwarn); // given again, once, when the station is computed for good
    expose(block, cursor, 1);
    newest_given = true;
    return true;
}

void Propagator::Impl::save_state() {
    saved.resize(plans.size());
    for (std::size_t t = 0; t < plans.size(); ++t) saved[t] = plans[t];
}

void Propagator::Impl::restore_state() {
    for (std::size_t t = 0; t < plans.size(); ++t) static_cast<PlanRunning&>(plans[t]) = saved[t];
}

void throw_non_finite(const std::string& file, int line, double md, double inc,
                      const char* what) {
    const SourceLocation where{file, line, 0, ""};
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.10g m (inclination %.6g deg)", md, inc * 180.0 / 3.14159265358979323846);
    std::string msg = format_location(where);
    msg += (msg.empty() ? "" : ": ") + std::string(what) + " is not finite at MD " + buf + "; ";
    // Realistic depths are below 1e7 m; far larger ones overflow a double once squared and
    // multiplied by the term magnitudes.
    if (!(std::fabs(md) < 1e50))
        msg += "depths this large overflow a double in m²; expected MD in metres of a real well";
    else
        msg += "a term magnitude or weighting function of the model overflows here (check huge "
               "magnitudes and terms that divide by sin or cos of the inclination)";
    throw NumericError(msg);
}

Propagator::Propagator(const ToolModel& model, const WellGeometry& well,
                       const WellParameters& params, PropagationOptions options)
    : impl_(std::make_unique<Impl>(model, well, params, options, false)) {}

Propagator::Propagator(const ToolModel& model, const WellGeometry& first,
                       const WellParameters& params, PropagationOptions options, Streaming)
    : impl_(std::make_unique<Impl>(model, first, params, options, true)) {}

void Propagator::push(const WellGeometry& more) { impl_->push(more); }

void Propagator::finish() { impl_->complete = true; }

void Propagator::finish(std::size_t measured_count) {
    impl_->options.measured_count = measured_count;
    impl_->complete = true;
}

bool term_is_single_vector(const ErrorTerm& t) {
    if (t.propagation == Propagation::Random) return false;
    if (t.weighting == Weighting::XCLH || t.weighting == Weighting::XCLA) return false;
    if (weighting_is_recurrence(t.weighting)) {
        // Random-walk terms are split by section, and the exact form is not one vector.
        return t.recurrence.type != RecurrenceType::RandomWalk;
    }
    return t.carry != Carry::InitOnly;
}

Propagator::~Propagator() = default;

const std::vector<const ErrorTerm*>& Propagator::terms() const { return impl_->terms; }

bool Propagator::next(Block& block) { return impl_->next(block); }

bool Propagator::next_newest(Block& block) { return impl_->next_newest(block); }

bool Propagator::has_term_vector(std::size_t t) const {
    return t < impl_->plans.size() && Impl::single_vector(impl_->plans[t]);
}

const std::vector<std::string>& Propagator::warnings() const { return impl_->warnings; }

void Propagator::start_vector(std::size_t t, const std::array<double, 3>& v) {
    if (t >= impl_->plans.size() || !Impl::single_vector(impl_->plans[t]) || impl_->cursor > 0)
        throw InternalError("Propagator::start_vector on a term without one vector or after next()");
    for (int c = 0; c < 3; ++c) impl_->plans[t].s[c] = v[static_cast<std::size_t>(c)];
}

// The state after the last station equals the covariance of one more station with zero weights
// (docs/error-model.md §2.7): R and XCL their sums, S/W/G the outer product of the running sum,
// section-split terms the finished sections plus the open one, exact random walk §4.8 at Q = G.
CarriedTerm Propagator::carried(std::size_t t) const {
    const Plan& pl = impl_->plans.at(t);
    const double* a = pl.acc;
    CarriedTerm c;
    double add[6] = {0, 0, 0, 0, 0, 0};
    if (pl.exact_rw) {
        exact_rw_cov(pl, pl.rw_g, add);
    } else if (pl.mode != Propagation::Random && !pl.random_including_k) {
        const double* s = pl.s;
        add[0] = s[0] * s[0];
        add[1] = s[1] * s[1];
        add[2] = s[2] * s[2];
        add[3] = s[0] * s[1];
        add[4] = s[0] * s[2];
        add[5] = s[1] * s[2];
        if (Impl::single_vector(pl)) {
            c.vec = {s[0], s[1], s[2]};
            c.has_vec = true;
        }
    }
    // Single-vector terms never add into acc, so their carried covariance is exactly s sᵀ.
    const bool own = Impl::single_vector(pl);
    c.cov = {own ? add[0] : a[0] + add[0], own ? add[1] : a[1] + add[1],
             own ? add[2] : a[2] + add[2], own ? add[3] : a[3] + add[3],
             own ? add[4] : a[4] + add[4], own ? add[5] : a[5] + add[5]};
    return c;
}

std::vector<double> gyro_accumulated_weight(const ToolModel& model, const ErrorTerm& term,
                                            const WellGeometry& well, const TimeBase& time) {
    const WellWindow window{&well, 0};
    GyroClock clock(window, model.parameters.gyro, time);
    if (!clock.has_time()) throw ModelError(no_time_message(term));
    std::vector<double> out(well.md.size(), 0.0);
    double h = 0;
    for (std::size_t k = 0; k < out.size(); ++k) {
        const GyroClock::Step st = clock.step(k);
        if (!st.in) {
            h = 0;
            continue;
        }
        if (st.fresh) h = 0;
        if (st.dt > 0) h = gyro_step(term.recurrence, h, st.dt, st.ibar);
        out[k] = h;
    }
    return out;
}

PropagationResult propagate(const ToolModel& model, const WellGeometry& well,
                            const WellParameters& params, PropagationOptions options) {
    Propagator prop(model, well, params, options);
    PropagationResult r;
    const std::size_t n = well.md.size();
    r.total.assign(n);
    for (const auto* t : prop.terms()) r.term_codes.push_back(t->code);
    if (options.per_term) {
        r.per_term.resize(prop.terms().size());
        for (auto& tab : r.per_term) tab.assign(n);
    }
    Propagator::Block b;
    while (prop.next(b)) {
        auto copy = [&](CovarianceTable& dst, const std::array<const double*, 6>& src) {
            std::vector<double>* cols[6] = {&dst.nn, &dst.ee, &dst.vv, &dst.ne, &dst.nv, &dst.ev};
            for (int c = 0; c < 6; ++c)
                std::copy(src[c], src[c] + b.count, cols[c]->begin() + static_cast<long>(b.first));
        };
        copy(r.total, b.total);
        for (std::size_t t = 0; t < b.per_term.size(); ++t) copy(r.per_term[t], b.per_term[t]);
    }
    r.warnings = prop.warnings();
    return r;
}

} // namespace eou

