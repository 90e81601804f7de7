// Survey programs with several legs: see leg_runner.hpp. docs/survey-program.md §2.
#include "eou/leg_runner.hpp"

#include "eou/error.hpp"
#include "eou/io/table.hpp"

#include <algorithm>
#include <cmath>

namespace eou {

namespace {

bool well_wide(Propagation p) { return p == Propagation::Well || p == Propagation::Global; }

// The terms whose Propagator::Block::increments are set (mode R, XCL).
bool is_random(const ErrorTerm& t) {
    return t.propagation == Propagation::Random || t.weighting == Weighting::XCLH ||
           t.weighting == Weighting::XCLA;
}

std::string leg_label(const WellTools& t, std::size_t l) {
    const ToolLeg& leg = t.legs[l];
    std::string s = "leg " + std::to_string(l + 1);
    if (!leg.name.empty()) s += " (" + leg.name + ")";
    return s;
}

} // namespace

LegRunner::LegRunner(const WellTools& tools, const WellParameters& explicit_params,
                     const PropagationOptions& options, std::string source,
                     std::function<int(std::size_t)> line_of)
    : tools_(tools), explicit_(explicit_params), options_(options), source_(std::move(source)),
      line_of_(std::move(line_of)) {
    if (options_.block_size == 0) options_.block_size = 256;
    // Sources: R and S terms once per leg, W and G terms once per well, by code.
    leg_sources_.resize(tools_.legs.size());
    for (std::size_t l = 0; l < tools_.legs.size(); ++l) {
        for (const ErrorTerm& t : tools_.legs[l].model->terms) {
            if (!t.enabled) continue;
            std::size_t src = sources_.size();
            if (well_wide(t.propagation)) {
                for (std::size_t s = 0; s < sources_.size(); ++s)
                    if (sources_[s].leg == WellRun::kWholeWell &&
                        sources_[s].term->code == t.code) {
                        src = s;
                        break;
                    }
            }
            if (src == sources_.size()) {
                Source s;
                s.term = &t;
                s.leg = well_wide(t.propagation) ? WellRun::kWholeWell : l;
                s.single_vector = term_is_single_vector(t);
                sources_.push_back(s);
            } else {
                // A W/G error in several legs is one vector summed over them.
                if (!sources_[src].single_vector || !term_is_single_vector(t))
                    throw ModelError(format_location(t.where) +
                                     (t.where.file.empty() ? "" : ": ") + "term " + t.code +
                                     " (mode " + (t.propagation == Propagation::Well ? "W" : "G") +
                                     ") appears in several legs of the program, but its "
                                     "covariance is not one error vector (a random-walk or "
                                     "initialisation term split by gyro section), so it cannot "
                                     "be correlated across legs; expected mode S for it");
            }
            leg_sources_[l].push_back(src);
        }
    }
    for (const Source& s : sources_) term_ptrs_.push_back(s.term);
    live_.assign(sources_.size(), 0);
    const std::size_t bs = options_.block_size;
    for (auto& v : total_) v.assign(bs, 0.0);
    if (options_.per_term) per_term_.assign(sources_.size() * 6, std::vector<double>(bs, 0.0));
    if (options_.term_vectors) {
        vec_.assign(sources_.size() * 3, std::vector<double>(bs, 0.0));
        incr_.assign(sources_.size() * 6, std::vector<double>());
        for (std::size_t s = 0; s < sources_.size(); ++s)
            if (is_random(*sources_[s].term))
                for (int c = 0; c < 6; ++c) incr_[s * 6 + static_cast<std::size_t>(c)].assign(bs, 0.0);
    }
}

void LegRunner::fail(std::size_t k, const std::string& what) const {
    throw InputError({source_, line_of_ ? line_of_(k) : 0, 0, "md"}, what);
}

void LegRunner::push(const WellGeometry& more) {
    auto add = [](std::vector<double>& d, const std::vector<double>& s) {
        d.insert(d.end(), s.begin(), s.end());
    };
    add(buf_.md, more.md);
    add(buf_.inc, more.inc);
    add(buf_.azi, more.azi);
    add(buf_.tvd, more.tvd);
    add(buf_.time_h, more.time_h);
}

void LegRunner::finish() { input_done_ = true; }

const WellGeometry& LegRunner::slice(std::size_t from, std::size_t to) {
    WellGeometry& g = slice_;
    const auto a = static_cast<long>(from - buf_base_), b = static_cast<long>(to - buf_base_);
    g.md.assign(buf_.md.begin() + a, buf_.md.begin() + b);
    g.inc.assign(buf_.inc.begin() + a, buf_.inc.begin() + b);
    g.azi.assign(buf_.azi.begin() + a, buf_.azi.begin() + b);
    g.tvd.assign(buf_.tvd.begin() + a, buf_.tvd.begin() + b);
    if (!buf_.time_h.empty()) g.time_h.assign(buf_.time_h.begin() + a, buf_.time_h.begin() + b);
    else g.time_h.clear();
    return g;
}

// Opens leg_ at station prop_base_ (the tie-on, or the previous leg's last station).
void LegRunner::start_leg() {
    const ToolLeg& leg = tools_.legs[leg_];
    WellParameters p = explicit_; // each leg's own model fills what is not given explicitly
    fed_end_ = prop_base_ + 1; // the leg's tie-on; route() feeds the rest
    prop_.emplace(*leg.model, slice(prop_base_, fed_end_), p, options_, Propagator::Streaming{});
    // Live sources, start vectors of W/G errors seen by earlier legs, and the constant of the rest.
    std::fill(live_.begin(), live_.end(), 0);
    for (std::size_t t = 0; t < leg_sources_[leg_].size(); ++t) {
        const std::size_t s = leg_sources_[leg_][t];
        live_[s] = 1;
        if (sources_[s].leg == WellRun::kWholeWell && sources_[s].started)
            prop_->start_vector(t, sources_[s].carried.vec);
    }
    constant_ = {};
    has_constant_ = false;
    for (std::size_t s = 0; s < sources_.size(); ++s) {
        if (live_[s] || !sources_[s].started) continue;
        const Cov6& c = sources_[s].carried.cov;
        constant_.nn += c.nn;
        constant_.ee += c.ee;
        constant_.vv += c.vv;
        constant_.ne += c.ne;
        constant_.nv += c.nv;
        constant_.ev += c.ev;
        has_constant_ = true;
    }
    closed_ = false;
}

// Feeds buffered stations of the current leg to its propagator, up to the first station of the
// next leg (included, masked).
void LegRunner::route() {
    if (closed_) return;
    const ToolLeg& leg = tools_.legs[leg_];
    const std::size_t buffered_end = buf_base_ + buf_.md.size();
    std::size_t k = fed_end_;
    while (k < buffered_end && md_at(k) <= leg.to_md) ++k;
    if (k < buffered_end) {
        if (k == prop_base_ + 1)
            fail(k, leg_label(tools_, leg_) + " (to MD " + io::number_text(leg.to_md, 10) +
                        " m) covers no station: the station after its tie-on is at MD " +
                        io::number_text(md_at(k), 10) +
                        " m; expected every leg to contain at least one station");
        if (leg_ + 1 >= tools_.legs.size())
            fail(k, "station at MD " + io::number_text(md_at(k), 10) +
                        " m is below the last leg of the program (" + leg_label(tools_, leg_) +
                        " ends at MD " + io::number_text(leg.to_md, 10) +
                        " m); expected a leg that covers every station (to_md: end for the last)");
        prop_->push(slice(fed_end_, k + 1));
        fed_end_ = k + 1;
        leg_end_ = k;
        closed_ = true;
        prop_->finish(leg_end_ - prop_base_);
        return;
    }
    if (buffered_end > fed_end_) {
        prop_->push(slice(fed_end_, buffered_end));
        fed_end_ = buffered_end;
    }
    if (input_done_) {
        if (fed_end_ == prop_base_ + 1)
            fail(prop_base_, leg_label(tools_, leg_) + " covers no station: the survey ends at "
                             "its tie-on; expected at least one station after the tie-on");
        if (leg_ + 1 < tools_.legs.size()) {
            const ToolLeg& nl = tools_.legs[leg_ + 1];
            fail(buffered_end - 1,
                 leg_label(tools_, leg_ + 1) + " (to MD " +
                     (std::isinf(nl.to_md) ? std::string("end") : io::number_text(nl.to_md, 10)) +
                     ") covers no station: the survey ends at MD " +
                     io::number_text(md_at(buffered_end - 1), 10) + " m in " +
                     leg_label(tools_, leg_) + "; expected the legs to end with the survey");
        }
        leg_end_ = buffered_end;
        closed_ = true;
        prop_->finish();
        return;
    }
    // Stations before fed_end_ - 1 are in the propagator and cannot start a later leg.
    if (fed_end_ > buf_base_ + 1) {
        const auto d = static_cast<long>(fed_end_ - 1 - buf_base_);
        for (auto* v : {&buf_.md, &buf_.inc, &buf_.azi, &buf_.tvd, &buf_.time_h})
            if (!v->empty()) v->erase(v->begin(), v->begin() + d);
        buf_base_ = fed_end_ - 1;
    }
}

void LegRunner::end_leg() {
    for (std::size_t t = 0; t < leg_sources_[leg_].size(); ++t) {
        Source& s = sources_[leg_sources_[leg_][t]];
        s.carried = prop_->carried(t);
        s.started = true;
    }
    for (const auto& w : prop_->warnings()) warnings_.push_back(leg_label(tools_, leg_) + ": " + w);
}

bool LegRunner::next(Propagator::Block& out, bool newest) {
    for (;;) {
        if (done_) return false;
        if (!prop_) {
            if (buf_base_ + buf_.md.size() <= prop_base_) return false;
            start_leg();
        }
        route();
        Propagator::Block raw;
        bool got = prop_->next(raw);
        if (!got && newest && !closed_) got = prop_->next_newest(raw);
        if (got) {
            const std::size_t first = prop_base_ + raw.first;
            std::size_t count = raw.count;
            if (first + count > leg_end_ && closed_) count = leg_end_ > first ? leg_end_ - first : 0;
            // The leg's tie-on (its station 0) is the previous leg's last station: produced there.
            std::size_t skip = (leg_ > 0 && raw.first == 0) ? 1 : 0;
            if (skip >= count) continue;
            const std::size_t n = count - skip;
            out.first = first + skip;
            out.count = n;
            for (int c = 0; c < 6; ++c) {
                const double* src = raw.total[c] + skip;
                if (!has_constant_) {
                    std::copy(src, src + n, total_[c].begin());
                } else {
                    const double add = c == 0 ? constant_.nn : c == 1 ? constant_.ee
                                     : c == 2 ? constant_.vv : c == 3 ? constant_.ne
                                     : c == 4 ? constant_.nv : constant_.ev;
                    for (std::size_t j = 0; j < n; ++j) total_[c][j] = src[j] + add;
                }
                out.total[c] = total_[c].data();
            }
            out.per_term.clear();
            if (options_.per_term) {
                out.per_term.resize(sources_.size());
                for (std::size_t s = 0; s < sources_.size(); ++s) {
                    const Cov6& k = sources_[s].carried.cov;
                    const double cst[6] = {k.nn, k.ee, k.vv, k.ne, k.nv, k.ev};
                    for (int c = 0; c < 6; ++c) {
                        auto& dst = per_term_[s * 6 + static_cast<std::size_t>(c)];
                        std::fill(dst.begin(), dst.begin() + static_cast<long>(n),
                                  !live_[s] && sources_[s].started ? cst[c] : 0.0);
                        out.per_term[s][c] = dst.data();
                    }
                }
                for (std::size_t t = 0; t < leg_sources_[leg_].size(); ++t) {
                    const std::size_t s = leg_sources_[leg_][t];
                    for (int c = 0; c < 6; ++c)
                        std::copy(raw.per_term[t][c] + skip, raw.per_term[t][c] + skip + n,
                                  per_term_[s * 6 + static_cast<std::size_t>(c)].begin());
                }
            }
            out.term_vector.clear();
            if (options_.term_vectors) {
                out.term_vector.assign(sources_.size(), {nullptr, nullptr, nullptr});
                for (std::size_t s = 0; s < sources_.size(); ++s) {
                    if (!sources_[s].single_vector) continue;
                    for (int c = 0; c < 3; ++c) {
                        auto& dst = vec_[s * 3 + static_cast<std::size_t>(c)];
                        std::fill(dst.begin(), dst.begin() + static_cast<long>(n),
                                  !live_[s] && sources_[s].started
                                      ? sources_[s].carried.vec[static_cast<std::size_t>(c)]
                                      : 0.0);
                        out.term_vector[s][c] = dst.data();
                    }
                }
                for (std::size_t t = 0; t < leg_sources_[leg_].size(); ++t) {
                    const std::size_t s = leg_sources_[leg_][t];
                    if (!sources_[s].single_vector || !raw.term_vector[t][0]) continue;
                    for (int c = 0; c < 3; ++c)
                        std::copy(raw.term_vector[t][c] + skip, raw.term_vector[t][c] + skip + n,
                                  vec_[s * 3 + static_cast<std::size_t>(c)].begin());
                }
                // Random sources: e* and e of this leg's stations, 0 elsewhere.
                out.increments.assign(sources_.size(), {nullptr, nullptr, nullptr, nullptr, nullptr, nullptr});
                for (std::size_t s = 0; s < sources_.size(); ++s) {
                    if (incr_[s * 6].empty()) continue;
                    for (int c = 0; c < 6; ++c) {
                        auto& dst = incr_[s * 6 + static_cast<std::size_t>(c)];
                        if (!live_[s]) std::fill(dst.begin(), dst.begin() + static_cast<long>(n), 0.0);
                        out.increments[s][c] = dst.data();
                    }
                }
                for (std::size_t t = 0; t < leg_sources_[leg_].size(); ++t) {
                    const std::size_t s = leg_sources_[leg_][t];
                    if (incr_[s * 6].empty() || t >= raw.increments.size() || !raw.increments[t][0]) continue;
                    for (int c = 0; c < 6; ++c)
                        std::copy(raw.increments[t][c] + skip, raw.increments[t][c] + skip + n,
                                  incr_[s * 6 + static_cast<std::size_t>(c)].begin());
                }
            }
            return true;
        }
        if (!closed_) return false; // needs more stations
        // The leg is drained: keep what it leaves, open the next one at its last station.
        end_leg();
        if (leg_end_ >= buf_base_ + buf_.md.size() && input_done_) {
            done_ = true;
            return false;
        }
        prop_.reset();
        ++leg_;
        prop_base_ = leg_end_ - 1;
        // Drop stations the next legs no longer need.
        if (prop_base_ > buf_base_) {
            const auto d = static_cast<long>(prop_base_ - buf_base_);
            for (auto* v : {&buf_.md, &buf_.inc, &buf_.azi, &buf_.tvd, &buf_.time_h})
                if (!v->empty()) v->erase(v->begin(), v->begin() + d);
            buf_base_ = prop_base_;
        }
    }
}

} // namespace eou
