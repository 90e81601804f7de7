// Inclinometer log readers: `survey`, `displacement` and `a0a180` logs to a Survey.
//
// Notation (thesis Odei-Lartey 2018, Eqs. 4.1-4.2; probe practice):
//   A, B      probe axes; B is 90 deg clockwise from A (seen from above); the A axis points to
//             azimuth a_axis_azimuth (rad, clockwise from north).
//   d_A, d_B  cumulative lateral displacement at a depth (m internally; mm or cm in the file).
//   L_k       along-hole length of interval k = depth_k - depth_{k-1} (m).
//   Interval tilt: the displacement over interval k is the DIFFERENCE
//             dd_k = d(depth_k) - d(depth_{k-1}); sin I_k = |dd_k| / L_k (Eq. 4.1 applied to
//             the interval, with the exact biaxial combination sin²I = sin²I_A + sin²I_B
//             instead of the small-angle Eq. 4.2 I = sqrt(I_A² + I_B²)).
//             Thesis Tables 4.1/4.2 apply Eq. 4.1 to the cumulative values; eou does not.
//   a0a180:   reading = G·sinθ (+ bias) in probe units, G = probe constant (or degrees);
//             tilt sinθ = (A0 - A180) / (2G); checksum c = A0 + A180 = 2·bias.
//             Each of the N readings is one probe interval of length L (the wheel base): reading
//             k at depth d_k covers [d_k, d_k + L] (depth at the top wheels, the default) or
//             [d_k - L, d_k] (bottom wheels). The N intervals give the cumulative displacement
//             at N + 1 depths, 0 at the top of the first interval, d += L·sinθ_A, L·sinθ_B, and
//             the stations are those of that displacement log (below): an a0a180 log and the
//             displacement log of the same hole give the same survey. docs/inclinometer.md.
// Station directions of a displacement log: the horizontal direction vector s = sinI·(cosA,
// sinA) of station k is the mean of the two adjacent interval vectors (the end stations take
// their only interval). Desurveyed by balanced tangential this returns the logged displacement
// exactly at the top and the toe and within L/4·|v_{k+1} - v_k| at interior depths.
// Units: m, rad internally.
#pragma once

#include "eou/survey.hpp"

#include <cstddef>
#include <istream>
#include <optional>
#include <string>
#include <vector>

namespace eou::io {

enum class LogFormat { Survey, Displacement, A0A180 };

std::string log_format_name(LogFormat f);           // "survey", "displacement", "a0a180"
std::optional<LogFormat> parse_log_format(const std::string& s);

enum class ProbeUnits { SinG, Degrees };
// Which probe wheels an a0a180 reading's depth refers to (the interval hangs below the top
// wheels, above the bottom wheels). docs/inclinometer.md.
enum class ReadingDepth { TopWheel, BottomWheel };

struct LogReadOptions {
    std::optional<LogFormat> format;  // --input-format (otherwise detected from the header row)
    double a_axis_azimuth = 0.0;      // rad, direction of the A+ axis
    double probe_constant = 25000.0;  // G: reading = G·sinθ (metric probes)
    ProbeUnits probe_units = ProbeUnits::SinG;
    double checksum_limit = 3.0;      // flag |c - mean| > limit·σ
    std::optional<double> wheel_base; // a0a180: interval length L (m); default: the smallest spacing
    ReadingDepth reading_depth = ReadingDepth::TopWheel;
};

struct ChecksumStats {
    std::size_t count = 0;
    double mean = 0.0, sigma = 0.0; // probe units (or deg), sample σ (n-1)
};

struct InclinometerLog {
    LogFormat format = LogFormat::Survey;
    Survey survey;                    // md ascending, first station = top (tie-on)
    std::string hole;                 // metadata hole/hole_id, else the file stem
    std::string date;                 // metadata date ("" when absent)
    // a0a180 only
    ChecksumStats checksum_a, checksum_b;
    std::size_t flagged = 0;
    // Per station: "" or e.g. "checksum-A" / "checksum-A+B" (same size as survey when a0a180).
    std::vector<std::string> flags;
    // displacement only: the logged cumulative displacement in N/E (m), per station, and the
    // interval tilts (rad) of interval k (depth k-1 -> k; index 0 unused = 0).
    std::vector<double> logged_north, logged_east, interval_inc, interval_azi;
    std::vector<std::string> warnings;
};

// Reads a whole log; collects up to 20 row errors and throws InputErrors with all of them.
InclinometerLog read_inclinometer_log(std::istream& in, const std::string& name,
                                      const LogReadOptions& options = {});
InclinometerLog read_inclinometer_log_file(const std::string& path,
                                           const LogReadOptions& options = {});

// Only the '# key: value' lines at the top and the header row: hole ID and format, cheap
// (for grouping a batch before the full read). Throws InputError when unreadable.
struct LogHead {
    std::string hole, date;
};
LogHead read_log_head(const std::string& path);

} // namespace eou::io
