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
#include <iterator>
#include <memory>
#include <ostream>
#include <variant>

namespace eou::cli {

namespace {

std::string num(double v, int digits = 10) { return io::number_text(v, digits); }

// Column diameters and spacings of soil-mixing walls and secant piles are metres; 100 m keeps
// every chord and probability finite (1e300m overflowed the chord to inf).
constexpr RealRange kColumnLength{0, 100, "m"};

const std::vector<std::string> kColumns = {
    "pair",       "md",         "planned_distance", "distance", "planned_overlap",
    "overlap",    "sigma_distance", "sigma_overlap", "rel_cov_nn", "rel_cov_ee",
    "rel_cov_ne", "p_below",    "fail"};
const std::string kTitle = "eou overlap";

// io::write_table's message for a non-finite cell (column index, 1-based row).
std::string non_finite_message(std::size_t column, std::size_t row) {
    return "non-finite value in column '" + kColumns[column] + "' of row " + std::to_string(row) +
           " of " + kTitle + ": an input is outside the range this computation supports";
}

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
        s += ": never overlaps (planned centre distance " + num(p.planned_distance) +
             " m >= diameter " + num(o.diameter) + " m);";
    const OverlapRow &r = p.first_fail_row;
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

    run.model = std::make_unique<ToolModel>(io::load_model_file(in.model));
    const ToolModel &model = *run.model;
    for (const auto &w : model.load_warnings)
        ctx.warn(w);
    run.model_name = model.info.short_name;
    const WellParameters cli_params = in.well.parameters();
    RunSettings rs;
    rs.cli = cli_params;
    rs.sigma = o.sigma;
    rs.propagation.time = in.well.time_base();
    // The surveys are held, not the columns; each pair runs both its columns block by block
    // (stream_overlap_pair), here to judge it and again when the rows are written
    // (write_overlap_table). Warnings in the order of the columns.
    run.tools = std::make_unique<WellTools>(model);
    std::vector<std::string> not_cancelled;
    std::size_t rows_before = 0;
    std::string non_finite; // the first non-finite cell's message
    for (std::size_t i = 0; i < in.surveys.size(); ++i) {
        io::SurveyReadResult read =
            io::read_survey_csv_file(in.surveys[i], ctx.in, in.well.read_options());
        run.surveys.push_back(std::move(read.survey));
        run.inputs.push_back({run.tools.get(), nullptr, rs, in.surveys[i], heads[i].north,
                              heads[i].east});
        if (i == 0) {
            for (const auto &w : read.warnings)
                ctx.warn(w);
            continue;
        }
        for (std::size_t k = 0; k < run.inputs.size(); ++k)
            run.inputs[k].survey = &run.surveys[k];
        std::vector<std::string> warnings_a, warnings_b;
        run.p_below.emplace_back();
        const auto check = [&](const OverlapRow &r) {
            if (!non_finite.empty())
                return;
            const double cells[] = {r.md, r.planned_distance, r.distance, r.planned_overlap,
                                    r.overlap, r.sigma_distance,
                                    r.sigma_overlap ? *r.sigma_overlap : 0.0, r.rel.nn,
                                    r.rel.ee, r.rel.ne, r.p_below};
            for (std::size_t j = 0; j < std::size(cells) && non_finite.empty(); ++j)
                if (!std::isfinite(cells[j]))
                    non_finite = non_finite_message(j + 1, rows_before + 1);
            ++rows_before;
        };
        run.pairs.push_back(stream_overlap_pair(run.inputs[i - 1], i - 1, run.inputs[i], i, o,
                                                check, run.p_below.back(),
                                                i == 1 ? &warnings_a : nullptr, &warnings_b,
                                                i == 1 ? &not_cancelled : nullptr));
        for (const auto &w : warnings_a)
            ctx.warn(w);
        for (const auto &w : read.warnings)
            ctx.warn(w);
        for (const auto &w : warnings_b)
            ctx.warn(w);
    }
    for (const auto &c : not_cancelled)
        ctx.warn("term " + c +
                 " is global but not one error vector per station (section-split "
                 "or random walk); treated as independent between columns (conservative)");
    // Every user of the run (the table, the report) stops here: a verdict or a plot of a
    // non-finite number would be wrong (io::write_table's check and message).
    if (!non_finite.empty())
        throw NumericError(non_finite);

    auto &h = run.header;
    h.push_back(std::string("eou ") + EOU_VERSION + " overlap");
    h.push_back("model: " + model.info.short_name + " (id " + model.info.id + ") from " + in.model);
    for (std::size_t i = 0; i < in.surveys.size(); ++i)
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

void for_each_overlap_row(const OverlapRun &run, std::size_t k,
                          const std::function<void(const OverlapRow &)> &row) {
    // The second pass over the pair: the same rows, p_below from the first.
    std::vector<double> p_below = run.p_below.at(k);
    const OverlapPairResult &p = run.pairs.at(k);
    stream_overlap_pair(run.inputs.at(k), p.a, run.inputs.at(k + 1), p.b, run.options, row,
                        p_below);
}

void write_overlap_table(std::ostream &out, const OverlapRun &run, io::Format format,
                         const std::vector<std::string> &more_comments) {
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
    // Non-finite cells were refused by run_overlap, before anything is written.
    std::vector<std::string> comments = run.header;
    comments.push_back("sigma_overlap empty where overlap = 0 (first-order sigma undefined)");
    comments.insert(comments.end(), more_comments.begin(), more_comments.end());
    io::TableWriter::Options o;
    o.title = format == io::Format::Csv ? std::string() : kTitle;
    io::TableWriter w(out, format, comments, kColumns, o);
    for (std::size_t k = 0; k < run.pairs.size(); ++k) {
        const auto &p = run.pairs[k];
        const std::string name = std::to_string(p.a + 1) + "-" + std::to_string(p.b + 1);
        const auto write = [&](const OverlapRow &r) {
            cells(name, r);
            w.row(row);
        };
        for_each_overlap_row(run, k, write);
    }
    w.finish();
}

} // namespace eou::cli
