// --model / --program / --leg: the tools that measured a well, as the commands that run one
// (run, compare, report) take them. docs/survey-program.md §3, docs/cli.md.
#pragma once

#include "cli/app.hpp"

#include "eou/io/program_yaml.hpp"
#include "eou/model.hpp"
#include "eou/run.hpp"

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

} // namespace eou::cli
