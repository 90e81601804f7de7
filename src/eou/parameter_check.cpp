#include "eou/parameter_check.hpp"

#include "eou/error.hpp"
#include "eou/io/table.hpp"
#include "eou/units.hpp"

#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace eou {

namespace {

std::string text(double v) { return io::number_text(v, 10); }

struct Param {
    std::optional<double> WellParameters::*member;
    const char* option;   // command line
    const char* key;      // survey metadata and model parameters
    double unit;          // internal per displayed unit
    const char* unit_name;
    double lo, hi;        // displayed units
    bool lo_open, hi_open;
};

constexpr double kInf = 1e300;

const Param kParams[] = {
    {&WellParameters::latitude, "--latitude", "latitude_deg", units::kDeg, "deg", -90, 90, false, false},
    // Earth's gravity is 9.78-9.83 m/s2 at the surface; a value far outside is a unit slip
    // (1 for "1 g") or a typo, and would scale every accelerometer term silently.
    {&WellParameters::gravity, "--gravity", "gravity_mps2", 1.0, "m/s2", 9.7, 9.9, false, false},
    // The main geomagnetic field is ~22,000-67,000 nT at the surface (WMM2025); the range
    // leaves room for crustal anomalies but refuses a value in the wrong unit (uT, gauss).
    {&WellParameters::btotal, "--btotal", "btotal_nT", 1.0, "nT", 10000, 100000, false, false},
    {&WellParameters::dip, "--dip", "dip_deg", units::kDeg, "deg", -90, 90, true, true},
    {&WellParameters::declination, "--declination", "declination_deg", units::kDeg, "deg", -180, 180, false, false},
    {&WellParameters::convergence, "--convergence", "convergence_deg", units::kDeg, "deg", -180, 180, false, false},
    {&WellParameters::vertical_inc_limit, "--vertical-inc-limit", "vertical_inc_limit_deg", units::kDeg, "deg", 0, 90, false, true},
};

std::string range_text(const Param& p) {
    if (p.hi >= kInf) return std::string(p.lo_open ? "> " : ">= ") + text(p.lo) + " " + p.unit_name;
    return std::string("in ") + (p.lo_open ? "(" : "[") + text(p.lo) + ", " + text(p.hi) +
           (p.hi_open ? ")" : "]") + " " + p.unit_name;
}

bool inside(const Param& p, double v) {
    if (!std::isfinite(v)) return false;
    if (p.lo_open ? !(v > p.lo) : !(v >= p.lo)) return false;
    if (p.hi >= kInf) return true;
    return p.hi_open ? v < p.hi : v <= p.hi;
}

[[noreturn]] void fail_model(const ToolModel& m, const std::string& what) {
    throw InputError({m.file, 0, 0, "parameters"}, "model parameter " + what);
}

} // namespace

void check_parameter_ranges(const std::vector<ParameterLayer>& layers) {
    for (const Param& p : kParams) {
        for (const ParameterLayer& l : layers) {
            const std::optional<double>& v = l.values->*p.member;
            if (!v) continue; // the next layer may give it
            SourceLocation where{l.file, 0, 0, p.key};
            std::string from;
            switch (l.kind) {
            case ParameterLayer::Option:
                where = {"", 0, 0, p.option};
                from = std::string("(from ") + p.option + ")";
                break;
            case ParameterLayer::Metadata:
                from = std::string("(from '# ") + p.key + ":' in " + l.what + ")";
                break;
            case ParameterLayer::Program:
                where.field = std::string("well.") + p.key;
                from = std::string("(from well.") + p.key + " in the survey program)";
                break;
            case ParameterLayer::Model: from = "(from the model's parameters)"; break;
            }
            const double shown = *v / p.unit;
            if (!inside(p, shown))
                throw InputError(where, std::string(p.key) + " = " + text(shown) + " " + from +
                                            "; must be " + range_text(p));
            break; // the resolved value is this layer's
        }
    }
}

void check_parameters(const WellParameters& cli, const Survey& survey, const ToolModel& model,
                      const WellParameters* program, const std::string& program_source) {
    std::vector<ParameterLayer> layers = {{&cli, "", ParameterLayer::Option, ""},
                                          {&survey.params, survey.source, ParameterLayer::Metadata,
                                           "the survey"}};
    if (program) layers.push_back({program, program_source, ParameterLayer::Program, ""});
    layers.push_back({&model.parameters.well, model.file, ParameterLayer::Model, ""});
    check_parameter_ranges(layers);

    const ModelParameters& mp = model.parameters;
    if (!(mp.inc_min >= 0 && mp.inc_min <= mp.inc_max && mp.inc_max <= units::kPi + 1e-12))
        fail_model(model, "inclination range [" + text(mp.inc_min / units::kDeg) + ", " +
                              text(mp.inc_max / units::kDeg) +
                              "] deg; must satisfy 0 <= min <= max <= 180 deg");
    if (!(mp.vertical_inc_limit >= 0 && mp.vertical_inc_limit < units::kPi / 2))
        fail_model(model, "vertical_inc_limit = " + text(mp.vertical_inc_limit / units::kDeg) +
                              " deg; must be in [0, 90) deg");
    if (!(mp.noise_reduction_factor > 0 && std::isfinite(mp.noise_reduction_factor)))
        fail_model(model, "noise_reduction_factor = " + text(mp.noise_reduction_factor) +
                              "; must be > 0");
    if (!(mp.earth_rate > 0 && std::isfinite(mp.earth_rate)))
        fail_model(model, "earth_rate = " + text(mp.earth_rate / units::kDeg) +
                              " deg/h; must be > 0");
    if (mp.has_gyro) {
        const GyroParameters& g = mp.gyro;
        if (g.running_speed && !(*g.running_speed > 0 && std::isfinite(*g.running_speed)))
            fail_model(model, "gyro.running_speed = " + text(*g.running_speed) +
                                  " m/h; must be > 0 (a negative speed would make the elapsed "
                                  "time, and with it the drift terms, vanish)");
        if (!(g.stop_time >= 0 && std::isfinite(g.stop_time)))
            fail_model(model, "gyro.stop_time = " + text(g.stop_time * 3600.0) + " s; must be >= 0");
        if (g.station_time && !(*g.station_time > 0 && std::isfinite(*g.station_time)))
            fail_model(model, "gyro.station_time = " + text(*g.station_time * 3600.0) +
                                  " s; must be > 0");
        if (g.min_distance_between_inits && !(*g.min_distance_between_inits >= 0))
            fail_model(model, "gyro.min_distance_between_inits = " +
                                  text(*g.min_distance_between_inits) + " m; must be >= 0");
    }
}

} // namespace eou
