// eou survey -- raw tool readings (accelerometer, magnetometer, gyro axes) to survey stations
// that `eou run` reads, with per-station Gtotal/Btotal/dip QC. docs/raw-survey.md.
#include "cli/app.hpp"
#include "cli/follow.hpp"

#include "eou/error.hpp"
#include "eou/geomag.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/raw_survey_csv.hpp"
#include "eou/io/table.hpp"
#include "eou/io/text.hpp"
#include "eou/magnetic_reference.hpp"
#include "eou/parameter_check.hpp"
#include "eou/raw_survey.hpp"
#include "eou/units.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

namespace eou::cli {

namespace {

constexpr double kStandardGravity = 9.80665;

struct SurveyOptions {
    std::string input = "-", output = "-", format = "csv", axes = "x,y,z", qc, qc_model;
    std::optional<double> gravity, btotal, dip, declination, latitude, longitude, altitude;
    std::string date, magnetic_model;
    bool allow_extrapolation = false, reject = false, specific_force = false;
    double vertical_limit_deg = 0.05;
    bool follow = false;     // one station per line as it arrives (docs/cli.md "eou survey --follow")
    double idle_timeout = 0; // s, with follow
};

struct QcLimits {
    std::optional<double> g, b, dip; // m/s², nT, rad
};

// "g=3mg,b=300nT,dip=0.3deg"
QcLimits parse_qc(const std::string& text) {
    QcLimits q;
    if (text.empty()) return q;
    std::size_t pos = 0;
    while (pos <= text.size()) {
        const std::size_t end = std::min(text.find(',', pos), text.size());
        const std::string item = io::trim(std::string_view(text).substr(pos, end - pos));
        pos = end + 1;
        const auto eq = item.find('=');
        const std::string key = eq == std::string::npos ? item : io::lower(io::trim(item.substr(0, eq)));
        const std::string val = eq == std::string::npos ? "" : io::trim(item.substr(eq + 1));
        std::size_t ndig = 0;
        while (ndig < val.size() && (std::isdigit(static_cast<unsigned char>(val[ndig])) || val[ndig] == '.' ||
                                     val[ndig] == 'e' || val[ndig] == 'E' || val[ndig] == '+'))
            ++ndig;
        const auto number = io::parse_real(std::string_view(val).substr(0, ndig));
        const std::string unit = val.substr(ndig);
        auto fail = [&](const char* expected) {
            return Error("--qc '" + item + "': expected " + expected);
        };
        if (!number || !(*number > 0) || !std::isfinite(*number)) {
            if (key == "g" || key == "b" || key == "dip") throw fail("a positive limit with its unit");
            throw fail("g=LIMIT(mps2|mg|g), b=LIMIT(nT|uT) or dip=LIMIT(deg)");
        }
        if (key == "g") {
            if (unit == "mg") q.g = *number * kStandardGravity / 1000.0;
            else if (unit == "g") q.g = *number * kStandardGravity;
            else if (unit == "mps2") q.g = *number;
            else throw fail("the gravity limit in mg, g or mps2 (e.g. g=3mg)");
        } else if (key == "b") {
            if (unit == "nT") q.b = *number;
            else if (unit == "uT") q.b = *number * 1000.0;
            else throw fail("the field limit in nT or uT (e.g. b=300nT)");
        } else if (key == "dip") {
            if (unit == "deg") q.dip = *number * units::kDeg;
            else throw fail("the dip limit in deg (e.g. dip=0.3deg)");
        } else {
            throw fail("g=LIMIT(mps2|mg|g), b=LIMIT(nT|uT) or dip=LIMIT(deg)");
        }
        if (end == text.size()) break;
    }
    return q;
}

// Normal gravity on the WGS-84 ellipsoid (Somigliana), with the free-air gradient for height.
double normal_gravity(double lat, double height) {
    const double s2 = std::sin(lat) * std::sin(lat);
    return 9.7803253359 * (1 + 0.00193185265241 * s2) / std::sqrt(1 - 0.00669437999013 * s2) -
           3.086e-6 * height;
}

std::string num(double v, int digits = 10) {
    std::string s;
    io::append_number(s, v, digits);
    return s;
}

int execute(const SurveyOptions& o, Context& ctx) {
    const io::Format format = io::parse_format(o.format);
    const AxesConvention axes = parse_axes(o.axes);
    const QcLimits qc = parse_qc(o.qc);
    std::optional<SensorSigmas> sigmas;
    std::string qc_model_name;
    if (!o.qc_model.empty()) {
        const ToolModel model = io::load_model_file(o.qc_model);
        sigmas = sensor_sigmas(model);
        qc_model_name = model.info.short_name;
        if (!sigmas->any_accelerometer() && !sigmas->any_magnetometer())
            throw ModelError(o.qc_model + ": no accelerometer or magnetometer terms (ABXY-TI1S, ABZ, ASXY-TI1S, "
                             "ASZ, MBXY-TI1S, MBZ, MSXY-TI1S, MSZ) to derive QC limits from");
    }
    // One station per reading as it is read, in constant memory: the header lines depend only
    // on the options and the log's metadata; the counts close the table (docs/raw-survey.md §1).
    // Following, each reading as its line arrives, every row flushed before the next is awaited.
    std::unique_ptr<FollowInput> input;
    std::unique_ptr<io::RawSurveyReader> reader;
    if (o.follow) {
        input = std::make_unique<FollowInput>(o.input, ctx.in, o.idle_timeout);
        FollowInput* in = input.get();
        reader = std::make_unique<io::RawSurveyReader>(
            [in](char* dst, std::size_t n) { return in->read_some(dst, n); }, in->name());
    } else {
        reader = io::open_raw_survey_csv(o.input, ctx.in);
    }
    const io::RawSurveyLog log = reader->header();

    // Reference: options > log metadata; magnetic values from the model when named.
    WellParameters p;
    auto deg = [](const std::optional<double>& v) -> std::optional<double> {
        if (!v) return std::nullopt;
        return *v * units::kDeg;
    };
    p.gravity = o.gravity;
    p.btotal = o.btotal;
    p.dip = deg(o.dip);
    p.declination = deg(o.declination);
    p.latitude = deg(o.latitude);
    p.longitude = deg(o.longitude);
    p.altitude = o.altitude;
    if (!o.date.empty()) p.survey_year = parse_iso_date(o.date, "--date");
    if (!o.magnetic_model.empty()) p.magnetic_model = o.magnetic_model;
    if (o.allow_extrapolation) p.allow_extrapolation = true;
    WellParameters meta;
    for (const auto& entry : log.metadata) {
        const std::string& k = entry.first; // named: clang 14 cannot capture a structured binding
        const std::string& v = entry.second;
        const std::string key = io::lower(k);
        const auto x = io::parse_real(v);
        auto number = [&](std::optional<double>& dst, double f) {
            if (!x || !std::isfinite(*x))
                throw InputError({log.source, 0, 0, k}, "metadata '" + k + "': cannot parse \"" + v + "\" as a number");
            dst = *x * f;
        };
        if (key == "latitude_deg") number(meta.latitude, units::kDeg);
        else if (key == "longitude_deg") number(meta.longitude, units::kDeg);
        else if (key == "altitude_m") number(meta.altitude, 1.0);
        else if (key == "gravity_mps2") number(meta.gravity, 1.0);
        else if (key == "btotal_nt") number(meta.btotal, 1.0);
        else if (key == "dip_deg") number(meta.dip, units::kDeg);
        else if (key == "declination_deg") number(meta.declination, units::kDeg);
        else if (key == "survey_date") meta.survey_year = parse_iso_date(v, "metadata 'survey_date' of " + log.source);
        else if (key == "magnetic_model") meta.magnetic_model = v;
    }
    // The one range check of the resolved values, naming the option or the log's metadata line.
    check_parameter_ranges({{&p, "", ParameterLayer::Option, ""},
                            {&meta, log.source, ParameterLayer::Metadata, "the log"}});
    p.fill_from(meta);
    resolve_magnetic_reference(p);
    std::string gravity_source = "given";
    if (!p.gravity) {
        if (p.latitude) {
            p.gravity = normal_gravity(*p.latitude, p.altitude.value_or(0.0));
            gravity_source = "WGS-84 normal gravity at the latitude" +
                             std::string(p.altitude ? " and altitude" : " (altitude 0)");
        } else {
            p.gravity = kStandardGravity;
            gravity_source = "standard gravity (no latitude given)";
        }
    }
    if (sigmas && sigmas->any_magnetometer() && log.has_b && (!p.btotal || !p.dip))
        throw Error("--qc-from-model checks Btotal and dip: give --btotal and --dip, or --magnetic-model wmm2025");
    if (qc.b && !p.btotal) throw Error("--qc b=... needs the reference field: give --btotal or --magnetic-model wmm2025");
    if (qc.dip && !p.dip) throw Error("--qc dip=... needs the reference dip: give --dip or --magnetic-model wmm2025");
    if ((qc.b || qc.dip) && !log.has_b) throw Error("--qc b=/dip= needs magnetometer columns (bx, by, bz) in " + log.source);

    const bool gyro = log.has_w;
    const bool to_true = gyro || p.declination.has_value();
    if (!gyro && !log.has_b)
        throw InputError({log.source, 0, 0, ""}, "no azimuth sensor: the log has neither magnetometer (bx, by, bz) "
                                                 "nor gyro (wx, wy, wz) columns");

    io::Table t; // the header: title, comments, columns (the rows are streamed)
    t.title = "Survey from raw readings";
    t.comments.push_back(std::string("eou ") + EOU_VERSION + " survey from " + log.source + " (" +
                         (o.follow ? "followed: one row per station as it arrives"
                                   : "streamed, one row per station") +
                         "; counts at the end), axes " + o.axes +
                         (o.specific_force ? ", accelerometer specific force (negated)" : ""));
    t.comments.push_back(std::string("azimuth: ") +
                         (gyro ? "true north, gyrocompassing from the earth-rate components"
                               : to_true ? "true = magnetic + declination " + num(*p.declination / units::kDeg) + " deg"
                                         : "magnetic north (no declination known)"));
    t.comments.push_back("gravity reference: " + num(*p.gravity) + " m/s2 (" + gravity_source + ")");
    if (!p.magnetic_source.empty()) t.comments.push_back("magnetic reference: " + p.magnetic_source);
    else if (p.btotal || p.dip)
        t.comments.push_back("magnetic reference: btotal " + (p.btotal ? num(*p.btotal) + " nT" : "-") + ", dip " +
                             (p.dip ? num(*p.dip / units::kDeg) + " deg" : "-") + " (given)");
    std::string qtext = "qc limits:";
    if (qc.g) qtext += " |dG| <= " + num(*qc.g) + " m/s2";
    if (qc.b) qtext += " |dB| <= " + num(*qc.b) + " nT";
    if (qc.dip) qtext += " |ddip| <= " + num(*qc.dip / units::kDeg) + " deg";
    if (sigmas)
        qtext += " 3 sigma at each station's attitude from the accelerometer and magnetometer terms of " +
                 qc_model_name + " (" + o.qc_model + ")";
    else if (!qc.g && !qc.b && !qc.dip) qtext += " none";
    t.comments.push_back(qtext + "; qc column: ok, or the quantities that failed");
    t.comments.push_back("units: md in m; inc, azi, gtf, mtf, dip in deg; gtotal in m/s2; btotal in nT; "
                         "vertical stations (inc < " + num(o.vertical_limit_deg) + " deg) have azi and gtf 0");
    // Pass the site metadata through for `eou run` (not the azimuth reference nor depth unit:
    // this output states both through its columns).
    for (const auto& [k, v] : log.metadata) {
        const std::string key = io::lower(k);
        if (key == "azimuth_reference" || key == "depth_unit" || key == "declination_deg") continue;
        t.comments.push_back(k + ": " + v);
    }
    t.columns = {"md", "inc", to_true ? "azi_true" : "azi_mag", "gtf", "mtf", "gtotal_mps2"};
    if (log.has_b) {
        t.columns.push_back("btotal_nT");
        t.columns.push_back("dip");
    }
    if (gyro && log.has_b) t.columns.push_back("mag_azi");
    t.columns.push_back("qc");

    const double vlim = o.vertical_limit_deg * units::kDeg;
    std::size_t failed = 0, total = 0;
    // The station of one reading: its cells, false when it failed QC and --reject drops it.
    auto station = [&](const io::RawReading& r, std::vector<io::Cell>& row) {
        Vec3 g = axes.apply(r.g);
        const Vec3 b = axes.apply(r.b), w = axes.apply(r.w);
        if (o.specific_force)
            for (double& c : g) c = -c;
        const StationAttitude s = magnetic_attitude(g, b, vlim);
        double azi = s.azi;
        if (gyro) azi = s.vertical ? 0.0 : azimuth_from(g, w);
        else if (to_true && !s.vertical) azi = wrap_two_pi(azi + *p.declination);
        std::string flags;
        auto flag = [&](const char* f) { flags += std::string(flags.empty() ? "" : ";") + f; };
        QcLimits lim = qc;
        if (sigmas) {
            const QcSpread q = qc_spread(g, b, *sigmas);
            if (sigmas->any_accelerometer()) lim.g = 3 * q.g;
            if (log.has_b && sigmas->any_magnetometer()) {
                lim.b = 3 * q.b;
                lim.dip = 3 * q.dip;
            }
        }
        if (lim.g && std::abs(s.gtotal - *p.gravity) > *lim.g) flag("G");
        if (lim.b && std::abs(s.btotal - *p.btotal) > *lim.b) flag("B");
        if (lim.dip && std::abs(s.dip - *p.dip) > *lim.dip) flag("DIP");
        const bool fail = !flags.empty();
        failed += fail ? 1 : 0;
        ++total;
        if (fail && o.reject) return false;
        row = {r.md, s.inc / units::kDeg, azi / units::kDeg, s.gravity_toolface / units::kDeg,
               s.magnetic_toolface / units::kDeg, s.gtotal};
        if (log.has_b) {
            row.emplace_back(s.btotal);
            row.emplace_back(s.dip / units::kDeg);
        }
        if (gyro && log.has_b) row.emplace_back(s.azi / units::kDeg);
        row.emplace_back(fail ? flags : std::string(s.vertical ? "ok;vertical" : "ok"));
        return true;
    };
    t.significant_digits = 15;
    if (o.reject)
        t.comments.push_back(
            "rejected: stations that fail QC are not written (--reject; counted at the end)");
    // Not following, -o FILE is an io::AtomicFile: it appears only once the last row and the
    // counts are written (no partial file on an error); on stdout the rows already written (in
    // 64 KiB blocks) stay. Following, -o FILE is written in place and every row computed before
    // an error is written out (docs/cli.md "Following a survey").
    TableOutput file(o.output, ctx.out, o.follow);
    io::TableWriter::Options wo;
    wo.title = format == io::Format::Csv ? std::string() : t.title;
    wo.significant_digits = t.significant_digits;
    io::TableWriter rw(file.stream(), format, t.comments, t.columns, wo);
    if (input) input->before_wait = [&rw] { rw.flush_rows(); };
    std::size_t written = 0;
    try {
        io::RawReading r;
        std::vector<io::Cell> row;
        while (reader->next(r))
            if (station(r, row)) {
                rw.row(row);
                ++written;
            }
    } catch (...) {
        if (o.follow) {
            rw.flush_rows();
            file.keep_written();
        }
        throw;
    }
    const std::string counts =
        "stations: " + std::to_string(total) + " read, " + std::to_string(failed) + " failed QC" +
        (o.reject ? " and not written (--reject), " + std::to_string(written) + " written"
                  : failed > 0 ? " (flagged in the qc column)" : "");
    auto warn_failed = [&] {
        if (failed > 0)
            ctx.warn(std::to_string(failed) + " of " + std::to_string(total) +
                     " stations failed QC" +
                     (o.reject ? " and were removed (--reject)" : " (flagged in the qc column)"));
    };
    // Nothing to write is an error (exit 2), so the output file is not committed either.
    if (o.reject && written == 0) {
        warn_failed();
        throw Error("every station failed QC; nothing left to write");
    }
    rw.finish({counts});
    file.commit();
    if (input && input->timed_out())
        ctx.err << "eou: no input for " << num(o.idle_timeout, 6)
                << " s (--idle-timeout): the run ends here\n";
    warn_failed();
    return failed > 0 ? kExitCheckFailed : kExitOk;
}

} // namespace

void add_survey_command(CLI::App& app, Context& ctx) {
    auto o = std::make_shared<SurveyOptions>();
    auto* cmd = app.add_subcommand(
        "survey", "Raw tool readings (accelerometer, magnetometer, gyro axes) to survey stations "
                  "(md, inc, azi, toolfaces) with Gtotal/Btotal/dip QC; exit 1 if a station fails QC");
    cmd->add_option("input", o->input, "Raw log CSV (md, gx_*, gy_*, gz_*, bx_*, ...); - for stdin")
        ->capture_default_str();
    cmd->add_option("--axes", o->axes, "Tool axes in eou's convention, e.g. -x,y,-z (docs/raw-survey.md)")
        ->capture_default_str();
    cmd->add_flag("--specific-force", o->specific_force,
                  "The accelerometer columns are specific force (a vertical tool reads gz = -g): negate them");
    cmd->add_option("--qc", o->qc, "QC limits, e.g. g=3mg,b=300nT,dip=0.3deg");
    cmd->add_option("--qc-from-model", o->qc_model,
                    "QC limits = 3 sigma implied by this tool model's accelerometer/magnetometer terms at "
                    "each station's attitude")
        ->excludes("--qc");
    cmd->add_flag("--reject", o->reject, "Write only the stations that pass QC (and say how many were removed)");
    cmd->add_option("--vertical-inc-limit", o->vertical_limit_deg,
                    "Inclination below which azimuth and gravity toolface are undefined (set to 0), deg")
        ->capture_default_str();
    const char* ref = "Reference";
    cmd->add_option("--gravity", o->gravity, "Reference gravity, m/s2 (default: WGS-84 normal gravity at --latitude)")->group(ref);
    cmd->add_option("--btotal", o->btotal, "Reference total field, nT")->group(ref);
    cmd->add_option("--dip", o->dip, "Reference dip, degrees")->group(ref);
    cmd->add_option("--declination", o->declination, "Declination, degrees east (azimuths are then true)")->group(ref);
    cmd->add_option("--magnetic-model", o->magnetic_model, "wmm2025: btotal/dip/declination not given from WMM2025")
        ->check(CLI::IsMember({"wmm2025"}))
        ->group(ref);
    cmd->add_option("--latitude", o->latitude, "Site latitude, degrees")->group(ref);
    cmd->add_option("--longitude", o->longitude, "Site longitude, degrees east")->group(ref);
    cmd->add_option("--altitude", o->altitude, "Site height above the WGS-84 ellipsoid, m")->group(ref);
    cmd->add_option("--date", o->date, "Survey date YYYY-MM-DD")->group(ref);
    cmd->add_flag("--allow-extrapolation", o->allow_extrapolation, "Allow a date outside the magnetic model's validity")
        ->group(ref);
    CLI::Option* follow = cmd->add_flag("--follow", o->follow,
                  "Read the log as it arrives and write each station as soon as its line is "
                  "complete (a pipe until it closes; a file like tail -f), e.g. "
                  "eou survey --follow - | eou run --follow --survey - ...");
    cmd->add_option("--idle-timeout", o->idle_timeout,
                    "With --follow: end when no input has arrived for SECONDS (0: never)")
        ->capture_default_str()
        ->needs(follow);
    add_format_output_options(*cmd, o->format, o->output);
    cmd->callback([o, &ctx] { ctx.action = [o, &ctx] { return execute(*o, ctx); }; });
}

} // namespace eou::cli
