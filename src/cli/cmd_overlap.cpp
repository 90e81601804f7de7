// eou overlap -- column overlap of neighbouring columns. Adjacent pairs in the order
// of --survey; heads on a row at --spacing (east) or from --head-offsets.
#include "cli/app.hpp"
#include "cli/overlap_io.hpp"
#include "cli/tolerance_options.hpp"
#include "cli/well_options.hpp"

#include "eou/error.hpp"
#include "eou/io/atomic_file.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/run.hpp"
#include "eou/tolerance.hpp"
#include "eou/io/table.hpp"
#include "eou/overlap.hpp"
#include "eou/validity.hpp"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace eou::cli {

namespace {

struct OverlapCliOptions {
    OverlapInputs in;
    std::string output = "-", format = "csv";
    std::vector<std::string> tolerances;
    ToleranceOptions policy;
};

// --tolerance: every column judged as `eou compare` judges a survey (run_well's rows through
// ToleranceCheck); the design of a column is vertical below its head (--spacing or
// --head-offsets place the design heads; each survey is relative to its own head).
bool judge_columns(const OverlapCliOptions &o, Context &ctx, std::vector<std::string> &comments) {
    if (o.tolerances.empty())
        return true;
    std::vector<Tolerance> tol;
    for (const auto &t : o.tolerances)
        tol.push_back(parse_tolerance(t));
    const ToleranceRule rule{o.policy.parsed_policy(), HorizontalMetric::SemiMajor};
    const ToolModel model = io::load_model_file(o.in.model);
    std::string ts;
    for (const auto &t : tol)
        ts += (ts.empty() ? "" : ", ") + t.text;
    comments.push_back("tolerances: " + ts + "; policy: " + policy_description(rule));
    bool all = true;
    for (std::size_t i = 0; i < o.in.surveys.size(); ++i) {
        const io::SurveyReadResult read =
            io::read_survey_csv_file(o.in.surveys[i], ctx.in, o.in.well.read_options());
        RunSettings rs;
        rs.cli = o.in.well.parameters();
        rs.sigma = o.in.sigma;
        rs.ellipsoid = false;
        rs.propagation.time = o.in.well.time_base();
        // Block by block: the check keeps running maxima, not the rows.
        if (read.survey.size() == 0)
            throw InputError({read.survey.source, 0, 0, ""}, "the survey has no stations");
        const WellTools tools(model);
        SurveyStations stations(read.survey);
        WellRun run(tools, stations, rs);
        ToleranceCheck check(tol, rule);
        WellRun::Block b;
        while (run.next(b))
            for (const StationRow &row : b.rows)
                check.add(row);
        const std::size_t w = check.worst_tolerance();
        std::string line = "column " + std::to_string(i + 1) + " tolerances (" +
                           std::string(policy_name(rule.policy)) + "): ";
        if (check.pass()) {
            line += "PASS";
        } else {
            all = false;
            line += "FAIL";
            if (const auto md = check.first_exceeded_md())
                line += " first exceeded at MD " + io::number_text(*md, 10) + " m";
            // Outside the model's validity the tolerance is not shown to hold (gyro-model.md §6).
            if (check.outside_validity() > 0)
                line += std::string(check.first_exceeded_md() ? ";" : ":") + " " +
                        std::to_string(check.outside_validity()) +
                        " station(s) outside the model's validity (" +
                        ValidityCheck::names(check.outside_flags()) + ") from MD " +
                        io::number_text(*check.first_outside_md(), 10) + " m";
        }
        line += "; worst utilisation " + io::number_text(check.worst(), 4) +
                (w == std::string::npos ? "" : " (" + tol[w].text + ")");
        comments.push_back(line);
    }
    return all;
}

int execute(const OverlapCliOptions &o, Context &ctx) {
    const io::Format format = io::parse_format(o.format);
    OverlapRun run = run_overlap(o.in, ctx, true); // streamed: the columns are not held
    std::vector<std::string> comments;
    const bool columns_pass = judge_columns(o, ctx, comments);
    io::AtomicFile file(o.output, ctx.out);
    write_overlap_table(file.stream(), run, format, comments);
    file.commit();
    bool fail = false;
    for (const auto &p : run.pairs)
        fail = fail || !p.pass;
    fail = fail || !columns_pass;
    return fail ? kExitCheckFailed : kExitOk;
}

} // namespace

void add_overlap_command(CLI::App &app, Context &ctx) {
    auto o = std::make_shared<OverlapCliOptions>();
    auto *cmd = app.add_subcommand(
        "overlap",
        "Overlap of adjacent columns (soil-mixing walls, secant piles): chord width, "
        "its uncertainty and P(overlap < --min-overlap) per depth; exit 1 if a pair fails");
    add_overlap_options(*cmd, o->in);
    add_format_output_options(*cmd, o->format, o->output);
    cmd->add_option("--tolerance,-t", o->tolerances,
                    "Also judge every column: AXIS=LIMIT (h, n, e, tvd; 5cm, 1:75, 0.5%), "
                    "repeatable; exit 1 if a column fails");
    o->policy.add(*cmd, false);
    cmd->callback([o, &ctx] { ctx.action = [o, &ctx] { return execute(*o, ctx); }; });
}

} // namespace eou::cli
