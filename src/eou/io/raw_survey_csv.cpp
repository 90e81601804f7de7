#include "eou/io/raw_survey_csv.hpp"

#include "eou/error.hpp"
#include "eou/io/csv_tokenizer.hpp"
#include "eou/io/text.hpp"
#include "eou/units.hpp"

#include <array>
#include <cmath>
#include <fstream>

namespace eou::io {

namespace {

constexpr double kStandardGravity = 9.80665; // m/s² per g
constexpr double kFoot = 0.3048;

struct Triad {
    const char* letter = "";             // "g", "b", "w"
    std::array<int, 3> idx{-1, -1, -1};  // column of x, y, z
    std::string unit;                    // suffix seen first
    double factor = 0;
};

struct Unit {
    const char* suffix;
    double factor;
};

constexpr Unit kGUnits[] = {{"mps2", 1.0}, {"g", kStandardGravity}, {"mg", kStandardGravity / 1000.0}};
constexpr Unit kBUnits[] = {{"nt", 1.0}, {"ut", 1000.0}};
// Internal gyro unit rad/h: 1 deg/s = 3600 deg/h.
constexpr Unit kWUnits[] = {{"dps", 3600.0 * units::kDeg}, {"degph", units::kDeg}};

std::string suffix_list(const char* letter, const Unit* u, std::size_t n) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i) s += std::string(i ? ", " : "") + letter + "x_" + u[i].suffix;
    return s;
}

// The fields of `line` (split at ',', blanks trimmed) with their 1-based columns, into `out`
// (cleared; reused across rows, so a row allocates nothing).
void split(std::string_view line, std::vector<std::pair<std::string_view, int>>& out) {
    out.clear();
    std::size_t a = 0;
    for (;;) {
        const std::size_t e = line.find(',', a);
        const std::size_t end = e == std::string_view::npos ? line.size() : e;
        std::size_t s = a, t = end;
        while (s < t && std::isspace(static_cast<unsigned char>(line[s]))) ++s;
        while (t > s && std::isspace(static_cast<unsigned char>(line[t - 1]))) --t;
        out.emplace_back(line.substr(s, t - s), static_cast<int>(s) + 1);
        if (e == std::string_view::npos) break;
        a = e + 1;
    }
}

std::vector<std::pair<std::string_view, int>> split(std::string_view line) {
    std::vector<std::pair<std::string_view, int>> out;
    split(line, out);
    return out;
}

} // namespace

struct RawSurveyReader::Impl {
    std::unique_ptr<std::istream> owned; // first: `lines` reads it
    std::istream* in = nullptr;
    LineReader lines;
    bool stop_at_first_error = false;
    RawSurveyLog log; // header only: readings stay empty
    std::vector<InputError> errors;
    std::string_view line; // the current line, valid until the next one is read
    std::vector<std::pair<std::string_view, int>> fields; // of the current row
    int lineno = 0;
    int idx_md = -1, idx_time = -1;
    double md_factor = 1.0;
    Triad tg, tb, tw;
    std::size_t ncols = 0;
    double last_md = 0;
    bool have_last = false, done = false;
    std::size_t count = 0;

    Impl(std::istream& is, const std::string& name) : in(&is), lines(is, name) { start(name); }
    Impl(std::unique_ptr<std::istream> is, const std::string& name)
        : owned(std::move(is)), in(owned.get()), lines(*owned, name) {
        start(name);
    }
    Impl(LineReader::ReadSome rs, const std::string& name, bool stop)
        : lines(std::move(rs), name), stop_at_first_error(stop) {
        start(name);
    }

    void error(int ln, int col, const std::string& what) {
        errors.emplace_back(SourceLocation{log.source, ln, col, ""}, what);
        if (errors.size() >= 20 || stop_at_first_error) throw InputErrors(std::move(errors));
    }

    bool next_line() {
        std::string_view v;
        if (!lines.next(v)) return false;
        lineno = location_line(lines.line_number());
        line = v;
        return true;
    }

    bool read_failed() const { return (in && in->bad()) || lines.bad(); }

    void start(const std::string& name) {
        log.source = name;
        tg.letter = "g";
        tb.letter = "b";
        tw.letter = "w";
        while (next_line()) {
            const std::string t = trim(line);
            if (t.empty()) continue;
            if (t[0] == '#') {
                const std::string b = trim(std::string_view(t).substr(1));
                const auto colon = b.find(':');
                if (colon != std::string::npos)
                    log.metadata.emplace_back(trim(std::string_view(b).substr(0, colon)),
                                              trim(std::string_view(b).substr(colon + 1)));
                continue;
            }
            header(split(line));
            return;
        }
        if (read_failed()) error(lineno, 0, "read error");
        if (errors.empty())
            error(lineno > 0 ? lineno : 1, 1,
                  "no header row; expected e.g. md,gx_g,gy_g,gz_g,bx_nT,by_nT,bz_nT");
        throw InputErrors(std::move(errors));
    }

    void header(const std::vector<std::pair<std::string_view, int>>& fields) {
        ncols = fields.size();
        for (std::size_t i = 0; i < fields.size(); ++i) {
            const std::string raw(fields[i].first);
            const std::string n = lower(raw);
            const int col = fields[i].second;
            if (n == "md" || n == "md_m" || n == "md_ft") {
                if (idx_md >= 0) error(lineno, col, "a second MD column '" + raw + "'");
                idx_md = static_cast<int>(i);
                md_factor = n == "md_ft" ? kFoot : 1.0;
                continue;
            }
            if (n == "time_s") {
                idx_time = static_cast<int>(i);
                continue;
            }
            Triad* tr = nullptr;
            const Unit* units_of = nullptr;
            std::size_t nunits = 0;
            if (n.size() >= 2 && n[0] == 'g') tr = &tg, units_of = kGUnits, nunits = 3;
            else if (n.size() >= 2 && n[0] == 'b') tr = &tb, units_of = kBUnits, nunits = 2;
            else if (n.size() >= 2 && n[0] == 'w') tr = &tw, units_of = kWUnits, nunits = 2;
            const int axis = n.size() >= 2 ? n[1] - 'x' : -1;
            if (!tr || axis < 0 || axis > 2 || (n.size() > 2 && n[2] != '_')) {
                error(lineno, col, "column '" + raw + "' is not a raw-survey column; expected md, time_s, "
                                   "gx/gy/gz_{mps2,g,mg}, bx/by/bz_{nT,uT}, wx/wy/wz_{dps,degph}");
                continue;
            }
            const std::string suffix = n.size() > 3 ? n.substr(3) : "";
            double factor = 0;
            for (std::size_t u = 0; u < nunits; ++u)
                if (suffix == units_of[u].suffix) factor = units_of[u].factor;
            if (factor == 0) {
                error(lineno, col, "column '" + raw + "': " +
                                       (suffix.empty() ? "no unit suffix" : "unknown unit suffix '" + suffix + "'") +
                                       "; expected one of " + suffix_list(tr->letter, units_of, nunits) +
                                       " (likewise for y, z)");
                continue;
            }
            if (tr->idx[static_cast<std::size_t>(axis)] >= 0) {
                error(lineno, col, "a second column for " + n.substr(0, 2) + " ('" + raw + "')");
                continue;
            }
            if (!tr->unit.empty() && tr->unit != suffix) {
                error(lineno, col, "column '" + raw + "' is in " + suffix + " but the other " + tr->letter +
                                       " axes are in " + tr->unit + "; expected one unit per sensor");
                continue;
            }
            tr->unit = suffix;
            tr->factor = factor;
            tr->idx[static_cast<std::size_t>(axis)] = static_cast<int>(i);
        }
        if (idx_md < 0) error(lineno, 1, "header has no MD column; expected md, md_m or md_ft");
        auto check_triad = [&](Triad& tr, bool required) {
            const bool any = tr.idx[0] >= 0 || tr.idx[1] >= 0 || tr.idx[2] >= 0;
            if (!any && !required) return false;
            for (int a = 0; a < 3; ++a)
                if (tr.idx[static_cast<std::size_t>(a)] < 0)
                    error(lineno, 1, std::string("header has no ") + tr.letter + static_cast<char>('x' + a) +
                                         " column; " + (required ? "the accelerometer" : "a sensor") +
                                         " triad needs all three axes x, y, z");
            return true;
        };
        check_triad(tg, true);
        log.has_b = check_triad(tb, false);
        log.has_w = check_triad(tw, false);
        log.has_time = idx_time >= 0;
        if (!errors.empty()) throw InputErrors(std::move(errors));
    }

    // One data row (in `line`); false when it has an error (recorded).
    bool row(RawReading& r) {
        split(line, fields);
        if (fields.size() != ncols) {
            error(lineno, 1, "row has " + std::to_string(fields.size()) + " fields; the header has " +
                                 std::to_string(ncols));
            return false;
        }
        bool ok = true;
        auto get = [&](int idx, double& v) {
            const auto& f = fields[static_cast<std::size_t>(idx)];
            const auto x = parse_real(f.first);
            if (!x) {
                error(lineno, f.second, "cannot parse \"" + std::string(f.first) + "\" as a number");
                ok = false;
            } else if (!std::isfinite(*x)) {
                error(lineno, f.second, std::string(f.first) + " is not a finite number");
                ok = false;
            } else if (std::abs(*x) > 1e15) {
                // Bounded so that the squares behind |g|, |b| and the toolfaces stay finite.
                error(lineno, f.second, std::string(f.first) +
                                            " is outside the accepted range [-1e15, 1e15]");
                ok = false;
            } else {
                v = *x;
            }
        };
        r = RawReading{};
        r.line = lineno;
        get(idx_md, r.md);
        r.md *= md_factor;
        for (std::size_t a = 0; a < 3; ++a) {
            get(tg.idx[a], r.g[a]);
            r.g[a] *= tg.factor;
            if (log.has_b) {
                get(tb.idx[a], r.b[a]);
                r.b[a] *= tb.factor;
            }
            if (log.has_w) {
                get(tw.idx[a], r.w[a]);
                r.w[a] *= tw.factor;
            }
        }
        if (idx_time >= 0) get(idx_time, r.time_s);
        if (!ok) return false;
        const int gcol = fields[static_cast<std::size_t>(tg.idx[0])].second;
        if (r.g[0] == 0 && r.g[1] == 0 && r.g[2] == 0) {
            error(lineno, gcol, "|g| = 0: the accelerometer reads no gravity; expected about 9.81 m/s2");
            return false;
        }
        if (log.has_b && r.b[0] == 0 && r.b[1] == 0 && r.b[2] == 0) {
            error(lineno, fields[static_cast<std::size_t>(tb.idx[0])].second,
                  "|b| = 0: the magnetometer reads no field; expected tens of thousands of nT");
            return false;
        }
        if (have_last && !(r.md > last_md)) {
            error(lineno, fields[static_cast<std::size_t>(idx_md)].second,
                  "MD is not greater than the previous station's; MD must be strictly increasing");
            return false;
        }
        have_last = true;
        last_md = r.md;
        return true;
    }

    bool next(RawReading& r) {
        while (!done && next_line()) {
            const std::string_view t = trim_view(line);
            if (t.empty() || t[0] == '#') continue; // comments below the header are ignored
            if (row(r) && errors.empty()) {
                ++count;
                return true;
            }
            // After an error the rest is checked (up to 20 errors), nothing more is delivered.
        }
        done = true;
        if (read_failed()) error(lineno, 0, "read error");
        if (!errors.empty()) throw InputErrors(std::move(errors));
        if (count == 0) throw InputError({log.source, lineno, 0, ""}, "the log has no stations");
        return false;
    }
};

RawSurveyReader::RawSurveyReader(std::istream& in, const std::string& name)
    : impl_(std::make_unique<Impl>(in, name)) {}
RawSurveyReader::RawSurveyReader(ReadSome read_some, const std::string& name)
    : impl_(std::make_unique<Impl>(std::move(read_some), name, true)) {}
RawSurveyReader::RawSurveyReader(std::unique_ptr<std::istream> in, const std::string& name)
    : impl_(std::make_unique<Impl>(std::move(in), name)) {}
RawSurveyReader::~RawSurveyReader() = default;
const RawSurveyLog& RawSurveyReader::header() const { return impl_->log; }
bool RawSurveyReader::next(RawReading& r) { return impl_->next(r); }

RawSurveyLog read_raw_survey_csv(std::istream& in, const std::string& name) {
    RawSurveyReader reader(in, name);
    RawSurveyLog log = reader.header();
    RawReading r;
    while (reader.next(r)) log.readings.push_back(r);
    return log;
}

std::unique_ptr<RawSurveyReader> open_raw_survey_csv(const std::string& path,
                                                     std::istream& stdin_stream) {
    if (path == "-") return std::make_unique<RawSurveyReader>(stdin_stream, "<stdin>");
    auto f = std::make_unique<std::ifstream>(path, std::ios::binary);
    if (!*f) throw InputError({path, 0, 0, ""}, "cannot open the raw survey log");
    return std::make_unique<RawSurveyReader>(std::move(f), path);
}

} // namespace eou::io
