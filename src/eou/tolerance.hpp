// Position tolerances for `eou compare`, `eou batch` and `eou report`: "AXIS=LIMIT" specs, and
// the one evaluation of them at the stations of a well run.
//
// AXIS: h (horizontal), n, e, tvd. LIMIT: absolute length (5cm, 0.05m, 2in, 50mm, 0.1ft) or
// depth-proportional (1:75 = MD/75, 0.5% = 0.005·MD). Units: m; limit_at takes MD in m.
// Utilisation = value / limit (value and limit in metres); > 1 means exceeded.
//
// The value judged depends on the question asked (TolerancePolicy):
//   capability -- can the instrument verify the limit? value = K·σ only:
//       h: K·(horizontal semi-major) or, metric Axis, max(K·σ_N, K·σ_E); n: K·σ_N; e: K·σ_E;
//       tvd: K·σ_V.
//   as-built -- did the hole meet the limit? value = |deviation from the design| + K·σ:
//       h: sqrt(N² + E²) + K·(semi-major) or, metric Axis, max(|N| + K·σ_N, |E| + K·σ_E);
//       n: |N| + K·σ_N; e: |E| + K·σ_E; tvd: K·σ_V (no design TVD to deviate from).
//       N, E: deviation (m) = head offset + station position (relative to the tie-on) - design
//       position at the station's MD (DesignReference). Without a design trajectory the design
//       runs vertically below the design head (design position 0, 0); without a head offset the
//       measured head is on the design head. docs/cli.md "Tolerances" states the rules.
#pragma once

#include "eou/station_row.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace eou {

enum class ToleranceAxis { Horizontal, North, East, Tvd };

struct Tolerance {
    ToleranceAxis axis = ToleranceAxis::Horizontal;
    bool proportional = false; // true: limit = fraction * MD
    double absolute_m = 0.0;   // when !proportional, m
    double fraction = 0.0;     // when proportional (1:75 -> 1/75, 0.5% -> 0.005)
    std::string text;          // the spec as given, for reports
};

// Parses "AXIS=LIMIT" (whitespace around the parts is ignored). Throws eou::Error with a
// message naming the spec and what was expected.
Tolerance parse_tolerance(std::string_view spec);

// Limit at measured depth md_m (m). Absolute limits ignore md_m.
double limit_at(const Tolerance& t, double md_m);

// value_m / limit_at(t, md_m); +inf when the limit is 0 and value > 0, 0 when both are 0.
double utilisation(const Tolerance& t, double md_m, double value_m);

std::string_view axis_name(ToleranceAxis a); // "h", "n", "e", "tvd"

enum class TolerancePolicy { Capability, AsBuilt };
enum class HorizontalMetric { Axis, SemiMajor }; // h judged per N/E axis, or on the ellipse

struct ToleranceRule {
    TolerancePolicy policy = TolerancePolicy::Capability;
    HorizontalMetric metric = HorizontalMetric::SemiMajor;
};

std::string_view policy_name(TolerancePolicy p); // "capability", "as-built"
// One line naming the policy and the value judged per axis, for output headers and reports.
std::string policy_description(const ToleranceRule& rule);
struct DesignReference;
// The same, naming the design the as-built deviation is measured from.
std::string policy_description(const ToleranceRule& rule, const DesignReference& design);

// The design an as-built hole is judged against. Positions in m, north/east, relative to the
// design head; a design trajectory is interpolated by minimum curvature between its stations
// and continued straight along its last station's direction below its last MD.
struct DesignReference {
    double head_north = 0, head_east = 0; // measured head minus design head, m
    std::vector<double> md, inc, azi;     // design stations (m, rad, true azimuth); empty: vertical
    std::vector<double> north, east;      // design positions at those stations, m
    std::string label;                    // e.g. "vertical below the head", for headers

    // Design north/east at measured depth md_m (m), relative to the design head.
    void position_at(double md_m, double& north, double& east) const;
};

// A vertical design below a head offset (north, east in m) from the measured head.
DesignReference vertical_design(double head_north = 0, double head_east = 0);
// A design trajectory from a design survey (plan): md, inc and true azimuths (rad), positions by
// minimum curvature from its first station. Throws InputError when it has < 1 station.
DesignReference design_trajectory(const std::vector<double>& md, const std::vector<double>& inc,
                                  const std::vector<double>& azi_true, std::string label,
                                  double head_north = 0, double head_east = 0);

// The value (m) judged against `t` at station `r` (its k_sigma holds the K-scaled sigmas).
// `dev_north`, `dev_east`: the as-built deviation (m); the overload without them uses the
// station's position (a vertical design below the measured head).
double tolerance_value(const Tolerance& t, const ToleranceRule& rule, const StationRow& r,
                       double dev_north, double dev_east);
double tolerance_value(const Tolerance& t, const ToleranceRule& rule, const StationRow& r);

// Every tolerance judged at every station of a run, stations added in order.
class ToleranceCheck {
public:
    ToleranceCheck(std::vector<Tolerance> tolerances, ToleranceRule rule,
                   DesignReference design = vertical_design());

    void add(const StationRow& r);

    struct Outcome {
        double worst = 0;           // max over stations of the utilisation
        double worst_md = 0;        // m, first station attaining it
        std::optional<double> first_exceeded_md; // m, first station with utilisation > 1
        std::size_t first_exceeded_station = 0;
        double first_exceeded_value = 0; // m, value there
    };
    const std::vector<Tolerance>& tolerances() const { return tolerances_; }
    const ToleranceRule& rule() const { return rule_; }
    const DesignReference& design() const { return design_; }
    const std::vector<Outcome>& outcomes() const { return outcomes_; } // one per tolerance

    // The tolerance with the largest worst utilisation (the first on ties); npos without any.
    std::size_t worst_tolerance() const;
    double worst() const; // 0 without tolerances
    // MD of the first station where any tolerance is exceeded.
    std::optional<double> first_exceeded_md() const;
    // Stations outside their model's validity (StationRow::validity != 0): a tolerance is not
    // shown to hold where the model does not apply, so any such station fails the check.
    std::size_t outside_validity() const { return outside_; }
    std::optional<double> first_outside_md() const { return first_outside_md_; } // m
    std::uint8_t outside_flags() const { return outside_flags_; } // union of the rules broken
    // Every tolerance met at every station, and every station inside the model's validity.
    bool pass() const { return !first_exceeded_md() && outside_ == 0; }

private:
    std::vector<Tolerance> tolerances_;
    ToleranceRule rule_;
    DesignReference design_;
    std::vector<Outcome> outcomes_;
    bool any_ = false;
    std::size_t outside_ = 0;
    std::optional<double> first_outside_md_;
    std::uint8_t outside_flags_ = 0;
};

} // namespace eou
