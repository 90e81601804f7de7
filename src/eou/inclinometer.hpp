// Inclinometer logs, the mathematics: readings (displacement or A0/A180 probe readings, as read
// by io/inclinometer.hpp) to a Survey. docs/inclinometer.md.
//
// Notation (thesis Odei-Lartey 2018, Eqs. 4.1-4.2; probe practice):
//   A, B      probe axes; B is 90 deg clockwise from A (seen from above); the A axis points to
//             azimuth a_axis_azimuth (rad, clockwise from north).
//   d_A, d_B  cumulative lateral displacement at a depth (m).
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
//             the stations are those of that displacement profile (below): an a0a180 log and
//             the displacement log of the same hole give the same survey.
// Station directions of a displacement profile: the horizontal direction vector
// s = sinI·(cosA, sinA) of station k is the mean of the two adjacent interval vectors (the end
// stations take their only interval). Desurveyed by balanced tangential this returns the logged
// displacement exactly at the top and the toe and within L/4·|v_{k+1} - v_k| at interior depths.
// Units: m, rad.
#pragma once

#include "eou/error.hpp"
#include "eou/survey.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace eou {

enum class LogFormat { Survey, Displacement, A0A180 }; // names: io/inclinometer.hpp

enum class ProbeUnits { SinG, Degrees };
// Which probe wheels an a0a180 reading's depth refers to (the interval hangs below the top
// wheels, above the bottom wheels). docs/inclinometer.md.
enum class ReadingDepth { TopWheel, BottomWheel };

struct ProbeOptions {
    double a_axis_azimuth = 0.0;      // rad, direction of the A+ axis
    double probe_constant = 25000.0;  // G: reading = G·sinθ (metric probes)
    ProbeUnits probe_units = ProbeUnits::SinG;
    double checksum_limit = 3.0;      // flag |c - mean| > limit·σ
    std::optional<double> wheel_base; // a0a180: interval length L (m); default: the smallest spacing
    ReadingDepth reading_depth = ReadingDepth::TopWheel;
};

// A station's flag: a reading whose checksum lies beyond the limit, or the top of a gap in the
// readings (bridged along the tilt above it).
enum class ReadingFlag : std::uint8_t { None, ChecksumA, ChecksumB, ChecksumAB, Gap };
// "", "checksum-A", "checksum-B", "checksum-A+B", "gap".
const char* reading_flag_name(ReadingFlag f);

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
    // displacement and a0a180: one per station.
    std::vector<ReadingFlag> flags;
    // displacement and a0a180: the cumulative displacement profile along A and B (m) at each
    // station (a displacement log's values as logged, an a0a180 log's from 0 at the top), and
    // the A axis's azimuth (rad) it was desurveyed with.
    std::vector<double> disp_a, disp_b;
    double a_axis_azimuth = 0.0;
    std::vector<std::string> warnings;
};

// The rows of a displacement log as written, in file order.
struct DisplacementReadings {
    std::string source;               // file name, for messages
    int header_line = 0;              // 1-based line of the header row
    double depth_factor = 1.0;        // m per depth unit of the file (0.3048 for feet)
    double a_factor = 1.0, b_factor = 1.0; // m per displacement unit (1e-3 for mm)
    std::vector<double> depth, a, b;  // as written
    std::vector<int> line;            // source line of each row
};

// The rows of an a0a180 log as written, in file order.
struct ProbeReadings {
    std::string source;
    int header_line = 0;
    double depth_factor = 1.0;
    std::vector<double> depth, a0, a180, b0, b180; // depth units; probe units (or deg)
    std::vector<int> line;
};

// Throws Error for a probe constant or checksum limit that is not a finite number > 0, an A-axis
// azimuth that is not finite, or a wheel base given that is not a finite length > 0.
void check_probe_options(const ProbeOptions& o);

// The stations of a log. The rows may come in any depth order (they are sorted, stably); every
// array has one value per row (else Error) and every value is finite (else InputError at the
// row's line). `errors` are those already found in the same log (rows that could not be read):
// they are reported together with the ones found here, up to 20, as InputError(s).
// The result's survey has md, inc, azi and line; its source, metadata and parameters are the
// caller's to fill.
InclinometerLog desurvey_displacement(DisplacementReadings&& r, double a_axis_azimuth,
                                      std::vector<InputError> errors = {});
InclinometerLog desurvey_a0a180(ProbeReadings&& r, const ProbeOptions& o,
                                std::vector<InputError> errors = {});

// Derived on demand from a desurveyed displacement or a0a180 log, from its survey.md, disp_a,
// disp_b and a_axis_azimuth (one value per station of the shortest of the three arrays; none
// once they have been moved out of the log):
// the inclination and azimuth (rad) of each interval k (station k-1 -> k; index 0 is 0),
struct IntervalDirections {
    std::vector<double> inc, azi;
};
IntervalDirections interval_directions(const InclinometerLog& log);
// and the logged cumulative displacement in north and east (m) at each station.
struct LoggedDisplacement {
    std::vector<double> north, east;
};
LoggedDisplacement logged_displacement(const InclinometerLog& log);

} // namespace eou
