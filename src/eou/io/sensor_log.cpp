// Sensor log / calibration CSV readers and the datasheet YAML writer (see sensor_log.hpp); raw
// binary logs are in binary_log.cpp. About 900 lines: the two CSV readers share the column,
// unit and error conventions kept here, and the sensor log rows are read in blocks (below).
#include "eou/io/text.hpp"
#include "eou/huge_pages.hpp"
#include "eou/io/sensor_log.hpp"

#include "eou/error.hpp"
#include "eou/units.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>

#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace eou::io {

namespace {

constexpr std::size_t kMaxErrors = 20;

const LogUnit kLogUnits[] = {
    {"dps", "deg/s", LogQuantity::AngularRate, units::kDeg},
    {"degps", "deg/s", LogQuantity::AngularRate, units::kDeg},
    {"radps", "rad/s", LogQuantity::AngularRate, 1.0},
    {"rps", "rad/s", LogQuantity::AngularRate, 1.0},
    {"dph", "deg/hr", LogQuantity::AngularRate, units::kDeg / 3600.0},
    {"deg", "deg", LogQuantity::Angle, units::kDeg},
    {"rad", "rad", LogQuantity::Angle, 1.0},
    {"mps2", "m/s2", LogQuantity::Acceleration, 1.0},
    {"g", "g", LogQuantity::Acceleration, units::kStandardGravity},
    {"mg", "mg", LogQuantity::Acceleration, units::kStandardGravity * 1e-3},
    {"ug", "ug", LogQuantity::Acceleration, units::kStandardGravity * 1e-6},
    {"mps", "m/s", LogQuantity::Velocity, 1.0},
};

using Field = CsvField;

// The fields of `line` with blanks and quotes removed (columns after what was removed).
void split(std::string_view line, char delim, std::vector<Field> &out) {
    split_fields(line, delim, out);
    for (Field &f : out)
        f = unquote(f);
}

// Parses a finite double; false otherwise.
bool parse_double(std::string_view s, double &v) {
    return parse_number(s, v) && std::isfinite(v);
}

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

struct TimeColumn {
    std::string name;
    double to_s = 1.0;
    bool sample = false;
};

std::optional<TimeColumn> time_column_of(const std::string &name) {
    const std::string n = lower(name);
    if (n == "time_s" || n == "t_s" || n == "time" || n == "t" || n == "timestamp")
        return TimeColumn{name, 1.0, false};
    if (n == "time_ms" || n == "t_ms")
        return TimeColumn{name, 1e-3, false};
    if (n == "time_us" || n == "t_us")
        return TimeColumn{name, 1e-6, false};
    if (n == "sample" || n == "index" || n == "n")
        return TimeColumn{name, 1.0, true};
    return std::nullopt;
}

} // namespace

std::optional<LogUnit> log_unit_of(const std::string &column_name) {
    const auto pos = column_name.rfind('_');
    if (pos == std::string::npos)
        return std::nullopt;
    const std::string suffix = lower(column_name.substr(pos + 1));
    for (const LogUnit &u : kLogUnits)
        if (u.suffix == suffix)
            return u;
    return std::nullopt;
}

std::string log_unit_suffixes() {
    std::string s;
    for (const LogUnit &u : kLogUnits)
        s += (s.empty() ? "_" : ", _") + u.suffix + " (" + u.label + ")";
    return s;
}

namespace {

// Column selection and unit checks of a sensor log's header (CSV header or binary --column).
struct LogLayout {
    std::optional<TimeColumn> time_col;
    std::size_t time_index = 0;
    std::vector<std::size_t> data_index;
};

LogLayout layout_of(const std::vector<std::string> &header, const std::vector<int> &header_col,
                    const std::string &path, std::int64_t header_line_64,
                    const SensorLogOptions &opt, SensorLog &log) {
    const int header_line = location_line(header_line_64);
    LogLayout L;
    for (std::size_t i = 0; i < header.size(); ++i) {
        if (auto tc = time_column_of(header[i]); tc && !L.time_col) {
            L.time_col = tc;
            L.time_index = i;
        }
    }
    auto find_column = [&](const std::string &want) -> std::optional<std::size_t> {
        for (std::size_t i = 0; i < header.size(); ++i)
            if (header[i] == want)
                return i;
        // `--column gz` matches `gz_dps`.
        std::optional<std::size_t> hit;
        for (std::size_t i = 0; i < header.size(); ++i) {
            const std::string &name = header[i];
            const auto pos = name.rfind('_');
            if (pos != std::string::npos && name.compare(0, pos, want) == 0 && pos == want.size() &&
                log_unit_of(name))
                hit = i;
        }
        return hit;
    };
    std::string names;
    for (const std::string &f : header)
        names += (names.empty() ? "" : ", ") + f;
    if (opt.columns.empty()) {
        for (std::size_t i = 0; i < header.size(); ++i)
            if (!(L.time_col && i == L.time_index))
                L.data_index.push_back(i);
    } else {
        for (const std::string &want : opt.columns) {
            auto idx = find_column(want);
            if (!idx)
                throw InputError({path, header_line, 0, want},
                                 "no column '" + want + "' in the header (columns: " + names + ")");
            L.data_index.push_back(*idx);
        }
    }
    if (L.data_index.empty())
        throw InputError({path, header_line, 0, {}}, "no data column besides the time column");
    for (std::size_t i : L.data_index) {
        const std::string &name = header[i];
        auto u = log_unit_of(name);
        if (!u)
            throw InputError({path, header_line, header_col[i], name},
                             "column '" + name + "': no unit in the name; expected a suffix " +
                                 log_unit_suffixes());
        const auto pos = name.rfind('_');
        log.columns.push_back({name, name.substr(0, pos), *u, {}});
    }
    return L;
}

// Rows expected in the rest of a file of `size` bytes from the average length of the rows read
// so far (+10 %): the columns reserve that once instead of doubling (a doubling vector peaks at
// 3x its data while it copies).
std::size_t expected_rows(std::uint64_t size, std::uint64_t consumed, std::uint64_t row_bytes,
                          std::size_t rows) {
    if (rows == 0 || row_bytes == 0 || size <= consumed)
        return rows;
    const double per_row = static_cast<double>(row_bytes) / static_cast<double>(rows);
    const double more = static_cast<double>(size - consumed) / per_row;
    return rows + static_cast<std::size_t>(more * 1.1) + 1024;
}

// Appends `src` to `dst`, growing by a quarter when full (not doubling: see expected_rows).
void append(std::vector<double> &dst, const std::vector<double> &src) {
    if (dst.capacity() - dst.size() < src.size())
        reserve_huge(dst, std::max({dst.size() + src.size(), dst.capacity() + dst.capacity() / 4,
                                    std::size_t{4096}}));
    dst.insert(dst.end(), src.begin(), src.end());
}

// Line of each data row, kept as the rows where the line is not the previous row's + 1 (the first
// row, and each row after a comment, blank or skipped line): one entry for a plain log instead of
// an int per row.
class RowLines {
public:
    void add(std::size_t row, std::int64_t line) { jumps_.emplace_back(row, line); }
    std::int64_t line_of(std::size_t row) const {
        auto it = std::upper_bound(jumps_.begin(), jumps_.end(), row,
                                   [](std::size_t r, const auto &j) { return r < j.first; });
        if (it == jumps_.begin())
            return 0;
        --it;
        return it->second + static_cast<std::int64_t>(row - it->first);
    }

private:
    std::vector<std::pair<std::size_t, std::int64_t>> jumps_;
};

// Time-step checks and the sample rate (shared by the CSV and binary paths).
void finish_timing(SensorLog &log, const std::optional<TimeColumn> &time_col,
                   const std::vector<double> &time, const RowLines &time_line,
                   std::int64_t header_line_64, const SensorLogOptions &opt,
                   std::vector<InputError> &errors) {
    const std::string &path = log.path;
    const int header_line = location_line(header_line_64);
    auto add_error = [&](SourceLocation where, std::string msg) {
        if (errors.size() < kMaxErrors)
            errors.emplace_back(std::move(where), std::move(msg));
    };
    auto line_of = [&](std::size_t row) { return location_line(time_line.line_of(row)); };
    if (time_col) {
        // Steps are recomputed where needed (time[i + 1] - time[i], the same value each time)
        // rather than stored: one array of the log's length fewer.
        for (std::size_t i = 1; i < time.size(); ++i) {
            const double d = time[i] - time[i - 1];
            if (!(d > 0)) {
                add_error({path, line_of(i), 0, time_col->name},
                          "column '" + time_col->name + "': time " + fmt(time[i]) +
                              " s is not after the previous row's " + fmt(time[i - 1]) +
                              " s; time must increase strictly");
            }
        }
        if (!errors.empty())
            throw InputErrors(std::move(errors));
        double nominal;
        if (time_col->sample) {
            if (!opt.rate_hz)
                throw InputError({path, header_line, 0, time_col->name},
                                 "column '" + time_col->name + "' counts samples; give --rate HZ");
            nominal = 1.0;
        } else {
            std::vector<double> sorted(time.size() - 1);
            for (std::size_t i = 0; i + 1 < time.size(); ++i)
                sorted[i] = time[i + 1] - time[i];
            std::nth_element(sorted.begin(),
                             sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                             sorted.end());
            nominal = sorted[sorted.size() / 2];
            if (opt.rate_hz) {
                const double expect = 1.0 / *opt.rate_hz;
                if (std::abs(nominal - expect) > 0.01 * expect)
                    throw InputError({path, 0, 0, time_col->name},
                                     "--rate " + fmt(*opt.rate_hz) + " Hz (step " + fmt(expect) +
                                         " s) does not match the median time step " + fmt(nominal) +
                                         " s of column '" + time_col->name + "'");
            }
        }
        for (std::size_t i = 0; i + 1 < time.size(); ++i) {
            const double d = time[i + 1] - time[i];
            if (std::abs(d - nominal) > opt.gap_tolerance * nominal) {
                add_error(
                    {path, line_of(i + 1), 0, time_col->name},
                    "column '" + time_col->name + "': step " + fmt(d) +
                        " from the previous row; expected " + fmt(nominal) +
                        (d > nominal ? " (a gap: samples missing)" : " (samples too close)") +
                        "; Allan variance needs evenly spaced samples");
            }
        }
        if (!errors.empty())
            throw InputErrors(std::move(errors));
        log.time_column = time_col->name;
        log.rate_hz = time_col->sample ? *opt.rate_hz : 1.0 / nominal;
        if (opt.rate_hz)
            log.rate_hz = *opt.rate_hz;
    } else {
        if (!opt.rate_hz)
            throw InputError(
                {path, header_line, 0, {}},
                "the log has no time column (time_s, time, t, time_ms, sample); give --rate HZ");
        log.rate_hz = *opt.rate_hz;
    }
    if (opt.reserve_extra)
        for (LogColumn &c : log.columns)
            if (c.values.capacity() == c.values.size())
                c.values.reserve(c.values.size() + 1);
}

// ---- data rows -------------------------------------------------------------------------------
//
// The rows after the header are read in rounds of large blocks: each round is cut at line ends
// into pieces, the pieces are parsed (on the caller's executor, possibly concurrently) into
// arrays of their own, and the arrays are appended in file order. What a piece finds wrong is
// kept as events with piece-relative line numbers and replayed in order afterwards, so values,
// errors and their file:line:col are the same for any number of pieces. Memory: the log's
// values plus two rounds (pieces x block_bytes of text and their values each).

// How a data row is read: field k of the row goes to slot[k] (a data column, n_data for the
// time column, -1 for a field not used); a row needs `need` fields.
struct RowFormat {
    char delim = ',';
    std::size_t need = 0;
    std::size_t header_fields = 0;
    std::size_t n_data = 0;
    std::vector<std::ptrdiff_t> slot;
    std::vector<std::size_t> data_index;
    const std::vector<LogColumn> *columns = nullptr;
    const TimeColumn *time = nullptr; // nullptr: no time column
    std::size_t time_index = 0;
    std::size_t max_line = kMaxLineBytes;
};

// What a piece found, in file order: an error; a point where the sequential reader stops once
// kMaxErrors errors are known (after each row read by the general path); a line over the length
// cap, which ends the reading (as LineReader::next throws it, discarding the errors before).
struct PieceEvent {
    enum Kind { Error, StopCheck, TooLong } kind = Error;
    std::int64_t line = 0; // 1-based within the piece
    int column = 0;
    std::string field, message;
};

// Pieces are parsed concurrently and every row updates their vectors' ends: each piece, and each
// of its column vectors, has cache lines of its own (sharing them made two threads read ~2.5x
// slower than one).
struct alignas(64) PieceColumn {
    std::vector<double> v;
};

struct alignas(64) Piece {
    std::vector<PieceColumn> values; // per data column
    std::vector<double> time;                // seconds
    // (row, line) within the piece where a row's line is not the previous row's + 1.
    std::vector<std::pair<std::size_t, std::int64_t>> line_jumps;
    std::int64_t lines = 0;
    std::size_t rows = 0;
    std::size_t errors = 0;
    std::vector<PieceEvent> events;
};

// The usual row at p, parsed in place: fields 0 .. need-1 are plain numbers (spaces and tabs
// before them, blanks after them allowed) separated by the delimiter, the last one followed by
// the line end or a delimiter (fields after `need` are not read). Returns the start of the next
// line, or nullptr for anything else (the general path then reads the line and words the errors).
inline const char *fast_row(const RowFormat &F, const char *p, const char *const end,
                            double *row) {
    const char *const start = p;
    for (std::size_t k = 0; k < F.need; ++k) {
        const std::ptrdiff_t s = F.slot[k];
        if (s < 0) {
            while (p != end && *p != F.delim) {
                if (*p == '"' || *p == '\n')
                    return nullptr;
                ++p;
            }
            if (p == end)
                return nullptr; // `need` counts this field and at least one after it
            ++p;
            continue;
        }
        while (p != end && (*p == ' ' || *p == '\t'))
            ++p;
        double v;
        const char *q = parse_number_prefix(p, end, v);
        if (!q || !std::isfinite(v))
            return nullptr;
        while (q != end && *q != '\n' && csv_blank(*q))
            ++q;
        row[s] = v;
        if (k + 1 < F.need) {
            if (q == end || *q != F.delim)
                return nullptr;
            p = q + 1;
            continue;
        }
        if (q != end && *q != '\n') {
            if (*q != F.delim)
                return nullptr;
            q = static_cast<const char *>(std::memchr(q, '\n', static_cast<std::size_t>(end - q)));
            if (!q)
                q = end;
        }
        if (static_cast<std::size_t>(q - start) > F.max_line)
            return nullptr; // the general path reports it
        return q == end ? end : q + 1;
    }
    return nullptr; // need >= 1
}

void record_row(Piece &out, std::int64_t line, std::int64_t &last_line) {
    if (line != last_line + 1)
        out.line_jumps.emplace_back(out.rows, line);
    last_line = line;
    ++out.rows;
}

// Parses the lines of [p, end) (whole lines; the last may lack its '\n' at the end of the file).
void parse_piece(const RowFormat &F, const char *p, const char *const end, Piece &out) {
    out.values.resize(F.n_data);
    for (auto &v : out.values)
        v.v.clear();
    out.time.clear();
    out.line_jumps.clear();
    out.events.clear();
    out.lines = 0;
    out.rows = 0;
    out.errors = 0;
    std::vector<double> row(F.n_data + 1);
    std::vector<Field> fields;
    std::int64_t line = 0, last_line = -1;
    auto error = [&](int column, std::string field, std::string message) {
        ++out.errors;
        if (out.errors <= kMaxErrors) // more cannot be reported (the reader keeps kMaxErrors)
            out.events.push_back(
                {PieceEvent::Error, line, column, std::move(field), std::move(message)});
    };
    while (p < end) {
        ++line;
        if (const char *next = fast_row(F, p, end, row.data())) {
            if (F.time)
                out.time.push_back(row[F.n_data] * F.time->to_s);
            for (std::size_t c = 0; c < F.n_data; ++c)
                out.values[c].v.push_back(row[c]);
            record_row(out, line, last_line);
            p = next;
            continue;
        }
        // The general path: the line as LineReader::next returns it, then the checks of every
        // field with their messages.
        const auto *nl =
            static_cast<const char *>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
        std::string_view text(p, static_cast<std::size_t>((nl ? nl : end) - p));
        p = nl ? nl + 1 : end;
        if (!text.empty() && text.back() == '\r')
            text.remove_suffix(1);
        if (text.size() > F.max_line) {
            out.events.push_back({PieceEvent::TooLong, line, 1, {}, {}});
            break;
        }
        std::size_t k = 0;
        while (k < text.size() && (text[k] == ' ' || text[k] == '\t'))
            ++k;
        if (k == text.size() || text[k] == '#' || text[k] == '\r')
            continue;
        split_fields(text, F.delim, fields);
        if (fields.size() < F.need) {
            error(0, {},
                  "expected " + std::to_string(F.header_fields) + " fields, found " +
                      std::to_string(fields.size()));
            continue;
        }
        if (F.time) {
            double t;
            const Field f = unquote(fields[F.time_index]);
            if (!parse_double(f.text, t))
                error(f.column, F.time->name,
                      "column '" + F.time->name + "': cannot parse \"" + std::string(f.text) +
                          "\" as a finite number");
            else
                out.time.push_back(t * F.time->to_s);
        }
        for (std::size_t c = 0; c < F.n_data; ++c) {
            const Field f = unquote(fields[F.data_index[c]]);
            double v;
            const std::string &name = (*F.columns)[c].name;
            if (!parse_double(f.text, v)) {
                error(f.column, name,
                      "column '" + name + "': cannot parse \"" + std::string(f.text) +
                          "\" as a finite number");
                v = 0;
            }
            out.values[c].v.push_back(v);
        }
        record_row(out, line, last_line);
        if (out.events.empty() || out.events.back().kind != PieceEvent::StopCheck)
            out.events.push_back({PieceEvent::StopCheck, line, 0, {}, {}});
        if (out.errors >= kMaxErrors)
            break; // the reader stops here at the latest
    }
    out.lines = line;
}

SensorLog read_sensor_log_lines(LineReader &in, const std::string &path,
                                const SensorLogOptions &opt, std::uint64_t size) {
    SensorLog log;
    log.path = path;
    std::string_view line;
    std::vector<Field> fields;
    std::vector<std::string> header;
    std::vector<int> header_col;
    char delim = ',';
    std::int64_t header_line = 0;
    while (in.next(line)) {
        const std::string_view t = trim_view(line);
        if (t.empty() || t[0] == '#')
            continue;
        delim = detect_delimiter(line);
        split(line, delim, fields);
        for (const Field &f : fields) {
            header.emplace_back(f.text);
            header_col.push_back(f.column);
        }
        header_line = in.line_number();
        break;
    }
    if (header.empty())
        throw InputError({path, 0, 0, {}}, "no header row (expected e.g. 'time_s,gz_dps')");
    const LogLayout L = layout_of(header, header_col, path, header_line, opt, log);
    const auto &time_col = L.time_col;

    RowFormat F;
    F.delim = delim;
    F.header_fields = header.size();
    F.n_data = L.data_index.size();
    F.data_index = L.data_index;
    F.columns = &log.columns;
    F.time = time_col ? &*time_col : nullptr;
    F.time_index = L.time_index;
    F.max_line = in.max_line();
    F.need = std::max(time_col ? L.time_index : 0,
                      *std::max_element(L.data_index.begin(), L.data_index.end())) +
             1;
    F.slot.assign(F.need, -1);
    for (std::size_t c = 0; c < F.n_data; ++c)
        F.slot[L.data_index[c]] = static_cast<std::ptrdiff_t>(c);
    if (time_col)
        F.slot[L.time_index] = static_cast<std::ptrdiff_t>(F.n_data);

    std::vector<InputError> errors;
    auto add_error = [&](SourceLocation where, std::string msg) {
        if (errors.size() < kMaxErrors)
            errors.emplace_back(std::move(where), std::move(msg));
    };
    std::vector<double> time;
    RowLines row_lines;
    // More pieces than threads: the executor hands them out as threads come free, so the thread
    // that also reads the next round (task 0) costs the round little.
    // Memory stays bounded on a machine with many cores: at most 16 threads' worth of pieces,
    // and the pieces of a round share about 8 MiB (when that is less than block_bytes each).
    const unsigned threads = std::clamp(opt.parallelism, 1u, 16u);
    const std::size_t n_pieces = threads == 1 ? 1 : 4 * std::size_t{threads};
    const std::size_t block =
        std::max<std::size_t>(1, std::min(opt.block_bytes, (std::size_t{8} << 20) / n_pieces));
    const std::size_t round_bytes = n_pieces * block;
    const ForEach &for_each = opt.for_each ? opt.for_each : ForEach(for_each_in_order);
    // Two rounds in turn: while the pieces of one are parsed, task 0 appends the values of the
    // one before (already checked) and reads the text of the one after.
    struct Round {
        std::unique_ptr<char[]> buf;
        std::size_t cap = 0, have = 0;
        std::vector<Piece> pieces;
        std::vector<std::size_t> cut;
        bool pending = false; // merged, values not appended yet
    };
    Round rounds[2];
    for (Round &r : rounds) {
        r.pieces.resize(n_pieces);
        r.cut.resize(n_pieces + 1);
    }
    bool eof = false;
    auto reserve = [](Round &r, std::size_t want, bool keep) {
        if (r.cap >= want)
            return;
        const std::size_t grown_cap = std::max(want + (want >> 4), r.cap + r.cap / 2);
        std::unique_ptr<char[]> grown(new char[grown_cap]);
        if (keep && r.have)
            std::memcpy(grown.get(), r.buf.get(), r.have);
        r.buf = std::move(grown);
        r.cap = grown_cap;
    };
    // Reads into r until it holds `want` bytes or the input has ended.
    auto fill = [&](Round &r, std::size_t want) {
        reserve(r, want, true);
        while (r.have < want && !eof) {
            const std::size_t got = in.read_raw(r.buf.get() + r.have, want - r.have);
            eof = got == 0;
            r.have += got;
        }
    };
    auto append_values = [&](Round &r) {
        for (const Piece &P : r.pieces) {
            for (std::size_t c = 0; c < F.n_data; ++c)
                append(log.columns[c].values, P.values[c].v);
            if (time_col)
                append(time, P.time);
        }
        r.pending = false;
    };
    bool reserved = size == 0, stop = false;
    std::int64_t base_line = header_line; // lines before the round
    std::uint64_t data_bytes = 0;         // bytes of the rounds before
    int cur = 0;
    fill(rounds[0], round_bytes);
    for (;;) {
        Round &R = rounds[cur], &next = rounds[1 - cur];
        // Whole lines only (all of it at the end of the input). A line longer than a round is
        // read on in doubling steps (not scanned again per round), up to the cap.
        std::size_t usable = R.have;
        while (!eof) {
            if (const auto *nl = static_cast<const char *>(::memrchr(R.buf.get(), '\n', R.have))) {
                usable = static_cast<std::size_t>(nl - R.buf.get()) + 1;
                break;
            }
            if (R.have > F.max_line + 1)
                throw line_too_long(path, base_line + 1, F.max_line);
            fill(R, R.have + std::max(round_bytes, R.have));
            usable = R.have;
        }
        if (usable == 0)
            break;
        R.cut[0] = 0;
        for (std::size_t k = 1; k < n_pieces; ++k) {
            const std::size_t from = std::max(R.cut[k - 1], usable / n_pieces * k);
            const auto *nl = from < usable ? static_cast<const char *>(std::memchr(
                                                 R.buf.get() + from, '\n', usable - from))
                                           : nullptr;
            R.cut[k] = nl ? static_cast<std::size_t>(nl - R.buf.get()) + 1 : usable;
        }
        R.cut[n_pieces] = usable;
        // The partial last line starts the next round.
        const std::size_t carry = R.have - usable;
        reserve(next, carry + round_bytes, false);
        std::memcpy(next.buf.get(), R.buf.get() + usable, carry);
        next.have = carry;
        const bool more = !eof;
        const char *const text = R.buf.get();
        for_each(n_pieces + 1, [&](std::size_t task) {
            if (task == 0) {
                if (next.pending)
                    append_values(next);
                if (more)
                    fill(next, carry + round_bytes);
                return;
            }
            const std::size_t k = task - 1;
            parse_piece(F, text + R.cut[k], text + R.cut[k + 1], R.pieces[k]);
        });
        for (std::size_t k = 0; k < n_pieces && !stop; ++k) {
            const Piece &P = R.pieces[k];
            for (const PieceEvent &ev : P.events) {
                if (ev.kind == PieceEvent::Error) {
                    add_error({path, location_line(base_line + ev.line), ev.column, ev.field},
                              ev.message);
                } else if (ev.kind == PieceEvent::StopCheck) {
                    if (errors.size() >= kMaxErrors) {
                        stop = true;
                        break;
                    }
                } else {
                    throw line_too_long(path, base_line + ev.line, F.max_line);
                }
            }
            if (stop)
                break;
            if (!reserved && P.rows > 0) {
                // Rows expected in the file from the first piece's average (see expected_rows).
                reserved = true;
                const std::size_t rows =
                    static_cast<std::size_t>(log.rows) +
                    expected_rows(size, data_bytes + R.cut[k + 1], R.cut[k + 1] - R.cut[k],
                                  P.rows);
                for (LogColumn &c : log.columns)
                    reserve_huge(c.values, rows);
                if (time_col)
                    reserve_huge(time, rows);
            }
            for (const auto &[r, l] : P.line_jumps)
                row_lines.add(static_cast<std::size_t>(log.rows) + r, base_line + l);
            log.rows += static_cast<std::int64_t>(P.rows);
            base_line += P.lines;
        }
        if (stop)
            break;
        R.pending = true;
        data_bytes += usable;
        if (!more && carry == 0)
            break;
        cur = 1 - cur;
    }
    if (!stop) // the values of the last rounds, in order
        for (Round *r : {&rounds[1 - cur], &rounds[cur]})
            if (r->pending)
                append_values(*r);
    if (in.bad())
        add_error({path, location_line(base_line), 0, {}}, "read error");
    if (!errors.empty())
        throw InputErrors(std::move(errors));
    if (log.rows < 2)
        throw InputError({path, 0, 0, {}},
                         "the log has " + std::to_string(log.rows) + " data rows; need at least 2");
    finish_timing(log, time_col, time, row_lines, header_line, opt, errors);
    return log;
}

} // namespace

SensorLog read_sensor_log(std::istream &in, const std::string &path, const SensorLogOptions &opt) {
    LineReader reader(in, path);
    return read_sensor_log_lines(reader, path, opt, 0);
}

SensorLog read_sensor_log(const std::string &path, const SensorLogOptions &opt) {
    auto reader = LineReader::open(path, "cannot open the file");
    return read_sensor_log_lines(*reader, path, opt, regular_file_size(path));
}

// ---- calibration -----------------------------------------------------------------------------

namespace {

CalibrationLog read_calibration_lines(LineReader &in, const std::string &path) {
    CalibrationLog log;
    log.path = path;
    std::string_view line;
    int line_no = 0;
    std::vector<Field> header;
    char delim = ',';
    int header_line = 0;
    std::vector<InputError> errors;
    auto add_error = [&](SourceLocation where, std::string msg) {
        if (errors.size() < kMaxErrors)
            errors.emplace_back(std::move(where), std::move(msg));
    };
    while (in.next(line)) {
        line_no = location_line(in.line_number());
        const std::string t = trim(line);
        if (t.empty())
            continue;
        if (t[0] == '#') {
            // "# key: value" metadata.
            const auto colon = t.find(':');
            if (colon == std::string::npos)
                continue;
            const std::string key = lower(trim(t.substr(1, colon - 1)));
            const std::string val = trim(t.substr(colon + 1));
            double v;
            if (key == "rate_dps" || key == "gravity_g") {
                if (!parse_double(val, v) || v <= 0) {
                    add_error({path, line_no, 0, key},
                              key + " = \"" + val + "\"; must be a number > 0");
                    continue;
                }
                (key == "rate_dps" ? log.rate_dps : log.gravity_g) = v;
            }
            continue;
        }
        delim = detect_delimiter(line);
        split(line, delim, header);
        header_line = line_no;
        break;
    }
    if (header.empty())
        throw InputError({path, 0, 0, {}},
                         "no header row (expected 'sensor,axis,direction,x,y,z')");
    auto col = [&](std::initializer_list<const char *> names) -> std::optional<std::size_t> {
        for (std::size_t i = 0; i < header.size(); ++i) {
            std::string h = lower(std::string(header[i].text));
            const auto pos = h.rfind('_');
            const std::string base = pos == std::string::npos ? h : h.substr(0, pos);
            for (const char *n : names)
                if (h == n || base == n)
                    return i;
        }
        return std::nullopt;
    };
    const auto c_sensor = col({"sensor"}), c_axis = col({"axis"}),
               c_dir = col({"direction", "sign"});
    const auto c_x = col({"x", "out_x"}), c_y = col({"y", "out_y"}), c_z = col({"z", "out_z"});
    if (!c_sensor || !c_axis || !c_dir || !c_x || !c_y || !c_z)
        throw InputError({path, header_line, 0, {}},
                         "header must have columns sensor, axis, direction, x, y, z");
    const std::size_t need = std::max({*c_sensor, *c_axis, *c_dir, *c_x, *c_y, *c_z}) + 1;
    // The header's fields view `line`, which the data rows overwrite: keep the names.
    std::vector<std::string> names;
    for (const auto &h : header)
        names.emplace_back(h.text);
    const std::size_t n_columns = header.size();
    header.clear();
    std::vector<Field> f;
    while (in.next(line)) {
        line_no = location_line(in.line_number());
        const std::string_view t = trim_view(line);
        if (t.empty() || t[0] == '#')
            continue;
        split(line, delim, f);
        if (f.size() < need) {
            add_error({path, line_no, 0, {}}, "expected " + std::to_string(n_columns) +
                                                  " fields, found " + std::to_string(f.size()));
            continue;
        }
        CalibrationSample s;
        s.line = line_no;
        const std::string sensor = lower(std::string(f[*c_sensor].text));
        if (sensor == "gyro" || sensor == "gyroscope")
            s.gyro = true;
        else if (sensor == "accel" || sensor == "accelerometer" || sensor == "acc")
            s.gyro = false;
        else
            add_error({path, line_no, f[*c_sensor].column, "sensor"},
                      "sensor \"" + sensor + "\"; must be gyro or accel");
        const std::string axis = lower(std::string(f[*c_axis].text));
        if (axis == "x")
            s.axis = 0;
        else if (axis == "y")
            s.axis = 1;
        else if (axis == "z")
            s.axis = 2;
        else
            add_error({path, line_no, f[*c_axis].column, "axis"},
                      "axis \"" + axis + "\"; must be x, y or z");
        const std::string dir = lower(std::string(f[*c_dir].text));
        if (dir == "+" || dir == "+1" || dir == "1" || dir == "p" || dir == "pos" || dir == "a")
            s.sign = +1;
        else if (dir == "-" || dir == "-1" || dir == "n" || dir == "neg" || dir == "b")
            s.sign = -1;
        else
            add_error({path, line_no, f[*c_dir].column, "direction"},
                      "direction \"" + dir + "\"; must be + or -");
        const std::size_t cs[3] = {*c_x, *c_y, *c_z};
        for (int k = 0; k < 3; ++k) {
            if (!parse_double(f[cs[k]].text, s.out[k]))
                add_error({path, line_no, f[cs[k]].column, names[cs[k]]},
                          "column '" + names[cs[k]] + "': cannot parse \"" +
                              std::string(f[cs[k]].text) + "\" as a finite number");
        }
        log.samples.push_back(s);
    }
    if (!errors.empty())
        throw InputErrors(std::move(errors));
    if (log.samples.empty())
        throw InputError({path, 0, 0, {}}, "no calibration rows");
    return log;
}

} // namespace

CalibrationLog read_calibration_log(std::istream &in, const std::string &path) {
    LineReader reader(in, path);
    return read_calibration_lines(reader, path);
}

CalibrationLog read_calibration_log(const std::string &path) {
    auto reader = LineReader::open(path, "cannot open the file");
    return read_calibration_lines(*reader, path);
}

// ---- datasheet -------------------------------------------------------------------------------

namespace {

void emit_value(YAML::Emitter &e, const char *key, const std::optional<DatasheetValue> &v) {
    if (!v)
        return;
    e << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginMap;
    e << YAML::Key << "value" << YAML::Value << YAML::Precision(6) << v->value;
    e << YAML::Key << "unit" << YAML::Value << v->unit;
    e << YAML::EndMap;
    if (!v->comment.empty())
        e << YAML::Comment(v->comment);
}

// A figure `eou model from-datasheet` cannot turn into a term as it stands (rate random walk:
// the engine has no t^(3/2) recurrence; velocity random walk: needs the tool's stop time) is
// kept as a comment, so the file stays loadable and the measurement stays visible.
void emit_measured_only(YAML::Emitter &e, const char *key, const std::optional<DatasheetValue> &v,
                        const char *why) {
    if (!v)
        return;
    std::ostringstream c;
    c << "measured " << key << " = " << v->value << " " << v->unit;
    if (!v->comment.empty())
        c << " (" << v->comment << ")";
    c << "; " << why << " (docs/datasheet.md)";
    e << YAML::Newline << YAML::Comment(c.str());
}

} // namespace

void write_datasheet(std::ostream &out, const Datasheet &d) {
    YAML::Emitter e;
    e << YAML::BeginMap;
    e << YAML::Key << "datasheet_format" << YAML::Value << 1;
    e << YAML::Key << "sensor" << YAML::Value << YAML::Flow << YAML::BeginMap;
    if (!d.name.empty())
        e << YAML::Key << "name" << YAML::Value << YAML::DoubleQuoted << d.name;
    if (!d.vendor.empty())
        e << YAML::Key << "vendor" << YAML::Value << YAML::DoubleQuoted << d.vendor;
    if (!d.source.empty())
        e << YAML::Key << "source" << YAML::Value << YAML::DoubleQuoted << d.source;
    e << YAML::EndMap;
    const char *rrw_why = "not a datasheet quantity: eou models no rate-random-walk growth";
    const char *vrw_why = "add it as accelerometer.velocity_random_walk together with "
                          "deployment.stop_time to model it";
    const bool gyro = d.gyro_arw || d.gyro_bias_instability || d.gyro_bias ||
                      d.gyro_misalignment || d.gyro_scale_factor;
    if (!gyro)
        emit_measured_only(e, "gyro rate_random_walk", d.gyro_rrw, rrw_why);
    if (gyro) {
        e << YAML::Key << "gyro" << YAML::Value << YAML::BeginMap;
        emit_value(e, "angle_random_walk", d.gyro_arw);
        emit_value(e, "bias_instability", d.gyro_bias_instability);
        emit_measured_only(e, "rate_random_walk", d.gyro_rrw, rrw_why);
        emit_value(e, "bias", d.gyro_bias);
        emit_value(e, "misalignment", d.gyro_misalignment);
        emit_value(e, "scale_factor", d.gyro_scale_factor);
        e << YAML::EndMap;
    }
    const bool acc = d.acc_bias_instability || d.acc_bias || d.acc_misalignment ||
                     d.acc_scale_factor;
    if (!acc)
        emit_measured_only(e, "accelerometer velocity_random_walk", d.acc_vrw, vrw_why);
    if (acc) {
        e << YAML::Key << "accelerometer" << YAML::Value << YAML::BeginMap;
        emit_measured_only(e, "velocity_random_walk", d.acc_vrw, vrw_why);
        emit_value(e, "bias_instability", d.acc_bias_instability);
        emit_value(e, "bias", d.acc_bias);
        emit_value(e, "misalignment", d.acc_misalignment);
        emit_value(e, "scale_factor", d.acc_scale_factor);
        e << YAML::EndMap;
    }
    e << YAML::EndMap;
    if (!e.good())
        throw InternalError("datasheet YAML emitter: " + e.GetLastError());
    out << e.c_str() << '\n';
}

} // namespace eou::io
