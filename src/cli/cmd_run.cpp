// eou run -- docs/cli.md "eou run". Streams the station table block by block.
#include "cli/app.hpp"
#include "cli/option_range.hpp"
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
    check_range("--sigma", o.sigma, kSigmaScale);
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
    if (o.per_term) {
        header.push_back("units: md in " + ou.name + "; cov_* in m2 (1 sigma)");
        header.push_back("rows: one per station and term, then TOTAL");
    } else {
        header.push_back("sigma: " + sigma_label(o.sigma));
        header.push_back(io::station_units_line(ou.name, true));
    }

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
    io::TableWriter rw(file.stream(), format, header, columns, wo);
    const double lu = ou.metres;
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
                for (std::size_t t = 0; t < b.raw.per_term.size(); ++t) {
                    rw.begin_row();
                    rw.number(r.md / lu);
                    rw.text(run.terms()[t]->code);
                    for (int comp = 0; comp < 6; ++comp) rw.number(b.raw.per_term[t][comp][j]);
                    rw.end_row();
                }
                rw.begin_row();
                rw.number(r.md / lu);
                rw.text("TOTAL");
                for (int comp = 0; comp < 6; ++comp) rw.number(b.raw.total[comp][j]);
                rw.end_row();
                continue;
            }
            rw.begin_row();
            io::write_station_cells(rw, r, lu, true);
            rw.text(ValidityCheck::names(vf));
            rw.end_row();
        }
    }
    bar.finish();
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
    cmd->add_option("--output-unit", o->output_unit, "Unit of md, positions, sigmas and semi-axes: m, cm, mm or ft")->check(CLI::IsMember({"m", "cm", "mm", "ft"}))->capture_default_str();
    cmd->add_option("--filtered-azimuth", o->filtered_azimuth,
                    "Replace the gyro drift/random-walk terms by a random azimuth term of this 1-sigma "
                    "(e.g. 0.25deg) or of an 'eou ekf --result' JSON file (thesis 4.2.4)");
    o->well.add(*cmd);
    cmd->callback([o, &ctx] { ctx.action = [o, &ctx] { return execute(*o, ctx); }; });
}

} // namespace eou::cli
