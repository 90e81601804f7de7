// --model / --program / --leg: the tools that measured a well, as the commands that run one
// (run, compare, report) take them. docs/survey-program.md §3, docs/cli.md.
#pragma once

#include "cli/app.hpp"

#include "eou/io/program_yaml.hpp"
#include "eou/model.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/run.hpp"
#include "eou/sidetrack.hpp"

#include <memory>
#include <string>
#include <vector>

namespace eou::cli {

// A program as read (before the survey's depth unit is known).
struct ProgramSpec {
    io::ProgramFile file;
    bool given = false; // --program or --leg
};

// Reads --program FILE or the --leg options (not both: Error). Empty when neither.
ProgramSpec read_program_spec(const std::string& program, const std::vector<std::string>& legs);

// The tools of a well, with the models they point to (owned here).
struct LoadedTools {
    std::vector<std::unique_ptr<ToolModel>> models; // one per distinct model file
    std::vector<std::string> model_paths;           // per leg
    WellTools tools;
    std::string program_name;                       // the program's name, or its file
};

// Loads every leg's model (a file used by several legs is loaded once) and converts to_md from
// `depth_factor` (metres per survey depth unit) to metres. Model load warnings go to ctx.
LoadedTools load_program_tools(const ProgramSpec& spec, double depth_factor, Context& ctx);

// Header lines describing the legs: "leg 1: <model> (id …, hash …) MD (0, 500] m from <file>".
std::vector<std::string> program_header(const LoadedTools& t, const std::string& depth_unit_name,
                                        double depth_factor);

// A sidetrack program resolved with its parents (docs/survey-program.md §5): the combined well,
// and everything its legs point to.
struct LoadedSidetrack {
    std::vector<LoadedTools> owners; // the models of every program in the chain
    SidetrackWell well;
    std::string depth_unit_name;     // of the sidetrack's survey
    double depth_factor = 1;
};

// `spec` has a parent. `own_survey`: the sidetrack's survey (path or -). Parents are read from
// their program files (each needs survey:); a parent that is itself a sidetrack is resolved
// first. A cycle of parents is an InputError naming the file.
LoadedSidetrack load_sidetrack(const ProgramSpec& spec, const std::string& own_survey,
                               const io::SurveyReadOptions& read_options, Context& ctx);

} // namespace eou::cli
