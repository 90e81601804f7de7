// Clearance inputs from surveys and policy files: see clearance_inputs.hpp.
#include "eou/io/clearance_inputs.hpp"

#include "eou/error.hpp"
#include "eou/io/table.hpp"
#include "eou/well.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>

namespace eou::io {

namespace {

// Hole diameters: 0 (a line) to 10 m, so the radii subtracted from the centre distance stay
// numbers of the same order as the wells' separations.
constexpr double kMaxHoleDiameter = 10.0;
constexpr double kMaxReferencePoints = 1e7;

std::string num(double v, int digits = 10) {
    return number_text(v, digits);
}

// "" when d is an accepted diameter, else what is wrong (as the CLI's option ranges say it).
std::string diameter_problem(double d) {
    if (std::isfinite(d) && d >= 0 && d <= kMaxHoleDiameter)
        return {};
    return num(d) + " m is outside the accepted range [0, " + num(kMaxHoleDiameter) + "] m";
}

double metadata_number(const Survey &s, const std::string &key, bool required) {
    const std::string *v = survey_metadata(s, key);
    if (!v) {
        if (!required)
            return 0.0;
        throw InputError({s.source, 0, 0, key},
                         "no slot: expected metadata '# slot_north_m: N' and '# slot_east_m: E' "
                         "(the wellhead in the common site frame, m; '# slot_tvd_m:' optional)");
    }
    double x = 0;
    const auto r = std::from_chars(v->data(), v->data() + v->size(), x);
    if (r.ec != std::errc() || r.ptr != v->data() + v->size() || !std::isfinite(x))
        throw InputError({s.source, 0, 0, key},
                         "metadata '" + key + "' = \"" + *v + "\"; expected a number of metres");
    return x;
}

} // namespace

std::optional<double> parse_hole_diameter(const std::string &text) {
    std::string s = text;
    s.erase(std::remove(s.begin(), s.end(), ' '), s.end());
    double v = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
    if (r.ec != std::errc() || !std::isfinite(v) || v < 0)
        return std::nullopt;
    const std::string unit(r.ptr, static_cast<std::size_t>(s.data() + s.size() - r.ptr));
    if (unit == "in" || unit == "\"")
        return v * 0.0254;
    if (unit == "mm")
        return v * 1e-3;
    if (unit == "m")
        return v;
    return std::nullopt;
}

const std::string *survey_metadata(const Survey &s, const std::string &key) {
    for (const auto &[k, v] : s.metadata)
        if (k == key)
            return &v;
    return nullptr;
}

Vec3 survey_slot(const Survey &s) {
    return {metadata_number(s, "slot_north_m", true), metadata_number(s, "slot_east_m", true),
            metadata_number(s, "slot_tvd_m", false)};
}

HoleDiameter hole_diameter(const Survey &s, const std::string &path, const std::string &given,
                           const std::string &option) {
    if (!given.empty()) {
        const auto d = parse_hole_diameter(given);
        if (!d)
            throw InputError({option, 0, 0, ""},
                             "\"" + given +
                                 "\" is not a diameter; expected e.g. 8.5in, 216mm, 0.2159m");
        if (const std::string p = diameter_problem(*d); !p.empty())
            throw InputError({option, 0, 0, {}}, p);
        return {*d, option};
    }
    const std::string *v = survey_metadata(s, "hole_diameter");
    if (!v)
        throw InputError({path, 0, 0, "hole_diameter"},
                         "no hole diameter: expected metadata '# hole_diameter: 8.5in' or " +
                             option);
    const auto d = parse_hole_diameter(*v);
    if (!d)
        throw InputError({path, 0, 0, "hole_diameter"},
                         "metadata 'hole_diameter' = \"" + *v +
                             "\"; expected a length with unit, e.g. 8.5in, 216mm, 0.2159m");
    if (const std::string p = diameter_problem(*d); !p.empty())
        throw InputError({path, 0, 0, "hole_diameter"}, "metadata 'hole_diameter': " + p);
    return {*d, "metadata"};
}

ClearanceWellInput clearance_well(const Survey &s, const std::string &name, const ToolModel &model,
                                  const WellParameters &cli, const TimeBase &time,
                                  const std::string &diameter, const std::string &diameter_option) {
    ClearanceWellInput in;
    const Vec3 slot = survey_slot(s);
    const HoleDiameter d = hole_diameter(s, name, diameter, diameter_option);
    in.diameter_source = d.source;
    PreparedWell pw = prepare_well(model, s, cli, PositionMethod::MinimumCurvature);
    for (auto &w : pw.warnings)
        in.warnings.push_back(std::move(w));
    in.well = std::make_unique<ClearanceWell>(name, model, std::move(pw), time, slot, d.metres);
    return in;
}

void check_offset(const ClearanceWell &a, const std::string &ref_name, const ClearanceWell &b,
                  const std::string &off_name) {
    // Identical path and slot: every D is 0 (a copy of the reference under another name).
    if (a.size() == b.size()) {
        bool same = true;
        for (std::size_t k = 0; k < a.size() && same; ++k) {
            const Vec3 pa = a.position(k), pb = b.position(k);
            same = a.md(k) == b.md(k) && std::abs(pa[0] - pb[0]) < 1e-9 &&
                   std::abs(pa[1] - pb[1]) < 1e-9 && std::abs(pa[2] - pb[2]) < 1e-9;
        }
        if (same)
            throw InputError({off_name, 0, 0, ""},
                             "offset is identical to the reference " + ref_name +
                                 " (same stations and slot); expected a different well");
    }
    if (b.md(b.size() - 1) < a.md(0) || b.md(0) > a.md(a.size() - 1))
        throw InputError({off_name, 0, 0, ""},
                         "no common depth with the reference " + ref_name + ": MD " +
                             num(b.md(0), 6) + "-" + num(b.md(b.size() - 1), 6) + " m against " +
                             num(a.md(0), 6) + "-" + num(a.md(a.size() - 1), 6) + " m");
}

void check_reference_step(const ClearanceWell &ref, double step, const std::string &option) {
    if (!(step > 0) || ref.size() < 2)
        return;
    // Work bound: a step of 1e-300 asked for 1e303 reference points.
    const double span = ref.md(ref.size() - 1) - ref.md(0);
    if (span / step > kMaxReferencePoints)
        throw InputError({option, 0, 0, ""}, num(step) + " m over the reference's " + num(span) +
                                                 " m of MD gives more than " +
                                                 num(kMaxReferencePoints) +
                                                 " reference points; use a step of at least " +
                                                 num(span / kMaxReferencePoints) + " m");
}

std::vector<ClearanceThreshold> clearance_policy(std::vector<ClearanceThreshold> out,
                                                 const std::string &where) {
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (out[i].name.empty() || !std::isfinite(out[i].below))
            throw InputError({where, 0, 0, out[i].name},
                             "threshold '" + out[i].name + "' = " + num(out[i].below) +
                                 "; expected a name and a finite SF, e.g. 'caution: 1.5'");
        for (std::size_t j = 0; j < i; ++j)
            if (out[j].name == out[i].name)
                throw InputError({where, 0, 0, out[i].name},
                                 "threshold '" + out[i].name + "' given twice");
    }
    if (std::none_of(out.begin(), out.end(),
                     [](const ClearanceThreshold &t) { return t.name == "stop"; }))
        throw InputError(
            {where, 0, 0, ""},
            "no 'stop' threshold; expected a line such as 'stop: 1.0' (exit 1 below it)");
    std::sort(out.begin(), out.end(), [](const ClearanceThreshold &a, const ClearanceThreshold &b) {
        return a.below < b.below;
    });
    return out;
}

std::vector<ClearanceThreshold> read_clearance_policy(const std::string &path) {
    if (path.empty())
        return {{"stop", 1.0}, {"caution", 1.5}};
    std::ifstream in(path);
    if (!in)
        throw InputError({path, 0, 0, ""}, "cannot open the policy file");
    std::vector<ClearanceThreshold> out;
    std::string line;
    int lineno = 0;
    while (std::getline(in, line)) {
        ++lineno;
        const auto hash = line.find('#');
        if (hash != std::string::npos)
            line.erase(hash);
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos)
            continue;
        const auto colon = line.find(':');
        if (colon == std::string::npos)
            throw InputError({path, lineno, static_cast<int>(first) + 1, ""},
                             "expected 'name: threshold' (status when SF < threshold)");
        std::string name = line.substr(first, colon - first);
        while (!name.empty() && (name.back() == ' ' || name.back() == '\t'))
            name.pop_back();
        std::string value = line.substr(colon + 1);
        value.erase(0, value.find_first_not_of(" \t"));
        while (!value.empty() &&
               (value.back() == ' ' || value.back() == '\r' || value.back() == '\t'))
            value.pop_back();
        double v = 0;
        const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
        if (name.empty() || r.ec != std::errc() || r.ptr != value.data() + value.size() ||
            !std::isfinite(v))
            throw InputError({path, lineno, static_cast<int>(colon) + 2, name},
                             "threshold \"" + value + "\" of '" + name +
                                 "' is not a number; expected e.g. 'caution: 1.5'");
        for (const auto &t : out)
            if (t.name == name)
                throw InputError({path, lineno, static_cast<int>(first) + 1, name},
                                 "threshold '" + name + "' given twice");
        out.push_back({name, v});
    }
    return clearance_policy(std::move(out), path);
}

std::string clearance_status(double sf, const std::vector<ClearanceThreshold> &policy) {
    for (const auto &t : policy)
        if (sf < t.below)
            return t.name;
    return "ok";
}

double clearance_stop(const std::vector<ClearanceThreshold> &policy) {
    for (const auto &t : policy)
        if (t.name == "stop")
            return t.below;
    return 0;
}

} // namespace eou::io
