// The shared CSV tokenizer (see csv_tokenizer.hpp).
#include "eou/io/csv_tokenizer.hpp"

#include <fast_float/fast_float.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace eou::io {

namespace {
constexpr std::size_t kBlock = 1u << 20; // first buffer size and minimum read
} // namespace

LineReader::LineReader(std::string name, std::size_t max_line)
    : name_(std::move(name)), max_line_(max_line) {
    cap_ = std::min(kBlock, max_line_ + 3);
    buf_ = std::make_unique<char[]>(cap_);
}

LineReader::LineReader(std::istream &in, std::string name, std::size_t max_line)
    : LineReader(std::move(name), max_line) {
    in_ = &in;
}

LineReader::LineReader(ReadSome read_some, std::string name, std::size_t max_line)
    : LineReader(std::move(name), max_line) {
    read_some_ = std::move(read_some);
}

std::unique_ptr<LineReader> LineReader::open(const std::string &path,
                                             const std::string &open_error,
                                             std::size_t max_line) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        throw InputError({path, 0, 0, {}}, open_error);
#ifdef POSIX_FADV_SEQUENTIAL
    ::posix_fadvise(fd, 0, 0, POSIX_FADV_SEQUENTIAL);
#endif
    std::unique_ptr<LineReader> r(new LineReader(path, max_line));
    r->fd_ = fd;
    return r;
}

LineReader::~LineReader() {
    if (fd_ >= 0)
        ::close(fd_);
}

std::size_t LineReader::fill(char *dst, std::size_t n) {
    if (read_some_)
        return read_some_(dst, n);
    if (fd_ >= 0) {
        for (;;) {
            const ssize_t got = ::read(fd_, dst, n);
            if (got >= 0)
                return static_cast<std::size_t>(got);
            if (errno == EINTR)
                continue;
            bad_ = true;
            return 0;
        }
    }
    if (!in_->good())
        return 0;
    const std::streamsize got = in_->rdbuf() ? in_->rdbuf()->sgetn(dst, static_cast<std::streamsize>(n)) : 0;
    if (got < static_cast<std::streamsize>(n))
        in_->setstate(std::ios::eofbit);
    return got > 0 ? static_cast<std::size_t>(got) : 0;
}

InputError line_too_long(const std::string &name, std::int64_t line, std::size_t cap) {
    return InputError({name, location_line(line), 1, {}},
                      "line is longer than " + std::to_string(cap) +
                          " bytes; expected a text file with one record per line");
}

namespace {
[[noreturn]] void too_long(const std::string &name, std::int64_t line, std::size_t cap) {
    throw line_too_long(name, line, cap);
}
} // namespace

bool LineReader::next(std::string_view &line) {
    for (;;) {
        if (scan_ < end_) {
            const char *base = buf_.get();
            const void *nl = std::memchr(base + scan_, '\n', end_ - scan_);
            if (nl) {
                const auto at = static_cast<std::size_t>(static_cast<const char *>(nl) - base);
                ++line_no_;
                if (at - pos_ > max_line_ + 1) // + 1: a '\r' before the newline
                    too_long(name_, line_no_, max_line_);
                line = std::string_view(base + pos_, at - pos_);
                pos_ = scan_ = at + 1;
                break;
            }
            scan_ = end_;
        }
        if (end_ - pos_ > max_line_ + 1) // no newline in sight
            too_long(name_, line_no_ + 1, max_line_);
        if (eof_) {
            if (pos_ == end_)
                return false;
            ++line_no_;
            line = std::string_view(buf_.get() + pos_, end_ - pos_);
            pos_ = scan_ = end_;
            break;
        }
        // Keep the partial line, move it to the front, and read more behind it.
        if (pos_ > 0) {
            std::memmove(buf_.get(), buf_.get() + pos_, end_ - pos_);
            scan_ -= pos_;
            end_ -= pos_;
            pos_ = 0;
        }
        if (cap_ - end_ < kBlock / 2 && cap_ < max_line_ + 3) {
            const std::size_t cap = std::min(std::max(cap_ * 2, end_ + kBlock), max_line_ + 3);
            auto grown = std::make_unique<char[]>(cap);
            std::memcpy(grown.get(), buf_.get(), end_);
            buf_ = std::move(grown);
            cap_ = cap;
        }
        const std::size_t got = fill(buf_.get() + end_, cap_ - end_);
        total_read_ += got;
        if (got == 0)
            eof_ = true;
        end_ += got;
    }
    if (!line.empty() && line.back() == '\r')
        line.remove_suffix(1);
    if (line.size() > max_line_)
        too_long(name_, line_no_, max_line_);
    if (line_no_ == 1 && line.size() >= 3 && static_cast<unsigned char>(line[0]) == 0xEF &&
        static_cast<unsigned char>(line[1]) == 0xBB && static_cast<unsigned char>(line[2]) == 0xBF)
        line.remove_prefix(3);
    return true;
}

std::size_t LineReader::read_raw(char *dst, std::size_t n) {
    if (pos_ < end_) {
        const std::size_t k = std::min(n, end_ - pos_);
        std::memcpy(dst, buf_.get() + pos_, k);
        pos_ += k;
        scan_ = std::max(scan_, pos_);
        return k;
    }
    if (eof_ || n == 0)
        return 0;
    const std::size_t got = fill(dst, n);
    total_read_ += got;
    if (got == 0)
        eof_ = true;
    return got;
}

bool LineReader::has_line() const {
    if (scan_ < end_ && std::memchr(buf_.get() + scan_, '\n', end_ - scan_)) return true;
    return eof_ && pos_ < end_;
}

int location_line(std::int64_t line) {
    return line > INT_MAX ? INT_MAX : static_cast<int>(line);
}

char detect_delimiter(std::string_view header) {
    if (header.find(',') != std::string_view::npos)
        return ',';
    if (header.find(';') != std::string_view::npos)
        return ';';
    if (header.find('\t') != std::string_view::npos)
        return '\t';
    return ',';
}

void split_fields(std::string_view line, char delim, std::vector<CsvField> &out) {
    out.clear();
    const char *const b = line.data();
    const std::size_t n = line.size();
    std::size_t start = 0;
    // The usual line has no quotes: split at each delimiter until a quote turns up, then go on
    // with the quote-aware loop from that field.
    std::size_t i = 0;
    for (; i < n; ++i) {
        const char c = b[i];
        if (c == delim) {
            out.push_back({std::string_view(b + start, i - start), static_cast<int>(start) + 1});
            start = i + 1;
        } else if (c == '"') {
            break;
        }
    }
    if (i == n) {
        out.push_back({std::string_view(b + start, n - start), static_cast<int>(start) + 1});
        return;
    }
    bool quoted = false;
    for (; i < n; ++i) {
        const char c = b[i];
        if (c == '"')
            quoted = !quoted;
        else if (c == delim && !quoted) {
            out.push_back({std::string_view(b + start, i - start), static_cast<int>(start) + 1});
            start = i + 1;
        }
    }
    out.push_back({std::string_view(b + start, n - start), static_cast<int>(start) + 1});
}

std::string_view trim_view(std::string_view s) {
    std::size_t a = 0, b = s.size();
    while (a < b && csv_blank(s[a]))
        ++a;
    while (b > a && csv_blank(s[b - 1]))
        --b;
    return s.substr(a, b - a);
}

std::string field_text(std::string_view f) {
    std::string out;
    out.reserve(f.size());
    for (char c : f)
        if (c != '"')
            out += c;
    return std::string(trim_view(out));
}

namespace {

// Powers of ten a double holds exactly.
constexpr double kExactPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                  1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

// The value of the 8 decimal digits at p, or false when one of the 8 bytes is not a digit. Byte
// arithmetic in one 64-bit word: pairs of digits, then pairs of pairs, then the two halves (three
// multiplications instead of a chain of eight).
inline bool eight_digits(const char *p, std::uint64_t &value) {
    if constexpr (std::endian::native != std::endian::little)
        return false; // the byte arithmetic below reads the first digit as the lowest byte
    std::uint64_t c;
    std::memcpy(&c, p, 8);
    if (((c & 0xF0F0F0F0F0F0F0F0u) | (((c + 0x0606060606060606u) & 0xF0F0F0F0F0F0F0F0u) >> 4)) !=
        0x3333333333333333u)
        return false; // a byte whose high nibble is not 3, or whose low nibble is above 9
    std::uint64_t x = c - 0x3030303030303030u;           // byte i: digit i (first digit lowest)
    x = x * 10 + (x >> 8);                               // bytes 0, 2, 4, 6: two digits each
    x = (x & 0x00FF00FF00FF00FFu) * 100 + ((x >> 16) & 0x00FF00FF00FF00FFu); // 16-bit 0, 2
    x = (x & 0x0000FFFF0000FFFFu) * 10000 + ((x >> 32) & 0x0000FFFFu);     // low 32 bits
    value = x & 0xFFFFFFFFu;
    return true;
}

// The digits at d (at most 19 significant are used: more wrap m, and the caller refuses them).
inline const char *scan_digits(const char *d, const char *last, std::uint64_t &m) {
    std::uint64_t eight;
    while (last - d >= 8 && eight_digits(d, eight)) {
        m = m * 100000000u + eight;
        d += 8;
    }
    while (d != last && static_cast<unsigned char>(*d - '0') < 10)
        m = m * 10 + static_cast<unsigned>(*d++ - '0');
    return d;
}

// The plain decimal a logger writes ("-0.012345678": an optional '-', digits, optionally '.' and
// more digits, at most 19 digits, no exponent) when its digits as an integer m are at most 2^53:
// then m and 10^k are exact doubles and the one division m / 10^k is the correctly rounded
// value, the same double fast_float returns. nullptr for anything else (the caller falls back).
inline const char *parse_plain_decimal(const char *p, const char *last, double &v) {
    // The sign without a branch (it is random in a noise log: a branch would be mispredicted
    // for half the rows).
    const unsigned neg = p != last && *p == '-';
    const char *d = p + neg;
    const char *const digits = d;
    std::uint64_t m = 0; // wraps past 19 digits; such numbers are refused below
    d = scan_digits(d, last, m);
    const auto int_digits = d - digits;
    if (int_digits == 0)
        return nullptr;
    std::ptrdiff_t frac = 0;
    if (d != last && *d == '.') {
        const char *const f0 = ++d;
        d = scan_digits(d, last, m);
        frac = d - f0;
        if (frac == 0)
            return nullptr;
    }
    if (int_digits + frac > 19 || m > (std::uint64_t{1} << 53))
        return nullptr;
    if (d != last && (*d == 'e' || *d == 'E' || *d == '.'))
        return nullptr;
    const double x = static_cast<double>(m) / kExactPow10[frac];
    v = std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) | std::uint64_t{neg} << 63);
    return d;
}

} // namespace

const char *parse_number_prefix(const char *first, const char *last, double &v) {
    if (first != last && *first == '+')
        ++first;
    if (first == last)
        return nullptr;
    if (const char *end = parse_plain_decimal(first, last, v))
        return end;
    double x;
    const auto r = fast_float::from_chars(first, last, x);
    if (r.ec != std::errc())
        return nullptr;
    // fast_float rounds an out-of-range magnitude to 0 or inf where std::from_chars refuses
    // it: defer to std::from_chars there, so both accept exactly the same text.
    if (x == 0 || std::isinf(x)) {
        const auto q = std::from_chars(first, r.ptr, x);
        if (q.ec != std::errc() || q.ptr != r.ptr)
            return nullptr;
    }
    v = x;
    return r.ptr;
}

bool parse_number(std::string_view s, double &v) {
    const char *const first = s.data(), *const last = first + s.size();
    return !s.empty() && parse_number_prefix(first, last, v) == last;
}

std::uint64_t regular_file_size(const std::string &path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode))
        return static_cast<std::uint64_t>(st.st_size);
    return 0;
}

std::uint64_t remaining_stream_bytes(std::istream &in, const std::string &name) {
    std::streambuf *const b = in.rdbuf();
    if (!b)
        return 0;
    const std::streampos here = b->pubseekoff(0, std::ios::cur, std::ios::in);
    if (here == std::streampos(-1))
        return 0;
    const std::streampos end = b->pubseekoff(0, std::ios::end, std::ios::in);
    if (b->pubseekpos(here, std::ios::in) != here)
        throw InputError({name, 0, 0, ""}, "the stream could not be returned to its position "
                                           "after its size was asked; cannot read it");
    return end != std::streampos(-1) && end > here ? static_cast<std::uint64_t>(end - here) : 0;
}

} // namespace eou::io
