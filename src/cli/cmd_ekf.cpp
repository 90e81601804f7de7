// eou ekf -- Monte-Carlo simulation of the on-device indirect EKF (thesis §3.5, §4.2).
#include "cli/app.hpp"
#include "cli/option_range.hpp"

#include "eou/ekf_result.hpp"
#include "eou/ekf_sim.hpp"
#include "eou/error.hpp"
#include "eou/io/atomic_file.hpp"
#include "eou/io/ekf_scenario.hpp"
#include "eou/io/table.hpp"
#include "eou/units.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <limits>
#include <string>
#include <vector>

namespace eou::cli {

namespace {

struct EkfOptions {
    std::string scenario, schedule = "continuous", timeseries, result, output = "-", format = "csv",
                          fusion = "both", sweep;
    int runs = 100;
    std::uint64_t seed = 1;
    double max_work = 2e8; // filter steps; ~6 min on one core of the reference machine
};

constexpr double kDeg = units::kDeg;
constexpr double kMaxTimeseriesRows = 1e7;

std::string num_text(double v) { return io::number_text(v, 4); }

io::Cell num(double v) {
    if (!std::isfinite(v))
        return std::monostate{};
    return v;
}
io::Cell deg(double rad) {
    return num(rad / kDeg);
}

std::string text(double v) {
    std::string s;
    io::append_number(s, v, 6);
    return s;
}

std::vector<std::string> header(const EkfOptions &o, const ekf::Scenario &sc) {
    return {
        std::string("eou ") + EOU_VERSION + " ekf",
        "scenario: " + o.scenario + " (" + sc.name + ")",
        "runs: " + std::to_string(o.runs) + ", seed: " + std::to_string(o.seed) +
            " (mt19937_64 + polar Box-Muller; bit-reproducible)",
        "sample rate: " + text(sc.sample_rate) + " Hz, duration: " + text(sc.duration()) + " s",
        "angles in deg, rates in deg/s, times in s; errors are RMS (1 sigma), not scaled by "
        "--sigma",
        "scored samples: stationary segments marked evaluate, after the " +
            std::to_string(sc.moving_average) + "-point moving average has filled",
        "nees: time mean of the run-averaged NEES (6 states; yaw: 1 state) with 95 % chi-square "
        "bounds for the run count; in_bounds = share of samples inside; nees_scored = mean over "
        "the scored samples",
        "bias convergence: time after the last rotation stops until the mean b_z error over " +
            text(sc.bias_hold) + " s is <= " + text(sc.bias_tolerance / kDeg) + " deg/s",
        "empty cell: not defined (no scored sample, or no run converged); a diverged filter is "
        "an error, never an empty cell",
    };
}

std::vector<ekf::Fusion> parse_fusion(const std::string &f) {
    if (f == "naive")
        return {ekf::Fusion::Naive};
    if (f == "ci")
        return {ekf::Fusion::CovarianceIntersection};
    if (f == "both")
        return {ekf::Fusion::Naive, ekf::Fusion::CovarianceIntersection};
    throw InputError(SourceLocation{"", 0, 0, "--fusion"},
                     "--fusion '" + f + "': expected naive, ci or both");
}

io::Table summary_table(const EkfOptions &o, const ekf::Scenario &sc, const std::string &schedule,
                        const ekf::SimResult &r) {
    io::Table t;
    t.title = "eou ekf: " + sc.name + ", schedule " + schedule;
    t.comments = header(o, sc);
    t.significant_digits = 6;
    t.columns = {"schedule",
                 "node",
                 "fusion",
                 "runs",
                 "scored_samples",
                 "rms_yaw_deg",
                 "rms_yaw_all_deg",
                 "rms_inclination_deg",
                 "rms_azimuth_deg",
                 "azimuth_p05_deg",
                 "azimuth_p50_deg",
                 "azimuth_p95_deg",
                 "yaw_p05_deg",
                 "yaw_p50_deg",
                 "yaw_p95_deg",
                 "predicted_yaw_sigma_deg",
                 "bias_convergence_p05_s",
                 "bias_convergence_p50_s",
                 "bias_convergence_p95_s",
                 "converged_fraction",
                 "nees",
                 "nees_lo95",
                 "nees_hi95",
                 "nees_in_bounds",
                 "nees_scored",
                 "nees_yaw",
                 "nees_yaw_lo95",
                 "nees_yaw_hi95"};
    for (const auto &n : r.nodes) {
        t.rows.push_back({schedule,
                          static_cast<std::int64_t>(n.node),
                          std::string(ekf::fusion_name(n.fusion)),
                          static_cast<std::int64_t>(n.runs),
                          static_cast<std::int64_t>(n.evaluated_samples),
                          deg(n.rms_yaw),
                          deg(n.rms_yaw_all),
                          deg(n.rms_inclination),
                          deg(n.rms_azimuth),
                          deg(n.azimuth_p05),
                          deg(n.azimuth_p50),
                          deg(n.azimuth_p95),
                          deg(n.yaw_p05),
                          deg(n.yaw_p50),
                          deg(n.yaw_p95),
                          deg(n.predicted_yaw_sigma),
                          num(n.convergence_p05),
                          num(n.convergence_p50),
                          num(n.convergence_p95),
                          num(n.converged_fraction),
                          num(n.anees),
                          num(n.anees_lo),
                          num(n.anees_hi),
                          num(n.in_bounds_fraction),
                          num(n.anees_scored),
                          num(n.anees_yaw),
                          num(n.anees_yaw_lo),
                          num(n.anees_yaw_hi)});
    }
    return t;
}

// The sweeps print the shape of thesis Table 4.22 (outages) and the §4.2 frequency table.
std::vector<std::string> sweep_schedules(const std::string &spec) {
    const auto colon = spec.find(':');
    const std::string kind = spec.substr(0, colon);
    std::vector<std::string> items;
    if (colon != std::string::npos) {
        std::string rest = spec.substr(colon + 1), cur;
        for (char c : rest + ",") {
            if (c == ',') {
                if (!cur.empty())
                    items.push_back(cur);
                cur.clear();
            } else {
                cur += c;
            }
        }
    }
    std::vector<std::string> out{"continuous"};
    if (kind == "outage") {
        if (items.empty())
            items = {"5s", "10s", "15s", "20s", "25s", "30s", "35s", "40s", "45s", "50s", "60s"};
        for (const auto &i : items)
            out.push_back("burst:20s/" + i);
    } else if (kind == "frequency") {
        if (items.empty())
            items = {"0.2Hz", "0.1Hz", "0.05Hz", "0.022Hz", "0.02Hz", "0.0167Hz"};
        for (const auto &i : items)
            out.push_back("single:" + i);
    } else if (kind == "chain") {
        if (items.empty())
            items = {"1", "2", "3", "4", "5"};
        out.clear();
        for (const auto &i : items)
            out.push_back("chain:" + i);
    } else {
        throw InputError(
            SourceLocation{"", 0, 0, "--sweep"},
            "--sweep '" + spec +
                "': expected outage[:5s,10s,...], frequency[:0.2Hz,...] or chain[:1,2,...]");
    }
    for (const auto &s : out)
        ekf::parse_schedule(s); // validate before any work
    return out;
}

std::string mode_name(const std::string &s) {
    if (s == "continuous")
        return "Continuous measurement update";
    if (s.rfind("burst:", 0) == 0) {
        const auto slash = s.find('/');
        return s.substr(6, slash - 6) + " update with " + s.substr(slash + 1) + " time out period";
    }
    if (s.rfind("single:", 0) == 0)
        return "Update frequency of " + s.substr(7);
    return s;
}

// Work and memory are estimated before anything runs: a scenario of 10^7 s, or 10^5 Hz, would
// otherwise run for hours and fill memory with its time series.
void bound_work(const EkfOptions &o, const ekf::Scenario &sc, const ekf::RunOptions &ro) {
    const double steps = ekf::simulation_steps(sc, ro);
    if (steps > o.max_work)
        throw InputError(SourceLocation{o.scenario, 0, 0, "--max-work"},
                         "this simulation takes " + num_text(steps) +
                             " filter steps (samples per run x runs x nodes), more than the limit "
                             "of " + num_text(o.max_work) +
                             "; raise it with --max-work N, or use fewer --runs, a shorter "
                             "profile or a lower sample_rate");
    const double rows = ekf::timeseries_rows(sc, ro);
    if (rows > kMaxTimeseriesRows)
        throw InputError(SourceLocation{o.timeseries, 0, 0, "--timeseries"},
                         "the time series would have " + num_text(rows) + " rows, more than " +
                             num_text(kMaxTimeseriesRows) +
                             " (about 1.5 GB in memory); expected a shorter profile or a lower "
                             "sample_rate for --timeseries");
}

int execute(const EkfOptions &o, Context &ctx) {
    const io::Format format = io::parse_format(o.format);
    if (o.runs < 1)
        throw InputError(SourceLocation{"", 0, 0, "--runs"},
                         "--runs = " + std::to_string(o.runs) + "; must be >= 1");
    const ekf::Scenario sc = io::read_ekf_scenario_file(o.scenario);
    const std::vector<ekf::Fusion> fusions = parse_fusion(o.fusion);

    if (!o.sweep.empty()) {
        if (!o.timeseries.empty() || !o.result.empty()) {
            throw InputError(SourceLocation{"", 0, 0, "--sweep"},
                             "--sweep cannot be combined with --timeseries or --result");
        }
        const auto schedules = sweep_schedules(o.sweep);
        io::Table t;
        t.title = "eou ekf sweep: " + sc.name;
        t.comments = header(o, sc);
        t.significant_digits = 4;
        t.columns = {"measurement_mode",
                     "schedule",
                     "node",
                     "fusion",
                     "rms_inclination_deg",
                     "rms_azimuth_deg",
                     "azimuth_p05_deg",
                     "azimuth_p95_deg",
                     "rms_yaw_deg",
                     "bias_convergence_p50_s",
                     "converged_fraction",
                     "nees",
                     "nees_yaw"};
        for (const auto &s : schedules) {
            ekf::RunOptions ro;
            ro.schedule = ekf::parse_schedule(s);
            ro.runs = o.runs;
            ro.seed = o.seed;
            ro.fusions = fusions;
            bound_work(o, sc, ro);
            const ekf::SimResult r = ekf::simulate(sc, ro);
            for (const auto &n : r.nodes) {
                if (ro.schedule.kind == ekf::ScheduleKind::Chain && n.node != ro.schedule.nodes)
                    continue;
                t.rows.push_back({mode_name(s), s, static_cast<std::int64_t>(n.node),
                                  std::string(ekf::fusion_name(n.fusion)), deg(n.rms_inclination),
                                  deg(n.rms_azimuth), deg(n.azimuth_p05), deg(n.azimuth_p95),
                                  deg(n.rms_yaw), num(n.convergence_p50), num(n.converged_fraction),
                                  num(n.anees), num(n.anees_yaw)});
            }
        }
        io::AtomicFile out(o.output, ctx.out);
        io::write_table(out.stream(), t, format);
        out.commit();
        return kExitOk;
    }

    ekf::RunOptions ro;
    ro.schedule = ekf::parse_schedule(o.schedule);
    ro.runs = o.runs;
    ro.seed = o.seed;
    ro.fusions = fusions;
    ro.timeseries = !o.timeseries.empty();
    bound_work(o, sc, ro);
    const ekf::SimResult r = ekf::simulate(sc, ro);

    // All files are prepared before any is committed: an error leaves none behind.
    std::unique_ptr<io::AtomicFile> ts, res;
    if (!o.timeseries.empty()) {
        io::Table t;
        t.title = "eou ekf time series (run 0): " + sc.name;
        t.comments = header(o, sc);
        t.significant_digits = 8;
        t.columns = {"t_s",
                     "node",
                     "updated",
                     "yaw_true_deg",
                     "yaw_est_deg",
                     "yaw_error_deg",
                     "yaw_sigma_deg",
                     "bias_true_dps",
                     "bias_est_dps",
                     "bias_sigma_dps",
                     "nees",
                     "scored",
                     "inclination_error_deg",
                     "azimuth_error_deg"};
        for (const auto &s : r.series) {
            t.rows.push_back({s.t, static_cast<std::int64_t>(s.node),
                              static_cast<std::int64_t>(s.updated), deg(s.yaw_true), deg(s.yaw_est),
                              deg(kalman::wrap_pi(s.yaw_est - s.yaw_true)), deg(s.yaw_sigma),
                              deg(s.bias_true), deg(s.bias_est), deg(s.bias_sigma), num(s.nees),
                              static_cast<std::int64_t>(s.scored), deg(s.inclination_error),
                              deg(s.azimuth_error)});
        }
        ts = std::make_unique<io::AtomicFile>(o.timeseries, ctx.out);
        io::write_table(ts->stream(), t, io::Format::Csv);
    }
    if (!o.result.empty()) {
        // The node that matters is the last one (the sensor in the BHA); for chains the
        // consistent fusion is reported when it was run.
        const ekf::NodeSummary *pick = nullptr;
        for (const auto &n : r.nodes) {
            if (!pick || n.node > pick->node ||
                (n.node == pick->node && n.fusion == ekf::Fusion::CovarianceIntersection)) {
                pick = &n;
            }
        }
        if (!pick || !std::isfinite(pick->rms_azimuth)) {
            throw InputError(SourceLocation{o.scenario, 0, 0, "--result"},
                             "no scored samples (no stationary segment with evaluate: true long "
                             "enough for the moving average); cannot write a result");
        }
        EkfResult e;
        e.filtered_azimuth_sigma = pick->rms_azimuth;
        e.schedule = o.schedule;
        e.scenario = o.scenario;
        e.runs = o.runs;
        e.seed = o.seed;
        e.node = pick->node;
        e.fusion = ekf::fusion_name(pick->fusion);
        e.rms_yaw = pick->rms_yaw;
        e.rms_inclination = pick->rms_inclination;
        e.predicted_yaw_sigma = pick->predicted_yaw_sigma;
        e.anees = pick->anees;
        res = std::make_unique<io::AtomicFile>(o.result, ctx.out);
        res->stream() << ekf_result_json(e);
    }
    io::AtomicFile out(o.output, ctx.out);
    io::write_table(out.stream(), summary_table(o, sc, o.schedule, r), format);
    io::commit_all({&out, ts.get(), res.get()});
    return kExitOk;
}

} // namespace

void add_ekf_command(CLI::App &app, Context &ctx) {
    auto opt = std::make_shared<EkfOptions>();
    CLI::App *cmd = app.add_subcommand(
        "ekf", "Monte-Carlo simulation of the on-device indirect EKF (thesis ch. 3-4): azimuth "
               "accuracy for a gyro and update schedule");
    cmd->add_option("--scenario", opt->scenario, "scenario YAML (e.g. models/ekf/thesis-lab.yaml)")
        ->required();
    cmd->add_option("--schedule", opt->schedule,
                    "yaw update schedule: continuous | burst:20s/10s | single:0.2Hz | chain:N "
                    "[,burst:../single:.. for every link]")
        ->capture_default_str();
    cmd->add_option("--runs", opt->runs, "Monte-Carlo runs")->capture_default_str();
    cmd->add_option("--seed", opt->seed, "random seed (same seed = bit-identical results)")
        ->check(unsigned_in(0, std::numeric_limits<std::uint64_t>::max()))
        ->capture_default_str();
    cmd->add_option("--fusion", opt->fusion,
                    "chain:N neighbour fusion: naive (independent measurement), ci (covariance "
                    "intersection) or both")
        ->capture_default_str();
    cmd->add_option("--sweep", opt->sweep,
                    "table over schedules: outage[:5s,10s,..] (20 s bursts), "
                    "frequency[:0.2Hz,..] (single updates) or chain[:1,2,..]");
    cmd->add_option("--timeseries", opt->timeseries, "per-sample CSV of run 0 (every node)");
    cmd->add_option(
        "--result", opt->result,
        "result JSON for 'eou run --filtered-azimuth FILE' (RMS azimuth error, 1 sigma)");
    cmd->add_option("--max-work", opt->max_work,
                    "refuse simulations of more filter steps than this (samples per run x runs x "
                    "nodes)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("--format", opt->format, "csv | md | json")->capture_default_str();
    cmd->add_option("--output", opt->output, "output file or - for stdout")->capture_default_str();
    cmd->callback([opt, &ctx]() { ctx.action = [opt, &ctx]() { return execute(*opt, ctx); }; });
}

} // namespace eou::cli
