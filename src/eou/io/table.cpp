#include "eou/io/table.hpp"

#include "eou/error.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>

namespace eou::io {

Format parse_format(std::string_view name) {
    if (name == "csv") return Format::Csv;
    if (name == "md" || name == "markdown") return Format::Markdown;
    if (name == "json") return Format::Json;
    throw Error("unknown output format '" + std::string(name) + "'; expected csv, md or json");
}

std::vector<std::string> split_list(std::string_view text) {
    std::vector<std::string> out;
    std::size_t start = 0;
    while (start <= text.size()) {
        std::size_t end = text.find(',', start);
        if (end == std::string_view::npos) end = text.size();
        std::string_view f = text.substr(start, end - start);
        while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
        while (!f.empty() && (f.back() == ' ' || f.back() == '\t')) f.remove_suffix(1);
        if (!f.empty()) out.emplace_back(f);
        start = end + 1;
    }
    return out;
}

namespace {

std::string lower_text(std::string_view s) {
    std::string o(s);
    for (char& c : o) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return o;
}

// Exact powers of ten representable in a double.
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

double scale_pow10(double a, int p) {
    while (p > 22) {
        a *= 1e22;
        p -= 22;
    }
    while (p < -22) {
        a /= 1e22;
        p += 22;
    }
    return p >= 0 ? a * kPow10[p] : a / kPow10[-p];
}

} // namespace

namespace {

// 10^i for i in [-kPowOffset, kPowOffset] (the nearest doubles): the decimal exponent of a
// value in one comparison.
constexpr int kPowOffset = 30;
constexpr double kPow10Signed[] = {
    1e-30, 1e-29, 1e-28, 1e-27, 1e-26, 1e-25, 1e-24, 1e-23, 1e-22, 1e-21, 1e-20, 1e-19, 1e-18,
    1e-17, 1e-16, 1e-15, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9,  1e-8,  1e-7,  1e-6,  1e-5,
    1e-4,  1e-3,  1e-2,  1e-1,  1e0,   1e1,   1e2,   1e3,   1e4,   1e5,   1e6,   1e7,   1e8,
    1e9,   1e10,  1e11,  1e12,  1e13,  1e14,  1e15,  1e16,  1e17,  1e18,  1e19,  1e20,  1e21,
    1e22,  1e23,  1e24,  1e25,  1e26,  1e27,  1e28,  1e29,  1e30};

// 10^i, i = 0 .. 16.
constexpr std::uint64_t kPow10Int[] = {1ull,
                                       10ull,
                                       100ull,
                                       1000ull,
                                       10000ull,
                                       100000ull,
                                       1000000ull,
                                       10000000ull,
                                       100000000ull,
                                       1000000000ull,
                                       10000000000ull,
                                       100000000000ull,
                                       1000000000000ull,
                                       10000000000000ull,
                                       100000000000000ull,
                                       1000000000000000ull,
                                       10000000000000000ull};

// "00" .. "99".
constexpr char kDigitPairs[] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                               "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                               "8081828384858687888990919293949596979899";

// The 8 decimal digits of v (v < 10^8, leading zeros kept) at d, two at a time, in 32-bit
// arithmetic.
inline void put_8_digits(char* d, std::uint32_t v) {
    const std::uint32_t hi = v / 10000, lo = v % 10000;
    std::memcpy(d, kDigitPairs + 2 * (hi / 100), 2);
    std::memcpy(d + 2, kDigitPairs + 2 * (hi % 100), 2);
    std::memcpy(d + 4, kDigitPairs + 2 * (lo / 100), 2);
    std::memcpy(d + 6, kDigitPairs + 2 * (lo % 100), 2);
}

[[gnu::noinline, gnu::cold]] char* to_chars_general(char* p, double value, int digits) {
    char* const end = p + 40;
    return std::to_chars(p, end, value, std::chars_format::general, digits).ptr;
}

// printf("%.*g") semantics, exact: a fast path scales the value to a `digits`-digit integer,
// and values within ~1e-13 of a rounding half go to std::to_chars, so every output equals
// correctly rounded decimal (table_test.cpp: 18 M values incl. ties, subnormals, -0). About
// 3x faster than to_chars at 10 digits. Needs 48 bytes of room at p (writes past the number
// but returns its end).
char* format_number(char* p, double value, int digits) {
    if (!std::isfinite(value)) {
        const char* t = std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
        while (*t) *p++ = *t++;
        return p;
    }
    if (value == 0.0) {
        *p++ = '0'; // no "-0"
        return p;
    }
    if (digits < 1 || digits > 15) return to_chars_general(p, value, digits);
    const double a = std::fabs(value);
    std::uint64_t bits;
    std::memcpy(&bits, &a, sizeof bits);
    const int biased = static_cast<int>(bits >> 52);
    if (biased == 0) return to_chars_general(p, value, digits); // subnormal
    const int b2 = biased - 1022; // a = f 2^b2, f in [0.5, 1)
    // floor(log10 a) is e or e + 1 with e = floor((b2 - 1) log10 2) (|b2| < 2000).
    int e = ((b2 - 1) * 78913) >> 18;
    if (e + 1 >= -kPowOffset && e + 1 <= kPowOffset && a >= kPow10Signed[e + 1 + kPowOffset]) ++e;
    const std::uint64_t lo = kPow10Int[digits - 1], hi = kPow10Int[digits];
    // Scaled values are below 1e16, so the integer part and fraction are exact.
    // Exact like printf: with |digits - 1 - e| <= 22 the scaling is one correctly rounded
    // multiplication or division (relative error below 1.2e-16; beyond, scale_pow10's chain
    // stays below ~4e-15), so the digits of x are those of the exact value unless x lies within
    // x * 1e-13 of a half (at any exponent tried: a carry into a new digit is decided there
    // too). Those (about 1 value in 5000 at 10 digits, every value from 13 digits up) go to the
    // correctly rounded std::to_chars.
    bool near_half = false;
    auto scaled = [&](int ex) {
        const double x = scale_pow10(a, digits - 1 - ex);
        const auto t = static_cast<std::int64_t>(x); // signed: one instruction each way
        const double frac = x - static_cast<double>(t);
        near_half = near_half || std::fabs(frac - 0.5) <= x * 1e-13;
        return static_cast<std::uint64_t>(t) + (frac >= 0.5 ? 1u : 0u);
    };
    std::uint64_t m = scaled(e);
    for (int guard = 0; guard < 3 && (m < lo || m >= hi); ++guard) {
        e += m < lo ? -1 : 1; // a power of ten inexact in the table, or rounding carried
        m = scaled(e);
    }
    if (near_half) return to_chars_general(p, value, digits);
    if (m >= hi) m = lo; // 9.99...95 rounded up at the new exponent: exactly 10^(digits-1)
    if (value < 0) *p++ = '-';
    // The 16 digits of m (m < 10^15) with leading zeros at buf; its `digits` significant ones
    // from d on. They go to p by fixed-size copies (the slack past the digits is overwritten
    // or not counted): no byte loops of variable length.
    char buf[48];
    if (digits <= 8) {
        put_8_digits(buf + 8, static_cast<std::uint32_t>(m));
    } else {
        const auto upper = static_cast<std::uint32_t>(m / 100000000u); // digits - 8 of them
        if (digits <= 10) std::memcpy(buf + 6, kDigitPairs + 2 * upper, 2);
        else put_8_digits(buf, upper);
        put_8_digits(buf + 8, static_cast<std::uint32_t>(m - upper * std::uint64_t{100000000u}));
    }
    const char* const d = buf + 16 - digits;
    int nd = digits;
    while (nd > 1 && d[nd - 1] == '0') --nd; // %g strips trailing zeros
    if (e < -4 || e >= digits) {
        p[0] = d[0];
        p[1] = '.';
        std::memcpy(p + 2, d + 1, 16);
        p += nd > 1 ? nd + 1 : 1;
        *p++ = 'e';
        *p++ = e < 0 ? '-' : '+';
        const int ae = e < 0 ? -e : e;
        if (ae >= 100) *p++ = static_cast<char>('0' + ae / 100);
        *p++ = kDigitPairs[2 * (ae % 100)];
        *p++ = kDigitPairs[2 * (ae % 100) + 1];
    } else if (e >= 0) {
        if (nd <= e + 1) {
            std::memcpy(p, d, 16);
            std::memset(p + nd, '0', 16);
            p += e + 1;
        } else {
            std::memcpy(p, d, 16);
            p += e + 1;
            *p++ = '.';
            std::memcpy(p, d + e + 1, 16);
            p += nd - e - 1;
        }
    } else {
        std::memcpy(p, "0.000000", 8);
        p += 1 - e;
        std::memcpy(p, d, 16);
        p += nd;
    }
    return p;
}

} // namespace

void append_number(std::string& out, double value, int digits) {
    char buf[64];
    out.append(buf, static_cast<std::size_t>(format_number(buf, value, digits) - buf));
}

namespace {

// Control characters (C0 except tab, and DEL) written visibly: \n, \r, \xHH. Header lines
// (CSV "# ", Markdown title and comments) and Markdown cells are one line each, so a name
// carrying a newline (a model short_name, a file name) cannot start an unmarked line.
bool is_control(char ch) {
    const auto u = static_cast<unsigned char>(ch);
    return (u < 0x20 && ch != '\t') || u == 0x7f;
}

void append_line_safe(std::string& out, std::string_view s) {
    for (char ch : s) {
        if (!is_control(ch)) {
            out += ch;
        } else if (ch == '\n') {
            out += "\\n";
        } else if (ch == '\r') {
            out += "\\r";
        } else {
            static constexpr char kHex[] = "0123456789abcdef";
            const auto u = static_cast<unsigned char>(ch);
            out += "\\x";
            out += kHex[u >> 4];
            out += kHex[u & 0xf];
        }
    }
}

} // namespace

std::string line_safe(std::string_view s) {
    std::string out;
    out.reserve(s.size());
    append_line_safe(out, s);
    return out;
}

namespace {

// RFC 4180: a field holding a comma, a double quote, CR or LF is quoted, quotes doubled.
void append_csv(std::string& out, std::string_view s) {
    // (A plain loop: find_first_of calls memchr once per character of s.)
    bool plain = true;
    for (const char ch : s) plain = plain && ch != ',' && ch != '"' && ch != '\n' && ch != '\r';
    if (plain) {
        out.append(s);
        return;
    }
    out += '"';
    for (char ch : s) {
        if (ch == '"') out += '"';
        out += ch;
    }
    out += '"';
}

void append_md(std::string& out, std::string_view s) {
    for (std::size_t i = 0; i < s.size(); ++i) {
        const char ch = s[i];
        if (ch == '|') {
            out += "\\|";
        } else if (is_control(ch)) {
            append_line_safe(out, s.substr(i, 1));
        } else {
            out += ch;
        }
    }
}

// JSON text of a string or number exactly as nlohmann::json::dump writes it.
// Control characters come out as \uXXXX; bytes that are not UTF-8 are replaced by U+FFFD, so
// the document is valid JSON whatever the bytes of a name.
std::string json_text(const std::string& s) {
    return nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

constexpr std::size_t kFlushBytes = 1u << 16;

} // namespace

TableWriter::TableWriter(std::ostream& out, Format format, const std::vector<std::string>& comments,
                         std::vector<std::string> columns, Options options)
    : out_(out), format_(format), columns_(std::move(columns)), options_(std::move(options)) {
    out_columns_ = columns_.size();
    std::vector<std::string> shown = columns_;
    if (!options_.select.empty()) {
        auto index_of = [&](const std::string& name) -> std::size_t {
            for (std::size_t i = 0; i < columns_.size(); ++i)
                if (lower_text(columns_[i]) == lower_text(name)) return i;
            return columns_.size();
        };
        for (const std::string& want : options_.select) {
            std::vector<std::string> names{want};
            for (const auto& [alias, targets] : options_.aliases)
                if (lower_text(alias) == lower_text(want) && index_of(want) == columns_.size())
                    names = targets;
            for (const std::string& n : names) {
                const std::size_t i = index_of(n);
                if (i == columns_.size()) {
                    std::string all;
                    for (const auto& c : columns_) all += (all.empty() ? "" : ", ") + c;
                    std::string al;
                    for (const auto& a : options_.aliases) al += (al.empty() ? "" : ", ") + a.first;
                    throw Error("--columns: unknown column '" + want + "'; expected some of " + all +
                                (al.empty() ? std::string() : " or the short names " + al));
                }
                pick_.push_back(i);
            }
        }
        shown.clear();
        for (std::size_t i : pick_) shown.push_back(columns_[i]);
        out_columns_ = pick_.size();
        slots_.resize(columns_.size());
    }
    switch (format_) {
    case Format::Csv:
        for (const auto& c : comments) {
            buf_ += "# ";
            append_line_safe(buf_, c);
            buf_ += '\n';
        }
        for (std::size_t i = 0; i < shown.size(); ++i) {
            if (i) buf_ += ',';
            append_csv(buf_, shown[i]);
        }
        buf_ += '\n';
        break;
    case Format::Markdown:
        if (!options_.title.empty()) {
            buf_ += "## ";
            append_md(buf_, options_.title);
            buf_ += "\n\n";
        }
        for (const auto& c : comments) {
            buf_ += "- ";
            append_md(buf_, c);
            buf_ += '\n';
        }
        if (!comments.empty()) buf_ += '\n';
        buf_ += '|';
        for (const auto& c : shown) {
            buf_ += ' ';
            append_md(buf_, c);
            buf_ += " |";
        }
        buf_ += "\n|";
        for (std::size_t i = 0; i < shown.size(); ++i) buf_ += "---|";
        buf_ += '\n';
        break;
    case Format::Json: {
        buf_ += "{\n";
        if (!options_.title.empty()) buf_ += "  \"title\": " + json_text(options_.title) + ",\n";
        auto array = [&](const char* key, const std::vector<std::string>& v) {
            buf_ += std::string("  \"") + key + "\": ";
            if (v.empty()) {
                buf_ += "[]";
                return;
            }
            buf_ += '[';
            for (std::size_t i = 0; i < v.size(); ++i) buf_ += (i ? ",\n    " : "\n    ") + json_text(v[i]);
            buf_ += "\n  ]";
        };
        array("meta", comments);
        buf_ += ",\n";
        array("columns", shown);
        buf_ += ",\n  \"rows\": [";
        for (const auto& c : shown) json_keys_.push_back("\n      " + json_text(c) + ": ");
        break;
    }
    }
    complete_ = buf_.size();
}

void TableWriter::begin_row() {
    field_ = 0;
    if (format_ == Format::Markdown) buf_ += '|';
    else if (format_ == Format::Json) buf_ += rows_ ? ",\n    {" : "\n    {";
}

// Separator before a cell; false when the cell is beyond the columns (JSON drops it).
// Not used with a selection (cells go to slots_, framed at end_row).
void TableWriter::start_cell() {
    if (format_ == Format::Csv && field_ > 0) buf_ += ',';
    else if (format_ == Format::Markdown) buf_ += ' ';
    else if (format_ == Format::Json && field_ < columns_.size()) {
        if (field_ > 0) buf_ += ',';
        buf_ += json_keys_[field_];
    }
}

void TableWriter::raw_cell(std::string_view text, bool quote_csv) {
    if (!pick_.empty()) {
        if (field_ < slots_.size()) {
            std::string& slot = slots_[field_];
            slot.clear();
            if (format_ == Format::Csv) {
                if (quote_csv) append_csv(slot, text);
                else slot.append(text);
            } else if (format_ == Format::Markdown) {
                append_md(slot, text);
            } else {
                slot.append(text);
            }
        }
        ++field_;
        return;
    }
    start_cell();
    if (format_ == Format::Csv) {
        if (quote_csv) append_csv(buf_, text);
        else buf_.append(text);
    } else if (format_ == Format::Markdown) {
        append_md(buf_, text);
        buf_ += " |";
    } else if (field_ < columns_.size()) {
        buf_.append(text);
    }
    ++field_;
}

void TableWriter::number(double v) {
    if (!std::isfinite(v)) {
        if (options_.reject_non_finite)
            throw NumericError("non-finite value in column '" +
                               (field_ < columns_.size() ? columns_[field_] : std::string("?")) + "'");
        if (format_ == Format::Json) return raw_cell("null", false);
    }
    if (format_ == Format::Csv && pick_.empty()) { // the hot path of `eou run`: straight into the buffer
        char cell[64];
        char* p = cell;
        if (field_ > 0) *p++ = ',';
        p = format_number(p, v, options_.significant_digits);
        buf_.append(cell, static_cast<std::size_t>(p - cell));
        ++field_;
        return;
    }
    scratch_.clear();
    append_number(scratch_, v, options_.significant_digits);
    if (format_ == Format::Json) {
        // Rounded to the table's digits, then written as nlohmann::json writes a double.
        const double r = std::strtod(scratch_.c_str(), nullptr);
        return raw_cell(nlohmann::json(r).dump(), false);
    }
    raw_cell(scratch_, false);
}

TableWriter::Formatted TableWriter::format(double v) const {
    Formatted f;
    f.value = v;
    if (format_ == Format::Csv && pick_.empty() && std::isfinite(v))
        f.size = static_cast<std::uint8_t>(format_number(f.text, v, options_.significant_digits) - f.text);
    return f;
}

void TableWriter::number(const Formatted& f) {
    if (f.size == 0 || format_ != Format::Csv || !pick_.empty()) return number(f.value);
    if (field_ > 0) buf_ += ',';
    buf_.append(f.text, f.size);
    ++field_;
}

void TableWriter::numbers(const double* v, std::size_t n) {
    if (format_ != Format::Csv || !pick_.empty()) {
        for (std::size_t i = 0; i < n; ++i) number(v[i]);
        return;
    }
    constexpr std::size_t kChunk = 16; // cells formatted into `cells`, then one append
    char cells[kChunk * 64];
    for (std::size_t i = 0; i < n;) {
        char* p = cells;
        for (const std::size_t stop = std::min(n, i + kChunk); i < stop; ++i) {
            if (!std::isfinite(v[i])) { // written (or refused) by number(), in order
                buf_.append(cells, static_cast<std::size_t>(p - cells));
                p = cells;
                number(v[i]);
                continue;
            }
            if (field_ > 0) *p++ = ',';
            p = format_number(p, v[i], options_.significant_digits);
            ++field_;
        }
        buf_.append(cells, static_cast<std::size_t>(p - cells));
    }
}

void TableWriter::integer(std::int64_t v) {
    scratch_ = std::to_string(v);
    raw_cell(scratch_, false);
}

void TableWriter::text(const std::string& s) {
    if (format_ == Format::Json) return raw_cell(json_text(s), false);
    raw_cell(s, true);
}

void TableWriter::empty() { raw_cell(format_ == Format::Json ? "null" : "", false); }

void TableWriter::cell(const Cell& c) {
    if (std::holds_alternative<double>(c)) number(std::get<double>(c));
    else if (std::holds_alternative<std::int64_t>(c)) integer(std::get<std::int64_t>(c));
    else if (std::holds_alternative<std::string>(c)) text(std::get<std::string>(c));
    else empty();
}

void TableWriter::end_row() {
    if (!pick_.empty()) {
        for (std::size_t k = 0; k < pick_.size(); ++k) {
            const std::size_t i = pick_[k];
            const std::string_view cell = i < field_ ? std::string_view(slots_[i]) : std::string_view();
            if (format_ == Format::Csv) {
                if (k) buf_ += ',';
                buf_.append(cell);
            } else if (format_ == Format::Markdown) {
                buf_ += ' ';
                buf_.append(cell);
                buf_ += " |";
            } else {
                if (k) buf_ += ',';
                buf_ += json_keys_[k];
                buf_.append(i < field_ ? cell : std::string_view("null"));
            }
        }
        field_ = pick_.size();
    }
    if (format_ == Format::Json) buf_ += std::min(field_, out_columns_) ? "\n    }" : "}";
    else buf_ += '\n';
    ++rows_;
    complete_ = buf_.size();
    if (part_) row_ends_.push_back(complete_);
    else if (buf_.size() > kFlushBytes) flush();
}

TableWriter TableWriter::part() const {
    TableWriter w(*this);
    w.buf_.clear();
    w.scratch_.clear();
    w.field_ = w.rows_ = w.complete_ = 0;
    w.part_ = true;
    w.row_ends_.clear();
    return w;
}

void TableWriter::append(TableWriter& part) {
    // JSON: a part's first row opens without the separator (its rows_ was 0 there).
    if (format_ == Format::Json && rows_ && part.rows_) buf_ += ',';
    // Flushed after the first row that takes the buffer past kFlushBytes, as end_row does.
    std::size_t start = 0;
    for (const std::size_t end : part.row_ends_) {
        if (buf_.size() + (end - start) <= kFlushBytes) continue;
        buf_.append(part.buf_, start, end - start);
        flush();
        start = end;
    }
    buf_.append(part.buf_, start, part.complete_ - start);
    rows_ += part.rows_;
    complete_ = buf_.size();
    part.buf_.clear();
    part.field_ = part.rows_ = part.complete_ = 0;
    part.row_ends_.clear();
}

void TableWriter::row(const std::vector<Cell>& cells) {
    begin_row();
    for (const auto& c : cells) cell(c);
    end_row();
}

void TableWriter::finish() { finish({}); }

void TableWriter::finish(const std::vector<std::string>& trailer) {
    switch (format_) {
    case Format::Csv:
        for (const auto& c : trailer) {
            buf_ += "# ";
            append_line_safe(buf_, c);
            buf_ += '\n';
        }
        break;
    case Format::Markdown:
        if (!trailer.empty()) buf_ += '\n';
        for (const auto& c : trailer) {
            buf_ += "- ";
            append_md(buf_, c);
            buf_ += '\n';
        }
        break;
    case Format::Json:
        buf_ += rows_ ? "\n  ]" : "]";
        if (!trailer.empty()) {
            buf_ += ",\n  \"summary\": [";
            for (std::size_t i = 0; i < trailer.size(); ++i)
                buf_ += (i ? ",\n    " : "\n    ") + json_text(trailer[i]);
            buf_ += "\n  ]";
        }
        buf_ += "\n}\n";
        break;
    }
    flush();
}

void TableWriter::flush_rows() {
    // Whole rows only: a row still being written (an error between begin_row and end_row)
    // never reaches the stream.
    out_.write(buf_.data(), static_cast<std::streamsize>(complete_));
    buf_.erase(0, complete_);
    complete_ = 0;
    out_.flush();
}

void TableWriter::flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
    complete_ = 0;
}

void write_table(std::ostream& out, const Table& t, Format format) {
    for (std::size_t i = 0; i < t.rows.size(); ++i)
        for (std::size_t j = 0; j < t.rows[i].size(); ++j)
            if (const double* v = std::get_if<double>(&t.rows[i][j]); v && !std::isfinite(*v))
                throw NumericError("non-finite value in column '" +
                                   (j < t.columns.size() ? t.columns[j] : std::string("?")) +
                                   "' of row " + std::to_string(i + 1) +
                                   (t.title.empty() ? std::string() : " of " + t.title) +
                                   ": an input is outside the range this computation supports");
    TableWriter::Options o;
    o.title = format == Format::Csv ? std::string() : t.title;
    o.significant_digits = t.significant_digits;
    TableWriter w(out, format, t.comments, t.columns, o);
    for (const auto& r : t.rows) w.row(r);
    w.finish();
}

} // namespace eou::io
