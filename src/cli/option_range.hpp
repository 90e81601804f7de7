// Range-checked numeric options (docs/cli.md "Numeric options"): one rule for every subcommand.
// A value is accepted when it parses completely, is finite and lies in the option's range;
// otherwise the option is refused (exit 2) with a message naming it, the value and the accepted
// range, e.g. "--rate: 1e-300 Hz is outside the accepted range [1e-06, 1e+09] Hz". The ranges
// are generous physical bounds that keep the arithmetic behind each option finite.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <string_view>

namespace eou::cli {

struct RealRange {
    double lo, hi;
    const char *unit = ""; // shown after the numbers ("" for a plain factor)
    bool lo_open = false;  // (lo, ... instead of [lo, ...
    bool hi_open = false;
};

// The K of "K sigma" (--sigma of run, compare, report, overlap, batch).
inline constexpr RealRange kSigmaScale{0, 100, "", true, false};

// Worker threads of --jobs (0 = all cores where a subcommand says so).
inline constexpr std::uint64_t kMaxJobs = 1024;

// "[1e-06, 1e+09] Hz", "(0, 100]".
std::string range_text(const RealRange &r);

// Empty when `v` is finite and in `r`, else "<v> <unit> is outside the accepted range ...".
std::string range_problem(double v, const RealRange &r);

// Throws InputError naming `what` (an option or field) when range_problem(v, r) is not empty.
void check_range(std::string_view what, double v, const RealRange &r);

// CLI11 validators (->check(real_in({...}))); they leave the help text unchanged and let text
// that is not a number reach CLI11's own "Could not convert" message.
CLI::Validator real_in(RealRange r);
// Integers: decimal digits only (no sign for lo >= 0, no exponent, no wrap-around: a seed of -1
// or 99999999999999999999 is refused instead of becoming 18446744073709551615).
CLI::Validator integer_in(std::int64_t lo, std::int64_t hi);
CLI::Validator unsigned_in(std::uint64_t lo, std::uint64_t hi);

} // namespace eou::cli
