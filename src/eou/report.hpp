// `eou report`: a client report of one or more models along one or more surveys, as
// one self-contained HTML file (inline SVG and CSS, no external references, A4 print rules) or
// Markdown with SVG files beside it. Numbers come from run_well (run.hpp), the pipeline of
// `eou run`; tolerances from ToleranceCheck (tolerance.hpp) under ReportInputs::tolerance_rule
// (default as-built against ReportInputs::designs, h on the K-sigma semi-major, as `eou compare`
// and `eou batch`); the overlap
// section from overlap.hpp. Units in the report: m, deg; sigmas K-scaled (K = sigma).
#pragma once

#include "eou/clearance.hpp"
#include "eou/model.hpp"
#include "eou/run.hpp"
#include "eou/overlap.hpp"
#include "eou/propagate.hpp"
#include "eou/survey.hpp"
#include "eou/svg_plot.hpp"
#include "eou/tolerance.hpp"

#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace eou {

struct ReportModel {
    ToolModel model;
    std::string file; // as given
    std::string hash; // model_hash()
    // A survey program instead of one model (docs/survey-program.md): its legs (the models are
    // owned by the caller and must outlive the report), the model file and hash of each leg,
    // and its name. `model` is then the first leg's model.
    std::optional<WellTools> program;
    std::vector<std::string> leg_files, leg_hashes;
    std::string name;
    const std::string& label() const { return name.empty() ? model.info.short_name : name; }
};

struct ReportSurvey {
    Survey survey;
    std::string file;   // as given
    std::string sha256; // of the file's bytes
};

struct ReportOverlap {
    std::vector<std::string> column_names;
    std::vector<OverlapPairResult> pairs;
    std::vector<std::string> verdicts; // one per pair
    std::vector<std::string> header;   // the `eou overlap` header lines
    OverlapOptions options;
    // Pairs judged without their rows (stream_overlap_pair): per pair, the overlap width and
    // P(overlap < min) versus MD as svg::Decimator reduced them, and the first and last common
    // MD; drawn instead of the rows. Empty: the pairs' rows are drawn.
    std::vector<svg::Series> width, probability;
    std::vector<std::pair<double, double>> md_range;
};

// The anti-collision section (`eou report --offset`): the result of `eou clearance` (the same
// call, docs/clearance.md), drawn and tabulated; nothing is computed here.
struct ReportClearanceOffset {
    std::string name;
    std::vector<ClearanceRow> rows;
    std::vector<Vec3> path;     // site-frame stations (N, E, TVD)
    std::size_t min_row = 0;    // when rows is not empty
    std::string status;         // of the minimum SF under the policy
    std::string note;           // instead of a minimum (no rows)
};
struct ReportClearance {
    std::vector<std::string> header; // the `eou clearance` header lines
    std::vector<ReportClearanceOffset> offsets;
    std::vector<std::pair<std::string, double>> policy; // status name, SF threshold (ascending)
    std::vector<Vec3> reference_path;
    std::string reference;
    bool below_stop = false; // `eou clearance` exits 1
};

struct ReportInputs {
    std::vector<ReportModel> models;
    std::vector<ReportSurvey> surveys;
    std::vector<Tolerance> tolerances;
    ToleranceRule tolerance_rule{TolerancePolicy::AsBuilt, HorizontalMetric::SemiMajor};
    std::vector<DesignReference> designs; // empty (vertical below each head) or one per survey
    double sigma = 2.0;
    std::string sigma_text; // e.g. "2 (per-axis; 1-D 95.45 %, ...)"
    WellParameters cli;     // command-line well parameters
    TimeBase time;
    std::string version, date, title = "Wellbore position uncertainty report";
    std::size_t ellipses = 10; // horizontal ellipses drawn in each plan view
    // Site mode (`eou report --logs`, one survey per hole): a site summary table (hole, depth,
    // toe offset, 1:X, worst utilisation, verdict of the first model) on the first page, and
    // one compact section per hole (summary, plan view, tolerances; no per-axis sigma plots,
    // vertical section, error budget or station table, which the batch tables carry).
    bool site = false;
    std::optional<ReportOverlap> overlap;
    std::optional<ReportClearance> clearance;
    std::string overlap_note; // shown instead of the overlap section when it is absent
};

// Bounded size: the per-station table lists at most kMaxStationRows rows (past that, every
// ceil((N - 1) / (kMaxStationRows - 1))-th station and TD, said in its caption), and each plot
// series is decimated as svg::write_svg says (svg_plot.hpp), so a 1M-station survey gives a
// report of about the size of a 2000-station one. Past the bound every station goes to a CSV
// beside the report (Report::files, `<stem>-stations-<survey>.csv`).
inline constexpr std::size_t kMaxStationRows = 2000;

enum class ReportFormat { Html, Markdown };

struct ReportFile {
    std::string name; // file name relative to the report's folder
    std::string content;
    bool streamed = false; // written through the ReportFileOpener as it was made; content empty
};

// Opens a file beside the report (name relative to the report's folder) for make_report to
// stream into as it computes: the CSV of every station is written while the rows pass and is
// never held in memory. The caller keeps the file uncommitted until the report is complete
// (Report::files names it in its place, streamed) and discards it when make_report throws.
using ReportFileOpener = std::function<std::ostream &(const std::string &name)>;

struct Report {
    std::vector<ReportFile> files; // [0] the report itself; Markdown: then one SVG per plot
    std::vector<std::string> warnings;
    bool tolerances_met = true;
};

// `stem`: file name of the report without extension (SVG files are <stem>-<n>.svg). Throws
// InputError/ModelError/NumericError like `eou run` on bad input.
// `open`: where the station CSVs go; empty: they are held in Report::files like the rest.
Report make_report(const ReportInputs &in, ReportFormat format, const std::string &stem,
                   const ReportFileOpener &open = {});

} // namespace eou
