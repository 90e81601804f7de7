// The well-run pipeline: see run.hpp.
#include "eou/run.hpp"

#include "eou/error.hpp"
#include "eou/io/table.hpp"
#include "eou/leg_runner.hpp"
#include "eou/well.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <optional>

#include "eou/parameter_check.hpp"
#include "eou/validity.hpp"

namespace eou {

namespace {

std::string io_number(double v) {
    return std::isinf(v) ? std::string("end") : io::number_text(v, 10);
}

constexpr std::size_t kStreamChunk = 1 << 16; // stations read per chunk when streaming

// Streaming: the stations read but not yet produced, [base, base + md.size()).
struct StationWindow {
    std::size_t base = 0;
    std::vector<double> md, inc, azi, north, east, tvd;
    std::vector<int> line;
    void append(const Survey &c, const Positions &p) {
        auto add = [](std::vector<double> &d, const std::vector<double> &s) {
            d.insert(d.end(), s.begin(), s.end());
        };
        add(md, c.md);
        add(inc, c.inc);
        add(azi, c.azi);
        add(north, p.north);
        add(east, p.east);
        add(tvd, p.tvd);
        line.insert(line.end(), c.line.begin(), c.line.end());
    }
    void drop_before(std::size_t k) {
        const auto n = static_cast<long>(k - base);
        for (auto *v : {&md, &inc, &azi, &north, &east, &tvd})
            v->erase(v->begin(), v->begin() + n);
        line.erase(line.begin(), line.begin() + std::min<long>(n, static_cast<long>(line.size())));
        base = k;
    }
};

} // namespace

struct WellRun::Impl {
    WellTools tools;
    const ToolModel &model;
    RunSettings settings;
    WarningSink sink;
    std::vector<std::string> warnings;
    std::string source_name;
    WellPreparer prep;
    // In memory: the survey and its prepared geometry/positions; streaming: the source.
    const Survey *survey = nullptr;
    StationSource *source = nullptr;
    WellGeometry geometry;
    Positions positions;
    Survey chunk;
    StationWindow window;
    std::optional<Propagator> prop;  // one model
    std::optional<LegRunner> legs;   // a survey program
    std::size_t produced = 0;
    bool ended = false;
    std::vector<ValidityCheck> validity; // per leg (validity.hpp)
    double last_inc = 0;                 // rad, of the last station produced

    static WellPreparer::ProgramLayer layer(const WellTools &t) {
        WellPreparer::ProgramLayer l;
        if (t.program) {
            l.well = &t.well;
            l.source = t.well_source;
        }
        l.north0 = t.tie_on.north;
        l.east0 = t.tie_on.east;
        l.tvd0 = t.tie_on.tvd;
        if (t.legs.size() > 1)
            for (const ToolLeg &leg : t.legs) l.legs.emplace_back(leg.to_md, leg.model);
        return l;
    }

    Impl(const WellTools &t, const Survey &header, const RunSettings &s, WarningSink w)
        : tools(checked(t)), model(tools.first_model()), settings(s), sink(std::move(w)),
          source_name(s.source_name.empty() ? header.source : s.source_name),
          prep(model, header, s.cli, s.method, layer(tools)) {
        // Every leg's model is checked as the first one is (parameter_check.hpp).
        for (std::size_t l = 1; l < tools.legs.size(); ++l)
            check_parameters(s.cli, header, *tools.legs[l].model,
                             tools.program ? &tools.well : nullptr, tools.well_source);
        for (const ToolLeg &leg : tools.legs)
            validity.emplace_back(*leg.model);
    }

    static const WellTools &checked(const WellTools &t) {
        if (t.legs.empty()) throw InternalError("WellTools without a tool model");
        for (std::size_t l = 0; l < t.legs.size(); ++l) {
            if (!t.legs[l].model) throw InternalError("WellTools leg without a model");
            if (l > 0 && !(t.legs[l].to_md > t.legs[l - 1].to_md))
                throw InputError(t.legs[l].where,
                                 "leg " + std::to_string(l + 1) + " ends at MD " +
                                     io_number(t.legs[l].to_md) + " m, not below leg " +
                                     std::to_string(l) + " (MD " + io_number(t.legs[l - 1].to_md) +
                                     " m); expected to_md strictly increasing from leg to leg");
        }
        return t;
    }

    bool multi() const { return legs.has_value(); }

    void make_engine(const WellGeometry &first, bool streaming) {
        if (tools.program || tools.legs.size() > 1) {
            const Survey *sv = survey;
            legs.emplace(tools, prep.explicit_params(), settings.propagation, source_name,
                         [this, sv](std::size_t k) -> int {
                             if (sv) return sv->line_of(k);
                             const std::size_t i = k - window.base;
                             return k >= window.base && i < window.line.size() ? window.line[i] : 0;
                         });
            legs->push(first);
            if (!streaming || source->done()) legs->finish();
            return;
        }
        if (streaming) {
            prop.emplace(model, first, prep.params(), settings.propagation, Propagator::Streaming{});
            if (source->done()) prop->finish();
        } else {
            prop.emplace(model, first, prep.params(), settings.propagation);
        }
    }

    void warn(const std::string &w) {
        warnings.push_back(w);
        if (sink)
            sink(w);
    }

    std::size_t read_chunk() {
        for (auto *v : {&chunk.md, &chunk.inc, &chunk.azi, &chunk.tvd, &chunk.time_s})
            v->clear();
        chunk.line.clear();
        chunk.leg.clear();
        const std::size_t got = source->read(chunk, kStreamChunk);
        if (got > 0) {
            prep.add(chunk, geometry, positions);
            window.append(chunk, positions);
        }
        return got;
    }

    // The next raw block, reading more of the source as the propagator needs it.
    bool next_raw(Propagator::Block &b) {
        for (;;) {
            const bool newest = settings.follow && source;
            if (multi() ? legs->next(b, newest) : prop->next(b))
                return true;
            if (newest && !multi() && prop->next_newest(b))
                return true;
            if (!source || source->done())
                return false;
            window.drop_before(produced);
            if (read_chunk() > 0)
                multi() ? legs->push(geometry) : prop->push(geometry);
            if (source->done())
                multi() ? legs->finish() : prop->finish();
        }
    }

    void fill(StationRow &r, std::size_t s) const {
        r.index = s;
        if (survey) {
            r.line = survey->line_of(s);
            r.md = survey->md[s];
            r.inc = survey->inc[s];
            r.azi = survey->azi[s];
            r.north = positions.north[s];
            r.east = positions.east[s];
            r.tvd = positions.tvd[s];
            return;
        }
        const std::size_t i = s - window.base;
        r.line = i < window.line.size() ? window.line[i] : 0;
        r.md = window.md[i];
        r.inc = window.inc[i];
        r.azi = window.azi[i];
        r.north = window.north[i];
        r.east = window.east[i];
        r.tvd = window.tvd[i];
    }

    void end() {
        if (ended)
            return;
        ended = true;
        for (const auto &w : prep.finish_warnings())
            warn(w);
        for (const auto &w : multi() ? legs->warnings() : prop->warnings())
            warn(w);
    }
};

SurveyStations::SurveyStations(const Survey &s, std::size_t chunk)
    : survey_(s), chunk_(std::max<std::size_t>(1, chunk)) {
    if (s.size() == 0)
        throw InputError({s.source, 0, 0, ""}, "the survey has no stations");
    // Field by field: copying the survey and clearing its arrays would hold it twice.
    header_.source = s.source;
    header_.has_leg_column = s.has_leg_column;
    header_.azimuth_reference = s.azimuth_reference;
    header_.params = s.params;
    header_.metadata = s.metadata;
}

std::size_t SurveyStations::read(Survey &chunk, std::size_t max) {
    const std::size_t n = std::min({max, chunk_, survey_.size() - next_});
    const auto from = static_cast<std::ptrdiff_t>(next_), to = static_cast<std::ptrdiff_t>(next_ + n);
    auto take = [&](auto &dst, const auto &src) {
        // Optional columns (tvd, time_s, leg, line) are either complete or empty.
        if (src.size() >= next_ + n) dst.insert(dst.end(), src.begin() + from, src.begin() + to);
    };
    take(chunk.md, survey_.md);
    take(chunk.inc, survey_.inc);
    take(chunk.azi, survey_.azi);
    take(chunk.tvd, survey_.tvd);
    take(chunk.time_s, survey_.time_s);
    take(chunk.line, survey_.line);
    take(chunk.leg, survey_.leg);
    next_ += n;
    return n;
}

WellRun::WellRun(const WellTools &tools, const Survey &survey, const RunSettings &settings,
                 WarningSink warn) {
    if (survey.size() == 0)
        throw InputError({survey.source, 0, 0, ""}, "the survey has no stations");
    impl_ = std::make_unique<Impl>(tools, survey, settings, std::move(warn));
    Impl &m = *impl_;
    m.survey = &survey;
    m.prep.add(survey, m.geometry, m.positions);
    for (const auto &w : m.prep.start_warnings())
        m.warn(w);
    m.make_engine(m.geometry, false);
}

WellRun::WellRun(const WellTools &tools, StationSource &source, const RunSettings &settings,
                 WarningSink warn) {
    impl_ = std::make_unique<Impl>(tools, source.header(), settings, std::move(warn));
    Impl &m = *impl_;
    m.source = &source;
    m.read_chunk();
    for (const auto &w : m.prep.start_warnings())
        m.warn(w);
    m.make_engine(m.geometry, true);
}

WellRun::~WellRun() = default;

const WellParameters &WellRun::params() const {
    return impl_->prep.params();
}
double WellRun::azimuth_offset() const {
    return impl_->prep.azimuth_offset();
}
const std::vector<const ErrorTerm *> &WellRun::terms() const {
    return impl_->multi() ? impl_->legs->terms() : impl_->prop->terms();
}
std::size_t WellRun::term_leg(std::size_t t) const {
    return impl_->multi() ? impl_->legs->term_leg(t) : 0;
}
bool WellRun::has_term_vector(std::size_t t) const {
    return impl_->multi() ? impl_->legs->has_term_vector(t) : impl_->prop->has_term_vector(t);
}
const WellTools &WellRun::tools() const {
    return impl_->tools;
}
const std::vector<std::string> &WellRun::warnings() const {
    return impl_->warnings;
}

bool WellRun::next(Block &b) {
    Impl &m = *impl_;
    if (!m.next_raw(b.raw)) {
        b.rows.clear();
        m.end();
        return false;
    }
    const Propagator::Block &raw = b.raw;
    m.produced = raw.first + raw.count;
    b.rows.resize(raw.count);
    const double k = m.settings.sigma;
    const char *what = m.settings.covariance_name.c_str();
    const std::size_t leg = m.multi() ? m.legs->leg() : 0;
    const TieOn &tie = m.tools.tie_on;
    for (std::size_t j = 0; j < raw.count; ++j) {
        StationRow &r = b.rows[j];
        m.fill(r, raw.first + j);
        r.leg = leg;
        r.cov = raw.total_at(j);
        if (tie.has_cov) {
            r.cov.nn += tie.cov.nn;
            r.cov.ee += tie.cov.ee;
            r.cov.vv += tie.cov.vv;
            r.cov.ne += tie.cov.ne;
            r.cov.nv += tie.cov.nv;
            r.cov.ev += tie.cov.ev;
        }
        require_finite(r.cov, m.source_name, r.line, r.md, r.inc, what);
        if (m.settings.derive_rows) r.k_sigma = derive(r.cov, k, m.settings.ellipsoid);
        r.validity = m.validity[leg].flags(r.index, m.last_inc, r.inc);
        m.last_inc = r.inc;
    }
    return true;
}

void set_legs_from_column(WellTools &tools, const Survey &s) {
    if (s.leg.size() != s.size())
        throw InputError({s.source, 0, 0, "leg"}, "the survey has no leg column; expected a 'leg' "
                                                  "(or 'tool') column naming each station's leg");
    const std::size_t nl = tools.legs.size();
    for (std::size_t i = 0; i < nl; ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (tools.legs[i].name == tools.legs[j].name)
                throw InputError(tools.legs[i].where,
                                 "legs " + std::to_string(j + 1) + " and " + std::to_string(i + 1) +
                                     " are both named '" + tools.legs[i].name +
                                     "'; expected unique leg names for the survey's leg column");
    std::vector<double> last(nl, -1.0), first(nl, -1.0);
    std::size_t cur = 0;
    bool started = false;
    for (std::size_t k = 1; k < s.size(); ++k) {
        const SourceLocation at{s.source, s.line_of(k), 0, "leg"};
        std::size_t l = nl;
        for (std::size_t i = 0; i < nl; ++i)
            if (tools.legs[i].name == s.leg[k]) {
                l = i;
                break;
            }
        if (l == nl) {
            std::string names;
            for (const ToolLeg &t : tools.legs) names += (names.empty() ? "" : ", ") + t.name;
            throw InputError(at, "leg '" + s.leg[k] + "' is not a leg of the program; expected one "
                                 "of: " + names);
        }
        if (started && l < cur)
            throw InputError(at, "leg '" + s.leg[k] + "' appears again below leg '" +
                                     tools.legs[cur].name +
                                     "'; expected each leg's stations together, legs in the "
                                     "program's order down the hole");
        for (std::size_t i = started ? cur + 1 : 0; i < l; ++i)
            throw InputError(at, "leg " + std::to_string(i + 1) + " ('" + tools.legs[i].name +
                                     "') has no station in the leg column; expected every leg "
                                     "of the program to measure at least one station");
        if (!started || l != cur) first[l] = s.md[k];
        cur = l;
        started = true;
        last[l] = s.md[k];
    }
    if (!started || cur + 1 != nl)
        throw InputError({s.source, s.line_of(s.size() - 1), 0, "leg"},
                         "leg " + std::to_string((started ? cur + 1 : 0) + 1) + " ('" +
                             tools.legs[started ? cur + 1 : 0].name +
                             "') has no station in the leg column; expected every leg of the "
                             "program to measure at least one station");
    for (std::size_t i = 0; i < nl; ++i) {
        ToolLeg &t = tools.legs[i];
        const double to = i + 1 == nl ? std::numeric_limits<double>::infinity() : last[i];
        // A given to_md agrees when it puts the same stations in the leg.
        const bool agrees = i + 1 == nl ? !(t.to_md < last[i])
                                        : t.to_md >= last[i] && t.to_md < first[i + 1];
        if (std::isfinite(t.to_md) && !agrees)
            throw InputError(t.where, "leg " + std::to_string(i + 1) + " ('" + t.name +
                                          "') has to_md " + io_number(t.to_md) +
                                          " m, which does not hold the stations the leg column "
                                          "gives it (the last at MD " + io_number(last[i]) +
                                          " m); expected to_md to agree with the leg column, or "
                                          "no to_md");
        t.to_md = to;
    }
}

EndPosition end_position(const WellTools &tools, const Survey &survey, const RunSettings &settings) {
    SurveyStations stations(survey, kStreamChunk);
    const WellTools &t = WellRun::Impl::checked(tools);
    WellPreparer prep(t.first_model(), stations.header(), settings.cli, settings.method,
                      WellRun::Impl::layer(t));
    Survey chunk;
    WellGeometry geometry;
    Positions positions;
    EndPosition end;
    while (stations.read(chunk, kStreamChunk) > 0) {
        prep.add(chunk, geometry, positions);
        end = {positions.north.back(), positions.east.back(), positions.tvd.back()};
        for (auto *v : {&chunk.md, &chunk.inc, &chunk.azi, &chunk.tvd, &chunk.time_s}) v->clear();
        chunk.line.clear();
        chunk.leg.clear();
    }
    return end;
}

WellResult run_well(const WellTools &tools, const Survey &survey, const RunSettings &settings) {
    WellResult res;
    WellRun run(tools, survey, settings);
    res.params = run.params();
    res.azimuth_offset = run.azimuth_offset();
    for (const ErrorTerm *t : run.terms())
        res.term_codes.push_back(t->code);
    res.rows.reserve(survey.size());
    WellRun::Block b;
    while (run.next(b)) {
        res.rows.insert(res.rows.end(), b.rows.begin(), b.rows.end());
        if (settings.propagation.per_term && b.raw.first + b.raw.count == survey.size())
            res.per_term_last = b.raw.per_term_at(b.raw.count - 1);
    }
    res.warnings = run.warnings();
    return res;
}

} // namespace eou
