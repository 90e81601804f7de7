// Raw binary sensor logs for `eou allan --dtype` (see sensor_log.hpp, BinaryLogOptions).
#include "eou/io/sensor_log.hpp"
#include "eou/huge_pages.hpp"
#include "eou/io/text.hpp"

#include "eou/error.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <type_traits>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace eou::io {

namespace {

std::string fmt(double v) {
    std::ostringstream s;
    s.precision(10);
    s << v;
    return s.str();
}

} // namespace

// ---- raw binary logs -------------------------------------------------------------------------

std::optional<BinaryType> parse_binary_type(const std::string &name) {
    const std::string n = lower(name);
    if (n == "f32" || n == "float32" || n == "float")
        return BinaryType::Float32;
    if (n == "f64" || n == "float64" || n == "double")
        return BinaryType::Float64;
    if (n == "i16" || n == "int16")
        return BinaryType::Int16;
    if (n == "i32" || n == "int32")
        return BinaryType::Int32;
    return std::nullopt;
}

std::size_t binary_type_size(BinaryType t) {
    switch (t) {
    case BinaryType::Float32: return 4;
    case BinaryType::Float64: return 8;
    case BinaryType::Int16: return 2;
    case BinaryType::Int32: return 4;
    }
    return 8;
}

namespace {

template <class T> inline T load_le(const unsigned char *p) {
    using U = std::conditional_t<sizeof(T) == 2, std::uint16_t,
                                 std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>;
    U u;
    std::memcpy(&u, p, sizeof u);
    if constexpr (std::endian::native == std::endian::big) {
        U r = 0;
        for (std::size_t i = 0; i < sizeof u; ++i)
            r = static_cast<U>((r << 8) | ((u >> (8 * i)) & 0xFF));
        u = r;
    }
    T v;
    std::memcpy(&v, &u, sizeof v);
    return v;
}

// Decodes the elements [first, first + count) of a mapped window into the channels (sized to the
// whole log); returns the index (from `first`) of the first non-finite value, or count.
template <class T>
std::size_t decode(const unsigned char *p, std::uint64_t first, std::size_t count, double scale,
                   std::vector<LogColumn> &cols) {
    const std::size_t nch = cols.size();
    if (nch == 1) {
        double *out = cols[0].values.data() + first;
        bool finite = true;
        for (std::size_t i = 0; i < count; ++i) {
            const double x = static_cast<double>(load_le<T>(p + i * sizeof(T))) * scale;
            out[i] = x;
            finite &= std::isfinite(x);
        }
        if (finite)
            return count;
        for (std::size_t i = 0; i < count; ++i)
            if (!std::isfinite(out[i]))
                return i;
        return count;
    }
    std::size_t ch = static_cast<std::size_t>(first % nch);
    std::size_t row = static_cast<std::size_t>(first / nch);
    for (std::size_t i = 0; i < count; ++i) {
        const double x = static_cast<double>(load_le<T>(p + i * sizeof(T))) * scale;
        if (!std::isfinite(x))
            return i;
        cols[ch].values[row] = x;
        if (++ch == nch) {
            ch = 0;
            ++row;
        }
    }
    return count;
}

} // namespace

SensorLog read_binary_log(const std::string &path, const BinaryLogOptions &opt) {
    SensorLog log;
    log.path = path;
    if (opt.channels.empty())
        throw InputError({path, 0, 0, {}},
                         "a binary log needs its channel names (--column gz_dps, once per "
                         "interleaved channel)");
    if (!(opt.rate_hz > 0) || !std::isfinite(opt.rate_hz))
        throw InputError({path, 0, 0, {}}, "a binary log has no time channel; give --rate HZ");
    if (!std::isfinite(opt.scale) || opt.scale == 0)
        throw InputError({path, 0, 0, {}},
                         "--scale " + fmt(opt.scale) + "; must be a finite number other than 0");
    for (const std::string &name : opt.channels) {
        auto u = log_unit_of(name);
        if (!u)
            throw InputError({path, 0, 0, name},
                             "channel '" + name + "': no unit in the name; expected a suffix " +
                                 log_unit_suffixes());
        const auto pos = name.rfind('_');
        log.columns.push_back({name, name.substr(0, pos), *u, {}});
    }
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        throw InputError({path, 0, 0, {}}, "cannot open the file");
    struct Closer {
        int fd;
        ~Closer() { ::close(fd); }
    } closer{fd};
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode))
        throw InputError({path, 0, 0, {}},
                         "a binary log must be a regular file (it is memory-mapped)");
    const std::size_t elem = binary_type_size(opt.type);
    const std::size_t frame = elem * opt.channels.size();
    const auto bytes = static_cast<std::uint64_t>(st.st_size);
    if (bytes % frame != 0)
        throw InputError({path, 0, 0, {}},
                         "file size " + std::to_string(bytes) + " bytes is not a whole number of " +
                             std::to_string(frame) + "-byte frames (" +
                             std::to_string(opt.channels.size()) + " channel(s) of " +
                             std::to_string(elem) + "-byte samples)");
    const std::uint64_t frames = bytes / frame;
    if (frames < 2)
        throw InputError({path, 0, 0, {}},
                         "the log has " + std::to_string(frames) + " frames; need at least 2");
    const ForEach &for_each = opt.for_each ? opt.for_each : ForEach(for_each_in_order);
    // The columns: huge pages, populated in 32 MiB slices in parallel, then sized.
    constexpr std::size_t kSlice = std::size_t{32} << 20;
    const std::size_t column_bytes = static_cast<std::size_t>(frames) * sizeof(double);
    const std::size_t slices = (column_bytes + kSlice - 1) / kSlice;
    for (LogColumn &c : log.columns)
        reserve_huge(c.values, static_cast<std::size_t>(frames) + (opt.reserve_extra ? 1 : 0));
    if (opt.for_each)
        for_each(slices * log.columns.size(), [&](std::size_t k) {
            auto *base = reinterpret_cast<unsigned char *>(log.columns[k / slices].values.data());
            const std::size_t off = (k % slices) * kSlice;
            populate_pages(base + off, std::min(kSlice, column_bytes - off));
        });
    for (LogColumn &c : log.columns)
        c.values.resize(static_cast<std::size_t>(frames));
    // Windows of 8 MiB (a multiple of the page size and of every sample size), each mapped,
    // populated in one call, decoded into its rows and released, so resident memory is the output
    // plus a window per thread.
    constexpr std::uint64_t kWindow = 8ull << 20;
    const auto windows = static_cast<std::size_t>((bytes + kWindow - 1) / kWindow);
    std::vector<std::uint64_t> bad(windows, ~std::uint64_t{0}); // first non-finite element
    for_each(windows, [&](std::size_t w) {
        const std::uint64_t off = w * kWindow;
        const std::size_t len = static_cast<std::size_t>(std::min(kWindow, bytes - off));
        void *m = ::mmap(nullptr, len, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd,
                         static_cast<off_t>(off));
        if (m == MAP_FAILED)
            throw InputError({path, 0, 0, {}}, "cannot map the file into memory");
        const auto *p = static_cast<const unsigned char *>(m);
        const std::uint64_t first = off / elem;
        const std::size_t count = len / elem;
        std::size_t ok = count;
        switch (opt.type) {
        case BinaryType::Float32: ok = decode<float>(p, first, count, opt.scale, log.columns); break;
        case BinaryType::Float64: ok = decode<double>(p, first, count, opt.scale, log.columns); break;
        case BinaryType::Int16: ok = decode<std::int16_t>(p, first, count, opt.scale, log.columns); break;
        case BinaryType::Int32: ok = decode<std::int32_t>(p, first, count, opt.scale, log.columns); break;
        }
        ::munmap(m, len);
        if (ok != count)
            bad[w] = first + ok;
    });
    for (const std::uint64_t e : bad) {
        if (e == ~std::uint64_t{0})
            continue;
        const LogColumn &c = log.columns[static_cast<std::size_t>(e % log.columns.size())];
        throw InputError({path, 0, 0, c.name},
                         "frame " + std::to_string(e / log.columns.size()) + " (byte offset " +
                             std::to_string(e * elem) + "), channel '" + c.name +
                             "': the sample is not a finite number; expected finite samples");
    }
    log.rows = static_cast<std::int64_t>(frames);
    log.rate_hz = opt.rate_hz;
    return log;
}

} // namespace eou::io
