// Allan-variance family of a sampled sensor record (thesis Appendix V; NIST SP 1065, Riley 2008).
//
// Notation (SP 1065 §5.2):
//   x_i      "phase": the integrated quantity (angle, velocity), one sample every tau0 s;
//            identifier `phase`, N = phase.size() points
//   y_i      "frequency": the rate (angular rate, acceleration), y_i = (x_{i+1} - x_i) / tau0;
//            M = N - 1 points
//   m        averaging factor, tau = m * tau0
//   ADEV     non-overlapping Allan deviation   (SP 1065 Eq. 7, stride m)
//   OADEV    fully overlapping Allan deviation (Eq. 11, stride 1)
//   MDEV     modified Allan deviation          (Eq. 14)
// Deviations are in the units of y (rate units), whatever units the caller used; the library
// does not convert. tau and tau0 are in seconds.
//
// Cost: every estimator is O(N) per tau (MDEV with a running window sum); memory is the phase
// array alone.
//
// Confidence: the chi-square interval sigma * sqrt(edf / chi2(p, edf)) with the equivalent
// degrees of freedom of Greenhall & Riley (2004) for the noise exponent alpha of S_y(f) ~ f^alpha
// (alpha = 2 white PM, 1 flicker PM, 0 white FM = angle random walk, -1 flicker FM = bias
// instability, -2 random-walk FM = rate random walk), as Stable32 reports them; and the simple
// thesis Eq. V.30 relative error 1 / sqrt(2 (N/m - 1)).
#pragma once

#include "eou/for_each.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace eou::allan {

enum class Estimator { Adev, Oadev, Mdev };
enum class TauSet { Octave, Decade, All };

std::string_view estimator_name(Estimator e); // "adev", "oadev", "mdev"
std::optional<Estimator> parse_estimator(std::string_view name);

// Integrates a rate ("frequency") record into a phase record of rate.size() + 1 points,
// x_0 = 0, x_{i+1} = x_i + (y_i - mean(y)) * tau0. The mean is removed first: every estimator
// here is invariant to a constant rate, and without it x grows linearly and the second
// differences lose digits (a gyro that sees the earth rate for 10^8 samples).
std::vector<double> rate_to_phase(std::span<const double> rate, double tau0);
// The same into an existing buffer (its capacity is reused: no new pages to touch).
void rate_to_phase(std::span<const double> rate, double tau0, std::vector<double> &phase);
// The same in the rate's own storage (half the memory for 1e8 samples; reserve size() + 1 to
// avoid the one reallocation of the final push_back).
std::vector<double> rate_to_phase_in_place(std::vector<double> &&rate, double tau0);

// Largest averaging factor reported by the octave/decade/all sets: m <= (N - 1) / 4, the rule
// Stable32 applies (N = phase points), so every tau has at least 3 non-overlapping terms.
std::int64_t max_averaging_factor(std::int64_t n_phase);

// Octave: 1, 2, 4, ...; decade: 1, 2, 4, 10, 20, 40, 100, ...; all: every m. Empty when
// n_phase < 5.
std::vector<std::int64_t> averaging_factors(TauSet set, std::int64_t n_phase);

// Number of terms (second differences) the estimator averages at factor m for N phase points:
// ADEV floor((N-1)/m) - 1, OADEV N - 2m, MDEV N - 3m + 1. Zero or negative: tau too long.
std::int64_t term_count(Estimator e, std::int64_t n_phase, std::int64_t m);

struct Point {
    std::int64_t m = 0;     // averaging factor
    double tau = 0;         // s
    double deviation = 0;   // rate units
    std::int64_t terms = 0; // see term_count()
};

// One deviation. Preconditions (the caller validates): tau0 > 0, m >= 1, term_count(...) >= 1,
// all phase values finite.
Point deviation(std::span<const double> phase, double tau0, Estimator e, std::int64_t m);

// Deviations at each factor of `factors` (factors with no term are skipped).
std::vector<Point> deviations(std::span<const double> phase, double tau0, Estimator e,
                              std::span<const std::int64_t> factors);

// ---- confidence ------------------------------------------------------------------------------

// Lower/upper quantile of the chi-square distribution with `dof` (> 0, real) degrees of freedom:
// the x with P(chi2 <= x) = p, 0 < p < 1.
double chi2_quantile(double p, double dof);

// Equivalent degrees of freedom (Greenhall & Riley 2004, "Uncertainty of stability variances
// based on finite differences", the algorithm SP 1065 §5.3.3 and Stable32 use) for the estimator
// at factor m over N phase points and integer noise exponent alpha in [-2, 2] (-1, 0, 1, 2 for
// MDEV also, alpha = -2 as well). Returns nullopt when the algorithm has no case for it.
std::optional<double> edf_greenhall(Estimator e, int alpha, std::int64_t m, std::int64_t n_phase);

struct Interval {
    double lo = 0;
    double hi = 0;
};

// sigma * sqrt(edf / chi2((1 +- confidence) / 2, edf)); confidence 0.683 is Stable32's 1-sigma.
Interval chi2_interval(double deviation, double edf, double confidence = 0.683);

// Thesis Eq. V.30: relative error of the deviation 1 / sqrt(2 (N/m - 1)), N data points (rate
// samples), m points per cluster; the interval is deviation * (1 -+ that).
double relative_error_v30(std::int64_t n_samples, std::int64_t m);

// Dominant power-law noise at factor m by the lag-1 autocorrelation method (Riley & Greenhall
// 2004; SP 1065 §5.6): phase decimated by m, differenced until white. Returns alpha in [-2, 2],
// or nullopt when fewer than 30 averaged points remain.
std::optional<int> identify_noise(std::span<const double> phase, std::int64_t m);
// identify_noise(phase, m) for every m of `factors` (the same results), with the record read
// twice in all: each step of every factor is advanced in one blocked pass.
std::vector<std::optional<int>> identify_noise_all(std::span<const double> phase,
                                                   std::span<const std::int64_t> factors);

// A deviation with its confidence numbers (what `eou allan` reports per tau).
struct Row {
    Point point;
    int alpha = 0;  // noise exponent used for edf (identified or assumed)
    double edf = 0; // 0 when unknown
    Interval chi2;  // 68.3 % chi-square interval (zeros when edf unknown)
    Interval v30;   // thesis Eq. V.30 interval
};

// deviations() plus confidence. alpha_override: use this alpha for every tau instead of
// identifying it (the white-FM assumption alpha = 0 is the usual choice for a gyro ARW region).
std::vector<Row> analyse(std::span<const double> phase, double tau0, Estimator e,
                         std::span<const std::int64_t> factors,
                         std::optional<int> alpha_override = std::nullopt,
                         double confidence = 0.683);

// Runs work(i) for every i in [0, n), in any order and possibly concurrently. The library never
// starts threads: a caller that wants them passes an executor (the CLI passes parallel_for).
using ForEach = eou::ForEach; // eou/for_each.hpp

// analyse() with the noise identification split into `parallelism` groups of factors of about
// equal work, run through `for_each`; the rows are the same as analyse()'s whatever the
// executor and the split.
std::vector<Row> analyse(std::span<const double> phase, double tau0, Estimator e,
                         std::span<const std::int64_t> factors, std::optional<int> alpha_override,
                         double confidence, const ForEach &for_each, unsigned parallelism);

// ---- noise identification (IEEE Std 952 / thesis App. V) -------------------------------------

// A straight line of fixed slope through the log-log curve, read at tau_read.
struct SlopeFit {
    double value = 0;    // deviation of the line at tau_read (rate units)
    double slope = 0;    // -0.5 or +0.5
    double tau_read = 0; // s
    double tau_min = 0;  // s, first point used
    double tau_max = 0;  // s, last point used
    int points = 0;
    double rms_residual = 0; // rms of log10(sigma / line) over the points used (decades)
};

struct NoiseParameters {
    // Angle (velocity) random walk N: sigma = N / sqrt(tau); value = sigma(1 s) in
    // rate-units * sqrt(s) (deg/s * sqrt(s) = deg/sqrt(s) = (deg/s)/sqrt(Hz)).
    std::optional<SlopeFit> random_walk;
    // Flat minimum: sigma_min, tau where it occurs, B = sigma_min / 0.664 (rate units).
    std::optional<double> sigma_min;
    std::optional<double> tau_at_min;
    std::optional<double> bias_instability;
    // Rate random walk K: sigma = K sqrt(tau / 3); value = sigma(3 s) in rate-units / sqrt(s).
    std::optional<SlopeFit> rate_random_walk;
    // Why a figure may be missing: the points dropped for having fewer than min_terms
    // independent clusters (count, smallest tau), and the first local minimum of the whole
    // curve when the kept points do not show it (the point after it is dropped): its tau,
    // deviation and independent clusters.
    std::size_t excluded_points = 0;
    std::optional<double> excluded_from_tau;
    std::optional<double> excluded_minimum_tau, excluded_minimum_deviation;
    double excluded_minimum_clusters = 0;
};

// sqrt(2 ln 2 / pi): the flicker floor of ADEV relative to the bias-instability coefficient B
// (IEEE Std 952-1997 Annex C).
inline constexpr double kFlickerFloorFactor = 0.664;

// Fits on an ADEV/OADEV curve (MDEV has other slopes and is refused: returns empty parameters).
// Points with fewer than `min_terms` independent clusters (ADEV terms; about N/m - 2 for OADEV)
// are ignored: their scatter would pick the minimum.
NoiseParameters fit_noise(std::span<const Point> curve, Estimator e, std::int64_t min_terms = 10);

// The fitted coefficients in datasheet units (the units `eou model from-datasheet` reads, see
// docs/cli.md "Datasheet YAML"), from a fit made on data whose SI value is value * to_si (rad/s
// or rad for a gyro, m/s2 or m/s for an accelerometer). Gyro: random walk in deg/sqrt(hr) and
// deg/s/sqrt(Hz), bias instability in deg/hr, rate random walk in deg/hr/sqrt(hr).
// Accelerometer: random walk in m/s/sqrt(hr) and m/s2/sqrt(Hz), bias instability in mg,
// acceleration random walk in m/s2/sqrt(s). Absent where the fit found nothing.
struct DatasheetFigures {
    std::optional<double> random_walk;          // deg/sqrt(hr) | m/s/sqrt(hr)
    std::optional<double> random_walk_per_hz;   // deg/s/sqrt(Hz) | m/s2/sqrt(Hz)
    std::optional<double> bias_instability;     // deg/hr | mg
    std::optional<double> rate_random_walk;     // deg/hr/sqrt(hr) | m/s2/sqrt(s)
};
DatasheetFigures datasheet_figures(const NoiseParameters &fit, double to_si, bool gyro);

} // namespace eou::allan
