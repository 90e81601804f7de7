// eou batch -- inclinometer logs -> per-hole tables + summary (driver: cli/batch_driver.hpp;
// library: eou/batch.hpp).
#include "cli/app.hpp"
#include "cli/option_range.hpp"
#include "cli/progress.hpp"
#include "cli/tolerance_options.hpp"
#include "cli/well_options.hpp"

#include "cli/batch_driver.hpp"
#include "eou/batch.hpp"
#include "eou/error.hpp"
#include "eou/io/atomic_file.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/table.hpp"
#include "eou/units.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace eou::cli {

namespace {

constexpr const char* kDefaultModel = "models/rst-inclinometer-probe.yaml";

struct BatchCliOptions {
    std::vector<std::string> inputs, tolerances;
    std::string model, out_dir = ".", format = "csv", input_format, fuse = "inverse-variance",
                       probe_units = "sin", method = "min-curvature", reading_depth = "top-wheel";
    std::optional<double> wheel_base;
    double sigma = 2.0, outlier_sigma = 2.0, a_axis_azimuth = 0.0, probe_constant = 25000.0, checksum_limit = 3.0;
    unsigned jobs = 0;
    WellOptions well;
    ToleranceOptions policy;
};

// The bundled model: ./models/..., else next to the binary (<bin>/../models, <bin>/../../models).
std::string default_model() {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(kDefaultModel, ec)) return kDefaultModel;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec)
        for (fs::path p = exe.parent_path(); !p.empty() && p != p.root_path(); p = p.parent_path())
            if (fs::exists(p / kDefaultModel, ec)) return (p / kDefaultModel).string();
    throw Error(std::string("the default model ") + kDefaultModel + " was not found; give --model FILE");
}

int execute(const BatchCliOptions& o, Context& ctx) {
    if (!(o.sigma > 0) || !std::isfinite(o.sigma)) throw Error("--sigma must be a positive number");
    check_range("--sigma", o.sigma, kSigmaScale);
    // The probe options, finite and in range (a probe constant of inf would read every tilt as 0).
    check_range("--a-axis-azimuth", o.a_axis_azimuth, {-360, 360, "deg"});
    check_range("--probe-constant", o.probe_constant, {0, 1e9, "", true});
    check_range("--checksum-limit", o.checksum_limit, {0, 1000, "", true});
    if (o.wheel_base) check_range("--wheel-base", *o.wheel_base, {0, 100, "m", true});
    check_range("--outlier-sigma", o.outlier_sigma, kSigmaScale);
    BatchDriverOptions driver;
    BatchOptions& bo = driver.batch;
    if (!o.input_format.empty()) bo.read.format = io::parse_log_format(o.input_format);
    bo.read.a_axis_azimuth = o.a_axis_azimuth * units::kDeg;
    bo.read.probe_constant = o.probe_constant;
    bo.read.probe_units = o.probe_units == "deg" ? io::ProbeUnits::Degrees : io::ProbeUnits::SinG;
    bo.read.checksum_limit = o.checksum_limit;
    bo.read.wheel_base = o.wheel_base;
    bo.read.reading_depth = o.reading_depth == "bottom-wheel" ? io::ReadingDepth::BottomWheel
                                                               : io::ReadingDepth::TopWheel;
    bo.fuse = *parse_fuse_scheme(o.fuse);
    bo.outlier_k = o.outlier_sigma;
    for (const auto& t : o.tolerances) bo.tolerances.push_back(parse_tolerance(t));
    bo.sigma = o.sigma;
    bo.tolerance_rule.policy = o.policy.parsed_policy();
    driver.jobs = o.jobs;
    driver.out_dir = o.out_dir;
    driver.markdown = o.format == "md" || o.format == "markdown";
    bo.cli_params = o.well.parameters();
    bo.method = o.method == "balanced-tangential" ? PositionMethod::BalancedTangential
                                                  : PositionMethod::MinimumCurvature;
    bo.version = EOU_VERSION;
    bo.sigma_label = sigma_label(o.sigma);

    const std::string model_path = o.model.empty() ? default_model() : o.model;
    ToolModel model = io::load_ipm_yaml_file(model_path);
    for (const auto& w : model.load_warnings) ctx.warn(w);
    bo.model_label = model.info.short_name + " (id " + model.info.id +
                     (model.info.revision.empty() ? "" : ", revision " + model.info.revision) + ") from " + model_path;

    // All or nothing: the folder (when it is new) and every file appear only when the whole
    // batch has been written; an error or a signal before that leaves the folder as it was.
    io::OutputFolder folder(o.out_dir);
    io::AtomicFileSet outputs;
    driver.outputs = &outputs;
    std::vector<std::string> skipped;
    const std::vector<std::string> files = collect_inputs(o.inputs, o.out_dir, &skipped);
    std::string skipped_text;
    if (!skipped.empty()) {
        std::sort(skipped.begin(), skipped.end());
        skipped_text = std::to_string(skipped.size()) + " file" + (skipped.size() == 1 ? "" : "s") +
                       " in the input folders written by eou (an earlier batch's per-hole "
                       "tables or summary, or eou run output) skipped: ";
        for (std::size_t i = 0; i < skipped.size() && i < 5; ++i)
            skipped_text += (i ? ", " : "") + skipped[i];
        if (skipped.size() > 5) skipped_text += " and " + std::to_string(skipped.size() - 5) + " more";
        skipped_text += "; name a per-hole table as a file to read it as a survey";
    }
    if (files.empty())
        throw InputError({o.inputs.front(), 0, 0, ""},
                         "no log files found (*.csv, *.txt, *.log, *.dat)" +
                             (skipped_text.empty() ? std::string() : "; " + skipped_text));
    if (!skipped_text.empty()) ctx.warn(skipped_text);

    Progress bar(ctx.err, "holes");
    auto progress = [&](std::size_t done, std::size_t total) { bar.update(done, total); };
    BatchResult r = run_batch(files, model, driver, progress);
    bar.finish();
    write_batch_summary(r, driver);
    outputs.commit();
    folder.keep();
    for (const auto& h : r.holes)
        if (!h.error.empty()) ctx.err << "eou: error: " << io::line_safe(h.error) << '\n';
    ctx.out << "eou batch: " << r.holes.size() << " holes from " << files.size() << " files; " << r.unreadable
            << " unreadable, " << r.failed << " failing a tolerance; summary in "
            << io::line_safe((std::filesystem::path(o.out_dir) / "summary.csv").string()) << '\n';
    if (r.unreadable) return kExitBadInput;
    if (r.failed) return kExitCheckFailed;
    return kExitOk;
}

} // namespace

void add_batch_command(CLI::App& app, Context& ctx) {
    auto o = std::make_shared<BatchCliOptions>();
    auto* cmd = app.add_subcommand("batch", "Inclinometer logs (survey, displacement, a0a180) to per-hole uncertainty tables and a tolerance summary");
    cmd->add_option("inputs", o->inputs, "Log files, directories (recursive) or globs")->required();
    cmd->add_option("--model,-m", o->model, std::string("IPM YAML file (default ") + kDefaultModel + ")");
    cmd->add_option("--out-dir,-d", o->out_dir, "Output folder for <hole>.csv and summary.csv/.md")->capture_default_str();
    cmd->add_option("--tolerance,-t", o->tolerances, "Tolerance AXIS=LIMIT, repeatable: h=5cm, h=1:75, n=2cm, tvd=10cm");
    cmd->add_option("--jobs,-j", o->jobs, "Worker threads (default: all cores)")->check(unsigned_in(0, kMaxJobs));
    cmd->add_option("--sigma", o->sigma, "Scale K of the reported sigmas and semi-axes")->capture_default_str();
    cmd->add_option("--format,-f", o->format, "Per-hole output: csv, or md (csv plus a Markdown table)")->check(CLI::IsMember({"csv", "md", "markdown"}))->capture_default_str();
    cmd->add_option("--input-format", o->input_format, "Override format detection: survey, displacement or a0a180")->check(CLI::IsMember({"survey", "displacement", "a0a180"}));
    cmd->add_option("--a-axis-azimuth", o->a_axis_azimuth, "Azimuth of the probe A+ axis, degrees clockwise from north")->capture_default_str();
    cmd->add_option("--probe-constant", o->probe_constant, "a0a180: reading = G*sin(tilt); G")->capture_default_str();
    cmd->add_option("--probe-units", o->probe_units, "a0a180 readings: sin (G*sin tilt) or deg")->check(CLI::IsMember({"sin", "deg"}))->capture_default_str();
    cmd->add_option("--wheel-base", o->wheel_base, "a0a180: probe wheel base L in m, the length of one reading's interval (default: the smallest depth spacing of the log)");
    cmd->add_option("--reading-depth", o->reading_depth, "a0a180: the depth of a reading is that of the probe's top-wheel (interval hangs below it) or bottom-wheel (interval above it); docs/inclinometer.md")->check(CLI::IsMember({"top-wheel", "bottom-wheel"}))->capture_default_str();
    cmd->add_option("--checksum-limit", o->checksum_limit, "a0a180: flag readings whose checksum deviates more than this many sigma")->capture_default_str();
    cmd->add_option("--fuse", o->fuse, "Repeat logs of one hole: inverse-variance (Eqs. 3.39-3.40), equal, linear, quadratic or cubic (Table 4.30)")->check(CLI::IsMember({"inverse-variance", "equal", "linear", "quadratic", "cubic"}))->capture_default_str();
    cmd->add_option("--outlier-sigma", o->outlier_sigma, "Repeat logs: report readings beyond K sigma of the other logs (thesis 3.6.2: 2; with pure noise 2 flags ~9 % of readings)")->capture_default_str();
    cmd->add_option("--method", o->method, "Position method: min-curvature or balanced-tangential")->check(CLI::IsMember({"min-curvature", "balanced-tangential"}))->capture_default_str();
    o->policy.add(*cmd, false);
    o->well.add(*cmd);
    cmd->callback([o, &ctx] { ctx.action = [o, &ctx] { return execute(*o, ctx); }; });
}

} // namespace eou::cli
