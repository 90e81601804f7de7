// Survey program files: see program_yaml.hpp and docs/survey-program.md §3.
#include "eou/io/program_yaml.hpp"

#include "eou/io/table.hpp"
#include "eou/io/yaml_document.hpp"
#include "eou/units.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace eou::io {

namespace {

struct Reader {
    std::string name, base;

    SourceLocation at(const YAML::Node& n, const std::string& field = "") const {
        const auto m = n.Mark();
        return {name, m.is_null() ? 0 : m.line + 1, m.is_null() ? 0 : m.column + 1, field};
    }
    [[noreturn]] void fail(const YAML::Node& n, const std::string& msg) const {
        throw InputError(at(n), msg);
    }

    std::string text(const YAML::Node& n, const std::string& key) const {
        if (!n.IsScalar()) fail(n, key + ": expected a text value");
        return n.as<std::string>();
    }
    double number(const YAML::Node& n, const std::string& key) const {
        if (!n.IsScalar()) fail(n, key + ": expected a number");
        const std::string s = n.as<std::string>();
        double v = 0;
        try {
            std::size_t pos = 0;
            v = std::stod(s, &pos);
            if (pos != s.size()) throw std::invalid_argument(s);
        } catch (const std::exception&) {
            fail(n, key + ": cannot parse \"" + s + "\" as a number");
        }
        if (!std::isfinite(v)) fail(n, key + " = " + s + "; expected a finite number");
        return v;
    }
    std::string path(const YAML::Node& n, const std::string& key) const {
        const std::string p = text(n, key);
        if (p.empty()) fail(n, key + ": expected a file path");
        if (p == "-" || base.empty() || std::filesystem::path(p).is_absolute()) return p;
        return (std::filesystem::path(base) / p).lexically_normal().string();
    }

    void well(const YAML::Node& n, WellParameters& w) const {
        if (!n.IsMap()) fail(n, "well: expected a mapping of well parameters (latitude_deg, ...)");
        for (const auto& kv : n) {
            const std::string k = text(kv.first, "well key");
            const YAML::Node& v = kv.second;
            const std::string key = "well." + k;
            if (k == "latitude_deg") w.latitude = number(v, key) * units::kDeg;
            else if (k == "longitude_deg") w.longitude = number(v, key) * units::kDeg;
            else if (k == "altitude_m") w.altitude = number(v, key);
            else if (k == "gravity_mps2") w.gravity = number(v, key);
            else if (k == "btotal_nT") w.btotal = number(v, key);
            else if (k == "dip_deg") w.dip = number(v, key) * units::kDeg;
            else if (k == "declination_deg") w.declination = number(v, key) * units::kDeg;
            else if (k == "convergence_deg") w.convergence = number(v, key) * units::kDeg;
            else if (k == "vertical_inc_limit_deg") w.vertical_inc_limit = number(v, key) * units::kDeg;
            else
                fail(kv.first, "unknown key '" + key + "'; expected latitude_deg, longitude_deg, "
                               "altitude_m, gravity_mps2, btotal_nT, dip_deg, declination_deg, "
                               "convergence_deg or vertical_inc_limit_deg");
        }
    }

    void tie_on(const YAML::Node& n, TieOn& t) const {
        if (!n.IsMap()) fail(n, "tie_on: expected a mapping (north_m, east_m, tvd_m, cov_m2)");
        for (const auto& kv : n) {
            const std::string k = text(kv.first, "tie_on key");
            const YAML::Node& v = kv.second;
            if (k == "north_m") t.north = number(v, "tie_on.north_m");
            else if (k == "east_m") t.east = number(v, "tie_on.east_m");
            else if (k == "tvd_m") t.tvd = number(v, "tie_on.tvd_m");
            else if (k == "cov_m2") {
                if (!v.IsSequence() || v.size() != 6)
                    fail(v, "tie_on.cov_m2: expected six numbers [nn, ee, vv, ne, nv, ev] "
                            "(1-sigma covariance of the tie-on position, m2)");
                double c[6];
                for (std::size_t i = 0; i < 6; ++i) c[i] = number(v[i], "tie_on.cov_m2");
                t.cov = {c[0], c[1], c[2], c[3], c[4], c[5]};
                // A covariance: non-negative variances, |correlation| <= 1 (with rounding).
                const double tol = 1e-12;
                auto corr_ok = [&](double cxy, double a, double b) {
                    return cxy * cxy <= a * b * (1 + tol) + tol * tol;
                };
                if (!(c[0] >= 0 && c[1] >= 0 && c[2] >= 0) || !corr_ok(c[3], c[0], c[1]) ||
                    !corr_ok(c[4], c[0], c[2]) || !corr_ok(c[5], c[1], c[2]))
                    fail(v, "tie_on.cov_m2 is not a covariance (variances must be >= 0 and each "
                            "covariance at most the product of the standard deviations)");
                t.has_cov = true;
            } else
                fail(kv.first, "unknown key 'tie_on." + k + "'; expected north_m, east_m, tvd_m "
                               "or cov_m2");
        }
    }

    ProgramLegSpec leg(const YAML::Node& n, std::size_t i) const {
        const std::string where = "legs[" + std::to_string(i) + "]";
        if (!n.IsMap()) fail(n, where + ": expected {model: FILE, to_md: MD or end}");
        ProgramLegSpec l;
        l.where = at(n, where);
        bool have_model = false, have_to = false;
        for (const auto& kv : n) {
            const std::string k = text(kv.first, where + " key");
            if (k == "model") {
                l.model = path(kv.second, where + ".model");
                have_model = true;
            } else if (k == "to_md") {
                have_to = true;
                if (kv.second.IsScalar() && kv.second.as<std::string>() == "end") l.to_md.reset();
                else {
                    l.to_md = number(kv.second, where + ".to_md");
                    if (!(*l.to_md > 0))
                        fail(kv.second, where + ".to_md = " + number_text(*l.to_md, 10) +
                                            "; expected a measured depth > 0 or end");
                }
            } else if (k == "name") {
                l.name = text(kv.second, where + ".name");
            } else
                fail(kv.first, "unknown key '" + where + "." + k + "'; expected model, to_md or name");
        }
        if (!have_model) fail(n, where + ": the model is missing; expected model: FILE");
        if (!have_to && l.name.empty())
            fail(n, where + ": to_md is missing; expected to_md: MD (inclusive, in the survey's "
                            "depth unit), to_md: end, or a name: that the survey's leg column uses");
        l.to_md_given = have_to;
        return l;
    }

    ProgramFile load(const YAML::Node& root) const {
        if (!root.IsMap()) fail(root, "expected a survey program: a mapping with program_format, legs, ...");
        ProgramFile p;
        p.file = name;
        bool have_format = false, have_legs = false;
        for (const auto& kv : root) {
            const std::string k = text(kv.first, "key");
            const YAML::Node& v = kv.second;
            if (k == "program_format") {
                have_format = true;
                if (!v.IsScalar() || v.as<std::string>() != "1")
                    fail(v, "program_format must be 1 (the format this version of eou reads)");
            } else if (k == "name") p.name = text(v, "name");
            else if (k == "survey") p.survey = path(v, "survey");
            else if (k == "well") well(v, p.well);
            else if (k == "tie_on") tie_on(v, p.tie_on);
            else if (k == "legs") {
                have_legs = true;
                if (!v.IsSequence() || v.size() == 0)
                    fail(v, "legs: expected a list of at least one {model: FILE, to_md: MD or end}");
                for (std::size_t i = 0; i < v.size(); ++i) p.legs.push_back(leg(v[i], i));
            } else if (k == "parent") {
                p.parent = path(v, "parent");
                p.parent_where = at(v, "parent");
            } else if (k == "kop_md") {
                p.kop_md = number(v, "kop_md");
                p.kop_where = at(v, "kop_md");
            } else
                fail(kv.first, "unknown key '" + k + "'; expected program_format, name, survey, "
                               "well, tie_on, legs, parent or kop_md");
        }
        if (!have_format) fail(root, "program_format is missing; expected program_format: 1");
        if (!have_legs) fail(root, "legs is missing; expected legs: [{model: FILE, to_md: MD or end}, ...]");
        if (p.parent.empty() != !p.kop_md)
            fail(root, p.parent.empty() ? "kop_md is given without parent; a sidetrack needs both "
                                          "(parent: PROGRAM, kop_md: MD)"
                                        : "parent is given without kop_md; a sidetrack needs both "
                                          "(parent: PROGRAM, kop_md: MD)");
        if (!p.parent.empty() && (p.tie_on.north || p.tie_on.east || p.tie_on.tvd || p.tie_on.has_cov))
            fail(root, "a sidetrack has no tie_on of its own: it starts at its parent's tie-on");
        check_program_legs(p.legs);
        return p;
    }
};

} // namespace

void check_program_legs(const std::vector<ProgramLegSpec>& legs) {
    for (std::size_t i = 0; i < legs.size(); ++i) {
        const ProgramLegSpec& l = legs[i];
        if (!l.to_md_given) continue; // placed by the survey's leg column
        if (!l.to_md && i + 1 < legs.size())
            throw InputError(l.where, "leg " + std::to_string(i + 1) + " runs to the end of the "
                                      "survey, but leg " + std::to_string(i + 2) +
                                      " follows it; expected 'end' only on the last leg");
        if (i > 0 && l.to_md && legs[i - 1].to_md_given && !(*l.to_md > *legs[i - 1].to_md))
            throw InputError(l.where, "leg " + std::to_string(i + 1) + " ends at MD " +
                                          number_text(*l.to_md, 10) + ", not below leg " +
                                          std::to_string(i) + " (MD " +
                                          number_text(*legs[i - 1].to_md, 10) +
                                          "); expected to_md strictly increasing, legs in order "
                                          "down the hole");
    }
}

ProgramFile read_program_string(const std::string& text, const std::string& name,
                                const std::string& base_dir) {
    YAML::Node root;
    try {
        root = load_yaml_document(text, name);
    } catch (const YAML::Exception& e) {
        throw InputError({name, e.mark.line + 1, e.mark.column + 1, ""}, "YAML syntax: " + e.msg);
    }
    try {
        return Reader{name, base_dir}.load(root);
    } catch (const YAML::Exception& e) {
        throw InputError({name, e.mark.line + 1, e.mark.column + 1, ""},
                         "unexpected YAML structure: " + e.msg);
    }
}

ProgramFile read_program_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError({path, 0, 0, ""}, "cannot open the survey program");
    std::ostringstream ss;
    ss << in.rdbuf();
    return read_program_string(ss.str(), path,
                               std::filesystem::path(path).parent_path().string());
}

ProgramLegSpec parse_leg_option(const std::string& text, std::size_t index) {
    ProgramLegSpec l;
    l.where = {"--leg", 0, 0, "--leg #" + std::to_string(index + 1)};
    const auto colon = text.rfind(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
        throw InputError(l.where, "--leg \"" + text + "\"; expected MODEL:TO_MD or MODEL:end");
    l.model = text.substr(0, colon);
    const std::string md = text.substr(colon + 1);
    if (md == "end") return l;
    double v = 0;
    try {
        std::size_t pos = 0;
        v = std::stod(md, &pos);
        if (pos != md.size()) throw std::invalid_argument(md);
    } catch (const std::exception&) {
        throw InputError(l.where, "--leg \"" + text + "\": cannot parse \"" + md +
                                      "\" as a measured depth; expected MODEL:TO_MD or MODEL:end");
    }
    if (!(v > 0) || !std::isfinite(v))
        throw InputError(l.where, "--leg \"" + text + "\": to_md must be a measured depth > 0");
    l.to_md = v;
    return l;
}

} // namespace eou::io
