// --model / --program / --leg: see program_options.hpp.
#include "cli/program_options.hpp"

#include "eou/error.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/table.hpp"
#include "eou/model_hash.hpp"

#include <cmath>
#include <filesystem>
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

namespace {

std::string canonical(const std::string& p) {
    std::error_code ec;
    const auto c = std::filesystem::weakly_canonical(p, ec);
    return ec ? p : c.string();
}

// The well a program describes: its own survey and tools, or (sidetrack) the combined well.
SidetrackWell resolve(const ProgramSpec& spec, const std::string& survey_path,
                      const io::SurveyReadOptions& ro, Context& ctx, std::vector<std::string>& chain,
                      std::vector<LoadedTools>& owners, std::string& unit_name, double& factor) {
    io::SurveyReadResult own = io::read_survey_csv_file(survey_path, ctx.in, ro);
    for (const auto& w : own.warnings) ctx.warn(w);
    factor = io::depth_unit_factor(own.depth_unit);
    unit_name = io::depth_unit_name(own.depth_unit);
    owners.push_back(load_program_tools(spec, factor, ctx));
    const WellTools own_tools = owners.back().tools;
    if (spec.file.parent.empty()) {
        SidetrackWell w;
        w.survey = std::move(own.survey);
        w.tools = own_tools;
        return w;
    }
    const std::string key = canonical(spec.file.parent);
    for (const auto& c : chain)
        if (c == key)
            throw InputError(spec.file.parent_where,
                             "parent '" + spec.file.parent + "' is already in this chain of "
                             "sidetracks (a cycle of parents); expected each program's parent to "
                             "be an earlier well");
    chain.push_back(key);
    ProgramSpec ps;
    ps.file = io::read_program_file(spec.file.parent);
    ps.given = true;
    if (ps.file.survey.empty())
        throw InputError(spec.file.parent_where,
                         "parent '" + spec.file.parent + "' has no survey: key; a sidetrack's "
                         "parent program must name its survey");
    std::string pu;
    double pf = 1;
    const SidetrackWell parent =
        resolve(ps, ps.file.survey, ro, ctx, chain, owners, pu, pf);
    if (pf != factor)
        throw InputError(spec.file.kop_where,
                         "the parent's survey is in " + pu + " and the sidetrack's in " +
                             unit_name + "; expected both in one depth unit (use --depth-unit)");
    return make_sidetrack(parent.survey, parent.tools, *spec.file.kop_md * factor, own.survey,
                          own_tools, spec.file.kop_where);
}

} // namespace

LoadedSidetrack load_sidetrack(const ProgramSpec& spec, const std::string& own_survey,
                               const io::SurveyReadOptions& ro, Context& ctx) {
    LoadedSidetrack s;
    std::vector<std::string> chain = {canonical(spec.file.file)};
    s.well = resolve(spec, own_survey, ro, ctx, chain, s.owners, s.depth_unit_name, s.depth_factor);
    return s;
}

} // namespace eou::cli
