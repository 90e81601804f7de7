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

} // namespace

std::string clearance_policy_line(const std::vector<ClearanceThreshold> &policy) {
    std::string pol = "policy:";
    for (const auto &p : policy)
        pol += " " + p.name + " if SF < " + num(p.below) + ";";
    return pol + " ok otherwise; exit 1 if any SF < " + num(io::clearance_stop(policy));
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

namespace {

bool is_offset_file(const std::string &name) {
    auto ends = [&](const std::string &tail) {
        return name.size() >= tail.size() &&
               name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
    };
    return ends(".csv") || ends(".program.yaml") || ends(".program.yml");
}

} // namespace

std::vector<std::string> expand_offsets(const std::vector<std::string> &args,
                                        std::vector<std::string> *from_pattern) {
    namespace fs = std::filesystem;
    std::vector<std::string> out;
    for (const auto &a : args) {
        std::error_code ec;
        if (fs::is_directory(a, ec)) {
            std::vector<std::string> files;
            for (const auto &e : fs::directory_iterator(a))
                if (e.is_regular_file() && is_offset_file(e.path().filename().string()))
                    files.push_back(e.path().string());
            std::sort(files.begin(), files.end());
            if (files.empty())
                throw InputError({a, 0, 0, ""}, "folder holds no .csv survey or .program.yaml "
                                                "program; expected offsets");
            out.insert(out.end(), files.begin(), files.end());
            if (from_pattern)
                from_pattern->resize(out.size(), a);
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
            if (from_pattern)
                from_pattern->resize(out.size(), a);
        } else {
            out.push_back(a);
            if (from_pattern)
                from_pattern->resize(out.size(), "");
        }
    }
    return out;
}

LoadedWell load_clearance_well(const std::string &path, const ToolModel &model,
                               const WellOptions &well, const std::string &cli_diameter,
                               const char *diameter_option, std::istream &stdin_stream,
                               const WellParameters *program_well) {
    LoadedWell lw;
    io::SurveyReadResult read = io::read_survey_csv_file(path, stdin_stream, well.read_options());
    if (program_well)
        read.survey.params.fill_from(*program_well);
    for (auto &w : read.warnings)
        lw.warnings.push_back(w);
    io::ClearanceWellInput in = io::clearance_well(read.survey, path, model, well.parameters(),
                                                   well.time_base(), cli_diameter,
                                                   diameter_option);
    for (auto &w : in.warnings)
        lw.warnings.push_back(std::move(w));
    lw.diameter_source = in.diameter_source;
    lw.well = std::move(in.well);
    return lw;
}

} // namespace eou::cli
