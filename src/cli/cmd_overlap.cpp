// eou overlap -- column overlap of neighbouring columns. Adjacent pairs in the order
// of --survey; heads on a row at --spacing (east) or from --head-offsets.
#include "cli/app.hpp"
#include "cli/overlap_io.hpp"
#include "cli/tolerance_options.hpp"
#include "cli/well_options.hpp"

#include "eou/compare.hpp"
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

// --tolerance: every column judged as `eou compare` judges a survey (compare_one on the surveys
// the run holds; a survey given as "-" is not read twice); the design of a column is vertical
// below its head (--spacing or --head-offsets place the design heads; each survey is relative
// to its own head).
bool judge_columns(const OverlapCliOptions &o, const OverlapRun &run,
                   std::vector<std::string> &comments) {
    if (o.tolerances.empty())
        return true;
    std::vector<Tolerance> tol;
    for (const auto &t : o.tolerances)
        tol.push_back(parse_tolerance(t));
    const ToleranceRule rule{o.policy.parsed_policy(), HorizontalMetric::SemiMajor};
    std::string ts;
    for (const auto &t : tol)
        ts += (ts.empty() ? "" : ", ") + t.text;
    comments.push_back("tolerances: " + ts + "; policy: " + policy_description(rule));
    CompareOptions co;
    co.sigma = o.in.sigma;
    co.metric = rule.metric;
    co.policy = rule.policy;
    co.cli = o.in.well.parameters();
    co.time = o.in.well.time_base();
    bool all = true;
    for (std::size_t i = 0; i < run.surveys.size(); ++i) {
        const CompareRow r = compare_one(*run.tools, run.surveys[i], tol, co);
        std::string line = "column " + std::to_string(i + 1) + " tolerances (" +
                           std::string(policy_name(rule.policy)) + "): ";
        if (r.pass) {
            line += "PASS";
        } else {
            all = false;
            line += "FAIL";
            if (r.first_exceeded_md)
                line += " first exceeded at MD " + io::number_text(*r.first_exceeded_md, 10) + " m";
            // Outside the model's validity the tolerance is not shown to hold (gyro-model.md §6).
            if (r.outside_validity > 0)
                line += std::string(r.first_exceeded_md ? ";" : ":") + " " +
                        std::to_string(r.outside_validity) +
                        " station(s) outside the model's validity (" +
                        ValidityCheck::names(r.outside_flags) + ") from MD " +
                        io::number_text(*r.first_outside_md, 10) + " m";
        }
        line += "; worst utilisation " + io::number_text(r.worst, 4) +
                (r.worst_tolerance.empty() ? "" : " (" + r.worst_tolerance + ")");
        comments.push_back(line);
    }
    return all;
}

int execute(const OverlapCliOptions &o, Context &ctx) {
    const io::Format format = io::parse_format(o.format);
    OverlapRun run = run_overlap(o.in, ctx); // the columns are not held
    std::vector<std::string> comments;
    const bool columns_pass = judge_columns(o, run, comments);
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
