// eou compare -- models × surveys against position tolerances. Exit 1 when a row fails.
#include "cli/app.hpp"
#include "cli/option_range.hpp"
#include "cli/parallel.hpp"
#include "cli/program_options.hpp"
#include "cli/tolerance_options.hpp"
#include "cli/well_options.hpp"

#include "eou/compare.hpp"
#include "eou/filtered_azimuth.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/error.hpp"
#include "eou/io/atomic_file.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/io/table.hpp"
#include "eou/tolerance.hpp"
#include "eou/validity.hpp"

#include <algorithm>
#include <functional>
#include <cmath>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace eou::cli {

namespace {

struct CompareCli {
    std::vector<std::string> models, surveys, tolerances, programs;
    std::string output = "-", format = "csv", metric = "semi-major", output_unit = "m";
    double sigma = 2.0;
    bool budget = false;
    unsigned jobs = 2;
    std::string filtered_azimuth;
    WellOptions well;
    ToleranceOptions policy;
};

int execute(const CompareCli& o, Context& ctx) {
    const io::Format format = io::parse_format(o.format);
    const OutputUnit ou = parse_output_unit(o.output_unit);
    if (!(o.sigma > 0) || !std::isfinite(o.sigma)) throw Error("--sigma must be a positive number");
    check_range("--sigma", o.sigma, kSigmaScale);
    std::vector<Tolerance> tol;
    for (const auto& t : o.tolerances) tol.push_back(parse_tolerance(t));
    CompareOptions opt;
    opt.sigma = o.sigma;
    opt.metric = o.metric == "axis" ? HorizontalMetric::Axis : HorizontalMetric::SemiMajor;
    opt.budget = o.budget;
    opt.policy = o.policy.parsed_policy();
    opt.cli = o.well.parameters();
    opt.time = o.well.time_base();
    const unsigned threads = std::max(1u, o.jobs);

    std::vector<ToolModel> models;
    std::vector<std::string> labels;
    std::optional<FilteredAzimuth> filtered;
    if (!o.filtered_azimuth.empty()) filtered = parse_filtered_azimuth(o.filtered_azimuth);
    std::vector<std::string> paths; // the file of each row label, for the header
    for (const auto& m : o.models) {
        models.push_back(io::load_model_file(m));
        labels.push_back(models.back().info.short_name);
        paths.push_back(m);
        for (const auto& w : models.back().load_warnings) ctx.warn(w);
        // --filtered-azimuth: every model with gyro drift/random-walk terms also gets a row with
        // those terms replaced by the filter's random azimuth error, so both rank side by side.
        if (filtered) {
            std::vector<std::string> replaced;
            try {
                ToolModel f = apply_filtered_azimuth(models.back(), *filtered, replaced);
                models.push_back(std::move(f));
                labels.push_back(models.back().info.short_name + " (filtered " +
                                 o.filtered_azimuth + ")");
                paths.push_back(m);
            } catch (const ModelError&) {
                // No gyro terms to replace: the model is compared unfiltered only.
            }
        }
    }
    if (filtered && models.size() == o.models.size())
        throw Error("--filtered-azimuth " + o.filtered_azimuth + ": none of the models has gyro "
                    "drift or random-walk terms for a filter to replace");
    // Model short names label the rows; two files with one short name are told apart by path.
    for (std::size_t i = 0; i < labels.size(); ++i)
        for (std::size_t j = 0; j < labels.size(); ++j)
            if (i != j && models[i].info.short_name == models[j].info.short_name &&
                paths[i] != paths[j]) {
                labels[i] += " [" + paths[i] + "]";
                break;
            }
    // Survey programs (docs/survey-program.md): each is one candidate, like a model.
    std::vector<ProgramSpec> specs;
    for (const auto& p : o.programs) specs.push_back(read_program_spec(p, {}));
    if (models.empty() && specs.empty())
        throw Error("nothing to compare; expected --model FILE or --program FILE (repeatable)");
    if (!specs.empty() && filtered)
        throw Error("--filtered-azimuth applies to --model files; put the filtered model in a "
                    "program's leg instead");
    std::vector<std::string> survey_paths = o.surveys;
    if (survey_paths.empty())
        for (const auto& sp : specs)
            if (!sp.file.survey.empty() &&
                std::find(survey_paths.begin(), survey_paths.end(), sp.file.survey) == survey_paths.end())
                survey_paths.push_back(sp.file.survey);
    if (survey_paths.empty())
        throw Error("no survey; expected --survey FILE (repeatable) or survey: in the programs");
    opt.designs = o.policy.design_references(survey_paths.size(), o.well, ctx.in);
    std::vector<Survey> surveys;
    std::optional<io::DepthUnit> unit;
    for (const auto& s : survey_paths) {
        auto r = io::read_survey_csv_file(s, ctx.in, o.well.read_options());
        for (const auto& w : r.warnings) ctx.warn(w);
        if (!specs.empty() && unit && *unit != r.depth_unit)
            throw Error("the surveys are in different depth units (" + io::depth_unit_name(*unit) +
                        ", " + io::depth_unit_name(r.depth_unit) + " in " + s +
                        "), but a program's to_md is in the survey's unit; expected one unit "
                        "(use --depth-unit)");
        unit = r.depth_unit;
        surveys.push_back(std::move(r.survey));
    }
    std::vector<WellTools> tools;
    for (const ToolModel& m : models) tools.emplace_back(m);
    std::vector<LoadedTools> loaded;
    loaded.reserve(specs.size());
    for (std::size_t i = 0; i < specs.size(); ++i) {
        loaded.push_back(load_program_tools(specs[i], io::depth_unit_factor(*unit), ctx));
        tools.push_back(loaded.back().tools);
        labels.push_back(loaded.back().program_name);
    }
    const auto rows = compare_all(tools, labels, surveys, tol, opt,
                                  [threads](std::size_t n, const std::function<void(std::size_t)>& work) {
                                      parallel_for(n, threads, work);
                                  });

    io::Table t;
    t.comments.push_back(std::string("eou ") + EOU_VERSION + " compare");
    for (std::size_t i = 0; i < models.size(); ++i)
        t.comments.push_back("model " + labels[i] + ": id " + models[i].info.id +
                             (models[i].info.revision.empty() ? "" : ", revision " + models[i].info.revision) +
                             ", from " + paths[i]);
    for (std::size_t i = 0; i < loaded.size(); ++i) {
        std::string legs;
        for (const ToolLeg& l : loaded[i].tools.legs)
            legs += (legs.empty() ? "" : ", ") + l.model->info.short_name + " to " +
                    (std::isinf(l.to_md) ? std::string("end")
                                         : io::number_text(l.to_md / ou.metres, 10) + " " + ou.name);
        t.comments.push_back("program " + labels[models.size() + i] + ": " +
                             std::to_string(loaded[i].tools.legs.size()) + " legs (" + legs +
                             "), from " + o.programs[i]);
    }
    std::string ts = "tolerances:";
    for (const auto& x : tol) ts += " " + x.text;
    t.comments.push_back(ts + " (all must hold at every station; h judged on the " +
                         (opt.metric == HorizontalMetric::Axis ? "N and E axes" : "horizontal ellipse semi-major axis") + ")");
    if (opt.designs.empty())
        t.comments.push_back("tolerance policy: " + policy_description({opt.policy, opt.metric}));
    else
        for (std::size_t i = 0; i < opt.designs.size(); ++i)
            t.comments.push_back("tolerance policy, survey " + survey_paths[i] + ": " +
                                 policy_description({opt.policy, opt.metric}, opt.designs[i]));
    t.comments.push_back("sigma: " + sigma_label(o.sigma));
    t.comments.push_back("units: td, n, e, tvd, horiz_major, first_exceeded_md in " + ou.name +
                         "; worst_utilisation = max over stations of value / limit");
    t.comments.push_back("rows: best first (PASS before FAIL, then lower worst utilisation)");
    // A row with stations outside its model's validity fails whatever its utilisation: the
    // tolerance is not shown to hold where the model does not apply (docs/gyro-model.md §6).
    for (const auto& r : rows)
        if (r.outside_validity > 0) {
            const std::string what =
                r.model + " on " + r.survey + ": " + std::to_string(r.outside_validity) +
                " station(s) outside the model's validity (" +
                ValidityCheck::names(r.outside_flags) + "; first at MD " +
                io::number_text(*r.first_outside_md / ou.metres, 10) + " " + ou.name + ")";
            t.comments.push_back("validity: " + what + ", verdict FAIL whatever the tolerances");
            ctx.warn(what + ": verdict FAIL");
        }
    t.columns = {"model", "survey", "td", "n", "e", "tvd", "horiz_major", "worst_utilisation",
                 "worst_tolerance", "first_exceeded_md", "verdict", "policy"};
    if (o.budget)
        for (int i = 1; i <= 5; ++i) {
            t.columns.push_back("term_" + std::to_string(i));
            t.columns.push_back("share_" + std::to_string(i));
        }
    bool any_fail = false;
    const double lu = ou.metres;
    std::set<std::string> warned; // a survey's warning (e.g. a long course) once, not per model
    for (const auto& r : rows) {
        for (const auto& w : r.warnings)
            if (warned.insert(w).second) ctx.warn(w);
        std::vector<io::Cell> c = {r.model, r.survey, r.td / lu, r.n / lu, r.e / lu, r.tvd / lu, r.horiz / lu};
        if (!std::isfinite(r.worst)) throw NumericError(r.model + " / " + r.survey + ": utilisation is infinite (a depth-proportional limit of 0 at the tie-on with a non-zero error)");
        c.push_back(r.worst);
        c.push_back(r.worst_tolerance);
        if (r.first_exceeded_md) c.push_back(*r.first_exceeded_md / lu);
        else c.push_back(std::monostate{});
        c.push_back(std::string(r.pass ? "PASS" : "FAIL"));
        c.push_back(std::string(policy_name(opt.policy)));
        if (o.budget)
            for (std::size_t i = 0; i < 5; ++i) {
                if (i < r.budget.size()) {
                    c.push_back(r.budget[i].first);
                    c.push_back(r.budget[i].second);
                } else {
                    c.push_back(std::monostate{});
                    c.push_back(std::monostate{});
                }
            }
        any_fail = any_fail || !r.pass;
        t.rows.push_back(std::move(c));
    }
    io::AtomicFile f(o.output, ctx.out);
    io::write_table(f.stream(), t, format);
    f.commit();
    return any_fail ? kExitCheckFailed : kExitOk;
}

} // namespace

void add_compare_command(CLI::App& app, Context& ctx) {
    auto o = std::make_shared<CompareCli>();
    auto* cmd = app.add_subcommand("compare", "Compare models on surveys against position tolerances (exit 1 when any row fails)");
    cmd->add_option("--model,-m", o->models, "Model file: YAML, ISCWSA JSON or COMPASS .IPM (repeatable)");
    cmd->add_option("--program", o->programs,
                    "Survey program YAML (legs of tools, docs/survey-program.md), ranked beside "
                    "the models (repeatable)");
    cmd->add_option("--survey,-s", o->surveys, "Survey CSV (repeatable; default: the programs' surveys)");
    cmd->add_option("--tolerance,-t", o->tolerances, "AXIS=LIMIT, AXIS h|n|e|tvd, LIMIT 5cm, 0.05m, 2in, 1:75, 0.5% (repeatable)")->required();
    cmd->add_option("--metric", o->metric, "How h is judged: axis (N and E separately) or semi-major (horizontal ellipse)")->check(CLI::IsMember({"axis", "semi-major"}))->capture_default_str();
    cmd->add_flag("--budget", o->budget, "Add the five largest terms at TD with their share of C_NN + C_EE");
    cmd->add_option("--sigma", o->sigma, "Scale K of the reported sigmas (tolerances are judged at K sigma)")->capture_default_str();
    cmd->add_option("--format,-f", o->format, "csv, md or json")->check(CLI::IsMember({"csv", "md", "markdown", "json"}))->capture_default_str();
    cmd->add_option("--output,-o", o->output, "Output file (atomic); - for stdout")->capture_default_str();
    cmd->add_option("--output-unit", o->output_unit, "m, cm, mm or ft")->check(CLI::IsMember({"m", "cm", "mm", "ft"}))->capture_default_str();
    cmd->add_option("--jobs,-j", o->jobs, "Threads")->check(unsigned_in(0, kMaxJobs))->capture_default_str();
    cmd->add_option("--filtered-azimuth", o->filtered_azimuth,
                    "Also rank each gyro model with its drift/random-walk terms replaced by a random "
                    "azimuth term of this 1-sigma (0.25deg) or of an 'eou ekf --result' file");
    o->policy.add(*cmd);
    o->well.add(*cmd);
    cmd->callback([o, &ctx] { ctx.action = [o, &ctx] { return execute(*o, ctx); }; });
}

} // namespace eou::cli
