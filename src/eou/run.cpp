// The well-run pipeline: see run.hpp.
#include "eou/run.hpp"

#include "eou/error.hpp"
#include "eou/well.hpp"

#include <optional>

namespace eou {

namespace {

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
    std::optional<Propagator> prop;
    std::size_t produced = 0;
    bool ended = false;

    Impl(const WellTools &t, const Survey &header, const RunSettings &s, WarningSink w)
        : model(*t.model), settings(s), sink(std::move(w)),
          source_name(s.source_name.empty() ? header.source : s.source_name),
          prep(*t.model, header, s.cli, s.method) {}

    void warn(const std::string &w) {
        warnings.push_back(w);
        if (sink)
            sink(w);
    }

    std::size_t read_chunk() {
        for (auto *v : {&chunk.md, &chunk.inc, &chunk.azi, &chunk.tvd, &chunk.time_s})
            v->clear();
        chunk.line.clear();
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
            if (prop->next(b))
                return true;
            if (settings.follow && source && prop->next_newest(b))
                return true;
            if (!source || source->done())
                return false;
            window.drop_before(produced);
            if (read_chunk() > 0)
                prop->push(geometry);
            if (source->done())
                prop->finish();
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
        for (const auto &w : prop->warnings())
            warn(w);
    }
};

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
    m.prop.emplace(m.model, m.geometry, m.prep.params(), settings.propagation);
}

WellRun::WellRun(const WellTools &tools, StationSource &source, const RunSettings &settings,
                 WarningSink warn) {
    impl_ = std::make_unique<Impl>(tools, source.header(), settings, std::move(warn));
    Impl &m = *impl_;
    m.source = &source;
    m.read_chunk();
    for (const auto &w : m.prep.start_warnings())
        m.warn(w);
    m.prop.emplace(m.model, m.geometry, m.prep.params(), settings.propagation,
                   Propagator::Streaming{});
    if (source.done())
        m.prop->finish();
}

WellRun::~WellRun() = default;

const WellParameters &WellRun::params() const {
    return impl_->prep.params();
}
double WellRun::azimuth_offset() const {
    return impl_->prep.azimuth_offset();
}
const std::vector<const ErrorTerm *> &WellRun::terms() const {
    return impl_->prop->terms();
}
bool WellRun::has_term_vector(std::size_t t) const {
    return impl_->prop->has_term_vector(t);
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
    for (std::size_t j = 0; j < raw.count; ++j) {
        StationRow &r = b.rows[j];
        m.fill(r, raw.first + j);
        r.cov = raw.total_at(j);
        require_finite(r.cov, m.source_name, r.line, r.md, r.inc, what);
        r.k_sigma = derive(r.cov, k, m.settings.ellipsoid);
    }
    return true;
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
        if (settings.propagation.per_term && b.raw.first + b.raw.count == survey.size()) {
            const std::size_t j = b.raw.count - 1;
            res.per_term_last.clear();
            for (const auto &pt : b.raw.per_term)
                res.per_term_last.push_back(
                    {pt[0][j], pt[1][j], pt[2][j], pt[3][j], pt[4][j], pt[5][j]});
        }
    }
    res.warnings = run.warnings();
    return res;
}

} // namespace eou
