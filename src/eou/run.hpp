// One well run, the pipeline behind every command (`eou run`, batch, compare, report, overlap):
// survey stations -> well preparation (well.hpp: parameters, true azimuths, positions) ->
// propagation (propagate.hpp, docs/error-model.md §2) -> one StationRow per station with the
// K-sigma quantities of docs/error-model.md §5 (station_row.hpp).
//
// Two forms, bit-identical to each other: a whole survey held in memory, or a StationSource read
// chunk by chunk (memory O(chunk), `eou run` on surveys of any length). Rows come out in station
// order, one block at a time; `run_well` collects them all.
// Units: m, m² (1σ covariance), rad; K = RunSettings::sigma scales the derived lengths only.
#pragma once

#include "eou/model.hpp"
#include "eou/propagate.hpp"
#include "eou/station_row.hpp"
#include "eou/survey.hpp"

#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <memory>
#include <string>
#include <vector>

namespace eou {

// One leg of a survey program: the stations a tool run measured (docs/survey-program.md §1).
// Station k >= 1 belongs to the first leg whose to_md >= MD_k; station 0 is the tie-on.
struct ToolLeg {
    const ToolModel* model = nullptr; // not owned; must outlive the run
    double to_md = std::numeric_limits<double>::infinity(); // m, inclusive; inf: to the end
    std::string name;                 // for headers and messages (may be empty)
    SourceLocation where;             // where the leg was defined (program file line, --leg)
};

// Where the survey starts (docs/error-model.md §1.5): position of the tie-on station and the
// covariance C_tie of that position, added to every station (1σ, m²).
struct TieOn {
    std::optional<double> north, east, tvd; // m; unset: 0, 0 and the TVD rule of the survey
    Cov6 cov;
    bool has_cov = false;
};

// What measured the well: one tool model for every station, or a survey program (ordered legs,
// each a model over an MD range; docs/survey-program.md). Callers pass this value, never a loose
// model.
struct WellTools {
    std::vector<ToolLeg> legs;
    bool program = false;      // given as a program (--program/--leg): rows carry their leg
    WellParameters well;       // the program's well: block (below the survey, above the models)
    std::string well_source;   // the program file, for messages about `well`
    TieOn tie_on;
    WellTools() = default;
    explicit WellTools(const ToolModel& m) { legs.push_back({&m, std::numeric_limits<double>::infinity(), "", {}}); }
    const ToolModel& first_model() const { return *legs.front().model; }
};

// Sets the legs' to_md from the survey's `leg` column (docs/survey-program.md §3): each value
// names a leg (ToolLeg::name); a leg's stations must be contiguous and in the legs' order; the
// tie-on's value is not used. A leg whose to_md was given (finite) must agree with the column.
// InputError naming the line and column of the first station that breaks a rule.
void set_legs_from_column(WellTools& tools, const Survey& survey);

struct RunSettings {
    WellParameters cli;                                      // command-line well parameters
    PositionMethod method = PositionMethod::MinimumCurvature;
    PropagationOptions propagation;                          // per_term, term_vectors, time base
    double sigma = 2.0;                                      // K of the derived lengths
    bool ellipsoid = true; // derive the 3-D ellipsoid axes (StationUncertainty::ellipsoid)
    // False: WellRun does not derive StationRow::k_sigma (it holds whatever the block's row
    // held before: not to be read), for a caller that derives it later with
    // derive(cov, sigma, ellipsoid) (e.g. on another thread while the run computes on).
    bool derive_rows = true;
    // Names used when a covariance is not finite: the file (empty: the survey's source) and the
    // covariance ("the covariance of model X").
    std::string source_name;
    std::string covariance_name = "the covariance";
    // Streaming only: give each station's row as soon as it has been read, before its
    // successor (following a survey as it is drilled; the rows are bit-identical to the other
    // forms, Propagator::next_newest). A source that follows a live input returns from read()
    // with the stations that have arrived (at least one, unless it has ended); next() blocks
    // in StationSource::read while the source waits for input.
    bool follow = false;
};

// Survey stations arriving in chunks (e.g. a CSV reader). header(): source, metadata,
// parameters, azimuth reference, no stations.
class StationSource {
public:
    virtual ~StationSource() = default;
    virtual const Survey& header() const = 0;
    // Appends up to `max` stations to the (empty) arrays of `chunk`; returns how many, 0 at the end.
    virtual std::size_t read(Survey& chunk, std::size_t max) = 0;
    virtual bool done() const = 0;
};

// A whole survey in memory as a StationSource (the survey must outlive it). Given this, WellRun
// works chunk by chunk (geometry and positions of `chunk` stations at a time, rows bit-identical
// to the whole-survey form), so a run over an in-memory survey holds the survey's own arrays and
// nothing per station besides: compare, report and overlap use it.
class SurveyStations : public StationSource {
public:
    static constexpr std::size_t kChunk = 4096; // stations per read
    // Throws InputError for a survey without stations.
    explicit SurveyStations(const Survey& survey, std::size_t chunk = kChunk);
    const Survey& header() const override { return header_; }
    std::size_t read(Survey& chunk, std::size_t max) override;
    bool done() const override { return next_ >= survey_.size(); }

private:
    const Survey& survey_;
    Survey header_; // the survey without its stations
    std::size_t chunk_, next_ = 0;
};

using WarningSink = std::function<void(const std::string&)>;

struct EndPosition {
    double north = 0, east = 0, tvd = 0; // m
};

class WellRun {
public:
    // Whole survey in memory (it must outlive the run). InputError when it has no stations.
    WellRun(const WellTools& tools, const Survey& survey, const RunSettings& settings,
            WarningSink warn = {});
    // Streaming: the first chunk is read here, the rest as next() needs them.
    WellRun(const WellTools& tools, StationSource& source, const RunSettings& settings,
            WarningSink warn = {});
    ~WellRun();
    WellRun(const WellRun&) = delete;
    WellRun& operator=(const WellRun&) = delete;

    const WellParameters& params() const;    // resolved (CLI > survey > model)
    double azimuth_offset() const;           // rad, true = survey + offset
    // The error sources of the rows: one per enabled term of the model; for a program with
    // several legs, R and S terms once per leg and W and G terms once per well (their vectors
    // summed over the legs, docs/survey-program.md §2). term_leg(t): the leg of source t, or
    // kWholeWell.
    const std::vector<const ErrorTerm*>& terms() const;
    static constexpr std::size_t kWholeWell = static_cast<std::size_t>(-1);
    std::size_t term_leg(std::size_t t) const;
    bool has_term_vector(std::size_t t) const;
    const WellTools& tools() const;

    struct Block {
        std::vector<StationRow> rows; // this block's stations (storage reused between blocks)
        Propagator::Block raw;        // per-term covariances / term vectors when requested
    };
    // The next block of rows; false when every station has been produced. NumericError when a
    // covariance is not finite.
    bool next(Block& block);

    // Every warning so far, in the order given to the sink: preparation (tie-on TVD) at
    // construction; inclination range, long courses and propagation warnings at the end.
    const std::vector<std::string>& warnings() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    friend EndPosition end_position(const WellTools&, const Survey&, const RunSettings&);
};

// The position of the last station (m: north, east, TVD), bit-identical to the last row of a
// WellRun with the same inputs, from the well preparation alone (no propagation): for a caller
// that needs TD before it streams the rows (the report's vertical section along TD's azimuth).
// Throws what the preparation of a WellRun throws.
EndPosition end_position(const WellTools& tools, const Survey& survey, const RunSettings& settings);

struct WellResult {
    std::vector<StationRow> rows;
    std::vector<std::string> term_codes;
    std::vector<Cov6> per_term_last; // per term at the last station (settings.propagation.per_term)
    WellParameters params;
    double azimuth_offset = 0;
    std::vector<std::string> warnings;
};

// The whole well at once (rows kept: O(stations) memory).
WellResult run_well(const WellTools& tools, const Survey& survey, const RunSettings& settings);

} // namespace eou
