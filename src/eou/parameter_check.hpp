// One validation of the parameters a computation runs with, whatever their source: the
// command line, `# key: value` lines of the survey, or the model's `parameters:` (design:
// docs/cli.md "Well parameters"). Readers parse; this judges the resolved values, so a dip of
// 90° is refused the same way from `--dip 90`, `# dip_deg: 90` or a model file, and the
// message names where the value came from.
#pragma once

#include "eou/model.hpp"
#include "eou/survey.hpp"

#include <string>
#include <vector>

namespace eou {

// `cli`, `survey` (its params, source and metadata lines) and `model` are the three layers in
// precedence order. Throws InputError naming the parameter, its value, the rule and the source
// of the first resolved value that breaks a rule. Also checks the model's own numeric
// parameters that the readers of the three model formats share (inclination range, vertical
// limit, gyro running speed, stop and station times, noise-reduction factor, earth rate).
// `program` (optional) is a survey program's well block, between the survey and the model;
// `program_source` names its file.
void check_parameters(const WellParameters& cli, const Survey& survey, const ToolModel& model,
                      const WellParameters* program = nullptr,
                      const std::string& program_source = "");

// The range rules alone (latitude, gravity, Btotal, dip, declination, convergence, vertical
// limit), for a computation that resolves its well parameters from other layers (eou survey:
// its options, then the raw log's metadata). Layers in precedence order; the first that gives
// a parameter gives its resolved value, which is the one judged.
struct ParameterLayer {
    const WellParameters* values;
    std::string file; // where the layer was read (messages)
    enum Kind { Option, Metadata, Program, Model } kind;
    std::string what; // Metadata: "the survey", "the log"
};
void check_parameter_ranges(const std::vector<ParameterLayer>& layers);

} // namespace eou
