// eou calibrate -- six-position / turn-table calibration (thesis Appendix III).
#include "cli/app.hpp"
#include "cli/option_range.hpp"

#include "eou/calibrate.hpp"
#include "eou/error.hpp"
#include "eou/io/atomic_file.hpp"
#include "eou/io/sensor_log.hpp"
#include "eou/io/table.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

namespace eou::cli {

namespace {

struct CalibrateOptions {
    std::string input, output = "-", format = "csv", datasheet, name, vendor;
    std::optional<double> rate_dps, gravity_g;
    std::string datasheet_method = "least-squares";
};

std::string num(double v, int digits = 6) { return io::number_text(v, digits); }

const char *kAxes[] = {"x", "y", "z"};

void add_rows(io::Table &t, const std::string &sensor, const std::string &method,
              const calibrate::Result &r, const std::string &unit) {
    for (int k = 0; k < 3; ++k) {
        std::vector<io::Cell> row{sensor, method, std::string("b") + kAxes[k], r.bias[k], unit};
        row.emplace_back(r.bias_sigma ? io::Cell((*r.bias_sigma)[k]) : io::Cell(std::monostate{}));
        t.rows.push_back(std::move(row));
    }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            std::vector<io::Cell> row{sensor, method,
                                      "M" + std::to_string(i + 1) + std::to_string(j + 1),
                                      r.m(i, j), std::string("-")};
            row.emplace_back(r.m_sigma ? io::Cell((*r.m_sigma)(i, j)) : io::Cell(std::monostate{}));
            t.rows.push_back(std::move(row));
        }
    t.rows.push_back(
        {sensor, method, std::string("residual_rms"), r.rms_residual, unit, std::monostate{}});
}

std::vector<calibrate::Observation> observations(const io::CalibrationLog &log, bool gyro) {
    std::vector<calibrate::Observation> out;
    for (const auto &s : log.samples) {
        if (s.gyro != gyro)
            continue;
        calibrate::Observation o;
        o.axis = s.axis;
        o.sign = s.sign;
        o.output = Eigen::Vector3d(s.out[0], s.out[1], s.out[2]);
        o.line = s.line;
        out.push_back(o);
    }
    return out;
}

// Turn-table rates up to 1e5 deg/s, gravity references up to 100 g and readings up to 1e9 of
// their unit: the sums and the 3x3 solve of a six-position calibration stay finite (readings of
// 1e308 gave an infinite scale-factor matrix).
constexpr RealRange kRateRange{0, 1e5, "deg/s", true};
constexpr RealRange kGravityRange{0, 100, "g", true};
constexpr double kMaxReading = 1e9;

void check_readings(const io::CalibrationLog &log) {
    std::vector<InputError> errors;
    for (const auto &s : log.samples)
        for (int k = 0; k < 3 && errors.size() < 20; ++k)
            if (!(std::abs(s.out[k]) <= kMaxReading))
                errors.emplace_back(
                    SourceLocation{log.path, s.line, 0, kAxes[k]},
                    std::string(kAxes[k]) + " = " + num(s.out[k], 10) + " " +
                        (s.gyro ? "deg/s" : "g") + " is outside the accepted range [-" +
                        num(kMaxReading) + ", " + num(kMaxReading) + "]");
    if (errors.size() == 1) throw errors.front();
    if (!errors.empty()) throw InputErrors(std::move(errors));
}

// A dead or disconnected sensor axis reads the same (usually 0) in every position: its
// calibration would be M = 0 with a "perfect" residual. Legal, nearly certainly wrong: warn.
void warn_dead_outputs(const io::CalibrationLog &log, const Context &ctx) {
    for (bool gyro : {true, false}) {
        double lo[3], hi[3];
        std::size_t n = 0;
        int first_line = 0;
        for (const auto &s : log.samples) {
            if (s.gyro != gyro) continue;
            if (n++ == 0) first_line = s.line;
            for (int k = 0; k < 3; ++k) {
                lo[k] = n == 1 ? s.out[k] : std::min(lo[k], s.out[k]);
                hi[k] = n == 1 ? s.out[k] : std::max(hi[k], s.out[k]);
            }
        }
        if (n < 2) continue;
        for (int k = 0; k < 3; ++k)
            if (lo[k] == hi[k])
                ctx.warn(log.path + ":" + std::to_string(first_line) + ": " +
                         (gyro ? "gyro" : "accel") + " output " + kAxes[k] + " reads " +
                         num(lo[k]) + " in all " + std::to_string(n) +
                         " rows: a dead or disconnected sensor axis? Its scale factor and "
                         "residual below are meaningless");
    }
}

std::string utc_date() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
    return buf;
}

int execute(const CalibrateOptions &o, Context &ctx) {
    const io::Format format = io::parse_format(o.format);
    const io::CalibrationLog log = io::read_calibration_log(o.input);
    const std::optional<double> rate = o.rate_dps ? o.rate_dps : log.rate_dps;
    const double gravity = o.gravity_g.value_or(log.gravity_g.value_or(1.0));
    if (o.rate_dps && !(*o.rate_dps > 0))
        throw InputError({"--rate-dps", 0, 0, {}},
                         "rate = " + num(*o.rate_dps) + " deg/s; must be > 0");
    if (!(gravity > 0))
        throw InputError({"--gravity-g", 0, 0, {}},
                         "gravity = " + num(gravity) + " g; must be > 0");
    if (o.rate_dps) check_range("--rate-dps", *o.rate_dps, kRateRange);
    else if (rate && !range_problem(*rate, kRateRange).empty())
        throw InputError({log.path, 0, 0, "rate_dps"},
                         "rate_dps: " + range_problem(*rate, kRateRange));
    if (o.gravity_g) check_range("--gravity-g", gravity, kGravityRange);
    else if (!range_problem(gravity, kGravityRange).empty())
        throw InputError({log.path, 0, 0, "gravity_g"},
                         "gravity_g: " + range_problem(gravity, kGravityRange));
    check_readings(log);
    warn_dead_outputs(log, ctx);

    io::Table t;
    t.title = "eou calibrate";
    t.significant_digits = 10;
    t.comments.push_back(std::string("eou ") + EOU_VERSION + " calibrate");
    t.comments.push_back("input: " + log.path);
    t.comments.push_back(
        "model: output = M * input + b (thesis Eq. III.1.1); two-way: Eqs. III.1.5-18; "
        "least-squares: Eqs. III.1.19-30");
    t.comments.push_back(
        "units: gyro b and residual in deg/s, accel in g; M dimensionless; sigma = 1-sigma "
        "standard error (least squares)");
    t.columns = {"sensor", "method", "quantity", "value", "unit", "sigma"};

    io::Datasheet d;
    bool any = false;
    for (bool gyro : {true, false}) {
        const auto obs = observations(log, gyro);
        if (obs.empty())
            continue;
        const std::string sensor = gyro ? "gyro" : "accel";
        double ref;
        if (gyro) {
            if (!rate)
                throw InputError({log.path, 0, 0, "rate_dps"},
                                 "gyro rows need the turn-table rate: '# rate_dps: 720' in the "
                                 "file or --rate-dps");
            ref = *rate;
        } else {
            ref = gravity;
        }
        const std::string unit = gyro ? "deg/s" : "g";
        const auto sigma = calibrate::within_position_sigma(obs);
        calibrate::Result tw = calibrate::two_way(obs, ref);
        calibrate::Result ls = calibrate::least_squares(obs, ref, sigma);
        t.comments.push_back(
            sensor + ": " + std::to_string(obs.size()) + " observations, reference " + num(ref) +
            " " + unit + ", least-squares weights " +
            (sigma ? "from the within-position scatter (" + num((*sigma)[0], 3) + ", " +
                         num((*sigma)[1], 3) + ", " + num((*sigma)[2], 3) + " " + unit + ")"
                   : std::string("uniform (one sample per position)")) +
            ", " + std::to_string(ls.dof) + " degrees of freedom");
        add_rows(t, sensor, "two-way", tw, unit);
        add_rows(t, sensor, "least-squares", ls, unit);
        const calibrate::Residual res = calibrate::residual_of(ls);
        if (ls.dof > 0 && std::isfinite(res.bias)) {
            const std::string c =
                "1-sigma standard error of the least-squares estimate (residual after calibration)";
            if (gyro) {
                d.gyro_bias = io::DatasheetValue{res.bias * 3600.0, "deg/hr", c};
                d.gyro_misalignment = io::DatasheetValue{res.misalignment * 1e3, "mrad", c};
                d.gyro_scale_factor = io::DatasheetValue{res.scale * 1e6, "ppm", c};
            } else {
                d.acc_bias = io::DatasheetValue{res.bias * 1e3, "mg", c};
                d.acc_misalignment = io::DatasheetValue{res.misalignment * 1e3, "mrad", c};
                d.acc_scale_factor = io::DatasheetValue{res.scale * 1e6, "ppm", c};
            }
        } else if (!o.datasheet.empty()) {
            ctx.warn(sensor + ": no redundancy (" + std::to_string(ls.dof) +
                     " degrees of freedom): residual uncertainty not written to the datasheet");
        }
        any = true;
    }
    if (!any)
        throw InputError({log.path, 0, 0, {}}, "no gyro or accel rows");

    std::unique_ptr<io::AtomicFile> ds;
    if (!o.datasheet.empty()) {
        d.name = o.name.empty() ? log.path : o.name;
        d.vendor = o.vendor;
        const auto slash = log.path.find_last_of('/');
        d.source = "eou calibrate on " +
                   (slash == std::string::npos ? log.path : log.path.substr(slash + 1)) + " (" +
                   utc_date() + ")";
        ds = std::make_unique<io::AtomicFile>(o.datasheet, ctx.out);
        io::write_datasheet(ds->stream(), d);
    }
    io::AtomicFile file(o.output, ctx.out);
    io::write_table(file.stream(), t, format);
    io::commit_all({ds.get(), &file});
    return kExitOk;
}

} // namespace

void add_calibrate_command(CLI::App &app, Context &ctx) {
    auto o = std::make_shared<CalibrateOptions>();
    auto *cmd = app.add_subcommand(
        "calibrate",
        "Gyro/accelerometer bias and misalignment/scale-factor matrix from six-position "
        "recordings (two-way and least squares)");
    cmd->add_option("--input,-i", o->input,
                    "Calibration CSV: sensor (gyro|accel), axis (x|y|z), direction (+|-), x, y, z "
                    "(gyro deg/s, accel g); '# rate_dps: 720' and '# gravity_g: 1' header lines")
        ->required();
    cmd->add_option("--rate-dps", o->rate_dps,
                    "Turn-table rate in deg/s (overrides '# rate_dps:')");
    cmd->add_option("--gravity-g", o->gravity_g,
                    "Gravity reference in g (default 1, or '# gravity_g:')");
    add_format_output_options(*cmd, o->format, o->output);
    cmd->add_option("--emit-datasheet", o->datasheet,
                    "Write the residual (post-calibration) bias, misalignment and scale factor as "
                    "datasheet YAML");
    cmd->add_option("--sensor-name", o->name, "sensor.name in the datasheet");
    cmd->add_option("--vendor", o->vendor, "sensor.vendor in the datasheet");
    cmd->callback([o, &ctx] { ctx.action = [o, &ctx] { return execute(*o, ctx); }; });
}

} // namespace eou::cli
