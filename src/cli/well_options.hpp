// Options shared by the subcommands that run the error model: well parameters
// (docs/cli.md "Well parameters"), depth/output units, --sigma, --format, --output.
#pragma once

#include "eou/io/survey_csv.hpp"
#include "eou/io/table.hpp"
#include "eou/propagate.hpp"
#include "eou/survey.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace eou::cli {

struct WellOptions {
    std::optional<double> latitude_deg, gravity, btotal, dip_deg, declination_deg,
        convergence_deg, vertical_inc_limit_deg;
    std::string depth_unit, azimuth_reference;
    // Magnetic reference from a geomagnetic model (docs/magnetic-reference.md §4).
    std::optional<double> longitude_deg, altitude_m;
    std::string date, magnetic_model;
    std::string crs; // projected CRS of grid azimuths, for the grid convergence
    bool allow_extrapolation = false;
    // Time base of continuous gyro terms (docs/error-model.md §4.5): s between stations, or m/h running speed.
    std::optional<double> time_per_station_s, running_speed_m_per_h;

    void add(CLI::App& cmd);
    WellParameters parameters() const;          // internal units
    io::SurveyReadOptions read_options() const; // throws on a bad unit/reference
    TimeBase time_base() const;                 // internal units (h, m/h)
};

struct OutputUnit {
    std::string name = "m";
    double metres = 1.0; // metres per output unit
};
OutputUnit parse_output_unit(const std::string& s);

// "2 (per-axis; 1-D 95.45 %, 2-D ellipse 86.47 %, 3-D ellipsoid 73.85 %)"
std::string sigma_label(double k);

} // namespace eou::cli
