#include "eou/well.hpp"

#include "eou/grid_convergence.hpp"

#include "eou/io/table.hpp"
#include "eou/magnetic_reference.hpp"
#include "eou/parameter_check.hpp"
#include "eou/units.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace eou {

namespace {

std::string num(double v) { return io::number_text(v, 10); }

// the model's assumptions (constant tool errors along a course, minimum-curvature
// arcs between stations) weaken on long courses. Threshold 100 ft = 30.48 m, so the usual
// 30 m and 100 ft survey intervals pass.
constexpr double kLongCourse = 30.48; // m

// --crs (docs/raw-survey.md §6): the convergence of the projected CRS at the well's latitude
// and longitude, unless a convergence is given.
void resolve_grid_convergence(WellParameters& p) {
    if (p.convergence || !p.crs) return;
    if (!p.latitude || !p.longitude)
        throw InputError({"", 0, 0, "crs"},
                         "crs " + *p.crs + " is given to compute the grid convergence, but the " +
                             (p.latitude ? "longitude" : "latitude") + " is not; expected " +
                             "--latitude and --longitude (or '# latitude_deg:' and "
                             "'# longitude_deg:' in the survey), or --convergence");
    p.convergence = grid_convergence(*p.crs, *p.latitude, *p.longitude);
    p.convergence_source = num(*p.convergence / units::kDeg) + " deg from PROJ, " +
                           crs_code(*p.crs) + " at latitude " + num(*p.latitude / units::kDeg) +
                           " deg, longitude " + num(*p.longitude / units::kDeg) + " deg";
}

} // namespace

WellPreparer::WellPreparer(const ToolModel& model, const Survey& header, const WellParameters& cli,
                           PositionMethod method)
    : WellPreparer(model, header, cli, method, ProgramLayer{}) {}

WellPreparer::WellPreparer(const ToolModel& model, const Survey& header, const WellParameters& cli,
                           PositionMethod method, const ProgramLayer& program)
    : model_(model), source_(header.source), method_(method), north0_(program.north0),
      east0_(program.east0), tvd0_(program.tvd0), legs_(program.legs) {
    // whatever layer each value comes from
    check_parameters(cli, header, model, program.well, program.source);
    params_ = cli;
    params_.fill_from(header.params);
    if (program.well) params_.fill_from(*program.well);
    resolve_magnetic_reference(params_); // explicit values win; before the model's defaults
    resolve_grid_convergence(params_);
    explicit_ = params_;
    params_.fill_from(model.parameters.well);
    azimuth_offset_ = azimuth_offset_to_true(header, params_);
}

void WellPreparer::add(const Survey& chunk, WellGeometry& g, Positions& pos) {
    const std::size_t n = chunk.size();
    const bool has_tvd = !chunk.tvd.empty(), has_time = !chunk.time_s.empty();
    g.md.assign(chunk.md.begin(), chunk.md.end());
    g.inc.assign(chunk.inc.begin(), chunk.inc.end());
    g.azi.resize(n);
    for (std::size_t k = 0; k < n; ++k)
        g.azi[k] = azimuth_offset_ == 0.0 ? chunk.azi[k] : wrap_two_pi(chunk.azi[k] + azimuth_offset_);
    g.time_h.resize(has_time ? n : 0);
    for (std::size_t k = 0; k < g.time_h.size(); ++k) g.time_h[k] = chunk.time_s[k] / 3600.0;
    if (!integ_ && n > 0) {
        double tvd0 = 0.0;
        if (has_tvd) {
            tvd0 = chunk.tvd[0];
        } else if (tvd0_) {
            tvd0 = *tvd0_;
        } else if (chunk.md[0] != 0.0) {
            tvd0 = chunk.md[0];
            start_warnings_.push_back(source_ + ": the tie-on is at MD " + std::to_string(chunk.md[0]) +
                                      " m and no TVD column is given; its TVD is taken equal to "
                                      "its MD (vertical above the tie-on)");
        }
        integ_.emplace(method_, tvd0, north0_.value_or(0.0), east0_.value_or(0.0));
    }
    pos.north.resize(n);
    pos.east.resize(n);
    pos.tvd.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        try {
            integ_->add(g.md[k], g.inc[k], g.azi[k], pos.north[k], pos.east[k], pos.tvd[k]);
        } catch (const InputError& e) { // a course the position method cannot follow
            throw InputError({source_, chunk.line_of(k), 0, e.where().field}, e.message());
        }
    }
    if (has_tvd) g.tvd.assign(chunk.tvd.begin(), chunk.tvd.end());
    else g.tvd = pos.tvd;

    // docs/ipm-yaml.md §11 rule 5 (stations outside the model's inclination range, the tie-on
    // excepted) and long courses: counted here, reported by finish_warnings().
    for (std::size_t k = 0; k < n; ++k, ++count_) {
        const int line = chunk.line_of(k);
        if (count_ > 0) {
            while (leg_ + 1 < legs_.size() && chunk.md[k] > legs_[leg_].first) ++leg_;
            const ToolModel& m = legs_.empty() ? model_ : *legs_[leg_].second;
            const auto& p = m.parameters;
            if (chunk.inc[k] < p.inc_min - 1e-12 || chunk.inc[k] > p.inc_max + 1e-12) {
                if (outside_++ == 0) {
                    first_outside_md_ = chunk.md[k];
                    first_outside_line_ = line;
                    first_outside_model_ = &m;
                }
            }
            const double dmd = chunk.md[k] - last_md_;
            if (dmd > kLongCourse + 1e-9) {
                if (longer_++ == 0) first_long_line_ = line;
                longest_ = std::max(longest_, dmd);
            }
            // A listed TVD is used by the depth-weighted terms; its change over a course must
            // be the one the MD and inclinations give (within 1 % of the course + 5 cm for
            // rounding and another position method): TVD > MD, a TVD that falls while the
            // hole points down, or a TVD in another unit than the MD.
            if (has_tvd) {
                const double listed = chunk.tvd[k] - last_tvd_, computed = pos.tvd[k] - last_ctvd_;
                if (std::abs(listed - computed) > 0.01 * dmd + 0.05 && tvd_bad_++ == 0) {
                    first_tvd_line_ = line;
                    first_tvd_md_ = chunk.md[k];
                    first_tvd_listed_ = listed;
                    first_tvd_computed_ = computed;
                }
            }
        } else if (has_tvd && chunk.tvd[0] > chunk.md[0] + 0.05 && tvd_bad_++ == 0) {
            first_tvd_line_ = line; // the tie-on: TVD and MD share a datum, so TVD <= MD
            first_tvd_md_ = chunk.md[0];
            first_tvd_listed_ = chunk.tvd[0];
            first_tvd_computed_ = chunk.md[0];
        }
        last_md_ = chunk.md[k];
        if (has_tvd) last_tvd_ = chunk.tvd[k];
        last_ctvd_ = pos.tvd[k];
    }
}

std::vector<std::string> WellPreparer::finish_warnings() const {
    std::vector<std::string> w;
    const ToolModel& fm = first_outside_model_ ? *first_outside_model_ : model_;
    const auto& p = fm.parameters;
    if (outside_ > 0)
        w.push_back(format_location({source_, first_outside_line_, 0, ""}) + ": " +
                    std::to_string(outside_) + " station(s) outside " +
                    (legs_.size() > 1 ? "their leg's model's valid inclination range (first: " +
                                            fm.info.short_name + ", "
                                      : std::string("the model's valid inclination range ")) +
                    "[" + num(p.inc_min / units::kDeg) + ", " +
                    num(p.inc_max / units::kDeg) + "] deg" + (legs_.size() > 1 ? ")" : "") +
                    " (first at MD " + num(first_outside_md_) +
                    " m); results there are outside the model's validity");
    if (tvd_bad_ > 0)
        w.push_back(format_location({source_, first_tvd_line_, 0, ""}) + ": " +
                    std::to_string(tvd_bad_) + " station(s) whose listed TVD disagrees with " +
                    "MD and inclination (first at MD " + num(first_tvd_md_) + " m: TVD change " +
                    num(first_tvd_listed_) + " m listed, " + num(first_tvd_computed_) +
                    " m from the survey); TVD > MD, a falling TVD in a downward hole, or a TVD " +
                    "in another unit? The listed TVD is used by the depth-dependent terms");
    if (longer_ > 0)
        w.push_back(format_location({source_, first_long_line_, 0, ""}) + ": " +
                    std::to_string(longer_) + " course(s) longer than 30.48 m (100 ft), " +
                    "the longest " + num(longest_) + " m; the error model " +
                    "assumes short courses (survey intervals of 30 m / 100 ft or less)");
    return w;
}

PreparedWell prepare_well(const ToolModel& model, const Survey& survey, const WellParameters& cli,
                          PositionMethod method) {
    if (survey.size() == 0) throw InputError({survey.source, 0, 0, ""}, "the survey has no stations");
    WellPreparer prep(model, survey, cli, method);
    PreparedWell w;
    w.params = prep.params();
    w.azimuth_offset = prep.azimuth_offset();
    prep.add(survey, w.geometry, w.positions);
    w.warnings = prep.start_warnings();
    for (auto& s : prep.finish_warnings()) w.warnings.push_back(std::move(s));
    return w;
}

} // namespace eou
