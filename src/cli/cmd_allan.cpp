// eou allan -- Allan deviation of a raw sensor log, noise fits, datasheet YAML.
#include "cli/app.hpp"
#include "cli/option_range.hpp"

#include "eou/allan.hpp"
#include "eou/error.hpp"
#include "eou/io/atomic_file.hpp"
#include "eou/io/sensor_log.hpp"
#include "eou/io/table.hpp"
#include "cli/parallel.hpp"
#include "eou/svg_plot.hpp"
#include "eou/units.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace eou::cli {

namespace {

constexpr std::int64_t kMaxJobs = 256;
// Sample rates from one sample per ~12 days to 1 GHz: tau0 = 1/rate and the phase sums stay
// far from the double range for any log that fits in memory (1e-300 Hz gave NaN deviations).
constexpr RealRange kRateRange{1e-6, 1e9, "Hz"};
constexpr RealRange kScaleRange{-1e12, 1e12};

// --jobs default: every core (the result is the same for any --jobs).
std::int64_t default_jobs() {
    return std::clamp<std::int64_t>(std::thread::hardware_concurrency(), 1, kMaxJobs);
}

struct AllanOptions {
    std::string input, output = "-", format = "csv", type = "oadev", taus = "octave";
    std::vector<std::string> columns;
    std::optional<double> rate;
    std::optional<int> alpha;
    double confidence = 0.683;
    std::int64_t min_terms = 10;
    std::string datasheet, plot, name, vendor;
    std::string dtype;           // binary input: f32, f64, i16, i32
    std::optional<double> scale; // binary input: value = raw * scale
    std::int64_t jobs = default_jobs();
};

std::string num(double v, int digits = 5) { return io::number_text(v, digits); }

// k * m in decimal, without overflow (m up to INT64_MAX): the digits of m times k.
std::string times(unsigned k, std::int64_t m) {
    std::string d = std::to_string(m), out;
    unsigned carry = 0;
    for (auto it = d.rbegin(); it != d.rend(); ++it) {
        const unsigned v = static_cast<unsigned>(*it - '0') * k + carry;
        out.insert(out.begin(), static_cast<char>('0' + v % 10));
        carry = v / 10;
    }
    if (carry) // k <= 9: one digit
        out.insert(out.begin(), static_cast<char>('0' + carry));
    return out;
}

std::vector<std::int64_t> parse_taus(const std::string &spec, std::int64_t n_phase,
                                     allan::Estimator e, std::int64_t n_samples) {
    if (spec == "octave")
        return allan::averaging_factors(allan::TauSet::Octave, n_phase);
    if (spec == "decade")
        return allan::averaging_factors(allan::TauSet::Decade, n_phase);
    if (spec == "all")
        return allan::averaging_factors(allan::TauSet::All, n_phase);
    std::vector<std::int64_t> out;
    std::size_t start = 0;
    while (start <= spec.size()) {
        const std::size_t comma = std::min(spec.find(',', start), spec.size());
        const std::string item = spec.substr(start, comma - start);
        std::int64_t m = 0;
        const auto r = std::from_chars(item.data(), item.data() + item.size(), m);
        if (r.ec != std::errc() || r.ptr != item.data() + item.size() || m < 1)
            throw InputError({"--taus", 0, 0, {}},
                             "\"" + item +
                                 "\" is not an averaging factor (an integer >= 1); "
                                 "expected octave, decade, all or a list like 1,2,5,10");
        if (allan::term_count(e, n_phase, m) < 1)
            throw InputError({"--taus", 0, 0, {}},
                             "averaging factor " + item + " is too long for " +
                                 std::string(allan::estimator_name(e)) + " of a log with " +
                                 std::to_string(n_samples) + " samples (needs at least " +
                                 times(e == allan::Estimator::Mdev ? 3 : 2, m) + ")");
        out.push_back(m);
        start = comma + 1;
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

struct AxisResult {
    const io::LogColumn *column;
    std::vector<allan::Row> rows;
    allan::NoiseParameters fit;
};

std::string utc_date() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%d", &tm);
    return buf;
}

std::vector<std::string> fit_lines(const AxisResult &a, std::int64_t min_terms) {
    std::vector<std::string> out;
    const auto &u = a.column->unit;
    const bool gyro = io::is_gyro(u.quantity);
    const std::string ax = a.column->axis;
    const std::string rate_unit = io::is_integrated(u.quantity) ? u.label + "/s" : u.label;
    auto fit_desc = [](const allan::SlopeFit &f) {
        return "slope " + std::string(f.slope < 0 ? "-1/2" : "+1/2") + " fit over tau " +
               num(f.tau_min, 4) + ".." + num(f.tau_max, 4) + " s, " + std::to_string(f.points) +
               " points, rms residual " + num(f.rms_residual, 3) +
               " decades, read at tau = " + num(f.tau_read, 3) + " s";
    };
    const allan::DatasheetFigures d = allan::datasheet_figures(a.fit, u.to_si, gyro);
    if (a.fit.random_walk) {
        if (gyro)
            out.push_back(ax + ": angle_random_walk = " + num(*d.random_walk) +
                          " deg/sqrt(hr) = " + num(*d.random_walk_per_hz) + " deg/s/sqrt(Hz) (" +
                          fit_desc(*a.fit.random_walk) + ")");
        else
            out.push_back(ax + ": velocity_random_walk = " + num(*d.random_walk) +
                          " m/s/sqrt(hr) = " + num(*d.random_walk_per_hz) + " m/s2/sqrt(Hz) (" +
                          fit_desc(*a.fit.random_walk) + ")");
    } else {
        out.push_back(ax + ": random walk: no slope -1/2 region found");
    }
    if (a.fit.bias_instability) {
        const std::string v = num(*d.bias_instability) + (gyro ? " deg/hr" : " mg");
        out.push_back(ax + ": bias_instability = " + v + " (flat minimum " + num(*a.fit.sigma_min) +
                      " " + rate_unit + " at tau = " + num(*a.fit.tau_at_min, 4) +
                      " s, divided by " + num(allan::kFlickerFloorFactor, 3) + ")");
    } else if (a.fit.excluded_minimum_tau) {
        out.push_back(ax + ": bias instability: not used: the curve's minimum " +
                      num(*a.fit.excluded_minimum_deviation) + " " + rate_unit + " at tau = " +
                      num(*a.fit.excluded_minimum_tau, 4) + " s (" +
                      num(a.fit.excluded_minimum_clusters, 4) +
                      " independent clusters) is confirmed only by longer taus with fewer than "
                      "--min-terms " + std::to_string(min_terms) +
                      " independent clusters (too few to place it; log longer or lower "
                      "--min-terms)");
    } else {
        out.push_back(ax + ": bias instability: no interior minimum (the curve still falls at the "
                           "longest tau; log longer)");
    }
    const std::string excluded =
        a.fit.excluded_points
            ? "; " + std::to_string(a.fit.excluded_points) +
                  (a.fit.excluded_points == 1 ? " point" : " points") + " from tau = " +
                  num(*a.fit.excluded_from_tau, 4) + " s on have fewer than --min-terms " +
                  std::to_string(min_terms) + " independent clusters, not fitted"
            : std::string();
    const std::string rrw_name = gyro ? "rate random walk" : "acceleration random walk";
    if (a.fit.rate_random_walk) {
        if (gyro)
            out.push_back(ax + ": rate_random_walk = " + num(*d.rate_random_walk) +
                          " deg/hr/sqrt(hr) (" + fit_desc(*a.fit.rate_random_walk) + ")");
        else
            out.push_back(ax + ": acceleration_random_walk = " + num(*d.rate_random_walk) +
                          " m/s2/sqrt(s) (" + fit_desc(*a.fit.rate_random_walk) + ")");
    } else if (!a.fit.sigma_min) {
        out.push_back(ax + ": " + rrw_name + ": not found (it rises after the bias-instability "
                           "minimum, and no minimum was found" + excluded + ")");
    } else {
        out.push_back(ax + ": " + rrw_name + ": not found (no slope +1/2 region after the "
                           "minimum at tau = " + num(*a.fit.tau_at_min, 4) + " s" + excluded +
                           "; log longer to see it)");
    }
    return out;
}

// Worst (largest) value over the axes of one sensor; comment names each axis's value.
std::optional<io::DatasheetValue> worst(const std::vector<std::pair<std::string, double>> &v,
                                        const std::string &unit, const std::string &what) {
    if (v.empty())
        return std::nullopt;
    io::DatasheetValue d;
    d.unit = unit;
    d.value = 0;
    std::string parts;
    for (const auto &[axis, value] : v) {
        d.value = std::max(d.value, value);
        parts += (parts.empty() ? "" : ", ") + axis + " " + num(value, 4);
    }
    d.comment = "largest of " + parts + " (" + what + ")";
    return d;
}

// The rate unit a column's deviation is in.
std::string deviation_unit(const AxisResult &a) {
    const auto &u = a.column->unit;
    return io::is_integrated(u.quantity) ? u.label + "/s" : u.label;
}

// One SVG of the columns in one unit (one unit per y axis), finished but not committed (it
// appears together with the table). `path` is --plot for the first unit, PLOT-UNIT.svg after.
std::unique_ptr<io::AtomicFile> write_plot(const AllanOptions &o, const std::string &path,
                                           const std::vector<const AxisResult *> &group,
                                           allan::Estimator e) {
    static const char *kColors[] = {"#1f77b4", "#d62728", "#2ca02c",
                                    "#9467bd", "#ff7f0e", "#8c564b"};
    svg::Plot p;
    p.title = std::string(allan::estimator_name(e)) + " of " + o.input;
    p.x = {"tau (s)", true, {}, {}};
    p.y = {"deviation (" + deviation_unit(*group.front()) + ")", true, {}, {}};
    std::size_t k = 0;
    for (const AxisResult *ap : group) {
        const AxisResult &a = *ap;
        svg::Series s;
        s.label = a.column->name;
        s.color = kColors[k++ % 6];
        s.markers = true;
        for (const auto &r : a.rows) {
            s.x.push_back(r.point.tau);
            s.y.push_back(r.point.deviation);
            s.y_lo.push_back(r.edf > 0 ? r.chi2.lo : r.v30.lo);
            s.y_hi.push_back(r.edf > 0 ? r.chi2.hi : r.v30.hi);
        }
        const double t0 = s.x.empty() ? 1 : s.x.front(), t1 = s.x.empty() ? 1 : s.x.back();
        auto line = [&](const allan::SlopeFit &f, const std::string &label) {
            svg::Series l;
            l.label = label;
            l.color = s.color;
            l.dashed = true;
            for (double t : {t0, t1}) {
                l.x.push_back(t);
                l.y.push_back(f.value * std::pow(t / f.tau_read, f.slope));
            }
            p.series.push_back(l);
        };
        p.series.push_back(s);
        if (a.fit.random_walk)
            line(*a.fit.random_walk, a.column->axis + " slope -1/2");
        if (a.fit.rate_random_walk)
            line(*a.fit.rate_random_walk, a.column->axis + " slope +1/2");
        if (a.fit.sigma_min) {
            svg::Series l;
            l.label = a.column->axis + " bias instability floor";
            l.color = s.color;
            l.dashed = true;
            l.x = {t0, t1};
            l.y = {*a.fit.sigma_min, *a.fit.sigma_min};
            p.series.push_back(l);
        }
    }
    auto f = std::make_unique<io::AtomicFile>(path, std::cout);
    svg::write_svg(f->stream(), p);
    return f;
}

// --plot: the columns grouped by unit, one SVG per unit; the names, for the header.
std::vector<std::unique_ptr<io::AtomicFile>> write_plots(const AllanOptions &o,
                                                         const std::vector<AxisResult> &axes,
                                                         allan::Estimator e,
                                                         std::vector<std::string> &lines) {
    std::vector<std::string> units;
    std::vector<std::vector<const AxisResult *>> groups;
    for (const AxisResult &a : axes) {
        const std::string u = deviation_unit(a);
        const auto it = std::find(units.begin(), units.end(), u);
        if (it == units.end()) {
            units.push_back(u);
            groups.push_back({&a});
        } else {
            groups[static_cast<std::size_t>(it - units.begin())].push_back(&a);
        }
    }
    const auto dot = o.plot.find_last_of('.');
    const auto slash = o.plot.find_last_of('/');
    const bool has_ext = dot != std::string::npos && (slash == std::string::npos || dot > slash);
    const std::string stem = has_ext ? o.plot.substr(0, dot) : o.plot;
    const std::string ext = has_ext ? o.plot.substr(dot) : std::string();
    std::vector<std::unique_ptr<io::AtomicFile>> files;
    for (std::size_t g = 0; g < groups.size(); ++g) {
        std::string safe;
        for (char c : units[g])
            safe += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
        const std::string path = g == 0 ? o.plot : stem + "-" + safe + ext;
        files.push_back(write_plot(o, path, groups[g], e));
        std::string cols;
        for (const AxisResult *a : groups[g])
            cols += (cols.empty() ? "" : ", ") + a->column->name;
        lines.push_back("plot: " + path + " (deviation in " + units[g] + "; " + cols + ")");
    }
    return files;
}

int execute(const AllanOptions &o, Context &ctx) {
    const auto e = allan::parse_estimator(o.type);
    if (!e)
        throw InputError({"--type", 0, 0, {}}, "\"" + o.type + "\"; expected adev, oadev or mdev");
    if (!(o.confidence > 0 && o.confidence < 1))
        throw InputError({"--confidence", 0, 0, {}},
                         "confidence = " + num(o.confidence) + "; must be in (0, 1)");
    if (o.rate) check_range("--rate", *o.rate, kRateRange);
    if (o.scale) check_range("--scale", *o.scale, kScaleRange);
    if (o.min_terms < 0)
        throw InputError({"--min-terms", 0, 0, {}},
                         "min-terms = " + std::to_string(o.min_terms) + "; must be >= 0");
    if (o.jobs < 1 || o.jobs > kMaxJobs)
        throw InputError({"--jobs", 0, 0, {}}, "jobs = " + std::to_string(o.jobs) +
                                                   "; must be in [1, " +
                                                   std::to_string(kMaxJobs) + "]");
    const io::Format format = io::parse_format(o.format);

    io::SensorLog log;
    if (!o.dtype.empty()) {
        const auto type = io::parse_binary_type(o.dtype);
        if (!type)
            throw InputError({"--dtype", 0, 0, {}},
                             "\"" + o.dtype + "\"; expected f32, f64, i16 or i32");
        if (o.columns.empty())
            throw InputError({"--column", 0, 0, {}},
                             "binary input (--dtype) needs the channel names with their units, "
                             "one --column per interleaved channel (e.g. --column gz_dps)");
        if (!o.rate)
            throw InputError({"--rate", 0, 0, {}},
                             "binary input (--dtype) has no time channel; give --rate HZ");
        io::BinaryLogOptions bo;
        bo.type = *type;
        bo.channels = o.columns;
        bo.scale = o.scale.value_or(1.0);
        bo.rate_hz = *o.rate;
        if (const auto jobs = static_cast<unsigned>(o.jobs); jobs > 1)
            bo.for_each = [jobs](std::size_t n, const std::function<void(std::size_t)> &work) {
                parallel_for(n, jobs, work);
            };
        log = io::read_binary_log(o.input, bo);
    } else {
        if (o.scale)
            throw InputError({"--scale", 0, 0, {}},
                             "--scale applies to binary input; give --dtype as well");
        io::SensorLogOptions lo;
        lo.columns = o.columns;
        lo.rate_hz = o.rate;
        const auto jobs = static_cast<unsigned>(o.jobs);
        if (jobs > 1) {
            lo.for_each = [jobs](std::size_t n, const std::function<void(std::size_t)> &work) {
                parallel_for(n, jobs, work);
            };
            lo.parallelism = jobs;
        }
        log = io::read_sensor_log(o.input, lo);
    }
    if (!o.rate && !range_problem(log.rate_hz, kRateRange).empty())
        throw InputError({log.path, 0, 0, log.time_column},
                         "sample rate from column '" + log.time_column + "': " +
                             range_problem(log.rate_hz, kRateRange));
    const double tau0 = 1.0 / log.rate_hz;
    const std::int64_t n_samples = log.rows;

    // Factors first (a bad --taus is reported before any work), then the columns: in parallel
    // over columns when there are at least --jobs of them, else over the taus of each column.
    std::vector<std::vector<std::int64_t>> factors;
    for (io::LogColumn &c : log.columns) {
        const bool integrated = io::is_integrated(c.unit.quantity);
        const auto n_phase = static_cast<std::int64_t>(c.values.size()) + (integrated ? 0 : 1);
        factors.push_back(parse_taus(o.taus, n_phase, *e, n_samples));
        if (factors.back().empty())
            throw InputError({log.path, 0, 0, c.name},
                             "column '" + c.name + "': " + std::to_string(n_samples) +
                                 " samples are too few for an Allan deviation (need at least 4)");
    }
    const auto jobs = static_cast<unsigned>(o.jobs);
    const bool by_column = log.columns.size() >= jobs;
    const allan::ForEach sequential = [](std::size_t n,
                                         const std::function<void(std::size_t)> &work) {
        for (std::size_t i = 0; i < n; ++i)
            work(i);
    };
    const allan::ForEach threads = [jobs](std::size_t n,
                                          const std::function<void(std::size_t)> &work) {
        parallel_for(n, jobs, work);
    };
    std::vector<AxisResult> axes(log.columns.size());
    auto analyse_column = [&](std::size_t k) {
        io::LogColumn &c = log.columns[k];
        // Phase record: angle data as is; rate data integrated in its own storage.
        if (!io::is_integrated(c.unit.quantity))
            c.values = allan::rate_to_phase_in_place(std::move(c.values), tau0);
        const std::vector<double> &phase = c.values;
        AxisResult &a = axes[k];
        a.column = &c;
        try {
            a.rows = allan::analyse(phase, tau0, *e, factors[k], o.alpha, o.confidence,
                                    by_column ? sequential : threads, by_column ? 1 : jobs);
        } catch (const NumericError &x) {
            throw NumericError(log.path + ": column '" + c.name + "': " + x.what());
        }
        std::vector<allan::Point> pts;
        for (const auto &r : a.rows)
            pts.push_back(r.point);
        a.fit = allan::fit_noise(pts, *e, o.min_terms);
        c.values = {}; // the phase record is not needed for the output
    };
    if (by_column && jobs > 1)
        parallel_for(log.columns.size(), jobs, analyse_column);
    else
        for (std::size_t k = 0; k < log.columns.size(); ++k)
            analyse_column(k);
    if (*e == allan::Estimator::Mdev)
        ctx.warn("noise fits use the ADEV slopes; with --type mdev no parameters are fitted (use "
                 "adev or oadev)");

    io::Table t;
    t.title = "eou allan";
    t.significant_digits = 6;
    t.comments.push_back(std::string("eou ") + EOU_VERSION + " allan");
    t.comments.push_back(
        "input: " + log.path + " (" + std::to_string(n_samples) + " samples at " +
        num(log.rate_hz, 8) + " Hz" +
        (log.time_column.empty() ? ", rate given" : ", from column " + log.time_column) + ")");
    t.comments.push_back("estimator: " + std::string(allan::estimator_name(*e)) +
                         " (NIST SP 1065); taus: " + o.taus);
    t.comments.push_back(
        "confidence: " + num(o.confidence, 4) +
        " chi-square interval (Greenhall-Riley edf, noise alpha " +
        (o.alpha ? "given " + std::to_string(*o.alpha) : std::string("by lag-1 autocorrelation")) +
        ") in ci_lo/ci_hi; thesis Eq. V.30 interval in v30_lo/v30_hi");
    t.comments.push_back(
        "units: tau_s in s; deviation, ci_*, v30_* in the column's rate unit (unit column)");
    for (const auto &a : axes)
        for (auto &line : fit_lines(a, o.min_terms))
            t.comments.push_back(line);
    t.columns = {"axis",  "m",   "tau_s", "deviation", "unit",   "terms",
                 "alpha", "edf", "ci_lo", "ci_hi",     "v30_lo", "v30_hi"};
    for (const auto &a : axes) {
        const auto &u = a.column->unit;
        const std::string unit = io::is_integrated(u.quantity) ? u.label + "/s" : u.label;
        for (const auto &r : a.rows) {
            std::vector<io::Cell> row;
            row.emplace_back(a.column->name);
            row.emplace_back(r.point.m);
            row.emplace_back(r.point.tau);
            row.emplace_back(r.point.deviation);
            row.emplace_back(unit);
            row.emplace_back(r.point.terms);
            row.emplace_back(static_cast<std::int64_t>(r.alpha));
            if (r.edf > 0) {
                row.emplace_back(r.edf);
                row.emplace_back(r.chi2.lo);
                row.emplace_back(r.chi2.hi);
            } else {
                row.emplace_back(std::monostate{});
                row.emplace_back(std::monostate{});
                row.emplace_back(std::monostate{});
            }
            row.emplace_back(r.v30.lo);
            row.emplace_back(r.v30.hi);
            t.rows.push_back(std::move(row));
        }
    }

    // Build every output in memory first; then commit them (no partial set on error).
    std::unique_ptr<io::AtomicFile> ds;
    if (!o.datasheet.empty()) {
        io::Datasheet d;
        d.name = o.name.empty() ? log.path : o.name;
        d.vendor = o.vendor;
        const auto slash = log.path.find_last_of('/');
        d.source = "eou allan on " +
                   (slash == std::string::npos ? log.path : log.path.substr(slash + 1)) + " (" +
                   utc_date() + ")";
        std::vector<std::pair<std::string, double>> g_arw, g_bi, g_rrw, a_vrw, a_bi;
        for (const auto &a : axes) {
            const auto &u = a.column->unit;
            const bool gyro = io::is_gyro(u.quantity);
            const allan::DatasheetFigures f = allan::datasheet_figures(a.fit, u.to_si, gyro);
            if (f.random_walk)
                (gyro ? g_arw : a_vrw).emplace_back(a.column->axis, *f.random_walk);
            if (f.bias_instability)
                (gyro ? g_bi : a_bi).emplace_back(a.column->axis, *f.bias_instability);
            if (f.rate_random_walk && gyro)
                g_rrw.emplace_back(a.column->axis, *f.rate_random_walk);
        }
        const std::string est(allan::estimator_name(*e));
        d.gyro_arw = worst(g_arw, "deg/sqrt(hr)", est + " slope -1/2 read at 1 s");
        d.gyro_bias_instability = worst(g_bi, "deg/hr", est + " minimum / 0.664");
        d.gyro_rrw = worst(g_rrw, "deg/hr/sqrt(hr)", est + " slope +1/2 read at 3 s");
        d.acc_vrw = worst(a_vrw, "m/s/sqrt(hr)", est + " slope -1/2 read at 1 s");
        d.acc_bias_instability = worst(a_bi, "mg", est + " minimum / 0.664");
        ds = std::make_unique<io::AtomicFile>(o.datasheet, ctx.out);
        io::write_datasheet(ds->stream(), d);
    }
    std::vector<std::unique_ptr<io::AtomicFile>> plots;
    if (!o.plot.empty())
        plots = write_plots(o, axes, *e, t.comments);
    io::AtomicFile file(o.output, ctx.out);
    io::write_table(file.stream(), t, format);
    std::vector<io::AtomicFile *> all{&file, ds.get()};
    for (auto &p : plots)
        all.push_back(p.get());
    io::commit_all(all);
    return kExitOk;
}

} // namespace

void add_allan_command(CLI::App &app, Context &ctx) {
    auto o = std::make_shared<AllanOptions>();
    auto *cmd = app.add_subcommand(
        "allan", "Allan deviation of a sensor log; angle/velocity random walk, bias instability, "
                 "rate random walk; datasheet YAML");
    cmd->add_option("--input,-i", o->input,
                    "Log CSV: header row, optional time_s/time_ms/sample column, one column per "
                    "axis with the unit in the name (gz_dps, gx_radps, ax_mps2, ay_g, thz_deg)")
        ->required();
    cmd->add_option(
           "--column,-c", o->columns,
           "Column to analyse (full name or axis prefix: gz); repeat for more; default all")
        ->take_all();
    cmd->add_option(
        "--rate", o->rate,
        "Sample rate in Hz (required without a time column; checked against it otherwise)");
    cmd->add_option("--taus", o->taus,
                    "Averaging factors: octave, decade, all, or a list m1,m2,... (tau = m / rate)")
        ->capture_default_str();
    cmd->add_option("--type,-t", o->type,
                    "Estimator: adev (non-overlapping), oadev (overlapping), mdev (modified)")
        ->check(CLI::IsMember({"adev", "oadev", "mdev"}))
        ->capture_default_str();
    cmd->add_option(
           "--alpha", o->alpha,
           "Noise exponent for the confidence edf at every tau (2 WPM .. -2 RWFM; 0 = white "
           "rate noise); default: identified per tau by lag-1 autocorrelation")
        ->check(CLI::Range(-2, 2));
    cmd->add_option("--confidence", o->confidence, "Confidence level of the chi-square interval")
        ->capture_default_str();
    cmd->add_option("--min-terms", o->min_terms,
                    "Fits ignore taus with fewer independent clusters (about N/m) than this")
        ->capture_default_str();
    add_format_output_options(*cmd, o->format, o->output);
    cmd->add_option("--plot", o->plot, "Write the log-log curve with the fitted lines as SVG");
    cmd->add_option("--emit-datasheet", o->datasheet,
                    "Write the fitted parameters as datasheet YAML (for eou model from-datasheet)");
    cmd->add_option("--sensor-name", o->name,
                    "sensor.name in the datasheet (default: the log path)");
    cmd->add_option("--vendor", o->vendor, "sensor.vendor in the datasheet");
    cmd->add_option("--dtype", o->dtype,
                    "Binary input: raw little-endian samples of this type (f32, f64, i16, i32), "
                    "channels interleaved, no header; name each channel with --column gz_dps and "
                    "give --rate (the file is memory-mapped)");
    cmd->add_option("--scale", o->scale,
                    "Binary input: multiply every raw sample by this (e.g. LSB to deg/s); "
                    "default 1");
    cmd->add_option("--jobs,-j", o->jobs,
                    "Threads: CSV reading in blocks, then columns in parallel, or the taus of "
                    "one column; default: the machine's cores (the output is the same for any "
                    "number)")
        ->capture_default_str();
    cmd->callback([o, &ctx] { ctx.action = [o, &ctx] { return execute(*o, ctx); }; });
}

} // namespace eou::cli
