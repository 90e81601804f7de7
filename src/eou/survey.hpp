// Survey stations and wellbore positions.
// docs/error-model.md §1.1 (frames), §1.3 (minimum curvature, balanced tangential),
// §1.4 (wrapping), §1.5 (tie-on). Frame NEV with V positive down; azimuth clockwise from north.
// Units: m, rad.
#pragma once

#include "eou/error.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace eou {

// Geophysical and well parameters (docs/error-model.md §1.1). Internal units: rad, m/s², nT.
struct WellParameters {
    std::optional<double> latitude;           // rad
    std::optional<double> gravity;            // m/s²
    std::optional<double> btotal;             // nT
    std::optional<double> dip;                // rad
    std::optional<double> declination;        // rad, positive east: AzT = AzM + declination
    std::optional<double> convergence;        // rad, positive east: AzT = AzG + convergence
    std::optional<double> vertical_inc_limit; // rad
    // Site and date for a geomagnetic model (docs/magnetic-reference.md §4).
    std::optional<double> longitude;          // rad, east positive
    std::optional<double> altitude;           // m above the WGS-84 ellipsoid
    std::optional<double> survey_year;        // decimal year
    std::optional<std::string> magnetic_model; // e.g. "wmm2025"
    std::optional<bool> allow_extrapolation;  // outside the model's validity interval
    std::string magnetic_source; // how btotal/dip/declination were obtained (resolve_magnetic_reference)
    // Projected CRS of grid azimuths (EPSG:NNNN or a UTM zone "31N"): the grid convergence is
    // computed from it, the latitude and the longitude when not given (grid_convergence.hpp).
    std::optional<std::string> crs;
    std::string convergence_source; // how the convergence was obtained (empty: given)

    // Fills every parameter that is unset here from `lower` (lower precedence).
    void fill_from(const WellParameters& lower);
};

enum class AzimuthReference { True, Grid, Magnetic };

// Structure of arrays; station 0 is the tie-on (docs/error-model.md §1.5).
struct Survey {
    std::string source;              // file name, for messages
    std::vector<double> md;          // m, strictly increasing
    std::vector<double> inc;         // rad, [0, pi]
    std::vector<double> azi;         // rad, azimuth as read (in `azimuth_reference`), [0, 2pi)
    std::vector<double> tvd;         // m, listed TVD (optional: empty when not given)
    std::vector<double> time_s;      // s, elapsed time at the station (optional)
    std::vector<int> line;           // source line of each station (1-based), for messages
    // The `leg` (or `tool`) column: the survey-program leg that measured each station, by name
    // (docs/survey-program.md §3). Empty when the survey has no such column.
    std::vector<std::string> leg;
    bool has_leg_column = false;
    AzimuthReference azimuth_reference = AzimuthReference::True;
    WellParameters params;           // from `# key: value` metadata
    std::vector<std::pair<std::string, std::string>> metadata; // every metadata line, in order

    std::size_t size() const { return md.size(); }
    // Source line of station k; 0 when the survey was not read from a file.
    int line_of(std::size_t k) const { return k < line.size() ? line[k] : 0; }
};

// Azimuths in the NEV frame (true north) for every station, rad in [0, 2pi).
// Needs the declination (magnetic surveys) or the convergence (grid surveys).
std::vector<double> true_azimuths(const Survey& survey, const WellParameters& params);

// Offset added to the survey's azimuths to obtain true azimuths, rad.
double azimuth_offset_to_true(const Survey& survey, const WellParameters& params);

enum class PositionMethod { MinimumCurvature, BalancedTangential };

struct Positions {
    std::vector<double> north, east, tvd; // m, relative to the tie-on (station 0 at 0,0,tvd0)
};

// Positions station by station (streaming form of compute_positions, bit-identical to it).
class PositionIntegrator {
public:
    explicit PositionIntegrator(PositionMethod method, double tvd0 = 0.0, double north0 = 0.0,
                                double east0 = 0.0)
        : method_(method), north_(north0), east_(east0), tvd_(tvd0) {}
    // Adds the next station (md m, inc and true azimuth rad) and returns its position.
    void add(double md, double inc, double azi_true, double& north, double& east, double& tvd);

private:
    PositionMethod method_;
    bool first_ = true;
    double md_ = 0, inc_ = 0, azi_ = 0, un_ = 0, ue_ = 0, uv_ = 0;
    double north_ = 0, east_ = 0, tvd_ = 0;
};

// Positions of every station. `azi_true` in rad (NEV frame). `tvd0` is the tie-on TVD.
Positions compute_positions(const std::vector<double>& md, const std::vector<double>& inc,
                            const std::vector<double>& azi_true, PositionMethod method,
                            double tvd0 = 0.0);

// Dogleg angle between two stations (docs/error-model.md §1.3, haversine form), rad.
double dogleg(double inc1, double azi1, double inc2, double azi2);

// Minimum-curvature ratio factor RF(beta) (docs/error-model.md §1.3), with the series for beta < 1e-4.
double ratio_factor(double beta);

// x wrapped to [-pi, pi) with a floor-based modulo (docs/error-model.md §1.4).
double wrap_pi(double x);
// x wrapped to [0, 2pi).
double wrap_two_pi(double x);

} // namespace eou
