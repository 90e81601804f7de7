// eou run -- docs/cli.md "eou run". Streams the station table block by block.
#include "cli/app.hpp"
#include "cli/progress.hpp"
#include "cli/well_options.hpp"

#include "eou/error.hpp"
#include "eou/filtered_azimuth.hpp"
#include "eou/io/atomic_file.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/station_table.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/io/table.hpp"
#include "eou/run.hpp"
#include "eou/units.hpp"
#include "eou/validity.hpp"
#include "eou/well.hpp"

#include <cmath>
#include <cstdint>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace eou::cli {

namespace {

struct RunOptions {
    std::string model, survey, output = "-", format = "csv", method = "min-curvature",
                                             output_unit = "m";
    double sigma = 2.0;
    bool per_term = false;
    bool strict = false; // refuse stations outside the model's validity (validity.hpp)
    std::string filtered_azimuth;
    std::string columns, stations = "all"; // --columns, --stations (docs/cli.md "eou run")
    int precision = 10;                    // significant digits
    WellOptions well;
};

// The survey CSV reader as the façade's station source; draws the progress bar between chunks.
class CsvStations : public StationSource {
public:
    CsvStations(io::SurveyCsvFile& file, Progress& bar) : file_(file), bar_(bar) {}
    const Survey& header() const override { return file_.reader().header(); }
    std::size_t read(Survey& chunk, std::size_t max) override {
        io::SurveyCsvReader& r = file_.reader();
        if (r.stations_read() > 0) bar_.update(r.stations_read(), 0, file_.fraction_read());
        return r.read(chunk, max);
    }
    bool done() const override { return file_.reader().done(); }

private:
    io::SurveyCsvFile& file_;
    Progress& bar_;
};

std::string deg_text(double rad) { return io::number_text(rad / units::kDeg, 10); }

std::string num_text(double v) { return io::number_text(v, 10); }

int execute(const RunOptions& o, Context& ctx) {
    const io::Format format = io::parse_format(o.format);
    const OutputUnit ou = parse_output_unit(o.output_unit);
    if (!(o.sigma > 0) || !std::isfinite(o.sigma)) throw Error("--sigma must be a positive number");
    if (o.precision < 1 || o.precision > 17)
        throw Error("--precision " + std::to_string(o.precision) +
                    ": expected 1 to 17 significant digits");
    io::StationSelection selection(o.stations, ou.metres);
    const PositionMethod method = o.method == "balanced-tangential" ? PositionMethod::BalancedTangential
                                                                    : PositionMethod::MinimumCurvature;
    const WellParameters cli_params = o.well.parameters();

    ToolModel model = io::load_model_file(o.model); // YAML, ISCWSA JSON or COMPASS .IPM by extension
    for (const auto& w : model.load_warnings) ctx.warn(w);
    std::vector<std::string> replaced;
    std::optional<FilteredAzimuth> filtered;
    if (!o.filtered_azimuth.empty()) {
        filtered = parse_filtered_azimuth(o.filtered_azimuth);
        model = apply_filtered_azimuth(model, *filtered, replaced);
    }
    // Streaming: the survey is read, prepared and propagated in chunks (run.hpp), and rows are
    // written as they are computed, so memory does not grow with the number of stations.
    io::SurveyCsvFile source(o.survey, ctx.in, o.well.read_options());
    io::SurveyCsvReader& reader = source.reader();
    for (const auto& w : reader.warnings()) ctx.warn(w);
    const std::size_t header_warnings = reader.warnings().size();
    const Survey& survey = reader.header();
    Progress bar(ctx.err, "stations"); // long surveys only: drawn from the second chunk on
    CsvStations stations(source, bar);
    RunSettings rs;
    rs.cli = cli_params;
    rs.method = method;
    rs.sigma = o.sigma;
    rs.propagation.per_term = o.per_term;
    rs.ellipsoid = !o.per_term; // the long format has no axis columns
    rs.propagation.time = o.well.time_base();
    WellRun run(WellTools(model), stations, rs, [&ctx, &bar](const std::string& w) {
        bar.finish(); // a warning starts its own line
        ctx.warn(w);
    });
    const WellParameters& params = run.params();
    const double azimuth_offset = run.azimuth_offset();

    // Header (docs/cli.md: version, model, survey, sigma, units, method).
    std::vector<std::string> header;
    header.push_back(std::string("eou ") + EOU_VERSION + " run");
    header.push_back("model: " + model.info.short_name + " (id " + model.info.id +
                     (model.info.revision.empty() ? "" : ", revision " + model.info.revision) +
                     ", " + std::to_string(run.terms().size()) + " terms) from " + o.model);
    header.push_back("survey: " + survey.source + " (" +
                     (reader.done() ? std::to_string(reader.stations_read()) + " stations"
                                    : "more than " + std::to_string(reader.stations_read()) +
                                          " stations, streamed") +
                     ", depths read in " + io::depth_unit_name(reader.depth_unit()) + ")");
    if (filtered) {
        std::string codes;
        for (const auto& c : replaced) codes += (codes.empty() ? "" : ", ") + c;
        header.push_back("filtered azimuth: " + codes + " replaced by AZ-FILTERED, random, 1 sigma " +
                         num_text(filtered->sigma / units::kDeg) + " deg (from " + filtered->source + ")");
    }
    for (const auto& [k, v] : survey.metadata)
        if (k == "well" || k == "hole" || k == "site") header.push_back(k + ": " + v);
    const char* ref = survey.azimuth_reference == AzimuthReference::True       ? "true"
                      : survey.azimuth_reference == AzimuthReference::Grid     ? "grid"
                                                                               : "magnetic";
    std::string wp = "well parameters:";
    auto add_param = [&](const char* name, const std::optional<double>& v, double f, const char* unit) {
        if (v) wp += std::string(" ") + name + " " + num_text(*v / f) + " " + unit + ",";
    };
    add_param("latitude", params.latitude, units::kDeg, "deg");
    add_param("gravity", params.gravity, 1.0, "m/s2");
    add_param("btotal", params.btotal, 1.0, "nT");
    add_param("dip", params.dip, units::kDeg, "deg");
    add_param("declination", params.declination, units::kDeg, "deg");
    add_param("convergence", params.convergence, units::kDeg, "deg");
    if (wp.back() == ',') wp.pop_back();
    else wp += " none";
    header.push_back(wp);
    if (!params.magnetic_source.empty()) header.push_back("magnetic reference: " + params.magnetic_source);
    header.push_back("frame: NEV, true north, V down; survey azimuths " + std::string(ref) +
                     (azimuth_offset != 0 ? " (true = survey + " + deg_text(azimuth_offset) + " deg)" : ""));
    header.push_back(std::string("method: ") +
                     (method == PositionMethod::MinimumCurvature ? "minimum curvature" : "balanced tangential") +
                     " positions; ISCWSA balanced-tangential derivatives for the covariance");
    // Covariances in the output unit squared (m2 by default), named in the units line.
    if (o.per_term) {
        header.push_back("units: md in " + ou.name + "; cov_* in " + ou.name + "2 (1 sigma)");
        header.push_back("rows: one per station and term, then TOTAL");
    } else {
        header.push_back("sigma: " + sigma_label(o.sigma));
        header.push_back(io::station_units_line(ou.name, true, ou.name));
    }
    if (!selection.all()) header.push_back("stations: " + selection.description());
    if (o.precision != 10)
        header.push_back("precision: " + std::to_string(o.precision) + " significant digits");

    std::vector<std::string> columns;
    if (o.per_term) columns = {"md", "term", "cov_nn", "cov_ee", "cov_vv", "cov_ne", "cov_nv", "cov_ev"};
    else {
        columns = io::station_columns(true);
        columns.push_back("flags");
        header.push_back("flags: validity rules a station breaks (inc-range, xy-gyrocompass, "
                         "gyro-continuous; docs/gyro-model.md §6), empty when valid");
    }
    const ValidityCheck validity(model);
    double prev_inc = 0;

    io::AtomicFile file(o.output, ctx.out);
    io::TableWriter::Options wo;
    wo.reject_non_finite = true;
    wo.significant_digits = o.precision;
    wo.select = io::split_list(o.columns);
    if (!o.columns.empty() && wo.select.empty()) throw Error("--columns: no column named");
    wo.aliases = io::station_column_aliases();
    io::TableWriter rw(file.stream(), format, header, columns, wo);
    const double lu = ou.metres, cu2 = ou.metres * ou.metres;
    // One station's rows; terms: 6 per term then the 6 of TOTAL (per-term format only).
    auto write = [&](const StationRow& r, std::uint8_t vf, const std::vector<double>& terms) {
        if (o.per_term) {
            const std::size_t nt = run.terms().size();
            for (std::size_t t = 0; t <= nt; ++t) {
                rw.begin_row();
                rw.number(r.md / lu);
                rw.text(t < nt ? run.terms()[t]->code : std::string("TOTAL"));
                for (int comp = 0; comp < 6; ++comp) rw.number(terms[6 * t + comp] / cu2);
                rw.end_row();
            }
            return;
        }
        rw.begin_row();
        io::write_station_cells(rw, r, lu, true, lu);
        rw.text(ValidityCheck::names(vf));
        rw.end_row();
    };
    // --stations: a row is written once the next one has arrived (the last is known only at
    // the end of the input).
    StationRow held;
    std::uint8_t held_flags = 0;
    bool holding = false;
    std::vector<double> cur_terms, held_terms;
    WellRun::Block b;
    while (run.next(b)) {
        for (const StationRow& r : b.rows) {
            const std::uint8_t vf = validity.flags(r.index, prev_inc, r.inc);
            prev_inc = r.inc;
            if (vf && o.strict)
                throw InputError({survey.source, r.line, 0, ""},
                                 "station at MD " + num_text(r.md) + " m, inclination " +
                                     deg_text(r.inc) + " deg, is outside the validity of " +
                                     "model " + model.info.short_name + " (" +
                                     validity.rule_text(vf) + "; rules broken: " +
                                     ValidityCheck::names(vf) +
                                     "); expected stations the model covers, or run without "
                                     "--strict to get them flagged in the flags column");
            if (o.per_term) {
                const std::size_t j = r.index - b.raw.first;
                cur_terms.resize(6 * (b.raw.per_term.size() + 1));
                for (std::size_t t = 0; t < b.raw.per_term.size(); ++t)
                    for (int comp = 0; comp < 6; ++comp) cur_terms[6 * t + comp] = b.raw.per_term[t][comp][j];
                for (int comp = 0; comp < 6; ++comp)
                    cur_terms[6 * b.raw.per_term.size() + comp] = b.raw.total[comp][j];
            }
            if (selection.all()) {
                write(r, vf, cur_terms);
                continue;
            }
            if (holding && selection.keep(held)) write(held, held_flags, held_terms);
            held = r;
            held_flags = vf;
            held_terms.swap(cur_terms);
            holding = true;
        }
    }
    if (holding && selection.keep_last(held)) write(held, held_flags, held_terms);
    selection.finish();
    bar.finish();
    // Warnings the reader can give only once it has seen the stations (depths that look like feet).
    for (std::size_t i = header_warnings; i < reader.warnings().size(); ++i) ctx.warn(reader.warnings()[i]);
    rw.finish();
    file.commit();
    return kExitOk;
}

} // namespace

void add_run_command(CLI::App& app, Context& ctx) {
    auto o = std::make_shared<RunOptions>();
    auto* cmd = app.add_subcommand("run", "Propagate an IPM along a survey and write the covariance table");
    cmd->add_option("--model,-m", o->model, "Model file: IPM YAML, ISCWSA JSON (.json) or COMPASS (.ipm)")->required();
    cmd->add_option("--survey,-s", o->survey, "Survey CSV (md, inc, azi[, tvd, time_s]); - for stdin")->required();
    cmd->add_option("--sigma", o->sigma, "Scale K of the reported sigmas and semi-axes (covariances stay 1 sigma)")->capture_default_str();
    add_format_output_options(*cmd, o->format, o->output);
    cmd->add_flag("--strict", o->strict,
                  "Refuse (exit 2) a survey with a station outside the model's validity instead "
                  "of flagging it in the flags column");
    cmd->add_flag("--per-term", o->per_term, "Long format: one row per station and term plus TOTAL (cov_* only)");
    cmd->add_option("--method", o->method, "Position method: min-curvature or balanced-tangential")->check(CLI::IsMember({"min-curvature", "balanced-tangential"}))->capture_default_str();
    cmd->add_option("--output-unit", o->output_unit, "Unit of md, positions, sigmas and semi-axes (covariances in its square): m, cm, mm or ft")->check(CLI::IsMember({"m", "cm", "mm", "ft"}))->capture_default_str();
    cmd->add_option("--columns", o->columns,
                    "Columns to write, in this order, comma-separated (e.g. md,north,east,sigma_n; "
                    "short names n, e, v, sn, se, sv, major, minor, major_azi and the groups "
                    "position, cov, sigma, ellipse)");
    cmd->add_option("--precision", o->precision, "Significant digits of the numbers (1 to 17)")
        ->capture_default_str();
    cmd->add_option("--stations", o->stations,
                    "Stations to write: all, td, every:N (every Nth), every:30m (every 30 m of "
                    "MD; m, cm, mm, ft, in) or md:LIST (MDs of stations, in the output unit)")
        ->capture_default_str();
    cmd->add_option("--filtered-azimuth", o->filtered_azimuth,
                    "Replace the gyro drift/random-walk terms by a random azimuth term of this 1-sigma "
                    "(e.g. 0.25deg) or of an 'eou ekf --result' JSON file (thesis 4.2.4)");
    o->well.add(*cmd);
    cmd->callback([o, &ctx] { ctx.action = [o, &ctx] { return execute(*o, ctx); }; });
}

} // namespace eou::cli
