// eou report: see report.hpp.
#include "eou/report.hpp"

#include "eou/error.hpp"
#include "eou/run.hpp"
#include "eou/io/report_doc.hpp"
#include "eou/io/station_table.hpp"
#include "eou/io/table.hpp"
#include "eou/svg_plot.hpp"
#include "eou/units.hpp"
#include "eou/weighting.hpp"
#include "eou/well.hpp"

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <memory>
#include <numeric>
#include <optional>
#include <sstream>

namespace eou {

namespace {

const char *const kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd",
                               "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};
// The first eight fixed; then distinct hues by the golden angle (20+ holes stay apart).
std::string color(std::size_t i) {
    const std::size_t n = sizeof kColors / sizeof kColors[0];
    if (i < n)
        return kColors[i];
    const double h = std::fmod(static_cast<double>(i - n) * 137.508, 360.0);
    const double l = (i % 2) ? 0.38 : 0.50, sat = 0.65;
    const double c = (1 - std::fabs(2 * l - 1)) * sat, x = c * (1 - std::fabs(std::fmod(h / 60, 2) - 1));
    const double m = l - c / 2;
    double r = 0, g = 0, b = 0;
    if (h < 60) r = c, g = x;
    else if (h < 120) r = x, g = c;
    else if (h < 180) g = c, b = x;
    else if (h < 240) g = x, b = c;
    else if (h < 300) r = x, b = c;
    else r = c, b = x;
    char buf[32];
    std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>((r + m) * 255 + 0.5),
                  static_cast<int>((g + m) * 255 + 0.5), static_cast<int>((b + m) * 255 + 0.5));
    return buf;
}

std::string num(double v, int digits = 6) {
    if (!std::isfinite(v))
        return "n/a";
    std::string s;
    io::append_number(s, std::fabs(v) < 1e-300 ? 0.0 : v, digits);
    return s;
}

// Fixed decimals for lengths and angles in tables (reads better than significant digits).
std::string fixed(double v, int decimals) {
    if (!std::isfinite(v))
        return "n/a";
    std::ostringstream o;
    o.setf(std::ios::fixed);
    o.precision(decimals);
    o << (std::fabs(v) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : v);
    return o.str();
}

// One model along one survey, as the report shows it. The rows stream past once (WellRun over
// the survey in memory, block by block) and only what the tables and plots use is kept: the
// tie-on and TD rows, the tolerance check, every plotted series already reduced to the points
// svg::write_svg draws (svg::Decimator: the same SVG bytes as from every point), the rows at the
// plan view's ellipse depths and the rows of the station table. The CSV of every station beside
// the report is written as the rows pass, never held.
struct Run {
    StationRow first, last; // the tie-on and TD
    std::vector<std::string> term_codes;
    std::vector<Cov6> per_term_last; // per term at TD
    std::vector<std::string> warnings;
    std::optional<ToleranceCheck> check;
    svg::Series sigma[4];            // K-sigma north, east, TVD, horizontal semi-major vs MD
    std::vector<svg::Series> limits; // per tolerance: its limit vs MD
    svg::Series path;                // plan view: east, north
    svg::Series section[3];          // vertical section: path, -w, +w (displacement, TVD)
    std::vector<StationRow> ellipse_rows; // at RunPlan::ellipses
    std::vector<StationRow> table_rows;   // the station table's stations
};

// What a run keeps besides its summary.
struct RunPlan {
    std::vector<std::size_t> ellipses;  // station indices, ascending (repeats allowed)
    std::size_t table_step = 0;         // station table: every step-th station and TD; 0: none
    bool section = false;               // vertical section along (un, ue)
    double un = 1, ue = 0;
    io::TableWriter *csv = nullptr;     // every station (eou run's columns to horiz_major_azi)
};

std::size_t axis_index(ToleranceAxis a) {
    switch (a) {
    case ToleranceAxis::North:
        return 0;
    case ToleranceAxis::East:
        return 1;
    case ToleranceAxis::Tvd:
        return 2;
    case ToleranceAxis::Horizontal:
        break;
    }
    return 3;
}

Run run_model(const WellTools &tools, const Survey &survey, const RunSettings &rs,
              const ReportInputs &in, const DesignReference &design, const RunPlan &plan) {
    Run r;
    const std::size_t n = survey.size();
    SurveyStations stations(survey); // refuses an empty survey
    WellRun run(tools, stations, rs);
    for (const ErrorTerm *t : run.terms())
        r.term_codes.push_back(t->code);
    r.check.emplace(in.tolerances, in.tolerance_rule, design);
    std::vector<svg::Decimator> sig(4, svg::Decimator(n)), lim(in.tolerances.size(), svg::Decimator(n)),
        sec(plan.section ? 3 : 0, svg::Decimator(n));
    svg::Decimator path(n);
    const double k = in.sigma, un = plan.un, ue = plan.ue;
    std::size_t e = 0;
    WellRun::Block b;
    while (run.next(b)) {
        for (const StationRow &row : b.rows) {
            const std::size_t i = row.index;
            if (i == 0)
                r.first = row;
            if (i + 1 == n)
                r.last = row;
            r.check->add(row);
            const StationUncertainty &u = row.k_sigma;
            sig[0].add(row.md, u.sigma_n);
            sig[1].add(row.md, u.sigma_e);
            sig[2].add(row.md, u.sigma_v);
            sig[3].add(row.md, u.horizontal.major);
            for (std::size_t t = 0; t < lim.size(); ++t)
                lim[t].add(row.md, limit_at(in.tolerances[t], row.md));
            path.add(row.east, row.north);
            if (plan.section) {
                const Cov6 &cv = row.cov;
                // K sigma of the projection on the section direction (not an axis sigma).
                const double var = un * un * cv.nn + ue * ue * cv.ee + 2 * un * ue * cv.ne;
                const double d = un * row.north + ue * row.east;
                const double w = k * std::sqrt(std::max(var, 0.0));
                sec[0].add(d, row.tvd);
                sec[1].add(d - w, row.tvd);
                sec[2].add(d + w, row.tvd);
            }
            for (; e < plan.ellipses.size() && plan.ellipses[e] == i; ++e)
                r.ellipse_rows.push_back(row);
            if (plan.table_step > 0 && (i % plan.table_step == 0 || i + 1 == n))
                r.table_rows.push_back(row);
            if (plan.csv) {
                io::TableWriter &w = *plan.csv;
                w.begin_row();
                for (double v : {row.md, row.inc / units::kDeg, row.azi / units::kDeg, row.north,
                                 row.east, row.tvd, row.cov.nn, row.cov.ee, row.cov.vv,
                                 row.cov.ne, row.cov.nv, row.cov.ev, u.sigma_n, u.sigma_e,
                                 u.sigma_v, u.horizontal.major, u.horizontal.minor,
                                 u.horizontal.major_azi / units::kDeg})
                    w.number(v);
                w.end_row();
            }
        }
        if (b.raw.first + b.raw.count == n)
            r.per_term_last = b.raw.per_term_at(b.raw.count - 1);
    }
    r.warnings = run.warnings();
    for (std::size_t a = 0; a < 4; ++a)
        sig[a].take(r.sigma[a]);
    r.limits.resize(lim.size());
    for (std::size_t t = 0; t < lim.size(); ++t)
        lim[t].take(r.limits[t]);
    path.take(r.path);
    for (std::size_t c = 0; c < sec.size(); ++c)
        sec[c].take(r.section[c]);
    return r;
}

// The legs of the first survey program among the inputs, as shaded MD ranges (alternating greys).
std::vector<svg::Band> leg_bands(const ReportInputs &in, double td) {
    std::vector<svg::Band> bands;
    for (const ReportModel &m : in.models) {
        if (!m.program)
            continue;
        double from = 0;
        for (std::size_t l = 0; l < m.program->legs.size(); ++l) {
            const ToolLeg &leg = m.program->legs[l];
            svg::Band b;
            b.x0 = from;
            b.x1 = std::isinf(leg.to_md) ? td : leg.to_md;
            b.label = "leg " + std::to_string(l + 1) + " " + leg.model->info.short_name;
            b.color = l % 2 == 0 ? "#eeeeee" : "#f8f8f8";
            bands.push_back(b);
            from = leg.to_md;
        }
        break;
    }
    return bands;
}

} // namespace

Report make_report(const ReportInputs &in, ReportFormat format, const std::string &stem,
                   const ReportFileOpener &open) {
    if (in.models.empty())
        throw Error("eou report needs at least one --model");
    if (in.surveys.empty())
        throw Error("eou report needs at least one --survey");
    Report rep;
    io::ReportDoc doc(format == ReportFormat::Html, stem);
    const double k = in.sigma;
    const std::string ks = num(k, 4) + "σ";

    // Every model along every survey (the same path as eou run), each streamed once.
    std::vector<std::vector<Run>> runs(in.surveys.size());
    for (std::size_t s = 0; s < in.surveys.size(); ++s) {
        const Survey &sv = in.surveys[s].survey;
        const std::size_t n = sv.size();
        RunPlan plan;
        const std::size_t ne = std::max<std::size_t>(1, std::min(in.ellipses, n - 1));
        for (std::size_t e = 1; e <= ne; ++e)
            plan.ellipses.push_back((n - 1) * e / ne);
        // The station table and every station's CSV (first model) and the vertical section
        // along TD's azimuth (every model) are not on a site report's compact hole pages.
        const std::size_t step =
            n <= kMaxStationRows ? 1 : (n + kMaxStationRows - 2) / (kMaxStationRows - 1);
        std::ostringstream csv_text;
        std::unique_ptr<io::TableWriter> csv;
        std::string csv_name;
        for (std::size_t mi = 0; mi < in.models.size(); ++mi) {
            const ReportModel &m = in.models[mi];
            RunSettings rs;
            rs.cli = in.cli;
            rs.sigma = k;
            rs.ellipsoid = false; // the report shows sigmas and horizontal ellipses
            rs.propagation.per_term = true;
            rs.propagation.time = in.time;
            rs.source_name = in.surveys[s].file;
            rs.covariance_name = (m.program ? "the covariance of program " : "the covariance of model ") +
                                 m.label();
            const WellTools tools = m.program ? *m.program : WellTools(m.model);
            plan.table_step = !in.site && mi == 0 ? step : 0;
            if (!in.site && mi == 0 && n > 0) {
                // The section's direction: TD of the first model, before its rows stream.
                const EndPosition td = end_position(tools, sv, rs);
                const double vs_az =
                    (std::hypot(td.north, td.east) > 1e-9) ? std::atan2(td.east, td.north) : 0.0;
                plan.section = true;
                plan.un = std::cos(vs_az);
                plan.ue = std::sin(vs_az);
            }
            // Past the bound, every station goes to a CSV beside the report (eou run's columns).
            if (!in.site && mi == 0 && step > 1) {
                csv_name = stem + "-stations-" + std::to_string(s + 1) + ".csv";
                io::TableWriter::Options wo;
                std::vector<std::string> cols = io::station_columns(false);
                cols.resize(18); // through horiz_major_azi: the report derives no ellipsoid
                csv = std::make_unique<io::TableWriter>(
                    open ? open(csv_name) : csv_text, io::Format::Csv,
                    std::vector<std::string>{
                        "eou " + in.version + " report: every station of " + in.surveys[s].file +
                            ", " + in.models[0].label(),
                        "sigma: " + in.sigma_text,
                        "units: md, north, east, tvd, sigma_*, horiz_major, horiz_minor "
                        "in m; inc, azi, horiz_major_azi in deg; cov_* in m2 (1 sigma)"},
                    cols, wo);
            }
            plan.csv = mi == 0 ? csv.get() : nullptr;
            Run r = run_model(tools, sv, rs, in,
                              in.designs.empty() ? vertical_design() : in.designs.at(s), plan);
            if (plan.csv) {
                plan.csv->finish();
                if (open)
                    rep.files.push_back({csv_name, std::string(), true});
                else
                    rep.files.push_back({csv_name, csv_text.str()});
            }
            for (const auto &w : r.warnings)
                rep.warnings.push_back(w);
            runs[s].push_back(std::move(r));
        }
    }

    // Title block.
    doc.heading(1, in.title);
    doc.table({"item", "value"},
              {{"tool", "eou " + in.version + " (eou report)"},
               {"date", in.date},
               {"sigma", in.sigma_text},
               {"frame", "NEV, true north, vertical down; positions by minimum curvature; m, deg"}},
              "", "text");
    // Site summary: one row per hole, the first model, the report's tolerance rule.
    if (in.site) {
        std::vector<std::vector<std::string>> rows;
        std::size_t failed = 0;
        for (std::size_t s = 0; s < in.surveys.size(); ++s) {
            const Run &r = runs[s][0];
            const StationRow &top = r.first, &toe = r.last;
            const double depth = toe.md - top.md;
            const double offset = std::hypot(toe.north, toe.east);
            const ToleranceCheck &check = *r.check;
            std::string hole = in.surveys[s].file;
            for (const auto &[key, v] : in.surveys[s].survey.metadata)
                if (key == "hole")
                    hole = v;
            const bool pass = check.pass();
            failed += in.tolerances.empty() || pass ? 0 : 1;
            rows.push_back({hole, fixed(depth, 2), fixed(offset, 3),
                            offset > 0 ? "1:" + fixed(depth / offset, 0) : "—",
                            fixed(toe.k_sigma.horizontal.major, 3),
                            in.tolerances.empty() ? "—" : num(check.worst(), 3),
                            in.tolerances.empty() ? "—" : pass ? "PASS" : "FAIL"});
        }
        std::string tols;
        for (const auto &t : in.tolerances)
            tols += (tols.empty() ? "" : ", ") + t.text;
        doc.heading(2, "Site summary", "site");
        doc.table({"hole", "depth (m)", "toe offset (m)", "verticality", ks + " semi-major at toe (m)",
                   "worst utilisation", "verdict (" + std::string(policy_name(in.tolerance_rule.policy)) + ")"},
                  rows,
                  std::to_string(in.surveys.size()) + " holes, " + std::to_string(failed) +
                      " failing; model " + in.models[0].label() + "; tolerances " +
                      (tols.empty() ? std::string("none") : tols) + "; policy: " +
                      policy_description(in.tolerance_rule) +
                      "; offsets from each hole's top station",
                  "text");
        // Where every toe ended up relative to its head: one marker per hole.
        svg::Plot p;
        p.title = "Toe offsets from the head, every hole";
        p.x.label = "east (m)";
        p.y.label = "north (m)";
        p.equal_aspect = true;
        p.height = 560;
        for (std::size_t s = 0; s < in.surveys.size(); ++s) {
            svg::Series se;
            se.label = rows[s][0];
            se.color = color(s);
            se.line = false;
            se.markers = true;
            se.x = {runs[s][0].last.east};
            se.y = {runs[s][0].last.north};
            p.series.push_back(std::move(se));
        }
        svg::Series head;
        head.color = "#000000";
        head.line = false;
        head.markers = true;
        head.x = {0.0};
        head.y = {0.0};
        head.label = "head (0, 0)";
        p.series.push_back(std::move(head));
        doc.plot(std::move(p), "Toe of every hole (north, east) from its own head, equal scales");
    }

    // Inputs (after the site summary, which stays on the first page).
    {
        std::vector<std::vector<std::string>> rows;
        for (const auto &m : in.models) {
            if (!m.program) {
                rows.push_back({"model", m.file, m.model.info.short_name, "model hash " + m.hash});
                continue;
            }
            rows.push_back({"program", m.file, m.label() + " (" +
                                                   std::to_string(m.program->legs.size()) + " legs)",
                            ""});
            for (std::size_t l = 0; l < m.program->legs.size(); ++l)
                rows.push_back({"  leg " + std::to_string(l + 1), m.leg_files[l],
                                m.program->legs[l].model->info.short_name,
                                "model hash " + m.leg_hashes[l]});
        }
        for (const auto &s : in.surveys)
            rows.push_back({"survey", s.file, std::to_string(s.survey.size()) + " stations",
                            "SHA-256 " + s.sha256});
        doc.table({"input", "file", "content", "hash"}, rows, "Inputs", "text");
    }

    // Models.
    doc.heading(2, "Error models", "models");
    std::vector<const ToolModel *> shown_models; // each model's terms once
    for (std::size_t mi = 0; mi < in.models.size(); ++mi) {
        const ReportModel &rm = in.models[mi];
        std::vector<const ToolModel *> these;
        if (rm.program) {
            doc.heading(3, "Program " + std::to_string(mi + 1) + ": " + rm.label());
            std::vector<std::vector<std::string>> legs;
            double from = 0;
            for (std::size_t l = 0; l < rm.program->legs.size(); ++l) {
                const ToolLeg &leg = rm.program->legs[l];
                const bool end = std::isinf(leg.to_md);
                legs.push_back({std::to_string(l + 1), leg.name, leg.model->info.short_name,
                                leg.model->info.id, rm.leg_hashes[l].substr(0, 12),
                                (l == 0 ? std::string("tie-on") : num(from, 6)) + " – " +
                                    (end ? std::string("end") : num(leg.to_md, 6))});
                from = leg.to_md;
                if (std::find(these.begin(), these.end(), leg.model) == these.end())
                    these.push_back(leg.model);
            }
            doc.table({"leg", "name", "model", "id", "hash", "MD range (m)"}, legs,
                      "Legs of " + rm.label() +
                          ": R random per station, S systematic per leg, W and G one error per "
                          "well (docs/survey-program.md); shaded on the MD axis of the plots",
                      "text");
        } else {
            these.push_back(&rm.model);
        }
        for (const ToolModel *mp : these) {
        if (std::find(shown_models.begin(), shown_models.end(), mp) != shown_models.end())
            continue;
        shown_models.push_back(mp);
        const ToolModel &m = *mp;
        if (!rm.program) doc.heading(3, "Model " + std::to_string(mi + 1) + ": " + m.info.short_name);
        else doc.heading(4, "Leg model " + m.info.short_name);
        std::vector<std::string> info;
        if (!m.info.id.empty())
            info.push_back("id: " + m.info.id);
        if (!m.info.revision.empty())
            info.push_back("revision: " + m.info.revision);
        if (!m.info.source.empty())
            info.push_back("source: " + m.info.source);
        if (!info.empty())
            doc.list(info);
        std::vector<std::vector<std::string>> rows;
        for (const auto &t : m.terms) {
            std::string mag =
                num(t.magnitude_input, 6) + (t.unit.empty() || t.unit == "-" ? "" : " " + t.unit);
            if (!t.magnitude_ref.empty())
                mag += " (" + t.magnitude_ref + ")";
            rows.push_back({t.code, t.description, mag,
                            std::string(1, propagation_letter(t.propagation)),
                            std::string(weighting_name(t.weighting)), t.enabled ? "yes" : "no"});
        }
        doc.table({"code", "description", "magnitude (1σ)", "propagation", "weighting", "enabled"},
                  rows,
                  "Terms of " + m.info.short_name + " (R random, S systematic, W well, G global)",
                  "text");
        }
    }

    // Surveys and results.
    for (std::size_t s = 0; s < in.surveys.size(); ++s) {
        const Survey &sv = in.surveys[s].survey;
        const Run &r0 = runs[s][0];
        const std::size_t n = sv.size();
        const std::string sname = in.surveys[s].file;
        std::string hole_name;
        for (const auto &[key, v] : sv.metadata)
            if (key == "hole")
                hole_name = v;
        doc.heading(2,
                    in.site && !hole_name.empty() ? "Hole " + hole_name + " (" + sname + ")"
                                                  : "Survey " + std::to_string(s + 1) + ": " + sname,
                    // site reports: one printed page per hole (report_doc.hpp CSS)
                    (in.site ? "hole" : "survey") + std::to_string(s + 1));
        double max_inc = 0;
        for (double x : sv.inc)
            max_inc = std::max(max_inc, x);
        std::vector<std::vector<std::string>> rows = {
            {"stations", std::to_string(n)},
            {"MD range", fixed(sv.md.front(), 2) + " – " + fixed(sv.md.back(), 2) + " m"},
            {"max inclination", fixed(max_inc / units::kDeg, 3) + " deg"},
            {"TD position (N, E, TVD)", fixed(r0.last.north, 3) + ", " +
                                            fixed(r0.last.east, 3) + ", " +
                                            fixed(r0.last.tvd, 3) + " m"},
            {"azimuth reference", sv.azimuth_reference == AzimuthReference::True   ? "true"
                                  : sv.azimuth_reference == AzimuthReference::Grid ? "grid"
                                                                                   : "magnetic"}};
        for (const auto &[key, v] : sv.metadata)
            if (key == "well" || key == "hole" || key == "site")
                rows.push_back({key, v});
        doc.table({"item", "value"}, rows, "Survey summary", "text");

        std::vector<ToleranceCheck> checks; // per model
        for (const auto &r : runs[s])
            checks.push_back(*r.check);

        // K-sigma versus MD, models overlaid; tolerance limits dashed.
        struct Q {
            const char *name;
            ToleranceAxis axis;
        };
        const Q qs[] = {{"north", ToleranceAxis::North},
                        {"east", ToleranceAxis::East},
                        {"TVD", ToleranceAxis::Tvd},
                        {"horizontal semi-major", ToleranceAxis::Horizontal}};
        for (const Q &q : qs) {
            if (in.site)
                break; // compact hole page
            svg::Plot p;
            p.title = ks + " " + q.name + " vs MD — " + sname;
            p.x.label = "MD (m)";
            p.y.label = ks + " " + q.name + " (m)";
            p.height = 330;
            p.y.min = 0.0;
            p.bands = leg_bands(in, sv.md.empty() ? 0.0 : sv.md.back());
            for (std::size_t mi = 0; mi < in.models.size(); ++mi) {
                svg::Series se = runs[s][mi].sigma[axis_index(q.axis)];
                se.label = in.models[mi].label();
                se.color = color(mi);
                p.series.push_back(std::move(se));
            }
            for (std::size_t ti = 0; ti < in.tolerances.size(); ++ti) {
                const Tolerance &t = in.tolerances[ti];
                if (t.axis != q.axis)
                    continue;
                svg::Series lim = r0.limits[ti];
                lim.label = "limit " + t.text;
                lim.color = "#000000";
                lim.dashed = true;
                p.series.push_back(std::move(lim));
                for (std::size_t mi = 0; mi < in.models.size(); ++mi) {
                    const ToleranceCheck::Outcome &oc = checks[mi].outcomes()[ti];
                    if (!oc.first_exceeded_md)
                        continue;
                    svg::Series mk;
                    mk.label = "first exceedance, model " + std::to_string(mi + 1);
                    mk.color = color(mi);
                    mk.line = false;
                    mk.markers = true;
                    mk.x = {*oc.first_exceeded_md};
                    mk.y = {oc.first_exceeded_value};
                    p.series.push_back(std::move(mk));
                }
            }
            doc.plot(std::move(p), ks + " " + q.name +
                                       " position uncertainty versus measured depth" +
                                       (in.models.size() > 1 ? ", one line per model" : "") +
                                       (in.tolerances.empty() ? "" : "; dashed: tolerance limits"));
        }

        // Plan view with horizontal ellipses.
        {
            svg::Plot p;
            p.title = "Plan view with " + ks + " horizontal ellipses — " + sname;
            p.x.label = "east (m)";
            p.y.label = "north (m)";
            p.equal_aspect = true;
            p.height = 560;
            svg::Series path = r0.path;
            path.label = "well path";
            path.color = "#000000";
            p.series.push_back(path);
            const std::size_t ne = std::max<std::size_t>(1, std::min(in.ellipses, n - 1));
            for (std::size_t mi = 0; mi < in.models.size(); ++mi) {
                const Run &r = runs[s][mi];
                for (std::size_t e = 1; e <= ne; ++e) {
                    const StationRow &at = r.ellipse_rows[e - 1]; // station (n - 1) e / ne
                    const HorizontalEllipse &he = at.k_sigma.horizontal; // K-scaled
                    svg::Series el;
                    el.label = e == ne ? in.models[mi].label() + " ellipses" : "";
                    el.color = color(mi);
                    const double ca = std::cos(he.major_azi), sa = std::sin(he.major_azi);
                    for (int t = 0; t <= 72; ++t) {
                        const double th = 2 * units::kPi * t / 72.0;
                        const double a = he.major * std::cos(th), b = he.minor * std::sin(th);
                        el.y.push_back(at.north + a * ca - b * sa);
                        el.x.push_back(at.east + a * sa + b * ca);
                    }
                    p.series.push_back(std::move(el));
                }
            }
            doc.plot(std::move(p),
                     "Plan view (north–east, equal scales) of the well path with the " + ks +
                         " horizontal error ellipses at " + std::to_string(ne) + " regular depths");
        }

        // Vertical section along the azimuth of TD (north when TD is on the vertical).
        if (!in.site) {
            const double tn = r0.last.north, te = r0.last.east;
            const double vs_az = (std::hypot(tn, te) > 1e-9) ? std::atan2(te, tn) : 0.0;
            svg::Plot p;
            p.title = "Vertical section at " + fixed(vs_az / units::kDeg, 1) + " deg — " + sname;
            p.x.label = "vertical section displacement (m)";
            p.y.label = "TVD (m, down)";
            p.y.reverse = true;
            p.height = 520;
            for (std::size_t mi = 0; mi < in.models.size(); ++mi) {
                const Run &r = runs[s][mi];
                // Drawn along (cos, sin) of vs_az, the direction run_model was given.
                svg::Series c = r.section[0], lo = r.section[1], hi = r.section[2];
                c.label = mi == 0 ? "well path" : "";
                c.color = "#000000";
                lo.label = in.models[mi].label() + " ±" + ks + " (section direction)";
                lo.color = hi.color = color(mi);
                lo.dashed = hi.dashed = true;
                if (mi == 0)
                    p.series.push_back(std::move(c));
                p.series.push_back(std::move(lo));
                p.series.push_back(std::move(hi));
            }
            doc.plot(std::move(p), "Vertical section (TVD downwards) with the " + ks +
                                       " uncertainty in the section direction");
        }

        // Tolerances.
        if (!in.tolerances.empty()) {
            const std::string policy(policy_name(in.tolerance_rule.policy));
            doc.heading(3, "Tolerances (" + policy + ")");
            std::vector<std::vector<std::string>> trows;
            for (std::size_t mi = 0; mi < in.models.size(); ++mi)
                for (std::size_t ti = 0; ti < in.tolerances.size(); ++ti) {
                    const ToleranceCheck::Outcome &oc = checks[mi].outcomes()[ti];
                    const std::optional<double> &first = oc.first_exceeded_md;
                    // Stations outside the model's validity fail every tolerance
                    // (docs/gyro-model.md §6): not shown to hold where the model does not apply.
                    const bool outside = checks[mi].outside_validity() > 0;
                    if (first || outside)
                        rep.tolerances_met = false;
                    trows.push_back({in.models[mi].label(), in.tolerances[ti].text,
                                     num(oc.worst, 4), first ? fixed(*first, 2) : "—",
                                     first || !outside
                                         ? (first ? "FAIL" : "PASS")
                                         : "FAIL (" +
                                               std::to_string(checks[mi].outside_validity()) +
                                               " station(s) outside the model's validity from MD " +
                                               fixed(*checks[mi].first_outside_md(), 2) + " m)"});
                }
            doc.table({"model", "tolerance", "worst utilisation", "first exceedance MD (m)",
                       "verdict (" + policy + ")"},
                      trows,
                      ks + " values against the limits; policy: " +
                          policy_description(in.tolerance_rule,
                                             in.designs.empty() ? vertical_design()
                                                                : in.designs.at(s)));
        }

        // Error budget at TD.
        if (!in.site)
            doc.heading(3, "Error budget at TD (MD " + fixed(sv.md.back(), 2) + " m)");
        for (std::size_t mi = 0; mi < in.models.size() && !in.site; ++mi) {
            const Run &r = runs[s][mi];
            const StationRow &td = r.last;
            const Cov6 tot = td.cov;
            std::vector<std::vector<std::string>> brows;
            const int top = 5;
            struct Ax {
                const char *name;
                double total;
                int comp;
                double k_sigma; // K sigma of the axis, m
            };
            const Ax axes[] = {{"north", tot.nn, 0, td.k_sigma.sigma_n},
                               {"east", tot.ee, 1, td.k_sigma.sigma_e},
                               {"TVD", tot.vv, 2, td.k_sigma.sigma_v}};
            for (const Ax &ax : axes) {
                std::vector<std::pair<double, std::size_t>> shares;
                for (std::size_t t = 0; t < r.per_term_last.size(); ++t) {
                    const Cov6 &c = r.per_term_last[t];
                    const double v = ax.comp == 0 ? c.nn : ax.comp == 1 ? c.ee : c.vv;
                    shares.push_back({v, t});
                }
                std::stable_sort(shares.begin(), shares.end(),
                                 [](const auto &a, const auto &b) { return a.first > b.first; });
                for (int i = 0; i < top && i < static_cast<int>(shares.size()); ++i) {
                    const auto &[v, t] = shares[static_cast<std::size_t>(i)];
                    if (!(v > 0))
                        break;
                    brows.push_back({std::string(ax.name), r.term_codes[t],
                                     num(100.0 * v / ax.total, 4), num(k * std::sqrt(v), 4)});
                }
                brows.push_back({std::string(ax.name), "TOTAL", "100", num(ax.k_sigma, 4)});
            }
            doc.table({"axis", "term", "% of variance", ks + " alone (m)"}, brows,
                      "Top " + std::to_string(top) + " terms per axis, " +
                          in.models[mi].label());
        }

        // Per-station table (first model).
        if (!in.site) {
            doc.heading(3, "Station table, " + in.models[0].label() + ", " + ks);
            // Bounded: past kMaxStationRows stations the table lists every step-th station
            // and TD, and says so (the full table is `eou run` on the same inputs).
            const std::size_t rows_n = n;
            const std::size_t step =
                rows_n <= kMaxStationRows
                    ? 1
                    : (rows_n + kMaxStationRows - 2) / (kMaxStationRows - 1);
            std::vector<std::vector<std::string>> srows;
            for (const StationRow &row : r0.table_rows) { // every step-th station and TD
                const StationUncertainty &u = row.k_sigma;
                srows.push_back({fixed(row.md, 2), fixed(row.inc / units::kDeg, 3),
                                 fixed(row.azi / units::kDeg, 3), fixed(row.north, 3),
                                 fixed(row.east, 3), fixed(row.tvd, 3), fixed(u.sigma_n, 4),
                                 fixed(u.sigma_e, 4), fixed(u.sigma_v, 4),
                                 fixed(u.horizontal.major, 4), fixed(u.horizontal.minor, 4),
                                 fixed(u.horizontal.major_azi / units::kDeg, 2)});
            }
            // Past the bound, every station went to a CSV beside the report as the rows passed
            // (run_model).
            const std::string csv_name =
                step > 1 ? stem + "-stations-" + std::to_string(s + 1) + ".csv" : std::string();
            doc.table({"MD (m)", "inc (deg)", "azi (deg)", "N (m)", "E (m)", "TVD (m)", "σN (m)",
                       "σE (m)", "σTVD (m)", "major (m)", "minor (m)", "major azi (deg)"},
                      srows, ks + " values; σ columns and semi-axes K-scaled, K = " + num(k, 4) +
                                 (step == 1 ? std::string()
                                            : "; one station in " + std::to_string(step) +
                                                  " of " + std::to_string(rows_n) +
                                                  ", and TD (all stations: " + csv_name +
                                                  ", beside this report)"));
        }
    }

    // Overlap.
    if (in.overlap) {
        const ReportOverlap &ov = *in.overlap;
        doc.heading(2, "Column overlap", "overlap");
        doc.list(ov.header);
        std::vector<std::vector<std::string>> rows;
        for (std::size_t i = 0; i < ov.pairs.size(); ++i) {
            const auto &p = ov.pairs[i];
            rows.push_back({std::to_string(p.a + 1) + "-" + std::to_string(p.b + 1),
                            ov.column_names[p.a] + " / " + ov.column_names[p.b],
                            fixed(p.min_overlap_seen, 3), num(p.max_p_below, 4),
                            p.first_fail ? fixed(p.first_fail_row.md, 2) : "—",
                            p.pass ? "PASS" : "FAIL"});
        }
        doc.table({"pair", "columns", "min overlap (m)", "max P(overlap < min)",
                   "first failing MD (m)", "verdict"},
                  rows, "Verdicts (fail where P > " + num(1 - ov.options.confidence, 4) + ")");
        svg::Plot pw;
        pw.title = "Overlap (chord) width vs MD";
        pw.x.label = "MD (m)";
        pw.y.label = "overlap width (m)";
        pw.height = 330;
        pw.y.min = 0.0;
        svg::Plot pp = pw;
        pp.title = "P(overlap < " + num(ov.options.min_overlap) + " m) vs MD";
        pp.y.label = "probability";
        pp.y.max = 1.0;
        for (std::size_t i = 0; i < ov.pairs.size(); ++i) {
            const auto &p = ov.pairs[i];
            svg::Series w, pr;
            w.label = pr.label = "pair " + std::to_string(p.a + 1) + "-" + std::to_string(p.b + 1);
            w.color = pr.color = color(i);
            if (i < ov.width.size()) { // reduced as the rows streamed
                w.x = ov.width[i].x;
                w.y = ov.width[i].y;
                pr.x = ov.probability[i].x;
                pr.y = ov.probability[i].y;
                w.decimated = pr.decimated = true;
            }
            for (const auto &r : p.rows) {
                w.x.push_back(r.md);
                w.y.push_back(r.overlap);
                pr.x.push_back(r.md);
                pr.y.push_back(r.p_below);
            }
            pw.series.push_back(std::move(w));
            pp.series.push_back(std::move(pr));
        }
        if (!ov.pairs.empty() && (!ov.pairs[0].rows.empty() || !ov.md_range.empty())) {
            svg::Series lim;
            lim.label = "min overlap";
            lim.color = "#000000";
            lim.dashed = true;
            lim.x = ov.md_range.empty()
                        ? std::vector<double>{ov.pairs[0].rows.front().md, ov.pairs[0].rows.back().md}
                        : std::vector<double>{ov.md_range[0].first, ov.md_range[0].second};
            lim.y = {ov.options.min_overlap, ov.options.min_overlap};
            pw.series.push_back(lim);
            lim.label = "1 − confidence";
            lim.y = {1 - ov.options.confidence, 1 - ov.options.confidence};
            pp.series.push_back(std::move(lim));
        }
        doc.plot(std::move(pw),
                 "Measured overlap width of each adjacent pair; dashed: required minimum");
        doc.plot(std::move(pp),
                 "Probability that the overlap is below the minimum (relative covariance, "
                 "global terms cancelled); dashed: 1 − confidence");
    } else if (!in.overlap_note.empty()) {
        doc.heading(2, "Column overlap", "overlap");
        doc.para(in.overlap_note, "note");
    }

    // Anti-collision (eou clearance's rows; docs/clearance.md).
    if (in.clearance) {
        const ReportClearance &cl = *in.clearance;
        doc.heading(2, "Anti-collision", "clearance");
        doc.list(cl.header);
        std::vector<std::vector<std::string>> rows;
        for (const auto &off : cl.offsets) {
            if (off.rows.empty()) {
                rows.push_back({off.name, "—", "—", "—", off.note});
                continue;
            }
            const ClearanceRow &m = off.rows[off.min_row];
            rows.push_back({off.name, num(m.sf, 6), fixed(m.ref_md, 2), fixed(m.offset_md, 2),
                            off.status});
        }
        std::string pol;
        for (const auto &[name, below] : cl.policy)
            pol += (pol.empty() ? "" : ", ") + name + " below SF " + num(below, 4);
        doc.table({"offset", "min SF", "at reference MD (m)", "offset MD (m)", "status"}, rows,
                  "Minimum separation factor per offset (" + pol + ", ok otherwise)");
        auto policy_lines = [&](svg::Plot &p, double x0, double x1) {
            for (std::size_t i = 0; i < cl.policy.size(); ++i) {
                svg::Series l;
                l.label = cl.policy[i].first + " (SF " + num(cl.policy[i].second, 4) + ")";
                l.color = i == 0 ? "#d62728" : "#ff7f0e";
                l.dashed = true;
                l.x = {x0, x1};
                l.y = {cl.policy[i].second, cl.policy[i].second};
                p.series.push_back(std::move(l));
            }
        };
        for (std::size_t i = 0; i < cl.offsets.size(); ++i) {
            const auto &off = cl.offsets[i];
            if (off.rows.empty())
                continue;
            svg::Plot p;
            p.title = "Separation factor vs reference MD: " + off.name;
            p.x.label = "reference MD (m)";
            p.y.label = "separation factor";
            p.height = 330;
            svg::Series sf;
            sf.label = "SF";
            sf.color = color(0);
            for (const auto &r : off.rows) {
                sf.x.push_back(r.ref_md);
                sf.y.push_back(r.sf);
            }
            p.series.push_back(std::move(sf));
            policy_lines(p, off.rows.front().ref_md, off.rows.back().ref_md);
            doc.plot(std::move(p), "Ladder plot of " + off.name +
                                       ": SF at each reference point; dashed: the policy's "
                                       "thresholds");
        }
        svg::Plot plan;
        plan.title = "Plan view of the wells";
        plan.x.label = "east (m)";
        plan.y.label = "north (m)";
        plan.equal_aspect = true;
        svg::Series ref;
        ref.label = "reference";
        ref.color = "#000000";
        for (const auto &q : cl.reference_path) {
            ref.x.push_back(q[1]);
            ref.y.push_back(q[0]);
        }
        plan.series.push_back(std::move(ref));
        for (std::size_t i = 0; i < cl.offsets.size(); ++i) {
            svg::Series w;
            w.label = cl.offsets[i].name;
            w.color = color(i + 1);
            for (const auto &q : cl.offsets[i].path) {
                w.x.push_back(q[1]);
                w.y.push_back(q[0]);
            }
            plan.series.push_back(std::move(w));
        }
        doc.plot(std::move(plan), "Every well's stations in the site frame (north, east), equal "
                                  "scales");
        svg::Plot tc;
        tc.title = "Travelling cylinder (north up)";
        tc.x.label = "east of the reference point (m)";
        tc.y.label = "north of the reference point (m)";
        tc.equal_aspect = true;
        for (std::size_t i = 0; i < cl.offsets.size(); ++i) {
            svg::Series w;
            w.label = cl.offsets[i].name;
            w.color = color(i + 1);
            w.line = false;
            w.markers = true;
            for (const auto &r : cl.offsets[i].rows) {
                w.x.push_back(r.distance * std::sin(r.bearing));
                w.y.push_back(r.distance * std::cos(r.bearing));
            }
            tc.series.push_back(std::move(w));
        }
        doc.plot(std::move(tc),
                 "Each offset's point seen from each reference point: at the horizontal bearing "
                 "(grid, north up) and the centre-to-centre distance (m)");
    }

    if (!rep.warnings.empty()) {
        doc.heading(2, "Warnings");
        doc.list(rep.warnings);
    }
    // [0] the report itself, then its SVGs (Markdown), then the full station tables.
    std::vector<ReportFile> tables = std::move(rep.files);
    rep.files.clear();
    for (auto &f : doc.finish(in.title))
        rep.files.push_back({std::move(f.name), std::move(f.content), false});
    for (auto &f : tables)
        rep.files.push_back(std::move(f));
    return rep;
}

} // namespace eou
