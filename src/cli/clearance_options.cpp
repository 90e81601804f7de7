// What `eou clearance` and `eou run --offset` share: see clearance_options.hpp.
#include "cli/clearance_options.hpp"

#include "cli/option_range.hpp"

#include "eou/error.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/io/table.hpp"
#include "eou/well.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glob.h>

namespace eou::cli {

namespace {

std::string num(double v, int digits = 10) {
    return io::number_text(v, digits);
}

// Hole diameters: 0 (a line) to 10 m, so the radii subtracted from the centre distance stay
// numbers of the same order as the wells' separations.
constexpr RealRange kHoleDiameter{0, 10, "m"};

} // namespace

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
    if (std::none_of(out.begin(), out.end(),
                     [](const ClearanceThreshold &t) { return t.name == "stop"; }))
        throw InputError(
            {path, 0, 0, ""},
            "no 'stop' threshold; expected a line such as 'stop: 1.0' (exit 1 below it)");
    std::sort(out.begin(), out.end(), [](const ClearanceThreshold &a, const ClearanceThreshold &b) {
        return a.below < b.below;
    });
    return out;
}

std::string clearance_status(double sf, const std::vector<ClearanceThreshold> &policy) {
    for (const auto &t : policy)
        if (sf < t.below)
            return t.name;
    return "ok";
}

double stop_threshold(const std::vector<ClearanceThreshold> &policy) {
    double stop = 0;
    for (const auto &t : policy)
        if (t.name == "stop")
            stop = t.below;
    return stop;
}

std::string clearance_policy_line(const std::vector<ClearanceThreshold> &policy) {
    std::string pol = "policy:";
    for (const auto &p : policy)
        pol += " " + p.name + " if SF < " + num(p.below) + ";";
    return pol + " ok otherwise; exit 1 if any SF < " + num(stop_threshold(policy));
}

void ClearanceRuleOptions::add_diameters(CLI::App &cmd) {
    cmd.add_option(
        "--reference-diameter", reference_diameter,
        "Reference hole diameter with unit (8.5in, 216mm); default: metadata hole_diameter");
    cmd.add_option("--offset-diameter", offset_diameter,
                   "Offset hole diameter with unit; default: each offset's hole_diameter metadata");
}

void ClearanceRuleOptions::add_rule(CLI::App &cmd) {
    cmd.add_option("--k", k, "Confidence scaling factor k")->capture_default_str();
    cmd.add_option("--sigma-pa", sigma_pa, "Project-ahead uncertainty, m (1 sigma)")
        ->capture_default_str();
    cmd.add_option("--surface-margin", surface_margin, "Surface margin S_m, m")
        ->capture_default_str();
}

ClearanceOptions ClearanceRuleOptions::options() const {
    if (!(k > 0))
        throw InputError({"--k", 0, 0, ""}, "must be > 0");
    if (!(sigma_pa > 0))
        throw InputError({"--sigma-pa", 0, 0, ""}, "must be > 0 (m)");
    if (!(surface_margin >= 0))
        throw InputError({"--surface-margin", 0, 0, ""}, "must be ≥ 0 (m)");
    // Bounds that keep SF = (D - radii - S_m) / (k sigma_S) finite (--k 1e308 gave inf rows).
    check_range("--k", k, {0, 100, "", true});
    check_range("--sigma-pa", sigma_pa, {0, 1000, "m", true});
    check_range("--surface-margin", surface_margin, {0, 1000, "m"});
    ClearanceOptions co;
    co.k = k;
    co.sigma_pa = sigma_pa;
    co.surface_margin = surface_margin;
    return co;
}

std::string ClearanceRuleOptions::parameters_text() const {
    return "k " + num(k) + ", sigma_pa " + num(sigma_pa) + " m (1 sigma), S_m " +
           num(surface_margin) + " m";
}

std::string clearance_rule_line() {
    return "rule: SF = (D - R_ref - R_off - S_m) / (k * sqrt(sigma_S^2 + sigma_pa^2)); "
           "MASD = k * sqrt(sigma_S^2 + sigma_pa^2) + R_ref + R_off + S_m; separation = D - MASD "
           "(ISCWSA Collision Avoidance work group; Sawaryn et al., SPE Drilling & Completion "
           "2019)";
}

std::string independent_sigma_line() {
    return "sigma combination: independent wells, sigma_S^2 = PCR_ref^2 + PCR_off^2";
}

std::string clearance_covariance_line() {
    return "covariance: 1 sigma NEV; offset covariance at the closest point as if it "
           "were a station inserted there; offset path by minimum curvature";
}

std::optional<double> parse_diameter(const std::string &text) {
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

const std::string *survey_meta(const Survey &s, const std::string &key) {
    for (const auto &[k, v] : s.metadata)
        if (k == key)
            return &v;
    return nullptr;
}

double meta_number(const Survey &s, const std::string &key, bool required) {
    const std::string *v = survey_meta(s, key);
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

Vec3 survey_slot(const Survey &s) {
    return {meta_number(s, "slot_north_m", true), meta_number(s, "slot_east_m", true),
            meta_number(s, "slot_tvd_m", false)};
}

double hole_diameter(const Survey &s, const std::string &path, const std::string &cli_diameter,
                     const char *option, std::string *source) {
    if (!cli_diameter.empty()) {
        const auto d = parse_diameter(cli_diameter);
        if (!d)
            throw InputError({option, 0, 0, ""},
                             "\"" + cli_diameter +
                                 "\" is not a diameter; expected e.g. 8.5in, 216mm, 0.2159m");
        check_range(option, *d, kHoleDiameter);
        if (source)
            *source = option;
        return *d;
    }
    const std::string *v = survey_meta(s, "hole_diameter");
    if (!v)
        throw InputError({path, 0, 0, "hole_diameter"},
                         std::string("no hole diameter: expected metadata '# hole_diameter: "
                                     "8.5in' or ") +
                             option);
    const auto d = parse_diameter(*v);
    if (!d)
        throw InputError({path, 0, 0, "hole_diameter"},
                         "metadata 'hole_diameter' = \"" + *v +
                             "\"; expected a length with unit, e.g. 8.5in, 216mm, 0.2159m");
    if (const std::string p = range_problem(*d, kHoleDiameter); !p.empty())
        throw InputError({path, 0, 0, "hole_diameter"}, "metadata 'hole_diameter': " + p);
    if (source)
        *source = "metadata";
    return *d;
}

std::vector<std::string> expand_offsets(const std::vector<std::string> &args) {
    namespace fs = std::filesystem;
    std::vector<std::string> out;
    for (const auto &a : args) {
        std::error_code ec;
        if (fs::is_directory(a, ec)) {
            std::vector<std::string> files;
            for (const auto &e : fs::directory_iterator(a))
                if (e.is_regular_file() && e.path().extension() == ".csv")
                    files.push_back(e.path().string());
            std::sort(files.begin(), files.end());
            if (files.empty())
                throw InputError({a, 0, 0, ""}, "folder holds no .csv survey; expected offsets");
            out.insert(out.end(), files.begin(), files.end());
        } else if (a.find_first_of("*?[") != std::string::npos) {
            glob_t g{};
            const int rc = ::glob(a.c_str(), 0, nullptr, &g);
            std::vector<std::string> files;
            if (rc == 0)
                for (std::size_t i = 0; i < g.gl_pathc; ++i)
                    files.emplace_back(g.gl_pathv[i]);
            globfree(&g);
            if (files.empty())
                throw InputError({a, 0, 0, ""}, "pattern matches no file; expected offsets");
            std::sort(files.begin(), files.end());
            out.insert(out.end(), files.begin(), files.end());
        } else {
            out.push_back(a);
        }
    }
    return out;
}

LoadedWell load_clearance_well(const std::string &path, const ToolModel &model,
                               const WellOptions &well, const std::string &cli_diameter,
                               const char *diameter_option, std::istream &stdin_stream) {
    LoadedWell lw;
    io::SurveyReadResult read = io::read_survey_csv_file(path, stdin_stream, well.read_options());
    for (auto &w : read.warnings)
        lw.warnings.push_back(w);
    const Survey &s = read.survey;
    const Vec3 slot = survey_slot(s);
    const double diameter =
        hole_diameter(s, path, cli_diameter, diameter_option, &lw.diameter_source);
    PreparedWell pw = prepare_well(model, s, well.parameters(), PositionMethod::MinimumCurvature);
    for (auto &w : pw.warnings)
        lw.warnings.push_back(std::move(w));
    lw.well = std::make_unique<ClearanceWell>(path, model, std::move(pw), well.time_base(), slot,
                                              diameter);
    return lw;
}

} // namespace eou::cli
