// See station_table.hpp.
#include "eou/io/station_table.hpp"

#include "eou/error.hpp"
#include "eou/units.hpp"

#include <charconv>
#include <cctype>
#include <cmath>

namespace eou::io {

std::vector<std::string> station_columns(bool orientation) {
    std::vector<std::string> c = {
        "md",      "inc",         "azi",         "north",           "east",   "tvd",     "cov_nn",
        "cov_ee",  "cov_vv",      "cov_ne",      "cov_nv",          "cov_ev", "sigma_n", "sigma_e",
        "sigma_v", "horiz_major", "horiz_minor", "horiz_major_azi", "axis_1", "axis_2",  "axis_3"};
    if (orientation)
        for (int i = 1; i <= 3; ++i) {
            c.push_back("axis_" + std::to_string(i) + "_azi");
            c.push_back("axis_" + std::to_string(i) + "_inc");
        }
    return c;
}

std::string station_units_line(const std::string &unit, bool orientation,
                               const std::string &cov_unit) {
    const std::string cov = "cov_* in " + cov_unit + "2 (1 sigma)";
    if (!orientation)
        return "units: md, north, east, tvd, sigma_*, horiz_major, horiz_minor, axis_* in " + unit +
               "; inc, azi, horiz_major_azi in deg; " + cov;
    return "units: md, north, east, tvd, sigma_*, horiz_major, horiz_minor, axis_1, axis_2, axis_3 "
           "in " +
           unit +
           "; inc, azi, horiz_major_azi, axis_*_azi, axis_*_inc in deg (axis direction: "
           "azimuth from true north, inclination from vertical down); " + cov;
}

void write_station_cells(TableWriter &w, const StationRow &r, double lu, bool orientation,
                         double cov_unit_m) {
    const StationUncertainty &u = r.k_sigma;
    Cov6 c = r.cov;
    if (cov_unit_m != 1.0) {
        const double f = cov_unit_m * cov_unit_m;
        c.nn /= f;
        c.ee /= f;
        c.vv /= f;
        c.ne /= f;
        c.nv /= f;
        c.ev /= f;
    }
    double v[27] = {r.md / lu,
                    r.inc / units::kDeg,
                    r.azi / units::kDeg,
                    r.north / lu,
                    r.east / lu,
                    r.tvd / lu,
                    c.nn,
                    c.ee,
                    c.vv,
                    c.ne,
                    c.nv,
                    c.ev,
                    u.sigma_n / lu,
                    u.sigma_e / lu,
                    u.sigma_v / lu,
                    u.horizontal.major / lu,
                    u.horizontal.minor / lu,
                    u.horizontal.major_azi / units::kDeg};
    std::size_t n = 18;
    for (double a : u.ellipsoid.axis)
        v[n++] = a / lu;
    if (orientation)
        for (int i = 0; i < 3; ++i) {
            v[n++] = u.ellipsoid.azimuth[i] / units::kDeg;
            v[n++] = u.ellipsoid.inclination[i] / units::kDeg;
        }
    w.numbers(v, n);
}

std::vector<std::pair<std::string, std::vector<std::string>>> station_column_aliases() {
    return {{"n", {"north"}},
            {"e", {"east"}},
            {"v", {"tvd"}},
            {"sn", {"sigma_n"}},
            {"se", {"sigma_e"}},
            {"sv", {"sigma_v"}},
            {"major", {"horiz_major"}},
            {"minor", {"horiz_minor"}},
            {"major_azi", {"horiz_major_azi"}},
            {"position", {"north", "east", "tvd"}},
            {"cov", {"cov_nn", "cov_ee", "cov_vv", "cov_ne", "cov_nv", "cov_ev"}},
            {"sigma", {"sigma_n", "sigma_e", "sigma_v"}},
            {"ellipse", {"horiz_major", "horiz_minor", "horiz_major_azi"}}};
}

namespace {

[[noreturn]] void bad_stations(const std::string &spec, const std::string &what) {
    throw Error("--stations " + spec + ": " + what +
                "; expected all, td, every:N (every Nth station), every:LENGTH (e.g. every:30m, "
                "every:100ft) or md:LIST (e.g. md:0,500,1000 in the output unit)");
}

bool parse_number(std::string_view t, double &v) {
    while (!t.empty() && t.front() == ' ') t.remove_prefix(1);
    while (!t.empty() && t.back() == ' ') t.remove_suffix(1);
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    return r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(v);
}

} // namespace

StationSelection::StationSelection(const std::string &spec, double unit_m)
    : spec_(spec), unit_m_(unit_m) {
    if (spec == "all") return;
    if (spec == "td") {
        kind_ = Kind::Td;
        return;
    }
    if (spec.rfind("every:", 0) == 0) {
        const std::string v = spec.substr(6);
        std::size_t i = 0;
        while (i < v.size() && (std::isdigit(static_cast<unsigned char>(v[i])) || v[i] == '.')) ++i;
        double x = 0;
        if (i == 0 || !parse_number(std::string_view(v).substr(0, i), x) || !(x > 0))
            bad_stations(spec, "'" + v + "' is not a positive number");
        const std::string unit = v.substr(i);
        if (unit.empty()) {
            if (x != std::floor(x)) bad_stations(spec, "a station count must be a whole number");
            kind_ = Kind::EveryCount;
            count_ = static_cast<std::size_t>(x);
            return;
        }
        double f = 0;
        if (unit == "m") f = 1.0;
        else if (unit == "cm") f = 0.01;
        else if (unit == "mm") f = 0.001;
        else if (unit == "ft") f = 0.3048;
        else if (unit == "in") f = 0.0254;
        else bad_stations(spec, "unknown unit '" + unit + "' (m, cm, mm, ft, in, or none for a count)");
        kind_ = Kind::EveryLength;
        step_m_ = x * f;
        return;
    }
    if (spec.rfind("md:", 0) == 0) {
        kind_ = Kind::Md;
        const std::string list = spec.substr(3);
        for (const std::string &item : split_list(list)) {
            double x = 0;
            if (!parse_number(item, x)) bad_stations(spec, "'" + item + "' is not a number");
            md_m_.push_back(x * unit_m);
        }
        if (md_m_.empty()) bad_stations(spec, "no MD listed");
        found_.assign(md_m_.size(), false);
        return;
    }
    bad_stations(spec, "unknown form");
}

bool StationSelection::match(double md) {
    bool any = false;
    for (std::size_t i = 0; i < md_m_.size(); ++i)
        if (std::abs(md - md_m_[i]) <= 1e-6) {
            found_[i] = true;
            any = true;
        }
    return any;
}

bool StationSelection::keep(const StationRow &r) {
    switch (kind_) {
    case Kind::All: return true;
    case Kind::Td: return false;
    case Kind::EveryCount: return r.index % count_ == 0;
    case Kind::EveryLength:
        if (first_) {
            first_ = false;
            next_m_ = r.md + step_m_;
            return true;
        }
        if (r.md + 1e-9 < next_m_) return false;
        while (next_m_ <= r.md + 1e-9) next_m_ += step_m_;
        return true;
    case Kind::Md: return match(r.md);
    }
    return true;
}

bool StationSelection::keep_last(const StationRow &r) {
    if (kind_ == Kind::Md) return match(r.md);
    return true;
}

void StationSelection::finish() const {
    std::string missing;
    for (std::size_t i = 0; i < md_m_.size(); ++i)
        if (!found_[i]) missing += (missing.empty() ? "" : ", ") + number_text(md_m_[i] / unit_m_, 10);
    if (!missing.empty())
        throw Error("--stations " + spec_ + ": no station at MD " + missing +
                    " (in the output unit); expected MDs of survey stations (the covariance "
                    "exists only at stations)");
}

std::string StationSelection::description() const {
    switch (kind_) {
    case Kind::All: return "all";
    case Kind::Td: return "the last station (TD)";
    case Kind::EveryCount:
        return "stations 0, " + std::to_string(count_) + ", " + std::to_string(2 * count_) +
               ", ... (every " + std::to_string(count_) + "), and the last";
    case Kind::EveryLength:
        return "the first station, the first at or past each further " + number_text(step_m_, 10) +
               " m of MD, and the last";
    case Kind::Md: return "the stations at MD " + spec_.substr(3) + " (output unit)";
    }
    return spec_;
}

} // namespace eou::io
