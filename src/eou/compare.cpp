#include "eou/compare.hpp"

#include "eou/error.hpp"
#include "eou/run.hpp"

#include <algorithm>
#include <cmath>

namespace eou {

CompareRow compare_one(const ToolModel& model, const Survey& survey,
                       const std::vector<Tolerance>& tolerances, const CompareOptions& o,
                       const DesignReference& design) {
    return compare_one(WellTools(model), survey, tolerances, o, design);
}

CompareRow compare_one(const WellTools& tools, const Survey& survey,
                       const std::vector<Tolerance>& tolerances, const CompareOptions& o,
                       const DesignReference& design) {
    CompareRow row;
    row.survey = survey.source;
    RunSettings rs;
    rs.cli = o.cli;
    rs.sigma = o.sigma;
    rs.ellipsoid = false; // tolerances need sigmas and the horizontal ellipse only
    rs.propagation.per_term = o.budget;
    rs.propagation.time = o.time;
    // Chunk by chunk over the survey in memory: the run holds no per-station arrays of its own,
    // and the tolerance check and the TD values need only the running state below.
    SurveyStations stations(survey); // refuses an empty survey
    WellRun run(tools, stations, rs);
    ToleranceCheck check(tolerances, {o.policy, o.metric}, design);
    const std::size_t n = survey.size();
    WellRun::Block b;
    while (run.next(b)) {
        for (const StationRow& r : b.rows) {
            check.add(r);
            if (r.index + 1 != n) continue;
            row.td = r.md;
            row.n = r.k_sigma.sigma_n;
            row.e = r.k_sigma.sigma_e;
            row.tvd = r.k_sigma.sigma_v;
            row.horiz = r.k_sigma.horizontal.major;
            if (o.budget) {
                const std::size_t j = r.index - b.raw.first;
                const double tot = r.cov.nn + r.cov.ee;
                for (std::size_t t = 0; t < b.raw.per_term.size(); ++t) {
                    const double h = b.raw.per_term[t][0][j] + b.raw.per_term[t][1][j];
                    std::string code = run.terms()[t]->code;
                    if (tools.legs.size() > 1 && run.term_leg(t) != WellRun::kWholeWell)
                        code += "@leg" + std::to_string(run.term_leg(t) + 1);
                    row.budget.emplace_back(std::move(code), tot > 0 ? h / tot : 0.0);
                }
                std::stable_sort(row.budget.begin(), row.budget.end(),
                                 [](const auto& a, const auto& c2) { return a.second > c2.second; });
                if (row.budget.size() > 5) row.budget.resize(5);
            }
        }
    }
    row.warnings = run.warnings();
    row.worst = check.worst();
    const std::size_t w = check.worst_tolerance();
    if (w != std::string::npos && row.worst > 0) row.worst_tolerance = tolerances[w].text;
    row.first_exceeded_md = check.first_exceeded_md();
    row.outside_validity = check.outside_validity();
    row.first_outside_md = check.first_outside_md();
    row.outside_flags = check.outside_flags();
    row.pass = check.pass();
    return row;
}

std::vector<CompareRow> compare_all(const std::vector<ToolModel>& models,
                                    const std::vector<std::string>& labels,
                                    const std::vector<Survey>& surveys,
                                    const std::vector<Tolerance>& tolerances,
                                    const CompareOptions& o, const ForEach& for_each) {
    std::vector<WellTools> tools;
    for (const ToolModel& m : models) tools.emplace_back(m);
    return compare_all(tools, labels, surveys, tolerances, o, for_each);
}

std::vector<CompareRow> compare_all(const std::vector<WellTools>& models,
                                    const std::vector<std::string>& labels,
                                    const std::vector<Survey>& surveys,
                                    const std::vector<Tolerance>& tolerances,
                                    const CompareOptions& o, const ForEach& for_each) {
    const std::size_t total = models.size() * surveys.size();
    std::vector<CompareRow> rows(total);
    // Any error, std::bad_alloc included, reaches the caller from the lowest failing index:
    // deterministic whatever the thread count.
    for_each(total, [&](std::size_t i) {
        const std::size_t m = i / surveys.size(), s = i % surveys.size();
        rows[i] = compare_one(models[m], surveys[s], tolerances, o,
                              o.designs.empty() ? vertical_design() : o.designs.at(s));
        rows[i].model = labels[m];
        rows[i].model_index = m;
        rows[i].survey_index = s;
    });
    std::stable_sort(rows.begin(), rows.end(), [](const CompareRow& a, const CompareRow& b) {
        if (a.pass != b.pass) return a.pass;
        return a.worst < b.worst;
    });
    return rows;
}

} // namespace eou
