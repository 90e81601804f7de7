// --model / --program / --leg: see program_options.hpp.
#include "cli/program_options.hpp"

#include "eou/error.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/table.hpp"
#include "eou/model_hash.hpp"

#include <cmath>
#include <map>

namespace eou::cli {

ProgramSpec read_program_spec(const std::string& program, const std::vector<std::string>& legs) {
    ProgramSpec s;
    if (!program.empty() && !legs.empty())
        throw Error("--program and --leg both given; expected one way to give the legs");
    if (!program.empty()) {
        s.file = io::read_program_file(program);
        s.given = true;
    } else if (!legs.empty()) {
        for (std::size_t i = 0; i < legs.size(); ++i)
            s.file.legs.push_back(io::parse_leg_option(legs[i], i));
        io::check_program_legs(s.file.legs);
        s.given = true;
    }
    return s;
}

LoadedTools load_program_tools(const ProgramSpec& spec, double depth_factor, Context& ctx) {
    LoadedTools t;
    std::map<std::string, const ToolModel*> by_path;
    t.tools.program = true;
    t.tools.well = spec.file.well;
    t.tools.well_source = spec.file.file;
    t.tools.tie_on = spec.file.tie_on;
    t.program_name = !spec.file.name.empty() ? spec.file.name
                     : !spec.file.file.empty() ? spec.file.file
                                               : "--leg";
    for (const io::ProgramLegSpec& l : spec.file.legs) {
        const ToolModel* m = nullptr;
        const auto it = by_path.find(l.model);
        if (it != by_path.end()) {
            m = it->second;
        } else {
            try {
                t.models.push_back(std::make_unique<ToolModel>(io::load_model_file(l.model)));
            } catch (const InputError& e) {
                // The model file's own errors keep their location; a missing file names the leg.
                if (e.where().file == l.model && e.where().line == 0)
                    throw InputError(l.where, "model '" + l.model + "' of this leg: " + e.message());
                throw;
            }
            m = t.models.back().get();
            for (const auto& w : m->load_warnings) ctx.warn(w);
            by_path.emplace(l.model, m);
        }
        ToolLeg leg;
        leg.model = m;
        leg.to_md = l.to_md ? *l.to_md * depth_factor : std::numeric_limits<double>::infinity();
        leg.name = l.name;
        leg.where = l.where;
        t.tools.legs.push_back(leg);
        t.model_paths.push_back(l.model);
    }
    return t;
}

std::vector<std::string> program_header(const LoadedTools& t, const std::string& depth_unit_name,
                                        double depth_factor) {
    std::vector<std::string> h;
    h.push_back("program: " + t.program_name + " (" + std::to_string(t.tools.legs.size()) +
                (t.tools.legs.size() == 1 ? " leg" : " legs") +
                "; R per station, S per leg, W and G per well)");
    std::string from = "tie-on";
    for (std::size_t l = 0; l < t.tools.legs.size(); ++l) {
        const ToolLeg& leg = t.tools.legs[l];
        const ToolModel& m = *leg.model;
        const std::string to = std::isinf(leg.to_md)
                                   ? std::string("end")
                                   : io::number_text(leg.to_md / depth_factor, 10) + " " +
                                         depth_unit_name;
        h.push_back("leg " + std::to_string(l + 1) + (leg.name.empty() ? "" : " (" + leg.name + ")") +
                    ": " + m.info.short_name + " (id " + m.info.id + ", hash " +
                    model_hash(m).substr(0, 12) + ") from " + t.model_paths[l] + ", stations after " +
                    from + " to MD " + to);
        from = "MD " + to;
    }
    if (t.tools.tie_on.has_cov) {
        const Cov6& c = t.tools.tie_on.cov;
        h.push_back("tie-on covariance (added to every station, m2, 1 sigma): nn " +
                    io::number_text(c.nn, 10) + ", ee " + io::number_text(c.ee, 10) + ", vv " +
                    io::number_text(c.vv, 10) + ", ne " + io::number_text(c.ne, 10) + ", nv " +
                    io::number_text(c.nv, 10) + ", ev " + io::number_text(c.ev, 10));
    }
    return h;
}

} // namespace eou::cli
