// See tolerance_options.hpp.
#include "cli/tolerance_options.hpp"

#include "eou/error.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/survey.hpp"

#include <charconv>
#include <cmath>

namespace eou::cli {

namespace {

// "N,E" in metres.
void parse_head_offset(const std::string& text, double& n, double& e) {
    const auto comma = text.find(',');
    auto number = [&](std::string_view s, double& v) {
        while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
        while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
        const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
        return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(v);
    };
    if (comma == std::string::npos || !number(std::string_view(text).substr(0, comma), n) ||
        !number(std::string_view(text).substr(comma + 1), e))
        throw Error("--head-offset " + text +
                    ": expected NORTH,EAST in metres (the measured head's offset from the design "
                    "head), e.g. 0.05,-0.02");
}

} // namespace

void ToleranceOptions::add(CLI::App& cmd, bool with_design) {
    cmd.add_option("--policy", policy,
                   "How a tolerance is judged: as-built (measured deviation from the design "
                   "plus K sigma: did the hole meet it?) or capability (K sigma only: can the "
                   "instrument verify it?)")
        ->check(CLI::IsMember({"as-built", "capability"}))
        ->capture_default_str();
    if (!with_design) return;
    cmd.add_option("--design", designs,
                   "Design trajectory (survey CSV of the plan) the as-built deviation is measured "
                   "from; once for every survey or once per --survey (default: vertical below "
                   "the head)");
    cmd.add_option("--head-offset", head_offsets,
                   "NORTH,EAST (m) of the measured head from the design head; once for every "
                   "survey or once per --survey (default 0,0)");
}

TolerancePolicy ToleranceOptions::parsed_policy() const {
    return policy == "capability" ? TolerancePolicy::Capability : TolerancePolicy::AsBuilt;
}

std::vector<DesignReference> ToleranceOptions::design_references(std::size_t surveys,
                                                                 const WellOptions& well,
                                                                 std::istream& in) const {
    auto check_count = [&](const char* opt, std::size_t n) {
        if (n > 1 && n != surveys)
            throw Error(std::string(opt) + " is given " + std::to_string(n) + " times for " +
                        std::to_string(surveys) + " surveys; give it once (for every survey) or "
                        "once per --survey, in the same order");
    };
    check_count("--design", designs.size());
    check_count("--head-offset", head_offsets.size());
    std::vector<DesignReference> out;
    if (designs.empty() && head_offsets.empty()) return out; // vertical below every head
    std::vector<DesignReference> read; // one per --design
    for (const std::string& path : designs) {
        io::SurveyReadResult r = io::read_survey_csv_file(path, in, well.read_options());
        WellParameters p = well.parameters();
        p.fill_from(r.survey.params);
        const std::vector<double> azi = true_azimuths(r.survey, p);
        read.push_back(design_trajectory(r.survey.md, r.survey.inc, azi, path));
    }
    for (std::size_t s = 0; s < surveys; ++s) {
        double n = 0, e = 0;
        if (!head_offsets.empty())
            parse_head_offset(head_offsets[head_offsets.size() == 1 ? 0 : s], n, e);
        if (read.empty()) {
            out.push_back(vertical_design(n, e));
        } else {
            const std::string path = designs[designs.size() == 1 ? 0 : s];
            const DesignReference& d = read[designs.size() == 1 ? 0 : s];
            out.push_back(design_trajectory(d.md, d.inc, d.azi, path, n, e));
        }
    }
    return out;
}

} // namespace eou::cli
