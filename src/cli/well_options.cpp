#include "cli/well_options.hpp"
#include "cli/magnetic_options.hpp"

#include "eou/error.hpp"
#include "eou/ellipsoid.hpp"
#include "eou/units.hpp"

#include <cmath>
#include <cstdio>

namespace eou::cli {

void WellOptions::add(CLI::App& cmd) {
    cmd.add_option("--latitude", latitude_deg, "Latitude, degrees (gyro terms)")->group("Well parameters");
    cmd.add_option("--gravity", gravity, "Gravity, m/s2")->group("Well parameters");
    cmd.add_option("--btotal", btotal, "Total magnetic field, nT")->group("Well parameters");
    cmd.add_option("--dip", dip_deg, "Magnetic dip, degrees")->group("Well parameters");
    cmd.add_option("--declination", declination_deg, "Magnetic declination, degrees (east positive)")->group("Well parameters");
    cmd.add_option("--convergence", convergence_deg, "Grid convergence, degrees (east positive)")->group("Well parameters");
    cmd.add_option("--crs", crs,
                   "Projected CRS of grid azimuths (EPSG:NNNN or a UTM zone such as 31N): the "
                   "grid convergence from PROJ at --latitude/--longitude when --convergence is "
                   "not given")->group("Well parameters");
    cmd.add_option("--vertical-inc-limit", vertical_inc_limit_deg, "Inclination below which a station is vertical (singular), degrees")->group("Well parameters");
    add_magnetic_model_options(cmd, *this);
    cmd.add_option("--depth-unit", depth_unit, "Unit of survey depths: m, ft or usft (default: from the file, else m)")
        ->check(CLI::IsMember({"m", "ft", "usft"}));
    cmd.add_option("--azimuth-reference", azimuth_reference, "Azimuth reference of the survey: true, grid or magnetic (default: from the file, else true)")
        ->check(CLI::IsMember({"true", "grid", "magnetic"}));
    auto* tps = cmd.add_option("--time-per-station", time_per_station_s, "Elapsed time between stations, s, for continuous gyro terms (overrides a time_s column)")->group("Gyro time base");
    cmd.add_option("--running-speed", running_speed_m_per_h, "Running speed of a continuous gyro, m/h (plus the model's gyro.stop_time per interval)")->group("Gyro time base")->excludes(tps);
}

TimeBase WellOptions::time_base() const {
    TimeBase t;
    if (time_per_station_s) {
        if (!(*time_per_station_s > 0) || !std::isfinite(*time_per_station_s))
            throw Error("--time-per-station = " + std::to_string(*time_per_station_s) + "; must be > 0 seconds");
        t.time_per_station = *time_per_station_s / 3600.0;
    }
    if (running_speed_m_per_h) {
        if (!(*running_speed_m_per_h > 0) || !std::isfinite(*running_speed_m_per_h))
            throw Error("--running-speed = " + std::to_string(*running_speed_m_per_h) + "; must be > 0 m/h");
        t.running_speed = *running_speed_m_per_h;
    }
    return t;
}

WellParameters WellOptions::parameters() const {
    WellParameters p;
    auto conv = [](const std::optional<double>& v, double f) -> std::optional<double> {
        if (!v) return std::nullopt;
        return *v * f;
    };
    p.latitude = conv(latitude_deg, units::kDeg);
    p.gravity = gravity;
    p.btotal = btotal;
    p.dip = conv(dip_deg, units::kDeg);
    p.declination = conv(declination_deg, units::kDeg);
    p.convergence = conv(convergence_deg, units::kDeg);
    p.vertical_inc_limit = conv(vertical_inc_limit_deg, units::kDeg);
    if (p.gravity && !(*p.gravity > 0)) throw Error("--gravity must be > 0");
    if (p.btotal && !(*p.btotal > 0)) throw Error("--btotal must be > 0");
    if (latitude_deg && (*latitude_deg < -90 || *latitude_deg > 90)) throw Error("--latitude must be in [-90, 90] degrees");
    if (dip_deg && (*dip_deg <= -90 || *dip_deg >= 90)) throw Error("--dip must be in (-90, 90) degrees");
    if (vertical_inc_limit_deg && *vertical_inc_limit_deg < 0) throw Error("--vertical-inc-limit must be >= 0");
    apply_magnetic_model_options(*this, p);
    if (!crs.empty()) p.crs = crs;
    return p;
}

io::SurveyReadOptions WellOptions::read_options() const {
    io::SurveyReadOptions o;
    if (!depth_unit.empty()) o.depth_unit = io::parse_depth_unit(depth_unit);
    if (!azimuth_reference.empty()) o.azimuth_reference = io::parse_azimuth_reference(azimuth_reference);
    return o;
}

OutputUnit parse_output_unit(const std::string& s) {
    if (s == "m") return {"m", 1.0};
    if (s == "cm") return {"cm", 0.01};
    if (s == "mm") return {"mm", 0.001};
    if (s == "ft") return {"ft", units::kFoot};
    throw Error("unknown output unit '" + s + "'; expected m, cm, mm or ft");
}

std::string sigma_label(double k) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%g (per-axis; 1-D %.2f %%, 2-D ellipse %.2f %%, 3-D ellipsoid %.2f %%)",
                  k, 100 * confidence_probability(k, 1), 100 * confidence_probability(k, 2),
                  100 * confidence_probability(k, 3));
    return buf;
}

} // namespace eou::cli
