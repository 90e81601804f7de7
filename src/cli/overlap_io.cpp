// Shared overlap front end (eou overlap, eou report); see overlap_io.hpp.
#include "cli/overlap_io.hpp"

#include "cli/option_range.hpp"

#include "eou/error.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/units.hpp"
#include "eou/well.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <variant>

namespace eou::cli {

namespace {

std::string num(double v, int digits = 10) { return io::number_text(v, digits); }

// Column diameters and spacings of soil-mixing walls and secant piles are metres; 100 m keeps
// every chord and probability finite (1e300m overflowed the chord to inf).
constexpr RealRange kColumnLength{0, 100, "m"};

} // namespace

void add_overlap_options(CLI::App &cmd, OverlapInputs &in, bool with_survey_model) {
    if (with_survey_model) {
        cmd.add_option("--survey,-s", in.surveys,
                       "Survey CSV of one column, repeated in row order (at least two)")
            ->required();
        cmd.add_option("--model,-m", in.model, "Model file: IPM YAML, ISCWSA JSON or COMPASS .ipm")
            ->required();
        cmd.add_option("--sigma", in.sigma,
                       "Scale K of the reported sigma_* columns (covariances stay 1 sigma)")
            ->capture_default_str();
        in.well.add(cmd);
    }
    cmd.add_option("--spacing", in.spacing,
                   "Planned centre distance of adjacent columns (e.g. 0.75m); heads on a row "
                   "towards east. Not with --head-offsets");
    cmd.add_option("--diameter", in.diameter, "Column diameter (e.g. 0.88m)");
    cmd.add_option("--min-overlap", in.min_overlap,
                   "Required overlap (chord) width of adjacent columns (e.g. 0.80m)");
    cmd.add_option("--head-offsets", in.head_offsets,
                   "CSV north,east (m) of each column head, one row per --survey");
    cmd.add_option("--confidence", in.confidence,
                   "A pair fails where P(overlap < --min-overlap) > 1 - confidence")
        ->capture_default_str();
}

std::string overlap_verdict(const OverlapRun &run, const OverlapPairResult &p) {
    const OverlapOptions &o = run.options;
    if (p.pass)
        return "PASS (max P(overlap < min) = " + num(p.max_p_below, 4) + ")";
    std::string s = "FAIL";
    if (p.never_overlaps)
        s += ": never overlaps (planned centre distance " + num(p.rows.front().planned_distance) +
             " m >= diameter " + num(o.diameter) + " m);";
    const OverlapRow &r = p.rows[*p.first_fail];
    return s + " first depth MD " + num(r.md) + " m where P(overlap < " + num(o.min_overlap) +
           " m) = " + num(r.p_below, 4) + " > " + num(1.0 - o.confidence, 4);
}

OverlapRun run_overlap(const OverlapInputs &in, Context &ctx) {
    OverlapRun run;
    if (in.surveys.size() < 2)
        throw Error("--survey: the overlap check needs at least two surveys (columns), got " +
                    std::to_string(in.surveys.size()));
    if (in.diameter.empty())
        throw Error("--diameter is required (e.g. --diameter 0.88m)");
    if (in.min_overlap.empty())
        throw Error("--min-overlap is required (e.g. --min-overlap 0.80m)");
    if (in.spacing.empty() == in.head_offsets.empty())
        throw Error("give exactly one of --spacing (columns on a row) and --head-offsets FILE");
    OverlapOptions &o = run.options;
    o.diameter = parse_length_option("--diameter", in.diameter);
    o.min_overlap = parse_length_option("--min-overlap", in.min_overlap);
    o.confidence = in.confidence;
    o.sigma = in.sigma;
    if (!(o.diameter > 0))
        throw Error("--diameter = " + in.diameter + "; must be > 0");
    check_range("--diameter", o.diameter, kColumnLength);
    if (!(o.min_overlap >= 0) || !(o.min_overlap < o.diameter))
        throw Error("--min-overlap = " + in.min_overlap + "; must be >= 0 and < --diameter (" +
                    num(o.diameter) + " m)");
    if (!(o.confidence > 0 && o.confidence < 1))
        throw Error("--confidence = " + num(in.confidence) + "; must be in (0, 1)");
    if (!(o.sigma > 0) || !std::isfinite(o.sigma))
        throw Error("--sigma must be a positive number");
    check_range("--sigma", o.sigma, kSigmaScale);

    std::vector<HeadPosition> heads;
    double spacing = 0;
    if (!in.spacing.empty()) {
        spacing = parse_length_option("--spacing", in.spacing);
        if (!(spacing >= 0))
            throw Error("--spacing = " + in.spacing + "; must be >= 0");
        check_range("--spacing", spacing, kColumnLength);
        for (std::size_t i = 0; i < in.surveys.size(); ++i)
            heads.push_back({0.0, spacing * static_cast<double>(i)});
    } else {
        heads = read_head_offsets(in.head_offsets, in.surveys.size());
    }

    ToolModel model = io::load_model_file(in.model);
    for (const auto &w : model.load_warnings)
        ctx.warn(w);
    run.model_name = model.info.short_name;
    const WellParameters cli_params = in.well.parameters();
    for (std::size_t i = 0; i < in.surveys.size(); ++i) {
        io::SurveyReadResult read =
            io::read_survey_csv_file(in.surveys[i], ctx.in, in.well.read_options());
        for (const auto &w : read.warnings)
            ctx.warn(w);
        RunSettings rs;
        rs.cli = cli_params;
        rs.sigma = o.sigma;
        rs.propagation.time = in.well.time_base();
        std::vector<std::string> warnings;
        run.columns.push_back(make_overlap_column(WellTools(model), read.survey, rs, in.surveys[i],
                                                  heads[i].north, heads[i].east, &warnings));
        for (const auto &w : warnings)
            ctx.warn(w);
    }
    for (const auto &c : run.columns.front().global_not_cancelled)
        ctx.warn("term " + c +
                 " is global but not one error vector per station (section-split "
                 "or random walk); treated as independent between columns (conservative)");
    for (std::size_t i = 0; i + 1 < run.columns.size(); ++i)
        run.pairs.push_back(check_overlap_pair(run.columns[i], i, run.columns[i + 1], i + 1, o));

    auto &h = run.header;
    h.push_back(std::string("eou ") + EOU_VERSION + " overlap");
    h.push_back("model: " + model.info.short_name + " (id " + model.info.id + ") from " + in.model);
    for (std::size_t i = 0; i < run.columns.size(); ++i)
        h.push_back("column " + std::to_string(i + 1) + ": " + in.surveys[i] + ", head north " +
                    num(heads[i].north) + " m, east " + num(heads[i].east) + " m");
    h.push_back("geometry: diameter " + num(o.diameter) + " m, min overlap " + num(o.min_overlap) +
                " m (max centre distance " + num(max_centre_distance(o.diameter, o.min_overlap)) +
                " m), confidence " + num(o.confidence) +
                (in.spacing.empty() ? "" : ", spacing " + num(spacing) + " m"));
    h.push_back("relative covariance: global (G) terms cancel between columns; R, S, W terms "
                "add; positions by minimum curvature from each head");
    h.push_back("sigma: " + sigma_label(o.sigma) + " (sigma_distance, sigma_overlap)");
    h.push_back("units: md, planned_distance, distance, planned_overlap, overlap, sigma_* in m; "
                "rel_cov_* in m2 (1 sigma); p_below = P(overlap < min overlap)");
    for (const auto &p : run.pairs)
        h.push_back("pair " + std::to_string(p.a + 1) + "-" + std::to_string(p.b + 1) + ": " +
                    overlap_verdict(run, p));
    return run;
}

void write_overlap_table(std::ostream &out, const OverlapRun &run, io::Format format,
                         const std::vector<std::string> &more_comments) {
    static const std::vector<std::string> columns = {
        "pair",       "md",         "planned_distance", "distance", "planned_overlap",
        "overlap",    "sigma_distance", "sigma_overlap", "rel_cov_nn", "rel_cov_ee",
        "rel_cov_ne", "p_below",    "fail"};
    const std::string title = "eou overlap";
    // The cells of one row, as io::write_table would have them from a whole table.
    std::vector<io::Cell> row;
    auto cells = [&](const std::string &name, const OverlapRow &r) {
        row.clear();
        row.emplace_back(name);
        for (double v : {r.md, r.planned_distance, r.distance, r.planned_overlap, r.overlap,
                         r.sigma_distance})
            row.emplace_back(v);
        if (r.sigma_overlap)
            row.emplace_back(*r.sigma_overlap);
        else
            row.emplace_back(std::monostate{});
        for (double v : {r.rel.nn, r.rel.ee, r.rel.ne, r.p_below})
            row.emplace_back(v);
        row.emplace_back(static_cast<std::int64_t>(r.p_below > 1.0 - run.options.confidence));
    };
    // Nothing is written when a number is not finite (io::write_table's check and message).
    std::size_t i = 0;
    for (const auto &p : run.pairs)
        for (const auto &r : p.rows) {
            cells(std::string(), r);
            for (std::size_t j = 0; j < row.size(); ++j)
                if (const double *v = std::get_if<double>(&row[j]); v && !std::isfinite(*v))
                    throw NumericError("non-finite value in column '" + columns[j] + "' of row " +
                                       std::to_string(i + 1) + " of " + title +
                                       ": an input is outside the range this computation "
                                       "supports");
            ++i;
        }
    std::vector<std::string> comments = run.header;
    comments.push_back("sigma_overlap empty where overlap = 0 (first-order sigma undefined)");
    comments.insert(comments.end(), more_comments.begin(), more_comments.end());
    io::TableWriter::Options o;
    o.title = format == io::Format::Csv ? std::string() : title;
    io::TableWriter w(out, format, comments, columns, o);
    for (const auto &p : run.pairs) {
        const std::string name = std::to_string(p.a + 1) + "-" + std::to_string(p.b + 1);
        for (const auto &r : p.rows) {
            cells(name, r);
            w.row(row);
        }
    }
    w.finish();
}

} // namespace eou::cli
