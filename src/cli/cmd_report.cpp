// eou report -- self-contained HTML (or Markdown + SVG) report of models along surveys, with
// tolerances and, for several surveys with --diameter, the column-overlap section.
#include "cli/app.hpp"
#include "cli/batch_driver.hpp"
#include "cli/clearance_run.hpp"
#include "cli/option_range.hpp"
#include "cli/program_options.hpp"
#include "cli/overlap_io.hpp"
#include "cli/tolerance_options.hpp"
#include "cli/well_options.hpp"

#include "eou/batch.hpp"
#include "eou/error.hpp"
#include "eou/io/inclinometer.hpp"
#include "eou/io/atomic_file.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/model_hash.hpp"
#include "eou/report.hpp"
#include "eou/tolerance.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace eou::cli {

namespace {

struct ReportCliOptions {
    std::vector<std::string> models, surveys, tolerances, logs, programs, offsets;
    std::string clearance_policy;
    std::string input_format;
    std::string output, date, title;
    double sigma = 2.0;
    std::size_t ellipses = 10;
    OverlapInputs overlap; // geometry options only; surveys/model filled in here
    WellOptions well;
    ToleranceOptions policy;
};

std::string file_bytes(const std::string &path) {
    std::ifstream f(path, std::ios::binary);
    if (!f)
        throw InputError({path, 0, 0, ""}, "cannot open the file");
    return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

std::string utc_now() {
    const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
    return buf;
}

int execute(const ReportCliOptions &o, Context &ctx) {
    ReportFormat format;
    std::string stem, dir;
    {
        const auto slash = o.output.find_last_of('/');
        dir = slash == std::string::npos ? "" : o.output.substr(0, slash + 1);
        const std::string name = o.output.substr(dir.size());
        const auto dot = name.find_last_of('.');
        const std::string ext = dot == std::string::npos ? "" : name.substr(dot);
        if (ext == ".html" || ext == ".htm")
            format = ReportFormat::Html;
        else if (ext == ".md")
            format = ReportFormat::Markdown;
        else
            throw Error("--output " + o.output + ": expected a file name ending in .html or .md");
        stem = name.substr(0, dot);
    }
    if (!(o.sigma > 0) || !std::isfinite(o.sigma))
        throw Error("--sigma must be a positive number");
    check_range("--sigma", o.sigma, kSigmaScale);

    ReportInputs in;
    in.sigma = o.sigma;
    in.sigma_text = sigma_label(o.sigma);
    in.cli = o.well.parameters();
    in.time = o.well.time_base();
    in.version = EOU_VERSION;
    in.date = o.date.empty() ? utc_now() : o.date;
    if (!o.title.empty())
        in.title = o.title;
    in.ellipses = o.ellipses;
    for (const auto &t : o.tolerances)
        in.tolerances.push_back(parse_tolerance(t));
    in.tolerance_rule.policy = o.policy.parsed_policy();
    in.designs = o.policy.design_references(o.surveys.size(), o.well, ctx.in);
    io::DepthUnit first_unit = io::DepthUnit::Metre;
    std::vector<LoadedTools> programs; // the programs' models, alive until the report is written
    programs.reserve(o.programs.size());
    for (const auto &path : o.models) {
        ReportModel m;
        m.model = io::load_model_file(path);
        for (const auto &w : m.model.load_warnings)
            ctx.warn(w);
        m.file = path;
        m.hash = model_hash(m.model);
        in.models.push_back(std::move(m));
    }
    for (const auto &path : o.surveys) {
        if (path == "-")
            throw Error("--survey -: eou report hashes its inputs; give a file");
        ReportSurvey s;
        {
            // Hashed in blocks: the file is not held in memory beside its survey.
            std::ifstream f(path, std::ios::binary);
            if (!f)
                throw InputError({path, 0, 0, ""}, "cannot open the file");
            s.sha256 = sha256_hex(f);
        }
        io::SurveyReadResult read = io::read_survey_csv_file(path, ctx.in, o.well.read_options());
        for (const auto &w : read.warnings)
            ctx.warn(w);
        s.survey = std::move(read.survey);
        s.file = path;
        if (!in.surveys.empty() && !o.programs.empty() && read.depth_unit != first_unit)
            throw Error("the surveys are in different depth units, but a program's to_md is in "
                        "the survey's unit; expected one depth unit (use --depth-unit)");
        if (in.surveys.empty()) first_unit = read.depth_unit;
        in.surveys.push_back(std::move(s));
    }
    // Survey programs (docs/survey-program.md), each one entry like a model; to_md in the
    // surveys' depth unit.
    for (const auto &path : o.programs) {
        if (in.surveys.empty())
            throw Error("--program: give the program's survey with --survey (report hashes its inputs)");
        const ProgramSpec spec = read_program_spec(path, {});
        if (!spec.file.parent.empty())
            throw Error("--program " + path + ": a sidetrack program is not reported by this "
                        "version; run it with eou run --program");
        programs.push_back(load_program_tools(spec, io::depth_unit_factor(first_unit), ctx));
        const LoadedTools &lt = programs.back();
        ReportModel m;
        m.model = lt.tools.first_model();
        m.file = path;
        m.hash = model_hash(m.model);
        m.program = lt.tools;
        m.name = lt.program_name;
        m.leg_files = lt.model_paths;
        for (const ToolLeg &l : lt.tools.legs) m.leg_hashes.push_back(model_hash(*l.model));
        in.models.push_back(std::move(m));
    }
    if (in.models.empty())
        throw Error("eou report needs --model FILE or --program FILE (repeatable)");

    // --logs: inclinometer logs, folders or globs read as eou batch reads them (the same file
    // discovery, readers and fusion of repeat logs); each hole becomes one survey.
    if (!o.logs.empty()) {
        if (!o.surveys.empty())
            throw Error("give --survey or --logs, not both (a site report is one survey per hole)");
        std::vector<std::string> skipped;
        const std::vector<std::string> files = collect_inputs(o.logs, "", &skipped);
        if (!skipped.empty())
            ctx.warn(std::to_string(skipped.size()) + " files written by eou skipped in the log "
                     "folders (an earlier batch's tables or summary)");
        if (files.empty())
            throw InputError({o.logs.front(), 0, 0, ""}, "no log files found (*.csv, *.txt, *.log, *.dat)");
        BatchOptions bo;
        if (!o.input_format.empty())
            bo.read.format = io::parse_log_format(o.input_format);
        bo.sigma = o.sigma;
        bo.cli_params = o.well.parameters();
        bo.version = EOU_VERSION;
        std::vector<std::pair<std::string, std::vector<std::string>>> holes; // in hole order
        for (const auto &f : files) {
            const io::LogHead head = io::read_log_head(f);
            auto it = std::find_if(holes.begin(), holes.end(),
                                   [&](const auto &h) { return h.first == head.hole; });
            if (it == holes.end())
                holes.push_back({head.hole, {f}});
            else
                it->second.push_back(f);
        }
        std::sort(holes.begin(), holes.end());
        for (const auto &[hole, hole_files] : holes) {
            std::vector<io::InclinometerLog> logs;
            std::string bytes;
            for (const auto &f : hole_files) {
                logs.push_back(io::read_inclinometer_log_file(f, bo.read));
                for (const auto &w : logs.back().warnings)
                    ctx.warn(w);
                bytes += file_bytes(f);
            }
            HoleRun hr = process_hole(hole, hole_files, std::move(logs), in.models.front().model, bo);
            ReportSurvey rs;
            rs.sha256 = sha256_hex(bytes);
            for (const auto &f : hole_files)
                rs.file += (rs.file.empty() ? "" : "; ") + f;
            Survey &sv = rs.survey;
            sv.source = rs.file;
            sv.metadata.emplace_back("hole", hole);
            for (const StationRow &r : hr.table.rows) {
                sv.md.push_back(r.md);
                sv.inc.push_back(r.inc);
                sv.azi.push_back(r.azi);
                sv.line.push_back(r.line);
            }
            in.surveys.push_back(std::move(rs));
        }
        in.site = true;
        in.designs = o.policy.design_references(in.surveys.size(), o.well, ctx.in);
    } else if (o.surveys.empty()) {
        throw Error("give --survey FILE (repeatable) or --logs PATH (inclinometer logs or folders)");
    }

    if (o.surveys.size() >= 2 && !o.overlap.diameter.empty() && o.models.empty())
        throw Error("the overlap section (--diameter) uses one --model for the columns; give "
                    "--model FILE");
    if (o.surveys.size() >= 2 && !o.overlap.diameter.empty()) {
        OverlapInputs oi = o.overlap;
        oi.surveys = o.surveys;
        oi.model = o.models.front();
        oi.sigma = o.sigma;
        oi.well = o.well;
        // Streamed: the columns are not held; each pair's plotted series are reduced as its rows
        // pass again (svg::Decimator, the points the plot draws).
        OverlapRun run = run_overlap(oi, ctx);
        ReportOverlap ro;
        ro.column_names = o.surveys;
        ro.pairs = run.pairs;
        for (std::size_t k = 0; k < run.pairs.size(); ++k) {
            svg::Decimator w(run.pairs[k].row_count), p(run.pairs[k].row_count);
            std::pair<double, double> range{0.0, 0.0};
            bool first = true;
            for_each_overlap_row(run, k, [&](const OverlapRow &r) {
                w.add(r.md, r.overlap);
                p.add(r.md, r.p_below);
                if (first) range.first = r.md;
                first = false;
                range.second = r.md;
            });
            ro.width.emplace_back();
            ro.probability.emplace_back();
            w.take(ro.width.back());
            p.take(ro.probability.back());
            ro.md_range.push_back(range);
        }
        for (const auto &p : run.pairs)
            ro.verdicts.push_back(overlap_verdict(run, p));
        ro.header.assign(run.header.begin() + 1, run.header.end()); // without the tool line
        ro.options = run.options;
        in.overlap = std::move(ro);
    } else if (o.surveys.size() >= 2) {
        in.overlap_note = "Several surveys were given; add --diameter, --min-overlap and --spacing "
                          "(or --head-offsets) to check the overlap of adjacent columns.";
    }

    // Anti-collision: `eou clearance --reference SURVEY1 --offset ... --model MODEL1`, the same
    // call (docs/clearance.md); the report draws its outcome.
    if (!o.offsets.empty()) {
        // A first --program whose survey: is the first --survey is the reference program
        // (its sidetracks may then be offsets, docs/clearance.md §2.3).
        std::string ref_program;
        if (!o.programs.empty() && !o.surveys.empty()) {
            const ProgramSpec spec = read_program_spec(o.programs.front(), {});
            std::error_code ec;
            if (!spec.file.survey.empty() &&
                std::filesystem::equivalent(spec.file.survey, o.surveys.front(), ec))
                ref_program = o.programs.front();
        }
        if (o.surveys.empty() || (o.models.empty() && ref_program.empty()))
            throw InputError({"--offset", 0, 0, ""},
                             "needs --survey (the first is the reference well) and --model (the "
                             "first is every well's model) or a --program of that survey");
        ClearanceCliOptions co;
        co.reference = ref_program.empty() ? o.surveys.front() : ref_program;
        co.offsets = o.offsets;
        co.model = o.models.empty() ? std::string() : o.models.front();
        co.policy = o.clearance_policy;
        co.well = o.well;
        ClearanceOutcome out;
        co.capture = &out;
        run_clearance(co, ctx);
        ReportClearance rc;
        for (const auto &h : out.table.comments)
            if (h.rfind("summary: ", 0) != 0 && h.rfind("units: ", 0) != 0)
                rc.header.push_back(h);
        rc.reference = co.reference;
        rc.reference_path = out.reference_path;
        rc.below_stop = out.below_stop;
        for (const auto &t : out.policy)
            rc.policy.emplace_back(t.name, t.below);
        for (std::size_t i = 0; i < out.offsets.size(); ++i) {
            const ClearanceOffsetResult &r = out.results[i];
            ReportClearanceOffset ro;
            ro.name = out.offsets[i];
            ro.rows = r.pair.rows;
            ro.path = r.path;
            ro.min_row = r.pair.min_row;
            if (!ro.rows.empty())
                ro.status = io::clearance_status(ro.rows[ro.min_row].sf, out.policy);
            else
                ro.note = "no offset point";
            rc.offsets.push_back(std::move(ro));
        }
        in.clearance = std::move(rc);
    }

    // Every file is written to a temporary first; all are committed only when all are written
    // (the station CSVs, streamed while the report is made, too: discarded if it fails).
    std::vector<std::unique_ptr<io::AtomicFile>> streamed;
    const ReportFileOpener open = [&](const std::string &name) -> std::ostream & {
        streamed.push_back(std::make_unique<io::AtomicFile>(dir + name, ctx.out));
        return streamed.back()->stream();
    };
    Report rep = make_report(in, format, stem, open);
    for (const auto &w : rep.warnings)
        ctx.warn(w);
    std::vector<std::unique_ptr<io::AtomicFile>> files;
    std::size_t next_streamed = 0;
    for (const auto &f : rep.files) {
        if (f.streamed) {
            files.push_back(std::move(streamed.at(next_streamed++)));
            continue;
        }
        files.push_back(std::make_unique<io::AtomicFile>(dir + f.name, ctx.out));
        files.back()->stream() << f.content;
    }
    std::vector<io::AtomicFile *> all;
    for (auto &f : files)
        all.push_back(f.get());
    io::commit_all(all);
    bool overlap_fail = false;
    if (in.overlap)
        for (const auto &p : in.overlap->pairs)
            overlap_fail = overlap_fail || !p.pass;
    const bool clearance_stop = in.clearance && in.clearance->below_stop;
    return (rep.tolerances_met && !overlap_fail && !clearance_stop) ? kExitOk : kExitCheckFailed;
}

} // namespace

void add_report_command(CLI::App &app, Context &ctx) {
    auto o = std::make_shared<ReportCliOptions>();
    auto *cmd = app.add_subcommand(
        "report", "Client report: one self-contained HTML file (or Markdown + SVG) with model "
                  "terms, survey summary, station table, error budget, plots, tolerances, overlap");
    cmd->add_option("--model,-m", o->models,
                    "Model file(s), overlaid in the plots (YAML, JSON, .ipm)");
    cmd->add_option("--program", o->programs,
                    "Survey program YAML (legs of tools, docs/survey-program.md), overlaid like a "
                    "model; its legs are shaded on the MD axis of the plots (repeatable)");
    cmd->add_option("--survey,-s", o->surveys, "Survey CSV file(s); several: overlap section");
    cmd->add_option("--offset", o->offsets,
                    "Offset survey CSV, folder or glob (repeatable): an anti-collision section, "
                    "the first --survey as the reference and the first --model for every well, as "
                    "eou clearance computes it; exit 1 when an SF is below the stop threshold");
    cmd->add_option("--clearance-policy", o->clearance_policy,
                    "eou clearance's --policy for the anti-collision section (default: stop "
                    "1.0, caution 1.5)");
    cmd->add_option("--logs", o->logs,
                    "Inclinometer logs, folders (recursive) or globs, read as eou batch reads "
                    "them: a site report with a summary table and a compact page per hole");
    cmd->add_option("--input-format", o->input_format,
                    "--logs: override format detection: survey, displacement or a0a180")
        ->check(CLI::IsMember({"survey", "displacement", "a0a180"}));
    cmd->add_option("--tolerance,-t", o->tolerances,
                    "Tolerance AXIS=LIMIT (h, n, e, tvd; 5cm or 1:75 or 0.5%), repeatable");
    cmd->add_option("--output,-o", o->output,
                    "report.html (self-contained) or report.md (+ SVG files)")
        ->required();
    cmd->add_option("--sigma", o->sigma, "Scale K of the reported sigmas and ellipses")
        ->capture_default_str();
    cmd->add_option("--date", o->date, "Date text of the title block (default: now, UTC)");
    cmd->add_option("--title", o->title, "Report title");
    cmd->add_option("--ellipses", o->ellipses, "Horizontal ellipses per plan view")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    add_overlap_options(*cmd, o->overlap, false);
    o->policy.add(*cmd);
    o->well.add(*cmd);
    cmd->callback([o, &ctx] { ctx.action = [o, &ctx] { return execute(*o, ctx); }; });
}

} // namespace eou::cli
