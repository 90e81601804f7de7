#include "cli/option_range.hpp"

#include "eou/error.hpp"
#include "eou/io/table.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <string>

namespace eou::cli {

namespace {

std::string num(double v) {
    return io::number_text(v, 10);
}

std::string with_unit(const std::string &number, const char *unit) {
    return *unit ? number + " " + unit : number;
}

bool inside(double v, const RealRange &r) {
    if (!std::isfinite(v))
        return false;
    if (r.lo_open ? !(v > r.lo) : !(v >= r.lo))
        return false;
    return r.hi_open ? v < r.hi : v <= r.hi;
}

} // namespace

std::string range_text(const RealRange &r) {
    return with_unit(std::string(r.lo_open ? "(" : "[") + num(r.lo) + ", " + num(r.hi) +
                         (r.hi_open ? ")" : "]"),
                     r.unit);
}

std::string range_problem(double v, const RealRange &r) {
    if (inside(v, r))
        return {};
    return with_unit(num(v), r.unit) + " is outside the accepted range " + range_text(r);
}

void check_range(std::string_view what, double v, const RealRange &r) {
    const std::string problem = range_problem(v, r);
    if (!problem.empty())
        throw InputError({std::string(what), 0, 0, {}}, problem);
}

CLI::Validator real_in(RealRange r) {
    return CLI::Validator(
        [r](std::string &text) -> std::string {
            const char *begin = text.c_str();
            char *end = nullptr;
            const double v = std::strtod(begin, &end);
            if (end == begin || *end != '\0')
                return {}; // not a number: CLI11 says so
            return range_problem(v, r);
        },
        "");
}

namespace {

template <class T> std::string integer_problem(const std::string &text, T lo, T hi) {
    const std::string range = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    T v{};
    const char *first = text.data();
    const char *last = text.data() + text.size();
    if (first != last && *first == '+')
        ++first;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (first == last || ec == std::errc::invalid_argument || ptr != last)
        return "\"" + text + "\" is not an integer; expected an integer in " + range;
    if (ec == std::errc::result_out_of_range || v < lo || v > hi)
        return text + " is outside the accepted range " + range;
    return {};
}

} // namespace

CLI::Validator integer_in(std::int64_t lo, std::int64_t hi) {
    return CLI::Validator(
        [lo, hi](std::string &text) { return integer_problem<std::int64_t>(text, lo, hi); }, "");
}

CLI::Validator unsigned_in(std::uint64_t lo, std::uint64_t hi) {
    return CLI::Validator(
        [lo, hi](std::string &text) -> std::string {
            if (!text.empty() && text[0] == '-')
                return text + " is outside the accepted range [" + std::to_string(lo) + ", " +
                       std::to_string(hi) + "]";
            return integer_problem<std::uint64_t>(text, lo, hi);
        },
        "");
}

} // namespace eou::cli
