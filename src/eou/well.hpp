// From a survey and a model to what the engine needs: resolved well parameters (precedence
// CLI > survey metadata > model, docs/cli.md), true-north azimuths, positions and the TVD
// used by depth-dependent weights. docs/error-model.md §1.1, §1.3, §1.5.
#pragma once

#include "eou/model.hpp"
#include "eou/propagate.hpp"
#include "eou/survey.hpp"

#include <optional>
#include <string>
#include <vector>

namespace eou {

struct PreparedWell {
    WellGeometry geometry;       // internal units, true-north azimuths
    Positions positions;         // by the chosen method
    WellParameters params;       // resolved
    double azimuth_offset = 0;   // rad, added to survey azimuths to get true azimuths
    std::vector<std::string> warnings;
};

// `cli` holds the command-line well parameters (highest precedence).
PreparedWell prepare_well(const ToolModel& model, const Survey& survey, const WellParameters& cli,
                          PositionMethod method);

// Streaming form of prepare_well: the survey arrives in consecutive chunks (Survey objects
// holding successive stations; `header` carries source, metadata, parameters and azimuth
// reference). Memory O(chunk). Results are bit-identical to prepare_well.
class WellPreparer {
public:
    WellPreparer(const ToolModel& model, const Survey& header, const WellParameters& cli,
                 PositionMethod method);
    // A survey program (docs/survey-program.md §3): `program` is the program's well block
    // (precedence below the survey, above the model; `program_source` names it in messages) and
    // the tie-on position, when given, places station 0 (north, east, TVD in m).
    struct ProgramLayer {
        const WellParameters* well = nullptr;
        std::string source;
        std::optional<double> north0, east0, tvd0;
        // Legs (to_md in m, model) for the inclination-range warning of each station's own
        // model; empty: the model above for every station.
        std::vector<std::pair<double, const ToolModel*>> legs;
    };
    WellPreparer(const ToolModel& model, const Survey& header, const WellParameters& cli,
                 PositionMethod method, const ProgramLayer& program);

    const WellParameters& params() const { return params_; }
    // The resolved parameters before the model's defaults are filled in (for legs whose own
    // model supplies them).
    const WellParameters& explicit_params() const { return explicit_; }
    double azimuth_offset() const { return azimuth_offset_; }

    // Converts the next chunk; `geometry` and `positions` are overwritten with its stations.
    void add(const Survey& chunk, WellGeometry& geometry, Positions& positions);

    std::size_t stations() const { return count_; }
    // The survey-wide warnings (inclination range, long courses, a listed TVD that MD and
    // inclination contradict), once every chunk is added.
    std::vector<std::string> finish_warnings() const;
    // Warnings raised at the first chunk (tie-on TVD assumed).
    const std::vector<std::string>& start_warnings() const { return start_warnings_; }

private:
    const ToolModel& model_;
    std::string source_;
    PositionMethod method_;
    WellParameters params_, explicit_;
    std::optional<double> north0_, east0_, tvd0_;
    std::vector<std::pair<double, const ToolModel*>> legs_;
    std::size_t leg_ = 0;
    const ToolModel* first_outside_model_ = nullptr;
    double azimuth_offset_ = 0;
    std::optional<PositionIntegrator> integ_;
    std::vector<std::string> start_warnings_;
    std::size_t count_ = 0;
    double last_md_ = 0;
    std::size_t outside_ = 0, longer_ = 0;
    double first_outside_md_ = 0, longest_ = 0;
    int first_outside_line_ = 0, first_long_line_ = 0;
    double last_tvd_ = 0, last_ctvd_ = 0; // listed and computed TVD of the previous station
    std::size_t tvd_bad_ = 0;
    double first_tvd_md_ = 0, first_tvd_listed_ = 0, first_tvd_computed_ = 0;
    int first_tvd_line_ = 0;
};

} // namespace eou
