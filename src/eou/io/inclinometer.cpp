#include "eou/io/inclinometer.hpp"
#include "eou/io/text.hpp"

#include "eou/huge_pages.hpp"

#include "eou/io/survey_csv.hpp"
#include "eou/units.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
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

// The columns asked of the data rows: each value goes to its array, as does the row's line.
// The arrays are sized from the input's size when it is known (`size_hint`, bytes after the
// head): after the first 4096 rows, the rows to come are estimated from their mean length, so
// that the arrays are neither copied as they grow nor faulted in twice; otherwise they double.
constexpr std::size_t kMaxCols = 5;
struct RowSink {
    std::vector<std::vector<double>*> column; // one per column read
    std::vector<int>* line;
    std::uint64_t size_hint = 0;               // 0: unknown
    void grow(std::uint64_t bytes_so_far) {
        const std::size_t rows = line->size();
        std::size_t n = std::max<std::size_t>(4096, 2 * rows);
        if (size_hint > bytes_so_far && rows > 0) {
            // The estimate, at least 1.5 times the rows so far (a low estimate met again grows
            // geometrically) and at most 1024 times (a tail that is not rows, a giant comment,
            // reserves at most that much address space, untouched).
            const double per_row = static_cast<double>(bytes_so_far) / static_cast<double>(rows);
            const double rest = static_cast<double>(size_hint - bytes_so_far) / per_row;
            const double estimate = static_cast<double>(rows) + 1.02 * rest + 64;
            n = static_cast<std::size_t>(std::clamp(estimate, 1.5 * static_cast<double>(rows),
                                                    1024.0 * static_cast<double>(rows)));
        }
        for (std::vector<double>* c : column) reserve_huge(*c, n);
        reserve_huge(*line, n);
    }
    void push(const std::array<double, kMaxCols>& v, int l, std::uint64_t bytes_so_far) {
        if (line->size() == line->capacity()) grow(bytes_so_far);
        for (std::size_t k = 0; k < column.size(); ++k) column[k]->push_back(v[k]);
        line->push_back(l);
    }
};

// The usual row read in place: the asked columns are plain numbers (spaces or tabs around them
// allowed, the delimiter excepted) and the fields before the last asked one have no quotes.
// `slot[c]` is the index in `r` of column c, -1 for a column not read. False for anything
// else, which the general path of read_rows reads and words the errors of.
bool fast_row(std::string_view t, char delim, const std::vector<int>& slot, std::array<double, kMaxCols>& r) {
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
            double& v = r[static_cast<std::size_t>(slot[c])];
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

// Reads the numeric rows of `cols` (indices into the header) from the lines after the header
// into `out` (column k of `cols` to out.column[k]). Collects errors.
void read_rows(LineReader& in, const Header& h, const std::vector<int>& cols,
               const std::vector<std::string>& names, const std::string& file, RowSink out,
               std::vector<InputError>& errors) {
    std::vector<int> slot(static_cast<std::size_t>(*std::max_element(cols.begin(), cols.end())) + 1, -1);
    for (std::size_t k = 0; k < cols.size(); ++k) slot[static_cast<std::size_t>(cols[k])] = static_cast<int>(k);
    std::vector<CsvField> f; // reused: no allocation per row
    std::string_view l;
    std::uint64_t bytes = 0; // of the lines read so far, their line ends counted as one byte
    while (in.next(l)) {
        bytes += l.size() + 1;
        const std::string_view t = trim_view(l);
        if (t.empty() || t[0] == '#') continue;
        const int line = location_line(in.line_number());
        std::array<double, kMaxCols> r{};
        // The line as written is split (not `t`: with tabs as the delimiter, a leading or
        // trailing tab is an empty field, and the columns of messages are those of the line).
        if (fast_row(l, h.delim, slot, r)) {
            out.push(r, line, bytes);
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
            r[k] = v;
        }
        if (ok) out.push(r, line, bytes);
    }
    throw_if_bad(in);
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

// Reads a log's rows; the row errors are collected in `errors`, the others thrown. `size_hint`:
// the input's size in bytes when known (0 otherwise), to size the arrays of the rows.
LogReadings read_readings(LineReader& reader, const std::string& name, const LogReadOptions& o,
                          std::uint64_t size_hint, std::vector<InputError>& errors) {
    const std::vector<std::string> head = read_head(reader);
    std::uint64_t head_bytes = 0;
    for (const std::string& l : head) head_bytes += l.size() + 1;
    const std::uint64_t rows_hint = size_hint > head_bytes ? size_hint - head_bytes : 0;
    const Header h = scan_header(head);
    if (h.header_line == 0) throw InputError({name, 0, 0, ""}, "no header row; expected a survey, displacement or a0a180 log");

    LogReadings log;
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
        throw_if_errors(errors);
        DisplacementReadings& r = log.displacement;
        r.source = name;
        r.header_line = h.header_line;
        r.depth_factor = dfac;
        r.a_factor = fa;
        r.b_factor = fb;
        read_rows(reader, h, {dcol, ca, cb}, {"depth", h.columns[ca], h.columns[cb]}, name,
                  {{&r.depth, &r.a, &r.b}, &r.line, rows_hint}, errors);
        return log;
    }

    // a0a180
    const int c_a0 = find_col(h, "a0"), c_a180 = find_col(h, "a180"), c_b0 = find_col(h, "b0"),
              c_b180 = find_col(h, "b180");
    if (c_a0 < 0 || c_a180 < 0 || c_b0 < 0 || c_b180 < 0)
        errors.emplace_back(SourceLocation{name, h.header_line, 1, ""},
                            "a0a180 log needs columns depth,A0,A180,B0,B180");
    check_probe_options(o);
    throw_if_errors(errors);
    ProbeReadings& r = log.probe;
    r.source = name;
    r.header_line = h.header_line;
    r.depth_factor = dfac;
    read_rows(reader, h, {dcol, c_a0, c_a180, c_b0, c_b180}, {"depth", "A0", "A180", "B0", "B180"}, name,
              {{&r.depth, &r.a0, &r.a180, &r.b0, &r.b180}, &r.line, rows_hint}, errors);
    return log;
}

// The stations of a log read; `errors` (its row errors) are reported with the desurvey's own.
InclinometerLog desurvey(LogReadings&& r, const ProbeOptions& o, std::vector<InputError> errors) {
    if (r.format == LogFormat::Survey) {
        throw_if_errors(errors);
        InclinometerLog log;
        log.format = r.format;
        log.survey = std::move(r.survey);
        log.hole = std::move(r.hole);
        log.date = std::move(r.date);
        log.warnings = std::move(r.warnings);
        return log;
    }
    InclinometerLog log = r.format == LogFormat::Displacement
                              ? desurvey_displacement(std::move(r.displacement), o.a_axis_azimuth, std::move(errors))
                              : desurvey_a0a180(std::move(r.probe), o, std::move(errors));
    log.hole = std::move(r.hole);
    log.date = std::move(r.date);
    Survey& s = log.survey;
    s.source = std::move(r.survey.source);
    s.metadata = std::move(r.survey.metadata);
    s.params = std::move(r.survey.params);
    return log;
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

LogReadings read_log_readings(std::istream& in, const std::string& name, const LogReadOptions& options) {
    const std::uint64_t size = remaining_stream_bytes(in, name);
    LineReader reader(in, name);
    std::vector<InputError> errors;
    LogReadings r = read_readings(reader, name, options, size, errors);
    throw_if_errors(errors);
    return r;
}

LogReadings read_log_readings_file(const std::string& path, const LogReadOptions& options) {
    const std::unique_ptr<LineReader> reader = LineReader::open(path, "cannot open the file for reading");
    std::vector<InputError> errors;
    LogReadings r = read_readings(*reader, path, options, regular_file_size(path), errors);
    throw_if_errors(errors);
    return r;
}

InclinometerLog desurvey_log(LogReadings&& r, const ProbeOptions& options) {
    return desurvey(std::move(r), options, {});
}

InclinometerLog read_inclinometer_log(std::istream& in, const std::string& name,
                                      const LogReadOptions& options) {
    const std::uint64_t size = remaining_stream_bytes(in, name);
    LineReader reader(in, name);
    std::vector<InputError> errors;
    LogReadings r = read_readings(reader, name, options, size, errors);
    return desurvey(std::move(r), options, std::move(errors));
}

InclinometerLog read_inclinometer_log_file(const std::string& path, const LogReadOptions& options) {
    const std::unique_ptr<LineReader> reader = LineReader::open(path, "cannot open the file for reading");
    std::vector<InputError> errors;
    LogReadings r = read_readings(*reader, path, options, regular_file_size(path), errors);
    return desurvey(std::move(r), options, std::move(errors));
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
