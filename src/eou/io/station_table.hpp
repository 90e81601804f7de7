// The station table of `eou run` (and of each `eou batch` hole): the fixed 21 columns of
// docs/cli.md, optionally followed by the direction of each ellipsoid axis.
//   md, inc, azi, north, east, tvd, cov_nn, cov_ee, cov_vv, cov_ne, cov_nv, cov_ev,
//   sigma_n, sigma_e, sigma_v, horiz_major, horiz_minor, horiz_major_azi, axis_1, axis_2, axis_3
//   [, axis_1_azi, axis_1_inc, axis_2_azi, axis_2_inc, axis_3_azi, axis_3_inc]
// Lengths in the output unit (`unit_m` metres per unit), angles in deg, cov_* in m² (1σ) or,
// with `cov_unit_m` (eou run --output-unit), in the output unit squared.
#pragma once

#include "eou/io/table.hpp"
#include "eou/station_row.hpp"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace eou::io {

std::vector<std::string> station_columns(bool orientation);

// Header line naming the unit of every column; `cov_unit` the unit of cov_* ("m" -> m2).
std::string station_units_line(const std::string& unit_name, bool orientation,
                               const std::string& cov_unit = "m");

// Writes the cells of `r` (no begin_row/end_row: callers may add columns). cov_* are divided
// by cov_unit_m² (1: m²).
void write_station_cells(TableWriter& w, const StationRow& r, double unit_m, bool orientation,
                         double cov_unit_m = 1.0);

// Short names accepted by --columns (TableWriter::Options::aliases): n, e, v, sn, se, sv,
// major, minor, major_azi, and the groups position (north, east, tvd), cov (the six cov_*),
// sigma (sigma_n, sigma_e, sigma_v), ellipse (horiz_major, horiz_minor, horiz_major_azi).
std::vector<std::pair<std::string, std::vector<std::string>>> station_column_aliases();

// --stations: which stations a table keeps (docs/cli.md "eou run").
//   all          every station (default)
//   td           the last station only
//   every:N      stations 0, N, 2N, ... and the last (N a count)
//   every:30m    the first station and the first at or past each further 30 m of MD (units m,
//                cm, mm, ft, in), and the last
//   md:A,B,...   the stations at exactly these MDs (in the table's output unit; |diff| <= 1e-6
//                m); an MD without a station is an error at the end (finish()).
// Rows arrive in order; keep() says whether to write a row now, and the last row, unknown
// until the input ends, is held back: hold() stores it, last() returns it at the end.
class StationSelection {
public:
    StationSelection() = default;
    // Throws eou::Error naming --stations and what was expected.
    StationSelection(const std::string& spec, double unit_m);

    bool all() const { return kind_ == Kind::All; }
    // Whether station `r` (index, md in m) is written when it is not the last one.
    bool keep(const StationRow& r);
    // Whether the last station is written (every form but md: keeps it; md: if listed).
    bool keep_last(const StationRow& r);
    // Throws eou::Error for the listed MDs that matched no station.
    void finish() const;
    std::string description() const; // for the header

private:
    enum class Kind { All, Td, EveryCount, EveryLength, Md };
    Kind kind_ = Kind::All;
    std::string spec_;
    double unit_m_ = 1.0;
    std::size_t count_ = 1;
    double step_m_ = 0, next_m_ = 0;
    bool first_ = true;
    std::vector<double> md_m_;
    std::vector<bool> found_;
    bool match(double md_m);
};

} // namespace eou::io
