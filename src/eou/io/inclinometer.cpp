#include "eou/io/inclinometer.hpp"
#include "eou/io/text.hpp"

#include "eou/io/huge_pages.hpp"

#include "eou/io/survey_csv.hpp"
#include "eou/units.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <limits>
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

// A read error of the file (LineReader::bad) at the line after the last one read.
void throw_if_bad(const LineReader& in) {
    if (in.bad())
        throw InputError({in.name(), location_line(in.line_number() + 1), 0, ""},
                         "read error; the log could not be read to its end");
}

// The lines of a log up to and including its header row (the first line that is neither blank
// nor a '#' comment), or all of them when there is none, read with the shared line reader's
// rules (line cap, '\r' and BOM dropped). The data rows are then read from the same reader.
std::vector<std::string> read_head(LineReader& in) {
    std::vector<std::string> head;
    std::string_view l;
    while (in.next(l)) {
        head.emplace_back(l);
        const std::string_view t = trim_view(l);
        if (!t.empty() && t[0] != '#') break;
    }
    throw_if_bad(in);
    return head;
}

// An istream's buffer giving the head lines (each followed by '\n') and then the rest of the
// reader's input as it comes: a survey-format log goes to the survey reader without a copy.
class HeadThenRest : public std::streambuf {
public:
    HeadThenRest(const std::vector<std::string>& head, LineReader& rest) : rest_(rest) {
        for (const std::string& l : head) (head_ += l) += '\n';
        setg(head_.data(), head_.data(), head_.data() + head_.size());
    }

protected:
    int_type underflow() override {
        if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
        const std::size_t got = rest_.read_raw(block_, sizeof block_);
        if (got == 0) return traits_type::eof();
        setg(block_, block_, block_ + got);
        return traits_type::to_int_type(*gptr());
    }

private:
    LineReader& rest_;
    std::string head_;
    char block_[64 * 1024];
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
struct Header {
    std::vector<std::pair<std::string, std::string>> metadata;
    std::vector<std::string> columns; // normalised
    int header_line = 0;              // 1-based, 0 = none
    char delim = ',';
};

Header scan_header(const std::vector<std::string>& lines) {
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

// A data row: its line and the values of the columns asked for (at most kMaxCols).
constexpr std::size_t kMaxCols = 5;
struct Row {
    int line;
    std::array<double, kMaxCols> v;
};

// The usual row read in place: the asked columns are plain numbers (spaces or tabs around them
// allowed, the delimiter excepted) and the fields before the last asked one have no quotes.
// `slot[c]` is the index in Row::v of column c, -1 for a column not read. False for anything
// else, which the general path of read_rows reads and words the errors of.
bool fast_row(std::string_view t, char delim, const std::vector<int>& slot, Row& r) {
    const char* p = t.data();
    const char* const end = p + t.size();
    const std::size_t last = slot.size() - 1;
    for (std::size_t c = 0;; ++c) {
        if (slot[c] < 0) {
            while (p != end && *p != delim) {
                if (*p == '"') return false;
                ++p;
            }
        } else {
            double& v = r.v[static_cast<std::size_t>(slot[c])];
            while (p != end && (*p == ' ' || *p == '\t') && *p != delim) ++p;
            const char* q = parse_number_prefix(p, end, v);
            if (!q || !std::isfinite(v)) return false;
            while (q != end && csv_blank(*q) && *q != delim) ++q;
            p = q;
        }
        if (c == last) return p == end || *p == delim;
        if (p == end || *p != delim) return false;
        ++p;
    }
}

// Reads the numeric rows of `cols` (indices into the header) from the lines after the header.
// Collects errors.
std::vector<Row> read_rows(LineReader& in, const Header& h, const std::vector<int>& cols,
                           const std::vector<std::string>& names, const std::string& file,
                           std::vector<InputError>& errors) {
    std::vector<int> slot(static_cast<std::size_t>(*std::max_element(cols.begin(), cols.end())) + 1, -1);
    for (std::size_t k = 0; k < cols.size(); ++k) slot[static_cast<std::size_t>(cols[k])] = static_cast<int>(k);
    std::vector<Row> rows;
    std::vector<CsvField> f; // reused: no allocation per row
    std::string_view l;
    while (in.next(l)) {
        const std::string_view t = trim_view(l);
        if (t.empty() || t[0] == '#') continue;
        const int line = location_line(in.line_number());
        Row r{line, {}};
        if (rows.size() == rows.capacity()) reserve_huge(rows, std::max<std::size_t>(4096, 2 * rows.size()));
        // The line as written is split (not `t`: with tabs as the delimiter, a leading or
        // trailing tab is an empty field, and the columns of messages are those of the line).
        if (fast_row(l, h.delim, slot, r)) {
            rows.push_back(r);
            continue;
        }
        split_fields(l, h.delim, f);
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
                    errors.emplace_back(SourceLocation{file, line, f[c].column, names[k]},
                                        "column '" + names[k] + "': cannot parse \"" +
                                            std::string(text) + "\" as a finite number");
                ok = false;
                continue;
            }
            r.v[k] = v;
        }
        if (ok) rows.push_back(r);
    }
    throw_if_bad(in);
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

// hypot(x, y) > 1, decided without hypot for the usual short vector: x² + y² is within a few
// ulps of the true square, so below 0.999999 the length is certainly below 1. NaN goes to
// hypot, which is +inf when the other component is infinite.
bool longer_than_one(double x, double y) {
    return !(x * x + y * y < 0.999999) && std::hypot(x, y) > 1.0;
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

// Station flags while a log is desurveyed (the strings of InclinometerLog::flags at the end).
enum class Flag : std::uint8_t { None, ChecksumA, ChecksumB, ChecksumAB, Gap };
const char* flag_name(Flag f) {
    switch (f) {
    case Flag::None: return "";
    case Flag::ChecksumA: return "checksum-A";
    case Flag::ChecksumB: return "checksum-B";
    case Flag::ChecksumAB: return "checksum-A+B";
    case Flag::Gap: return "gap";
    }
    return "";
}

// A cumulative-displacement profile: depth (m, ascending), da/db the displacement along A and B
// (m) at each depth, any common reference (only differences enter), and each depth's source
// line and flag.
struct Profile {
    std::vector<double> depth, da, db;
    std::vector<int> line;
    std::vector<Flag> flag;
    void reserve(std::size_t n) {
        reserve_huge(depth, n);
        reserve_huge(da, n);
        reserve_huge(db, n);
        reserve_huge(line, n);
        reserve_huge(flag, n);
    }
    void push(double d, double a, double b, int l, Flag f) {
        depth.push_back(d);
        da.push_back(a);
        db.push_back(b);
        line.push_back(l);
        flag.push_back(f);
    }
};

// Stations of a profile. Interval k (depth k-1 -> k) has the direction vector
// v_k = (da_k - da_{k-1}, db_k - db_{k-1}) / L_k; a station takes the mean of its two adjacent
// intervals (the end stations their only one). Fills the survey (taking the profile's depths and
// lines), interval_inc/azi, logged_north/east and flags of `log`; errors are collected.
void stations_from_profile(Profile&& p, double a_az, const std::string& name, InclinometerLog& log,
                           std::vector<InputError>& errors) {
    const std::size_t n = p.depth.size();
    const auto interval = [&p](std::size_t k, double& va, double& vb) {
        const double L = p.depth[k] - p.depth[k - 1];
        va = (p.da[k] - p.da[k - 1]) / L;
        vb = (p.db[k] - p.db[k - 1]) / L;
        return L;
    };
    for (std::size_t k = 1; k < n && errors.size() < kMaxErrors; ++k) {
        double va, vb;
        const double L = interval(k, va, vb);
        if (longer_than_one(va, vb))
            errors.emplace_back(SourceLocation{name, p.line[k], 0, ""},
                                "displacement change " + fmt(std::hypot(va, vb) * L) +
                                    " m exceeds the interval length " + fmt(L) + " m");
    }
    if (!errors.empty()) return;
    Survey& s = log.survey;
    const AxisAzimuth axis(a_az);
    for (auto* v : {&s.inc, &s.azi, &log.interval_inc, &log.interval_azi, &log.logged_north, &log.logged_east}) {
        v->clear();
        reserve_huge(*v, n);
    }
    double va = 0, vb = 0; // interval k
    double na = 0, nb = 0; // interval k + 1
    for (std::size_t k = 0; k < n; ++k) {
        if (k + 1 < n) interval(k + 1, na, nb);
        double sa, sb;
        if (k == 0) sa = na, sb = nb;
        else if (k == n - 1) sa = va, sb = vb;
        else sa = 0.5 * (va + na), sb = 0.5 * (vb + nb);
        double inc, azi, iinc = 0, iazi = 0; // the interval's: 0 for the top station
        direction(sa, sb, axis, inc, azi);
        if (k > 0) direction(va, vb, axis, iinc, iazi);
        s.inc.push_back(inc);
        s.azi.push_back(azi);
        log.interval_inc.push_back(iinc);
        log.interval_azi.push_back(iazi);
        log.logged_north.push_back(p.da[k] * axis.c - p.db[k] * axis.s);
        log.logged_east.push_back(p.da[k] * axis.s + p.db[k] * axis.c);
        va = na, vb = nb;
    }
    s.md = std::move(p.depth);
    s.line = std::move(p.line);
    log.flags.clear();
    reserve_huge(log.flags, n);
    log.flags.resize(n);
    for (std::size_t k = 0; k < n; ++k)
        if (p.flag[k] != Flag::None) log.flags[k] = flag_name(p.flag[k]);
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

namespace {

InclinometerLog read_log(LineReader& reader, const std::string& name, const LogReadOptions& o) {
    const std::vector<std::string> head = read_head(reader);
    const Header h = scan_header(head);
    if (h.header_line == 0) throw InputError({name, 0, 0, ""}, "no header row; expected a survey, displacement or a0a180 log");

    InclinometerLog log;
    std::optional<LogFormat> fmt_detected = detect(h);
    // A table eou wrote: its station tables are surveys; anything else (the batch summary) is
    // not a log and is refused by name.
    for (std::size_t i = 0; i < head.size(); ++i) {
        if (trim(head[i]).empty()) continue;
        if (const auto cmd = eou_table_command(head[i])) {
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
        HeadThenRest buf(head, reader);
        std::istream is(&buf);
        SurveyReadResult r = read_survey_csv(is, name);
        throw_if_bad(reader); // the rest came through read_raw, whose errors the stream cannot show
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
        std::vector<Row> rows = read_rows(reader, h, {dcol, ca, cb}, {"depth", h.columns[ca], h.columns[cb]}, name, errors);
        sort_and_check_depths(rows, name, errors);
        if (errors.empty() && rows.size() < 2)
            errors.emplace_back(SourceLocation{name, h.header_line, 0, ""},
                                "a displacement log needs at least 2 depths; found " + std::to_string(rows.size()));
        Profile p;
        p.reserve(rows.size());
        for (const Row& r : rows) p.push(r.v[0] * dfac, r.v[1] * fa, r.v[2] * fb, r.line, Flag::None);
        stations_from_profile(std::move(p), o.a_axis_azimuth, name, log, errors);
        throw_if(errors);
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
    std::vector<Row> rows = read_rows(reader, h, {dcol, c_a0, c_a180, c_b0, c_b180},
                                      {"depth", "A0", "A180", "B0", "B180"}, name, errors);
    sort_and_check_depths(rows, name, errors);
    if (errors.empty() && rows.empty())
        errors.emplace_back(SourceLocation{name, h.header_line, 0, ""}, "no readings");
    const std::size_t n = rows.size();
    // The sine of the tilt along A and B of a reading.
    const auto tilt = [&o](const Row& r, double& sa, double& sb) {
        const auto& v = r.v;
        if (o.probe_units == ProbeUnits::SinG) {
            sa = (v[1] - v[2]) / (2.0 * o.probe_constant);
            sb = (v[3] - v[4]) / (2.0 * o.probe_constant);
        } else {
            sa = std::sin(0.5 * (v[1] - v[2]) * units::kDeg);
            sb = std::sin(0.5 * (v[3] - v[4]) * units::kDeg);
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
        void mean(std::size_t n) {
            stats.count = n;
            stats.mean = (sum + carry) / static_cast<double>(n);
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
        const auto& v = rows[k].v;
        double sa, sb;
        tilt(rows[k], sa, sb);
        if (longer_than_one(sa, sb) && errors.size() < kMaxErrors)
            errors.emplace_back(SourceLocation{name, rows[k].line, 0, ""},
                                "reading gives sin(tilt) = " + fmt(std::hypot(sa, sb)) +
                                    " > 1; check --probe-constant (" + fmt(o.probe_constant) + ")");
        ca.add(v[1], v[2]);
        cb.add(v[3], v[4]);
    }
    throw_if(errors);
    ca.mean(n);
    cb.mean(n);
    for (const Row& r : rows) {
        ca.spread(r.v[1], r.v[2]);
        cb.spread(r.v[3], r.v[4]);
    }
    ca.sigma();
    cb.sigma();
    log.checksum_a = ca.stats;
    log.checksum_b = cb.stats;
    const auto beyond = [&](const Axis& a, double c) {
        const double dev = std::abs(c - a.stats.mean);
        return a.stats.sigma > 0 && dev > o.checksum_limit * a.stats.sigma && dev > a.noise;
    };
    std::vector<Flag> reading_flag(n, Flag::None);
    for (std::size_t k = 0; k < n; ++k) {
        const auto& v = rows[k].v;
        const bool fa = beyond(ca, v[1] + v[2]);
        const bool fb = beyond(cb, v[3] + v[4]);
        if (fa || fb) {
            reading_flag[k] = fa && fb ? Flag::ChecksumAB : fa ? Flag::ChecksumA : Flag::ChecksumB;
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
    Profile p;
    p.reserve(n + 1);
    double sa = 0, sb = 0; // the tilt of reading k - 1, then k
    for (std::size_t k = 0; k < n; ++k) {
        const double start = rows[k].v[0] * dfac - (top ? 0.0 : L);
        if (k == 0) {
            p.push(start, 0.0, 0.0, rows[k].line, Flag::None);
        } else if (start < p.depth.back() - tol) {
            if (errors.size() < kMaxErrors)
                errors.emplace_back(SourceLocation{name, rows[k].line, 0, "depth"},
                                    "reading " + fmt(rows[k].v[0]) + " is " +
                                        fmt((rows[k].v[0] - rows[k - 1].v[0]) * dfac) +
                                        " m below the previous one, less than the wheel base " +
                                        fmt(L) + " m: the probe intervals would overlap");
            tilt(rows[k], sa, sb);
            continue;
        } else if (start > p.depth.back() + tol) {
            // A missing reading: the gap is bridged along the tilt of the reading above it.
            const double gap = start - p.depth.back();
            p.push(start, p.da.back() + gap * sa, p.db.back() + gap * sb, rows[k].line, Flag::Gap);
            log.warnings.push_back(format_location({name, rows[k].line, 0, ""}) + ": " + fmt(gap) +
                                   " m between this reading's interval and the one above "
                                   "(wheel base " + fmt(L) + " m); bridged along the tilt above");
        }
        tilt(rows[k], sa, sb);
        p.push(p.depth.back() + L, p.da.back() + L * sa, p.db.back() + L * sb, rows[k].line,
               reading_flag[k]);
    }
    throw_if(errors);
    stations_from_profile(std::move(p), o.a_axis_azimuth, name, log, errors);
    throw_if(errors);
    return log;
}

} // namespace

InclinometerLog read_inclinometer_log(std::istream& in, const std::string& name,
                                      const LogReadOptions& options) {
    LineReader reader(in, name);
    return read_log(reader, name, options);
}

InclinometerLog read_inclinometer_log_file(const std::string& path, const LogReadOptions& options) {
    const std::unique_ptr<LineReader> reader = LineReader::open(path, "cannot open the file for reading");
    return read_log(*reader, path, options);
}

LogHead read_log_head(const std::string& path) {
    const std::unique_ptr<LineReader> reader = LineReader::open(path, "cannot open the file for reading");
    const Header h = scan_header(read_head(*reader));
    LogHead head;
    if (const std::string* v = meta(h, {"hole", "hole_id", "holeid", "column", "pile"})) head.hole = *v;
    if (head.hole.empty()) head.hole = stem(path);
    if (const std::string* v = meta(h, {"date", "survey_date"})) head.date = *v;
    return head;
}

} // namespace eou::io
