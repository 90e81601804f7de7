// `eou batch` workflow over in-memory logs: see batch.hpp.
#include "eou/batch.hpp"

#include "eou/io/station_table.hpp"
#include "eou/units.hpp"
#include "eou/validity.hpp"

#include <cmath>

namespace eou {

namespace {

std::string num(double v, int digits = 10) {
    std::string s;
    io::append_number(s, v, digits);
    return s;
}

} // namespace

HoleRun process_hole(const std::string& hole, const std::vector<std::string>& files,
                     std::vector<io::InclinometerLog> logs, const ToolModel& model,
                     const BatchOptions& o) {
    if (logs.empty()) throw InternalError("process_hole without logs");
    HoleRun run;
    HoleSummary& h = run.summary;
    h.hole = hole;
    for (std::size_t i = 0; i < files.size(); ++i) h.files += (i ? ";" : "") + files[i];
    h.logs = logs.size();
    {
        std::vector<std::string>& header = run.header;
        header.push_back("eou " + o.version + " batch");
        header.push_back("model: " + o.model_label);
        for (const auto& l : logs)
            header.push_back("log: " + l.survey.source + " (" + io::log_format_name(l.format) + ", " +
                             std::to_string(l.survey.size()) + " stations)");
        h.format = io::log_format_name(logs.front().format);
        h.date = logs.front().date;
        for (const auto& [k, v] : logs.front().survey.metadata) header.push_back(k + ": " + v);
        std::vector<std::string> warnings;
        for (const auto& l : logs) {
            warnings.insert(warnings.end(), l.warnings.begin(), l.warnings.end());
            h.flagged += l.flagged;
        }
        if (logs.front().format == io::LogFormat::A0A180) {
            h.has_checksum = true;
            h.checksum_mean_a = logs.front().checksum_a.mean;
            h.checksum_sigma_a = logs.front().checksum_a.sigma;
            h.checksum_mean_b = logs.front().checksum_b.mean;
            h.checksum_sigma_b = logs.front().checksum_b.sigma;
            header.push_back("checksum A0+A180: mean " + num(h.checksum_mean_a, 6) + ", sigma " +
                             num(h.checksum_sigma_a, 6) + "; B0+B180: mean " + num(h.checksum_mean_b, 6) +
                             ", sigma " + num(h.checksum_sigma_b, 6) + " (probe units; bias = mean/2); " +
                             std::to_string(h.flagged) + " readings flagged beyond " +
                             num(o.read.checksum_limit, 6) + " sigma");
        }
        Survey survey;
        std::vector<std::string> flags;
        const ToolModel* use_model = &model;
        ToolModel scaled;
        if (logs.size() == 1) {
            survey = std::move(logs.front().survey);
            const std::vector<ReadingFlag>& read = logs.front().flags;
            flags.resize(read.size());
            for (std::size_t k = 0; k < read.size(); ++k)
                if (read[k] != ReadingFlag::None) flags[k] = reading_flag_name(read[k]);
        } else {
            std::vector<const Survey*> ptrs;
            for (const auto& l : logs) ptrs.push_back(&l.survey);
            FusedSurvey fs = fuse_surveys(ptrs, o.fuse, {}, o.outlier_k);
            survey = std::move(fs.survey);
            flags.assign(survey.size(), "");
            for (const auto& out : fs.outliers) {
                const std::string tag = out.confirmed ? "shift-confirmed" : "outlier";
                std::string& fl = flags[out.station];
                fl += (fl.empty() ? "" : "+") + tag + "(" + logs[out.log].survey.source + ")";
                if (!out.confirmed) ++h.outliers;
                warnings.push_back(format_location({logs[out.log].survey.source, out.line, 0, ""}) + ": " + tag +
                                   " at MD " + num(out.md, 6) + " m: deviation " + num(out.deviation, 4) +
                                   " > " + num(o.outlier_k, 4) + " sigma = " + num(out.limit, 4) +
                                   (out.confirmed ? " (neighbouring stations confirm: kept)" : " (excluded from the fusion)"));
            }
            // The fused survey carries its reduced random error: random terms scale by sqrt(Σw²).
            scaled = model;
            const double f = std::sqrt(fs.variance_factor);
            for (auto& term : scaled.terms)
                if (term.propagation == Propagation::Random) term.magnitude *= f;
            use_model = &scaled;
            header.push_back("fusion: " + std::to_string(logs.size()) + " logs, " + fuse_scheme_name(o.fuse) +
                             " (thesis Eqs. 3.39-3.40 / Table 4.30); reading sigma " + num(fs.reading_sigma, 4) +
                             " (sin units); random terms scaled by " + num(f, 6) + "; " +
                             std::to_string(fs.outliers.size()) + " readings beyond " + num(o.outlier_k, 4) + " sigma");
        }
        RunSettings rs;
        rs.cli = o.cli_params;
        rs.method = o.method;
        rs.sigma = o.sigma;
        WellResult t = run_well(WellTools(*use_model), survey, rs);
        warnings.insert(warnings.end(), t.warnings.begin(), t.warnings.end());
        header.push_back("sigma: " + o.sigma_label);
        header.push_back("method: " + std::string(o.method == PositionMethod::MinimumCurvature ? "minimum curvature"
                                                                                              : "balanced tangential") +
                         " positions; frame NEV, V down, relative to the top station");
        header.push_back(io::station_units_line("m", false));
        for (const auto& w : warnings) header.push_back("warning: " + w);
        h.warnings = warnings.size();

        const StationRow& toe = t.rows.back();
        h.stations = t.rows.size();
        h.depth = toe.md - t.rows.front().md;
        h.north = toe.north;
        h.east = toe.east;
        h.offset = std::hypot(toe.north, toe.east);
        h.horiz_major = toe.k_sigma.horizontal.major;
        h.verticality = h.offset > 0 ? h.depth / h.offset : 0.0;
        ToleranceCheck check(o.tolerances, o.tolerance_rule);
        for (const auto& r : t.rows) check.add(r);
        if (const std::size_t w = check.worst_tolerance(); w != std::string::npos) {
            h.worst_utilisation = check.worst();
            h.worst_tolerance = o.tolerances[w].text + " at MD " + num(check.outcomes()[w].worst_md, 6);
        }
        // A station outside the model's validity fails the hole whatever its utilisation
        // (the tolerance is not shown to hold there; docs/gyro-model.md §6).
        if (!o.tolerances.empty() && check.outside_validity() > 0)
            h.worst_tolerance += std::string(h.worst_tolerance.empty() ? "" : "; ") +
                                 std::to_string(check.outside_validity()) +
                                 " station(s) outside the model's validity (" +
                                 ValidityCheck::names(check.outside_flags()) + ") from MD " +
                                 num(*check.first_outside_md(), 6);
        h.verdict = o.tolerances.empty()                                              ? "-"
                    : h.worst_utilisation > 1.0 || check.outside_validity() > 0 ? "FAIL"
                                                                                : "pass";
        run.table = std::move(t);
        run.flags = std::move(flags);
    }
    return run;
}


io::Table batch_summary_table(const BatchResult& r, const BatchOptions& o) {
    io::Table t;
    t.comments.push_back("eou " + o.version + " batch summary");
    t.comments.push_back("model: " + o.model_label);
    t.comments.push_back("sigma: " + o.sigma_label);
    std::string tols;
    for (const auto& x : o.tolerances) tols += (tols.empty() ? "" : ", ") + x.text;
    t.comments.push_back("tolerances: " + (tols.empty() ? std::string("none") : tols) + "; policy: " +
                         policy_description(o.tolerance_rule));
    t.comments.push_back("holes: " + std::to_string(r.holes.size()) + ", unreadable: " + std::to_string(r.unreadable) +
                         ", failing a tolerance: " + std::to_string(r.failed));
    t.comments.push_back("units: depth, north, east, offset, horiz_major in m; verticality = depth/offset (1:X); "
                         "checksums in probe units");
    t.columns = {"hole", "file", "format", "date", "depth", "stations", "north_toe", "east_toe", "offset_toe",
                 "horiz_major_toe", "verticality", "worst_utilisation", "worst_tolerance", "verdict",
                 "policy", "checksum_mean_a", "checksum_sigma_a", "checksum_mean_b", "checksum_sigma_b", "flagged",
                 "outliers", "warnings", "error"};
    for (const auto& h : r.holes) {
        const bool ok = h.error.empty();
        auto n = [&](double v) -> io::Cell { return ok ? io::Cell(v) : io::Cell(); };
        auto c = [&](double v) -> io::Cell { return ok && h.has_checksum ? io::Cell(v) : io::Cell(); };
        t.rows.push_back({h.hole, h.files, h.format, h.date, n(h.depth),
                          ok ? io::Cell(static_cast<std::int64_t>(h.stations)) : io::Cell(), n(h.north), n(h.east),
                          n(h.offset), n(h.horiz_major),
                          ok && h.verticality > 0 ? io::Cell(h.verticality) : io::Cell(),
                          ok && !o.tolerances.empty() ? io::Cell(h.worst_utilisation) : io::Cell(),
                          h.worst_tolerance, h.verdict,
                          o.tolerances.empty() ? std::string() : std::string(policy_name(o.tolerance_rule.policy)),
                          c(h.checksum_mean_a), c(h.checksum_sigma_a),
                          c(h.checksum_mean_b), c(h.checksum_sigma_b), static_cast<std::int64_t>(h.flagged),
                          static_cast<std::int64_t>(h.outliers), static_cast<std::int64_t>(h.warnings), h.error});
    }
    t.significant_digits = 6;
    t.title = "eou batch summary"; // Markdown only (CSV has no title)
    return t;
}

} // namespace eou
