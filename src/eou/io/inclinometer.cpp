#include "eou/io/inclinometer.hpp"
#include "eou/io/text.hpp"

#include "eou/io/survey_csv.hpp"
#include "eou/units.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>
#include <streambuf>

namespace eou::io {

namespace {

constexpr std::size_t kMaxErrors = 20;

// The fields of a line (the shared tokenizer's rules), each trimmed.
std::vector<std::string> split(const std::string& s, char d) {
    std::vector<CsvField> fields;
    split_fields(s, d, fields);
    std::vector<std::string> out;
    out.reserve(fields.size());
    for (const CsvField& f : fields) out.emplace_back(trim_view(f.text));
    return out;
}

// All lines of `in` (the shared line reader's rules: line cap, '\r' and BOM dropped), kept in
// one buffer, each followed by '\n': no allocation per line, and one block for a file whose
// size is known.
struct Text {
    std::string all;                     // the lines, each followed by '\n'
    std::vector<std::string_view> lines; // into `all`
};
Text read_lines(LineReader& in, std::size_t size_hint) {
    Text t;
    t.all.reserve(size_hint);
    std::vector<std::pair<std::size_t, std::size_t>> spans;
    std::string_view l;
    while (in.next(l)) {
        spans.emplace_back(t.all.size(), l.size());
        (t.all += l) += '\n';
    }
    t.lines.reserve(spans.size());
    for (const auto& [at, n] : spans) t.lines.emplace_back(t.all.data() + at, n);
    return t;
}

// An istream over text held elsewhere (no copy of it).
struct ViewBuf : std::streambuf {
    explicit ViewBuf(const std::string& s) {
        char* p = const_cast<char*>(s.data()); // read only: the get area is never written
        setg(p, p, p + s.size());
    }
};

std::string stem(const std::string& path) {
    std::size_t slash = path.find_last_of('/');
    std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
    std::size_t dot = base.find_last_of('.');
    return dot == std::string::npos || dot == 0 ? base : base.substr(0, dot);
}

// Column name without spaces, brackets, '-' and '.'; "A-axis (cm)" -> "aaxis_cm".
std::string normalise(const std::string& raw) {
    std::string s = lower(trim(raw)), o;
    for (char c : s) {
        if (c == '(' || c == '[' || c == ' ') {
            if (!o.empty() && o.back() != '_') o += '_';
        } else if (c == ')' || c == ']' || c == '-' || c == '.') {
        } else o += c;
    }
    while (!o.empty() && o.back() == '_') o.pop_back();
    return o;
}

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }
struct Lines {
    std::vector<std::string> text;
};

struct Header {
    std::vector<std::pair<std::string, std::string>> metadata;
    std::vector<std::string> columns; // normalised
    int header_line = 0;              // 1-based, 0 = none
    char delim = ',';
};

Header scan_header(const std::vector<std::string_view>& lines) {
    Header h;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::string t = trim(lines[i]);
        if (t.empty()) continue;
        if (t[0] == '#') {
            std::string body = trim(t.substr(1));
            std::size_t c = body.find(':');
            if (c != std::string::npos && c > 0)
                h.metadata.emplace_back(lower(trim(body.substr(0, c))), trim(body.substr(c + 1)));
            continue;
        }
        h.header_line = static_cast<int>(i) + 1;
        if (t.find(',') == std::string::npos) {
            if (t.find(';') != std::string::npos) h.delim = ';';
            else if (t.find('\t') != std::string::npos) h.delim = '\t';
        }
        for (const auto& c : split(t, h.delim)) h.columns.push_back(normalise(c));
        break;
    }
    return h;
}

const std::string* meta(const Header& h, std::initializer_list<const char*> keys) {
    for (const char* k : keys)
        for (const auto& [key, v] : h.metadata)
            if (key == k) return &v;
    return nullptr;
}

// Displacement columns: [disp_|cum_]a[_axis|axis]_mm|cm.
struct DispCol {
    char axis = 0;
    double metres = 0;
};
DispCol displacement_column(const std::string& n) {
    DispCol d;
    double f = 0;
    std::string s = n;
    if (ends_with(s, "_mm")) f = 1e-3, s.resize(s.size() - 3);
    else if (ends_with(s, "_cm")) f = 1e-2, s.resize(s.size() - 3);
    else return d;
    for (const char* p : {"disp_", "cum_", "displacement_"})
        if (starts_with(s, p)) s = s.substr(std::string(p).size());
    if (s == "a" || s == "aaxis" || s == "a_axis") d.axis = 'a';
    else if (s == "b" || s == "baxis" || s == "b_axis") d.axis = 'b';
    else return d;
    d.metres = f;
    return d;
}

std::optional<LogFormat> detect(const Header& h) {
    bool a0 = false, a180 = false, da = false, db = false;
    for (const auto& c : h.columns) {
        if (c == "a0") a0 = true;
        if (c == "a180") a180 = true;
        DispCol d = displacement_column(c);
        if (d.axis == 'a') da = true;
        if (d.axis == 'b') db = true;
    }
    if (a0 && a180) return LogFormat::A0A180;
    if (da && db) return LogFormat::Displacement;
    for (const auto& c : h.columns)
        if (c == "md" || starts_with(c, "md_") || c == "inc" || starts_with(c, "inc")) return LogFormat::Survey;
    return std::nullopt;
}

// Depth column: depth, depth_m, md, md_m (metres) or depth_ft / md_ft.
int depth_column(const Header& h, double& factor) {
    for (std::size_t i = 0; i < h.columns.size(); ++i) {
        const std::string& c = h.columns[i];
        if (c == "depth" || c == "depth_m" || c == "md" || c == "md_m") {
            factor = 1.0;
            return static_cast<int>(i);
        }
        if (c == "depth_ft" || c == "md_ft") {
            factor = 0.3048;
            return static_cast<int>(i);
        }
    }
    return -1;
}

int find_col(const Header& h, const std::string& name) {
    for (std::size_t i = 0; i < h.columns.size(); ++i)
        if (h.columns[i] == name) return static_cast<int>(i);
    return -1;
}

bool parse_double(std::string_view s, double& v) {
    return parse_number(s, v) && std::isfinite(v);
}

// Column position of field i in a delimited line (1-based), for messages.
int column_of(std::string_view line, char delim, std::size_t field) {
    std::vector<CsvField> fields;
    split_fields(line, delim, fields);
    return field < fields.size() ? fields[field].column : 0;
}

// A data row: its line and the values of the columns asked for (at most kMaxCols).
constexpr std::size_t kMaxCols = 5;
struct Row {
    int line;
    std::array<double, kMaxCols> v;
};

// Reads the numeric rows of `cols` (indices into the header). Collects errors.
std::vector<Row> read_rows(const std::vector<std::string_view>& lines, const Header& h,
                           const std::vector<int>& cols, const std::vector<std::string>& names,
                           const std::string& file, std::vector<InputError>& errors) {
    std::vector<Row> rows;
    rows.reserve(lines.size() - std::min(lines.size(), static_cast<std::size_t>(h.header_line)));
    std::vector<CsvField> f; // reused: no allocation per row
    for (std::size_t i = static_cast<std::size_t>(h.header_line); i < lines.size(); ++i) {
        const std::string_view t = trim_view(lines[i]);
        if (t.empty() || t[0] == '#') continue;
        const int line = static_cast<int>(i) + 1;
        split_fields(t, h.delim, f);
        Row r{line, {}};
        bool ok = true;
        for (std::size_t k = 0; k < cols.size(); ++k) {
            const auto c = static_cast<std::size_t>(cols[k]);
            double v = 0;
            if (c >= f.size()) {
                if (errors.size() < kMaxErrors)
                    errors.emplace_back(SourceLocation{file, line, 0, names[k]},
                                        "column '" + names[k] + "' is missing; expected " +
                                            std::to_string(h.columns.size()) + " fields");
                ok = false;
                break;
            }
            const std::string_view text = trim_view(f[c].text);
            if (!parse_double(text, v)) {
                if (errors.size() < kMaxErrors)
                    errors.emplace_back(SourceLocation{file, line, column_of(lines[i], h.delim, c), names[k]},
                                        "column '" + names[k] + "': cannot parse \"" +
                                            std::string(text) + "\" as a finite number");
                ok = false;
                continue;
            }
            r.v[k] = v;
        }
        if (ok) rows.push_back(r);
    }
    return rows;
}

void sort_and_check_depths(std::vector<Row>& rows, const std::string& file,
                           std::vector<InputError>& errors) {
    // Inclinometer software often lists bottom-up: sort by depth, then reject duplicates.
    const auto by_depth = [](const Row& a, const Row& b) { return a.v[0] < b.v[0]; };
    if (!std::is_sorted(rows.begin(), rows.end(), by_depth)) // a stable sort of sorted rows is a no-op
        std::stable_sort(rows.begin(), rows.end(), by_depth);
    for (std::size_t k = 1; k < rows.size(); ++k)
        if (!(rows[k].v[0] > rows[k - 1].v[0]) && errors.size() < kMaxErrors)
            errors.emplace_back(SourceLocation{file, rows[k].line, 0, "depth"},
                                "depth " + std::to_string(rows[k].v[0]) + " repeats line " +
                                    std::to_string(rows[k - 1].line) + "; depths must be distinct");
    for (const auto& r : rows)
        if (r.v[0] < 0 && errors.size() < kMaxErrors)
            errors.emplace_back(SourceLocation{file, r.line, 0, "depth"},
                                "depth " + std::to_string(r.v[0]) + " is negative; must be >= 0");
}

void fill_params(const Header& h, Survey& s) {
    auto num = [&](const char* key, double f) -> std::optional<double> {
        if (const std::string* v = meta(h, {key})) {
            double x;
            if (parse_double(*v, x)) return x * f;
        }
        return std::nullopt;
    };
    s.params.latitude = num("latitude_deg", units::kDeg);
    s.params.gravity = num("gravity_mps2", 1.0);
    s.params.btotal = num("btotal_nt", 1.0);
    s.params.dip = num("dip_deg", units::kDeg);
    s.params.declination = num("declination_deg", units::kDeg);
    s.params.convergence = num("convergence_deg", units::kDeg);
    s.params.vertical_inc_limit = num("vertical_inc_limit_deg", units::kDeg);
}

// Horizontal direction vector (sin-components along A and B) -> NEV inc/azi.
// The A axis's azimuth as its cosine and sine (computed once per log).
struct AxisAzimuth {
    double c, s;
    explicit AxisAzimuth(double a_az) : c(std::cos(a_az)), s(std::sin(a_az)) {}
};

void direction(double sa, double sb, const AxisAzimuth& a, double& inc, double& azi) {
    const double n = sa * a.c - sb * a.s;
    const double e = sa * a.s + sb * a.c;
    const double s = std::min(1.0, std::hypot(n, e));
    inc = std::asin(s);
    azi = s == 0 ? 0.0 : wrap_two_pi(std::atan2(e, n));
}

void throw_if(std::vector<InputError>& errors) {
    if (errors.size() == 1) throw errors.front();
    if (!errors.empty()) throw InputErrors(std::move(errors));
}

std::string fmt(double v) {
    std::ostringstream o;
    o.precision(6);
    o << v;
    return o.str();
}

// Stations of a cumulative-displacement profile: depth (m, ascending), da/db the displacement
// along A and B (m) at each depth, any common reference (only differences enter). Interval k
// (depth k-1 -> k) has the direction vector v_k = (da_k - da_{k-1}, db_k - db_{k-1}) / L_k; a
// station takes the mean of its two adjacent intervals (the end stations their only one).
// Fills the survey, interval_inc/azi and logged_north/east of `log`; errors are collected.
void stations_from_displacement(const std::vector<double>& depth, const std::vector<double>& da,
                                const std::vector<double>& db, const std::vector<int>& line,
                                double a_az, const std::string& name, InclinometerLog& log,
                                std::vector<InputError>& errors) {
    const std::size_t n = depth.size();
    std::vector<double> va(n, 0.0), vb(n, 0.0);
    for (std::size_t k = 1; k < n && errors.size() < kMaxErrors; ++k) {
        const double L = depth[k] - depth[k - 1];
        va[k] = (da[k] - da[k - 1]) / L;
        vb[k] = (db[k] - db[k - 1]) / L;
        if (std::hypot(va[k], vb[k]) > 1.0)
            errors.emplace_back(SourceLocation{name, line[k], 0, ""},
                                "displacement change " + fmt(std::hypot(va[k], vb[k]) * L) +
                                    " m exceeds the interval length " + fmt(L) + " m");
    }
    if (!errors.empty()) return;
    Survey& s = log.survey;
    const AxisAzimuth axis(a_az);
    log.interval_inc.assign(n, 0.0);
    log.interval_azi.assign(n, 0.0);

    for (std::size_t k = 1; k < n; ++k)
        direction(va[k], vb[k], axis, log.interval_inc[k], log.interval_azi[k]);
    for (std::size_t k = 0; k < n; ++k) {
        double sa, sb;
        if (k == 0) sa = va[1], sb = vb[1];
        else if (k == n - 1) sa = va[k], sb = vb[k];
        else sa = 0.5 * (va[k] + va[k + 1]), sb = 0.5 * (vb[k] + vb[k + 1]);
        double inc, azi;
        direction(sa, sb, axis, inc, azi);
        s.md.push_back(depth[k]);
        s.inc.push_back(inc);
        s.azi.push_back(azi);
        s.line.push_back(line[k]);
        log.logged_north.push_back(da[k] * axis.c - db[k] * axis.s);
        log.logged_east.push_back(da[k] * axis.s + db[k] * axis.c);
    }
}

} // namespace

std::string log_format_name(LogFormat f) {
    switch (f) {
    case LogFormat::Survey: return "survey";
    case LogFormat::Displacement: return "displacement";
    case LogFormat::A0A180: return "a0a180";
    }
    return "?";
}

std::optional<LogFormat> parse_log_format(const std::string& s) {
    const std::string l = lower(s);
    if (l == "survey") return LogFormat::Survey;
    if (l == "displacement") return LogFormat::Displacement;
    if (l == "a0a180") return LogFormat::A0A180;
    return std::nullopt;
}

InclinometerLog read_inclinometer_log(std::istream& in, const std::string& name,
                                      const LogReadOptions& o) {
    // The bytes left in a seekable stream (a file), 0 when it cannot tell (a pipe).
    std::size_t size_hint = 0;
    if (in.good()) {
        const auto here = in.tellg();
        if (here != std::istream::pos_type(-1) && in.seekg(0, std::ios::end)) {
            const auto end = in.tellg();
            if (end != std::istream::pos_type(-1) && end >= here)
                size_hint = static_cast<std::size_t>(end - here);
        }
        in.clear();
        in.seekg(here);
        if (!in) // the stream cannot seek back: start from a clean state (nothing was read)
            in.clear();
    }
    LineReader reader(in, name);
    const Text text = read_lines(reader, size_hint);
    const std::vector<std::string_view>& lines = text.lines;
    const Header h = scan_header(lines);
    if (h.header_line == 0) throw InputError({name, 0, 0, ""}, "no header row; expected a survey, displacement or a0a180 log");

    InclinometerLog log;
    std::optional<LogFormat> fmt_detected = detect(h);
    // A table eou wrote: its station tables are surveys; anything else (the batch summary) is
    // not a log and is refused by name.
    for (std::size_t i = 0; i < lines.size(); ++i) {
        if (trim(lines[i]).empty()) continue;
        if (const auto cmd = eou_table_command(lines[i])) {
            if (!eou_station_table(*cmd))
                throw InputError({name, static_cast<int>(i) + 1, 1, ""},
                                 "this is the table of 'eou " + *cmd + "'" +
                                     (*cmd == "batch summary" ? " (one row per hole)" : "") +
                                     ", not an inclinometer log; expected a survey, "
                                     "displacement or a0a180 log (eou batch's per-hole "
                                     "<hole>.csv tables are read as surveys)");
            fmt_detected = LogFormat::Survey;
        }
        break;
    }
    if (o.format) log.format = *o.format;
    else if (fmt_detected) log.format = *fmt_detected;
    else
        throw InputError({name, h.header_line, 1, ""},
                         "cannot tell the log format from the header row; expected md,inc,azi (survey), "
                         "depth,A_mm,B_mm (displacement) or depth,A0,A180,B0,B180 (a0a180)");
    if (const std::string* v = meta(h, {"hole", "hole_id", "holeid", "column", "pile"})) log.hole = *v;
    if (log.hole.empty()) log.hole = stem(name);
    if (const std::string* v = meta(h, {"date", "survey_date"})) log.date = *v;

    if (log.format == LogFormat::Survey) {
        ViewBuf buf(text.all);
        std::istream is(&buf);
        SurveyReadResult r = read_survey_csv(is, name);
        log.survey = std::move(r.survey);
        log.warnings = std::move(r.warnings);
        return log;
    }

    Survey& s = log.survey;
    s.source = name;
    s.metadata = h.metadata;
    fill_params(h, s);
    std::vector<InputError> errors;
    double dfac = 1.0;
    const int dcol = depth_column(h, dfac);
    if (dcol < 0)
        errors.emplace_back(SourceLocation{name, h.header_line, 1, "depth"},
                            "no depth column; expected 'depth', 'depth_m', 'md' or 'depth_ft'");

    if (log.format == LogFormat::Displacement) {
        int ca = -1, cb = -1;
        double fa = 0, fb = 0;
        for (std::size_t i = 0; i < h.columns.size(); ++i) {
            DispCol d = displacement_column(h.columns[i]);
            if (d.axis == 'a' && ca < 0) ca = static_cast<int>(i), fa = d.metres;
            if (d.axis == 'b' && cb < 0) cb = static_cast<int>(i), fb = d.metres;
        }
        if (ca < 0 || cb < 0)
            errors.emplace_back(SourceLocation{name, h.header_line, 1, ""},
                                "displacement log needs A and B columns with the unit in the name "
                                "(A_mm, B_mm or A_cm, B_cm)");
        throw_if(errors);
        std::vector<Row> rows = read_rows(lines, h, {dcol, ca, cb}, {"depth", h.columns[ca], h.columns[cb]}, name, errors);
        sort_and_check_depths(rows, name, errors);
        if (errors.empty() && rows.size() < 2)
            errors.emplace_back(SourceLocation{name, h.header_line, 0, ""},
                                "a displacement log needs at least 2 depths; found " + std::to_string(rows.size()));
        std::vector<double> depth, da, db;
        std::vector<int> line;
        for (const Row& r : rows) {
            depth.push_back(r.v[0] * dfac);
            da.push_back(r.v[1] * fa);
            db.push_back(r.v[2] * fb);
            line.push_back(r.line);
        }
        stations_from_displacement(depth, da, db, line, o.a_axis_azimuth, name, log, errors);
        throw_if(errors);
        log.flags.assign(log.survey.size(), "");
        return log;
    }

    // a0a180
    const int c_a0 = find_col(h, "a0"), c_a180 = find_col(h, "a180"), c_b0 = find_col(h, "b0"),
              c_b180 = find_col(h, "b180");
    if (c_a0 < 0 || c_a180 < 0 || c_b0 < 0 || c_b180 < 0)
        errors.emplace_back(SourceLocation{name, h.header_line, 1, ""},
                            "a0a180 log needs columns depth,A0,A180,B0,B180");
    if (!(o.probe_constant > 0)) throw Error("--probe-constant must be > 0");
    throw_if(errors);
    std::vector<Row> rows = read_rows(lines, h, {dcol, c_a0, c_a180, c_b0, c_b180},
                                      {"depth", "A0", "A180", "B0", "B180"}, name, errors);
    sort_and_check_depths(rows, name, errors);
    if (errors.empty() && rows.empty())
        errors.emplace_back(SourceLocation{name, h.header_line, 0, ""}, "no readings");
    const std::size_t n = rows.size();
    std::vector<double> sa(n), sb(n);
    for (std::size_t k = 0; k < n; ++k) {
        const auto& v = rows[k].v;
        if (o.probe_units == ProbeUnits::SinG) {
            sa[k] = (v[1] - v[2]) / (2.0 * o.probe_constant);
            sb[k] = (v[3] - v[4]) / (2.0 * o.probe_constant);
        } else {
            sa[k] = std::sin(0.5 * (v[1] - v[2]) * units::kDeg);
            sb[k] = std::sin(0.5 * (v[3] - v[4]) * units::kDeg);
        }
        if (std::hypot(sa[k], sb[k]) > 1.0 && errors.size() < kMaxErrors)
            errors.emplace_back(SourceLocation{name, rows[k].line, 0, ""},
                                "reading gives sin(tilt) = " + fmt(std::hypot(sa[k], sb[k])) +
                                    " > 1; check --probe-constant (" + fmt(o.probe_constant) + ")");
    }
    throw_if(errors);
    // Checksum statistics per axis. The checksum c = A0 + A180 of two decimal readings carries
    // their rounding to binary, up to about eps·(|A0| + |A180|); a spread within that bound is
    // the arithmetic's, not the probe's. A log whose checksums are equal as written has σ = 0
    // (nothing flagged), and no reading is flagged by less than that bound. The mean is a
    // compensated (Neumaier) sum, so its own rounding stays within the bound at any length.
    struct Axis {
        ChecksumStats stats;
        double noise = 0; // rounding bound of a checksum and the mean, probe units
    };
    auto stats = [&](int i0, int i1) {
        Axis a;
        a.stats.count = n;
        double sum = 0, carry = 0, scale = 0;
        for (const auto& r : rows) {
            const double c = r.v[i0] + r.v[i1];
            const double t = sum + c;
            carry += std::abs(sum) >= std::abs(c) ? (sum - t) + c : (c - t) + sum;
            sum = t;
            scale = std::max(scale, std::abs(r.v[i0]) + std::abs(r.v[i1]));
        }
        a.stats.mean = (sum + carry) / static_cast<double>(n);
        double ss = 0;
        for (const auto& r : rows) {
            const double d = r.v[i0] + r.v[i1] - a.stats.mean;
            ss += d * d;
        }
        a.noise = 4 * std::numeric_limits<double>::epsilon() * (scale + std::abs(a.stats.mean));
        const double sigma = n > 1 ? std::sqrt(ss / static_cast<double>(n - 1)) : 0.0;
        a.stats.sigma = sigma > a.noise ? sigma : 0.0;
        return a;
    };
    const Axis ca = stats(1, 2), cb = stats(3, 4);
    log.checksum_a = ca.stats;
    log.checksum_b = cb.stats;
    const auto beyond = [&](const Axis& a, double c) {
        const double dev = std::abs(c - a.stats.mean);
        return a.stats.sigma > 0 && dev > o.checksum_limit * a.stats.sigma && dev > a.noise;
    };
    log.flags.assign(n, "");
    for (std::size_t k = 0; k < n; ++k) {
        const auto& v = rows[k].v;
        const bool fa = beyond(ca, v[1] + v[2]);
        const bool fb = beyond(cb, v[3] + v[4]);
        if (fa || fb) {
            log.flags[k] = fa && fb ? "checksum-A+B" : fa ? "checksum-A" : "checksum-B";
            ++log.flagged;
            log.warnings.push_back(format_location({name, rows[k].line, 0, ""}) + ": checksum " +
                                   (fa ? "A0+A180 = " + fmt(v[1] + v[2]) : "B0+B180 = " + fmt(v[3] + v[4])) +
                                   " deviates more than " + fmt(o.checksum_limit) + " sigma from the log mean; reading kept and flagged");
        }
    }
    // Each reading is one probe interval of length L (the wheel base): with the depth at the top
    // wheels (the cable-mark convention) reading k covers [d_k, d_k + L], with the depth at the
    // bottom wheels [d_k - L, d_k]. The profile is accumulated from the top of the first
    // interval (0 there) and desurveyed exactly as a displacement log of the same depths.
    double L = 0;
    if (o.wheel_base) {
        L = *o.wheel_base;
    } else if (n >= 2) {
        L = std::numeric_limits<double>::infinity();
        for (std::size_t k = 1; k < n; ++k) L = std::min(L, (rows[k].v[0] - rows[k - 1].v[0]) * dfac);
    } else {
        throw InputError({name, rows.front().line, 0, ""},
                         "one reading: the interval length is unknown; give --wheel-base (e.g. 0.5)");
    }
    if (!(L > 0) || !std::isfinite(L)) throw Error("--wheel-base must be > 0");
    const double tol = 1e-6 * L;
    const bool top = o.reading_depth == ReadingDepth::TopWheel;
    std::vector<double> depth, da, db;
    std::vector<int> line;
    std::vector<std::string> flags;
    for (std::size_t k = 0; k < n; ++k) {
        const double start = rows[k].v[0] * dfac - (top ? 0.0 : L);
        if (k == 0) {
            depth.push_back(start);
            da.push_back(0.0);
            db.push_back(0.0);
            line.push_back(rows[k].line);
            flags.emplace_back();
        } else if (start < depth.back() - tol) {
            if (errors.size() < kMaxErrors)
                errors.emplace_back(SourceLocation{name, rows[k].line, 0, "depth"},
                                    "reading " + fmt(rows[k].v[0]) + " is " +
                                        fmt((rows[k].v[0] - rows[k - 1].v[0]) * dfac) +
                                        " m below the previous one, less than the wheel base " +
                                        fmt(L) + " m: the probe intervals would overlap");
            continue;
        } else if (start > depth.back() + tol) {
            // A missing reading: the gap is bridged along the tilt of the reading above it.
            const double gap = start - depth.back();
            depth.push_back(start);
            da.push_back(da.back() + gap * sa[k - 1]);
            db.push_back(db.back() + gap * sb[k - 1]);
            line.push_back(rows[k].line);
            flags.emplace_back("gap");
            log.warnings.push_back(format_location({name, rows[k].line, 0, ""}) + ": " + fmt(gap) +
                                   " m between this reading's interval and the one above "
                                   "(wheel base " + fmt(L) + " m); bridged along the tilt above");
        }
        depth.push_back(depth.back() + L);
        da.push_back(da.back() + L * sa[k]);
        db.push_back(db.back() + L * sb[k]);
        line.push_back(rows[k].line);
        flags.push_back(log.flags[k]);
    }
    throw_if(errors);
    stations_from_displacement(depth, da, db, line, o.a_axis_azimuth, name, log, errors);
    throw_if(errors);
    log.flags = std::move(flags);
    return log;
}

InclinometerLog read_inclinometer_log_file(const std::string& path, const LogReadOptions& options) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError({path, 0, 0, ""}, "cannot open the file for reading");
    return read_inclinometer_log(f, path, options);
}

LogHead read_log_head(const std::string& path) {
    std::ifstream f(path);
    if (!f) throw InputError({path, 0, 0, ""}, "cannot open the file for reading");
    std::vector<std::string> kept;
    LineReader reader(f, path);
    std::string_view l;
    while (reader.next(l)) {
        kept.emplace_back(l);
        const std::string_view t = trim_view(l);
        if (!t.empty() && t[0] != '#') break;
    }
    const Header h = scan_header(std::vector<std::string_view>(kept.begin(), kept.end()));
    LogHead head;
    if (const std::string* v = meta(h, {"hole", "hole_id", "holeid", "column", "pile"})) head.hole = *v;
    if (head.hole.empty()) head.hole = stem(path);
    if (const std::string* v = meta(h, {"date", "survey_date"})) head.date = *v;
    return head;
}

} // namespace eou::io
