// ISCWSA JSON reader/writer (iscwsa_json.hpp). nlohmann::json keeps no positions, so a small
// scanner over the text finds the line of each term object and key for messages.
#include "eou/io/iscwsa_json.hpp"
#include "eou/io/model_terms.hpp"

#include "eou/formula.hpp"
#include "eou/model_hash.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace eou::io {

namespace {

using nlohmann::json;
using ojson = nlohmann::ordered_json;

// Offsets of the objects of the array under the top-level key `"terms"`, and line lookup.
class TextIndex {
public:
    explicit TextIndex(const std::string& text) : text_(text) {
        for (std::size_t i = 0; i < text.size(); ++i)
            if (text[i] == '\n') newlines_.push_back(i);
        scan_terms();
    }
    std::pair<int, int> line_col(std::size_t offset) const {
        std::size_t line = 0;
        while (line < newlines_.size() && newlines_[line] < offset) ++line;
        const std::size_t start = line == 0 ? 0 : newlines_[line - 1] + 1;
        return {static_cast<int>(line + 1), static_cast<int>(offset - start + 1)};
    }
    // Offset of `"key"` inside [from, to), or `from`.
    std::size_t key_offset(const std::string& key, std::size_t from, std::size_t to) const {
        const std::string needle = "\"" + key + "\"";
        const std::size_t p = text_.find(needle, from);
        return (p == std::string::npos || p >= to) ? from : p;
    }
    std::pair<std::size_t, std::size_t> term_span(std::size_t i) const {
        if (i < terms_.size()) return terms_[i];
        return {0, text_.size()};
    }
    std::pair<std::size_t, std::size_t> section(const std::string& key) const {
        const std::size_t p = text_.find("\"" + key + "\"");
        if (p == std::string::npos) return {0, text_.size()};
        return {p, text_.size()};
    }

private:
    void scan_terms() {
        const std::size_t p = text_.find("\"terms\"");
        if (p == std::string::npos) return;
        std::size_t i = text_.find('[', p);
        if (i == std::string::npos) return;
        int depth = 0;
        bool in_str = false;
        std::size_t start = 0;
        for (; i < text_.size(); ++i) {
            const char c = text_[i];
            if (in_str) {
                if (c == '\\') ++i;
                else if (c == '"') in_str = false;
                continue;
            }
            if (c == '"') in_str = true;
            else if (c == '[' || c == '{') {
                ++depth;
                if (c == '{' && depth == 2) start = i;
            } else if (c == ']' || c == '}') {
                if (c == '}' && depth == 2) terms_.push_back({start, i + 1});
                if (--depth == 0) break;
            }
        }
    }
    const std::string& text_;
    std::vector<std::size_t> newlines_;
    std::vector<std::pair<std::size_t, std::size_t>> terms_;
};

std::string fmt_g(double v) {
    char buf[64];
    for (int prec : {15, 16, 17}) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

// Values the writer fills in for schema-required fields the model leaves empty.
const char* const kPlaceholderComment = "written by eou";
const char* const kPlaceholder = "unspecified";

// Built-in weightings that the JSON reader takes by name (no point formula exists).
std::optional<Weighting> mapped_by_name(const std::string& name) {
    static const std::map<std::string, Weighting> k = {
        {"XCLA", Weighting::XCLA},         {"XCLH", Weighting::XCLH},
        {"GXY-GD", Weighting::GXY_GD},     {"GXY-GRW", Weighting::GXY_GRW},
        {"GXYZ-GD", Weighting::GXYZ_GD},   {"GXYZ-GRW", Weighting::GXYZ_GRW},
        {"GZ-GD", Weighting::GZ_GD},       {"GZ-GRW", Weighting::GZ_GRW},
    };
    auto it = k.find(name);
    if (it == k.end()) return std::nullopt;
    return it->second;
}

class Reader {
public:
    Reader(const std::string& text, std::string name) : text_(text), name_(std::move(name)), idx_(text) {}

    SourceLocation at(std::size_t offset, std::string field = {}) const {
        auto [l, c] = idx_.line_col(offset);
        return {name_, l, c, std::move(field)};
    }
    [[noreturn]] void fail(std::size_t offset, const std::string& msg) const { throw InputError(at(offset), msg); }

    ToolModel read() {
        json root;
        try {
            root = json::parse(text_);
        } catch (const json::parse_error& e) {
            const std::size_t off = e.byte > 0 ? e.byte - 1 : 0;
            std::string what = e.what();
            const auto p = what.find("syntax error");
            fail(std::min(off, text_.size()), "JSON syntax error: " + (p == std::string::npos ? what : what.substr(p)));
        }
        if (!root.is_object()) fail(0, "an ISCWSA JSON model must be an object with metadata, parameters and terms");
        ToolModel m;
        m.file = name_;
        for (const char* k : {"metadata", "parameters", "terms"})
            if (!root.contains(k)) fail(0, std::string("missing top-level '") + k + "' (ISCWSA error-model schema draft.json)");
        for (auto it = root.begin(); it != root.end(); ++it) {
            static const std::set<std::string> known = {"$schema", "metadata", "parameters", "terms", "hash_function", "hash_value"};
            if (!known.count(it.key()) && it.key().rfind("x_", 0) != 0)
                fail(idx_.key_offset(it.key(), 0, text_.size()), "unknown top-level key '" + it.key() + "'; expected $schema, metadata, parameters, terms, hash_function, hash_value (or x_* extensions)");
        }
        read_metadata(root["metadata"], m);
        m.parameters.first_station_full_interval = m.info.framework == Framework::Rev5;
        read_parameters(root["parameters"], m);
        if (root.contains("x_eou_parameters")) read_eou_parameters(root["x_eou_parameters"], m);
        const json& terms = root["terms"];
        const auto tsec = idx_.section("terms");
        if (!terms.is_array() || terms.empty()) fail(tsec.first, "'terms' must be a non-empty array of error terms");
        std::set<std::string> names;
        for (std::size_t i = 0; i < terms.size(); ++i) {
            ErrorTerm t = read_term(terms[i], i, m);
            if (!names.insert(t.code).second)
                fail(idx_.term_span(i).first, "duplicate term name '" + t.code + "'; names must be unique within a model");
            m.terms.push_back(std::move(t));
        }
        m.load_warnings = warnings_;
        return m;
    }

private:
    std::string get_str(const json& o, const char* key, std::size_t from, std::size_t to, bool required, const std::string& ctx) const {
        if (!o.contains(key) || o[key].is_null()) {
            if (required) fail(from, ctx + ": missing '" + key + "'");
            return {};
        }
        if (!o[key].is_string()) fail(idx_.key_offset(key, from, to), ctx + "." + key + " must be a string");
        return o[key].get<std::string>();
    }

    void read_metadata(const json& md, ToolModel& m) {
        const auto [from, to] = idx_.section("metadata");
        if (!md.is_object()) fail(from, "'metadata' must be an object");
        ModelInfo& info = m.info;
        info.id = get_str(md, "model_id", from, to, true, "metadata");
        info.short_name = get_str(md, "short_name", from, to, true, "metadata");
        info.long_name = get_str(md, "long_name", from, to, false, "metadata");
        info.revision_date = get_str(md, "revision_date", from, to, false, "metadata");
        info.source = get_str(md, "source", from, to, false, "metadata");
        info.application = get_str(md, "application", from, to, false, "metadata");
        info.notes = get_str(md, "revision_comment", from, to, false, "metadata");
        info.tool_type = get_str(md, "tool_type", from, to, false, "metadata");
        if (info.notes == kPlaceholderComment) info.notes.clear();
        if (info.source == kPlaceholder) info.source.clear();
        if (info.application == kPlaceholder) info.application.clear();
        if (md.contains("revision_number")) {
            const json& r = md["revision_number"];
            if (r.is_number()) info.revision = r.is_number_integer() ? std::to_string(r.get<long long>()) : fmt_g(r.get<double>());
            else if (r.is_string()) info.revision = r.get<std::string>();
            else fail(idx_.key_offset("revision_number", from, to), "metadata.revision_number must be a number");
        }
        if (!info.tool_type.empty() && info.tool_type != "Magnetic" && info.tool_type != "Gyroscopic" && info.tool_type != "Inertial" && info.tool_type != "Unknown")
            fail(idx_.key_offset("tool_type", from, to), "metadata.tool_type = \"" + info.tool_type + "\"; expected Magnetic, Gyroscopic, Inertial or Unknown");
        info.framework_name = get_str(md, "framework", from, to, false, "metadata");
        static const std::set<std::string> fws = {"ISCWSA Rev5", "ISCWSA Rev4", "ISCWSA Rev3", "ISCWSA Rev2", "ISCWSA Rev1", "ISCWSA Rev0", "Cone", "Wolff and de Wardt", "Other"};
        if (info.framework_name.empty()) info.framework_name = "Other";
        if (!fws.count(info.framework_name))
            fail(idx_.key_offset("framework", from, to), "metadata.framework = \"" + info.framework_name + "\"; expected one of the schema's frameworks (ISCWSA Rev5, ISCWSA Rev4, ..., Other)");
        info.framework = info.framework_name == "ISCWSA Rev5" ? Framework::Rev5 : info.framework_name == "ISCWSA Rev4" ? Framework::Rev4 : Framework::Other;
    }

    void read_parameters(const json& p, ToolModel& m) {
        const auto [from, to] = idx_.section("parameters");
        if (!p.is_object()) fail(from, "'parameters' must be an object {inc_min, inc_max}");
        for (auto it = p.begin(); it != p.end(); ++it) {
            if (it.key() != "inc_min" && it.key() != "inc_max")
                fail(idx_.key_offset(it.key(), from, to), "unknown key parameters." + it.key() + "; expected inc_min, inc_max (integer degrees)");
            if (!it.value().is_number()) fail(idx_.key_offset(it.key(), from, to), "parameters." + it.key() + " must be a number of degrees");
            const double v = it.value().get<double>();
            if (v < 0 || v > 180) fail(idx_.key_offset(it.key(), from, to), "parameters." + it.key() + " = " + fmt_g(v) + "; expected 0..180 deg");
            (it.key() == "inc_min" ? m.parameters.inc_min : m.parameters.inc_max) = v * units::kDeg;
        }
        if (m.parameters.inc_min > m.parameters.inc_max) fail(from, "parameters: inc_min > inc_max");
    }

    double num(const json& o, const char* key, std::size_t from, std::size_t to, const std::string& ctx) const {
        if (!o[key].is_number()) fail(idx_.key_offset(key, from, to), ctx + "." + key + " must be a number");
        return o[key].get<double>();
    }

    void read_eou_parameters(const json& p, ToolModel& m) {
        const auto [from, to] = idx_.section("x_eou_parameters");
        if (!p.is_object()) fail(from, "x_eou_parameters must be an object");
        ModelParameters& mp = m.parameters;
        const std::string c = "x_eou_parameters";
        std::map<std::string, double*> dbl = {
            {"vertical_inc_limit", &mp.vertical_inc_limit}, {"xcl_tortuosity", &mp.xcl_tortuosity},
            {"xcl_prev_vertical_limit", &mp.xcl_prev_vertical_limit},
            {"misalignment_min_course_length", &mp.misalignment_min_course_length},
            {"noise_reduction_factor", &mp.noise_reduction_factor}, {"earth_rate", &mp.earth_rate},
            {"inc_min", &mp.inc_min}, {"inc_max", &mp.inc_max}};
        std::map<std::string, std::optional<double>*> opt = {
            {"latitude", &mp.well.latitude}, {"gravity", &mp.well.gravity}, {"btotal", &mp.well.btotal},
            {"dip", &mp.well.dip}, {"declination", &mp.well.declination}, {"convergence", &mp.well.convergence}};
        for (auto it = p.begin(); it != p.end(); ++it) {
            const std::string& k = it.key();
            if (dbl.count(k)) *dbl[k] = num(p, k.c_str(), from, to, c);
            else if (opt.count(k)) *opt[k] = num(p, k.c_str(), from, to, c);
            else if (k == "first_station_full_interval") {
                if (!it.value().is_boolean()) fail(idx_.key_offset(k, from, to), c + "." + k + " must be true or false");
                mp.first_station_full_interval = it.value().get<bool>();
            } else if (k == "xcla_angle_form") {
                const std::string v = it.value().is_string() ? it.value().get<std::string>() : "";
                if (v == "sin_abs") mp.xcla_angle_form = XclaAngleForm::SinAbs;
                else if (v == "abs") mp.xcla_angle_form = XclaAngleForm::Abs;
                else fail(idx_.key_offset(k, from, to), c + ".xcla_angle_form: expected sin_abs or abs");
            } else if (k == "gyro") {
                read_eou_gyro(it.value(), mp, from, to);
            } else fail(idx_.key_offset(k, from, to), "unknown key " + c + "." + k);
        }
    }

    void read_eou_gyro(const json& g, ModelParameters& mp, std::size_t from, std::size_t to) {
        if (!g.is_object()) fail(from, "x_eou_parameters.gyro must be an object");
        mp.has_gyro = true;
        GyroParameters& gp = mp.gyro;
        auto choice = [&](const char* key, std::initializer_list<const char*> opts) -> int {
            const std::string v = g[key].is_string() ? g[key].get<std::string>() : "";
            int i = 0;
            for (const char* o : opts) { if (v == o) return i; ++i; }
            fail(idx_.key_offset(key, from, to), std::string("x_eou_parameters.gyro.") + key + ": unexpected value \"" + v + "\"");
        };
        for (auto it = g.begin(); it != g.end(); ++it) {
            const std::string& k = it.key();
            const char* kc = k.c_str();
            if (k == "configuration") gp.configuration = static_cast<GyroConfiguration>(choice(kc, {"xy", "xyz", "z"}));
            else if (k == "mode") gp.mode = static_cast<GyroMode>(choice(kc, {"stationary", "continuous", "hybrid"}));
            else if (k == "initialisation") gp.initialisation = static_cast<GyroInitialisation>(choice(kc, {"stationary", "external"}));
            else if (k == "random_walk_propagation") gp.random_walk_propagation = static_cast<RandomWalkPropagation>(choice(kc, {"spe90408", "exact"}));
            else if (k == "static_end_inc") gp.static_end_inc = num(g, kc, from, to, "gyro");
            else if (k == "init_inc") gp.init_inc = num(g, kc, from, to, "gyro");
            else if (k == "continuous_end_inc") gp.continuous_end_inc = num(g, kc, from, to, "gyro");
            else if (k == "stop_time") gp.stop_time = num(g, kc, from, to, "gyro");
            else if (k == "running_speed") gp.running_speed = num(g, kc, from, to, "gyro");
            else if (k == "station_time") gp.station_time = num(g, kc, from, to, "gyro");
            else if (k == "min_distance_between_inits") gp.min_distance_between_inits = num(g, kc, from, to, "gyro");
            else fail(idx_.key_offset(k, from, to), "unknown key x_eou_parameters.gyro." + k);
        }
    }

    ErrorTerm read_term(const json& o, std::size_t i, ToolModel& m) {
        // Not a structured binding: clang 14 cannot capture those in the lambdas below.
        const auto span = idx_.term_span(i);
        const std::size_t from = span.first, to = span.second;
        if (!o.is_object()) fail(from, "term #" + std::to_string(i + 1) + " must be an object");
        ErrorTerm t;
        t.where = at(from);
        t.code = get_str(o, "name", from, to, true, "term #" + std::to_string(i + 1));
        if (t.code.empty()) fail(idx_.key_offset("name", from, to), "term name must not be empty");
        const std::string tc = "term " + t.code;
        static const std::set<std::string> known = {"uuid", "name", "value", "units", "depth_factor", "inclination_factor", "azimuth_factor", "propagation_mode", "depth_formula", "inclination_formula", "azimuth_formula", "north_singularity", "east_singularity", "vertical_singularity", "hash_value"};
        for (auto it = o.begin(); it != o.end(); ++it)
            if (!known.count(it.key()) && it.key().rfind("x_", 0) != 0)
                fail(idx_.key_offset(it.key(), from, to), tc + ": unknown key '" + it.key() + "' (schema error_term.json; extensions must start with x_)");
        t.description = get_str(o, "x_eou_description", from, to, false, tc);

        // Magnitude and unit.
        if (!o.contains("value")) fail(from, tc + ": missing 'value' (1-sigma magnitude)");
        t.magnitude_input = num(o, "value", from, to, tc);
        t.unit = get_str(o, "units", from, to, true, tc);
        const std::size_t uoff = idx_.key_offset("units", from, to);
        std::optional<UnitInfo> info = find_unit(t.unit);
        if (!info && t.unit == "deg/nT") {
            // The schema enum spells the DBH unit deg/nT; the quantity is deg x nT (docs/error-model.md §3.3).
            info = find_unit("deg.nT");
            warnings_.push_back(format_location(at(uoff)) + ": [ambiguous-unit] " + tc + ": unit 'deg/nT' read as deg.nT (degree x nanotesla, the DBH magnitude)");
            t.unit = "deg.nT";
        }
        if (!info) fail(uoff, tc + ": unknown unit \"" + t.unit + "\"; expected one of the schema units (m, 1/m, nT, m/s2, deg, deg/nT, deg/hr, rad) or an eou unit (docs/ipm-yaml.md §6: -, deg.nT, deg/sqrt(hr), ...)");
        t.magnitude = t.magnitude_input * info->to_internal;
        if (t.magnitude < 0) fail(idx_.key_offset("value", from, to), tc + ": value = " + fmt_g(t.magnitude_input) + "; a 1-sigma magnitude must be >= 0");

        // Propagation.
        const std::string pm = get_str(o, "propagation_mode", from, to, true, tc);
        if (pm == "Random") t.propagation = Propagation::Random;
        else if (pm == "Systematic") t.propagation = Propagation::Systematic;
        else if (pm == "Well") t.propagation = Propagation::Well;
        else if (pm == "Global") t.propagation = Propagation::Global;
        else fail(idx_.key_offset("propagation_mode", from, to), tc + ".propagation_mode = \"" + pm + "\"; expected Random, Systematic, Well or Global");

        // Weighting.
        std::optional<Weighting> builtin;
        const std::string eouw = get_str(o, "x_eou_weighting", from, to, false, tc);
        if (!eouw.empty()) {
            builtin = find_weighting(eouw);
            if (!builtin) fail(idx_.key_offset("x_eou_weighting", from, to), tc + ": x_eou_weighting = \"" + eouw + "\" is not a built-in weighting (docs/ipm-yaml.md §5.1)");
        } else {
            builtin = mapped_by_name(t.code);
            if (!builtin) builtin = mapped_by_name(get_str(o, "x_owsg_weight_function", from, to, false, tc));
            if (builtin)
                warnings_.push_back(format_location(at(from)) + ": [mapped-builtin] " + tc + ": not a point formula; mapped by name to built-in weighting " + std::string(weighting_name(*builtin)) + " (JSON formulas not used)");
        }
        auto formula_text = [&](const char* key, bool required) -> std::string {
            if (!o.contains(key) || o[key].is_null()) {
                if (required) fail(from, tc + ": missing '" + key + "'");
                return "0";
            }
            if (!o[key].is_string() || o[key].get<std::string>().empty())
                fail(idx_.key_offset(key, from, to), tc + "." + key + " must be a non-empty string (or null for singularities)");
            return o[key].get<std::string>();
        };
        if (builtin) {
            t.weighting = *builtin;
            set_builtin_recurrence(t);
            if (builtin_recurrence(t.weighting)) m.parameters.has_gyro = true;
            if (const auto want = dimension_conflict(t.weighting, info->dimension))
                fail(uoff, tc + ": unit \"" + t.unit + "\" is a " + std::string(dimension_name(info->dimension)) + " but built-in " + std::string(weighting_name(t.weighting)) + " needs a " + std::string(dimension_name(*want)));
        } else {
            t.weighting = Weighting::Formula;
            FormulaVariables probe;
            auto parse = [&](const char* key, bool required, std::string& dst) {
                dst = formula_text(key, required);
                Formula f(dst, &probe, at(idx_.key_offset(key, from, to), key));
                (void)f;
            };
            parse("depth_formula", true, t.formula.depth);
            parse("inclination_formula", true, t.formula.inclination);
            parse("azimuth_formula", true, t.formula.azimuth);
            const bool sing = (o.contains("north_singularity") && !o["north_singularity"].is_null()) ||
                              (o.contains("east_singularity") && !o["east_singularity"].is_null()) ||
                              (o.contains("vertical_singularity") && !o["vertical_singularity"].is_null());
            if (sing) {
                t.formula.has_singular = true;
                parse("north_singularity", false, t.formula.north);
                parse("east_singularity", false, t.formula.east);
                parse("vertical_singularity", false, t.formula.vertical);
            } else {
                Formula az(t.formula.azimuth, &probe, t.where);
                if (az.uses_sin_inc_division())
                    warnings_.push_back(format_location(at(idx_.key_offset("azimuth_formula", from, to))) + ": [no-singular] " + tc + ": the azimuth formula divides by sin(Inc) but all singularities are null; vertical stations contribute 0");
            }
        }
        if (o.contains("x_eou_enabled")) t.enabled = o["x_eou_enabled"].is_boolean() ? o["x_eou_enabled"].get<bool>() : true;
        if (o.contains("x_eou_replaced_by_filter") && o["x_eou_replaced_by_filter"].is_boolean()) t.replaced_by_filter = o["x_eou_replaced_by_filter"].get<bool>();
        if (o.contains("x_eou_carry")) {
            const std::string c = o["x_eou_carry"].is_string() ? o["x_eou_carry"].get<std::string>() : "";
            if (c == "none") t.carry = Carry::None;
            else if (c == "freeze_above_max") t.carry = Carry::FreezeAboveMax;
            else if (c == "init_only") t.carry = Carry::InitOnly;
            else fail(idx_.key_offset("x_eou_carry", from, to), tc + ".x_eou_carry: expected none, freeze_above_max or init_only");
        }
        if (o.contains("x_eou_active_inc")) {
            const json& a = o["x_eou_active_inc"];
            if (!a.is_object()) fail(idx_.key_offset("x_eou_active_inc", from, to), tc + ".x_eou_active_inc must be {min, max} in rad");
            if (a.contains("min")) t.active_inc_min = num(a, "min", from, to, tc + ".x_eou_active_inc");
            if (a.contains("max")) t.active_inc_max = num(a, "max", from, to, tc + ".x_eou_active_inc");
        }
        return t;
    }

    const std::string& text_;
    std::string name_;
    TextIndex idx_;
    std::vector<std::string> warnings_;
};

std::string uuid_from(const std::string& seed) {
    std::string h = sha256_hex(seed);
    return h.substr(0, 8) + "-" + h.substr(8, 4) + "-" + h.substr(12, 4) + "-" + h.substr(16, 4) + "-" + h.substr(20, 12);
}

const char* propagation_word(Propagation p) {
    switch (p) {
    case Propagation::Random: return "Random";
    case Propagation::Systematic: return "Systematic";
    case Propagation::Well: return "Well";
    case Propagation::Global: return "Global";
    }
    return "Systematic";
}

} // namespace

std::optional<FormulaSpec> builtin_formula(Weighting w) {
    auto f = [](const char* d, const char* i, const char* a) { return FormulaSpec{d, i, a, false, "", "", ""}; };
    auto fs = [](const char* d, const char* i, const char* a, const char* n, const char* e, const char* v) { return FormulaSpec{d, i, a, true, n, e, v}; };
    const char* M = "Max(1, Sqrt(MisalignmentMinCourseLength / (MD - MDPrev)))";
    static const std::string x3i = std::string("Abs(Cos(Inc)) * Cos(AzT) * ") + M;
    static const std::string x3a = std::string("-(Abs(Cos(Inc)) * Sin(AzT) / Sin(Inc)) * ") + M;
    static const std::string x4i = std::string("Abs(Cos(Inc)) * Sin(AzT) * ") + M;
    static const std::string x4a = std::string("(Abs(Cos(Inc)) * Cos(AzT) / Sin(Inc)) * ") + M;
    switch (w) {
    case Weighting::DREF: return f("1", "0", "0");
    case Weighting::DSF: return f("MD", "0", "0");
    case Weighting::DST: return f("MD * TVD", "0", "0");
    case Weighting::ABXY_TI1: return f("0", "-Cos(Inc) / Gfield", "(Tan(Dip) * Cos(Inc) * Sin(AzM)) / Gfield");
    case Weighting::ABXY_TI2: return fs("0", "0", "((Tan((pi / 2) - Inc)) - Tan(Dip) * Cos(AzM)) / Gfield", "-Sin(Az) / Gfield", "Cos(Az) / Gfield", "0");
    case Weighting::ABZ: return f("0", "-Sin(Inc) / Gfield", "Tan(Dip) * Sin(Inc) * Sin(AzM) / Gfield");
    case Weighting::ASXY_TI1: return f("0", "Sin(Inc) * Cos(Inc) / Sqr(2)", "(-Tan(Dip) * Sin(Inc) * Cos(Inc) * Sin(AzM)) / Sqr(2)");
    case Weighting::ASXY_TI2: return f("0", "Sin(Inc) * Cos(Inc) / 2", "(-Tan(Dip) * Sin(Inc) * Cos(Inc) * Sin(AzM)) / 2");
    case Weighting::ASXY_TI3: return f("0", "0", "(Tan(Dip) * Sin(Inc) * Cos(AzM) - Cos(Inc)) / 2");
    case Weighting::ASZ: return f("0", "-Sin(Inc) * Cos(Inc)", "Tan(Dip) * Sin(Inc) * Cos(Inc) * Sin(AzM)");
    case Weighting::MBXY_TI1: return f("0", "0", "-Cos(Inc) * Sin(AzM) / (BField * Cos(Dip))");
    case Weighting::MBXY_TI2: return f("0", "0", "Cos(AzM) / (BField * Cos(Dip))");
    case Weighting::MBZ: return f("0", "0", "-Sin(Inc) * Sin(AzM) / (BField * Cos(Dip))");
    case Weighting::MSXY_TI1: return f("0", "0", "Sin(Inc) * Sin(AzM) * (Tan(Dip) * Cos(Inc) + Sin(Inc) * Cos(AzM)) / Sqr(2)");
    case Weighting::MSXY_TI2: return f("0", "0", "Sin(AzM) * (Tan(Dip) * Sin(Inc) * Cos(Inc) - Cos(Inc) * Cos(Inc) * Cos(AzM) - Cos(AzM)) / 2");
    case Weighting::MSXY_TI3: return f("0", "0", "(Cos(Inc) * Cos(AzM) * Cos(AzM) - Cos(Inc) * Sin(AzM) * Sin(AzM) - Tan(Dip) * Sin(Inc) * Cos(AzM)) / 2");
    case Weighting::MSZ: return f("0", "0", "-(Sin(Inc) * Cos(AzM) + Tan(Dip) * Cos(Inc)) * Sin(Inc) * Sin(AzM)");
    case Weighting::AZ: return f("0", "0", "1");
    case Weighting::DBH: return f("0", "0", "1 / (BField * Cos(Dip))");
    case Weighting::AMIL: return f("0", "0", "Sin(Inc) * Sin(AzM) / (BField * Cos(Dip))");
    case Weighting::SAG: return f("0", "Sin(Inc)", "0");
    case Weighting::SAGE: return f("0", "(Sin(Inc))^0.25", "0");
    case Weighting::XYM1: return f("0", "Abs(Sin(Inc))", "0");
    case Weighting::XYM2: return f("0", "0", "-1");
    case Weighting::XYM3: return fs("0", "Abs(Cos(Inc)) * Cos(AzT)", "-(Abs(Cos(Inc)) * Sin(AzT)) / Sin(Inc)", "1", "0", "0");
    case Weighting::XYM4: return fs("0", "Abs(Cos(Inc)) * Sin(AzT)", "(Abs(Cos(Inc)) * Cos(AzT)) / Sin(Inc)", "0", "1", "0");
    case Weighting::XYM3E: return fs("0", x3i.c_str(), x3a.c_str(), M, "0", "0");
    case Weighting::XYM4E: return fs("0", x4i.c_str(), x4a.c_str(), "0", M, "0");
    case Weighting::GXY_B1: return f("0", "0", "Sin(AzT) / (EarthRate * Cos(Latitude) * Cos(Inc))");
    case Weighting::GXY_B2: return f("0", "0", "Cos(AzT) / (EarthRate * Cos(Latitude))");
    case Weighting::GXY_G1: return f("0", "0", "Cos(AzT) * Sin(Inc) / (EarthRate * Cos(Latitude))");
    case Weighting::GXY_G4: return f("0", "0", "Sin(AzT) * Tan(Inc) / (EarthRate * Cos(Latitude))");
    case Weighting::GXY_RN: return f("0", "0", "NoiseReductionFactor * (Sqr(1 - (Cos(AzT)) ^ 2 * (Sin(Inc)) ^ 2)) / (EarthRate * Cos(Latitude) * Cos(Inc))");
    default: return std::nullopt;
    }
}

ToolModel load_iscwsa_json_string(const std::string& text, const std::string& name) {
    Reader r(text, name);
    try {
        return r.read();
    } catch (const json::exception& e) {
        // Not a parse_error: e.g. out_of_range 406, a number that overflows a double
        // ("1E66666"), found by fuzzing. nlohmann gives no position for these.
        throw InputError({name, 0, 0, ""}, std::string("JSON: ") + e.what() +
                                               "; expected a finite number or a valid value");
    }
}

ToolModel load_iscwsa_json_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError({path, 0, 0, ""}, "cannot open model file");
    std::ostringstream ss;
    ss << in.rdbuf();
    return load_iscwsa_json_string(ss.str(), path);
}

std::string write_iscwsa_json(const ToolModel& m) {
    ojson root;
    root["$schema"] = "https://github.com/iscwsa/error-models/blob/main/schemas/draft.json";
    const std::string hash = model_hash(m);
    ojson md;
    md["schema_uuid"] = "00000000-0000-0000-0000-000000000000";
    md["model_uuid"] = uuid_from("model:" + m.info.id + ":" + hash);
    md["model_id"] = m.info.id.empty() ? std::string("unnamed") : m.info.id;
    md["short_name"] = m.info.short_name.empty() ? md["model_id"].get<std::string>() : m.info.short_name;
    md["long_name"] = m.info.long_name.empty() ? md["short_name"].get<std::string>() : m.info.long_name;
    {
        char* end = nullptr;
        const double rev = std::strtod(m.info.revision.c_str(), &end);
        if (!m.info.revision.empty() && end && *end == '\0') md["revision_number"] = rev;
        else md["revision_number"] = 0;
    }
    if (!m.info.revision_date.empty()) md["revision_date"] = m.info.revision_date;
    md["revision_comment"] = m.info.notes.empty() ? std::string(kPlaceholderComment) : m.info.notes;
    md["source"] = m.info.source.empty() ? std::string(kPlaceholder) : m.info.source;
    md["application"] = m.info.application.empty() ? std::string(kPlaceholder) : m.info.application;
    md["tool_type"] = m.info.tool_type.empty() ? std::string("Unknown") : m.info.tool_type;
    md["author"] = "eou";
    md["framework"] = m.info.framework_name.empty() ? std::string("Other") : m.info.framework_name;
    md["tags"] = ojson::array();
    root["metadata"] = md;
    const ModelParameters& p = m.parameters;
    root["parameters"] = {{"inc_min", static_cast<int>(std::lround(p.inc_min / units::kDeg))},
                          {"inc_max", static_cast<int>(std::lround(p.inc_max / units::kDeg))}};
    ojson terms = ojson::array();
    for (const ErrorTerm& t : m.terms) {
        ojson o;
        o["uuid"] = uuid_from("term:" + m.info.id + ":" + t.code);
        o["name"] = t.code;
        if (!t.description.empty()) o["x_eou_description"] = t.description;
        if (t.unit.empty()) {
            o["value"] = t.magnitude;
            const auto dim = weighting_dimension(t.weighting);
            o["units"] = std::string(internal_unit_name(dim ? *dim : Dimension::Dimensionless));
        } else {
            o["value"] = t.magnitude_input;
            o["units"] = t.unit;
        }
        std::optional<FormulaSpec> fs;
        if (t.weighting == Weighting::Formula) fs = t.formula;
        else fs = builtin_formula(t.weighting);
        const FormulaSpec f = fs ? *fs : FormulaSpec{"0", "0", "0", false, "", "", ""};
        auto nz = [](const std::string& s) { return s.empty() || s == "0" ? 0 : 1; };
        o["depth_factor"] = nz(f.depth);
        o["inclination_factor"] = nz(f.inclination);
        o["azimuth_factor"] = nz(f.azimuth);
        o["propagation_mode"] = propagation_word(t.propagation);
        o["depth_formula"] = f.depth.empty() ? "0" : f.depth;
        o["inclination_formula"] = f.inclination.empty() ? "0" : f.inclination;
        o["azimuth_formula"] = f.azimuth.empty() ? "0" : f.azimuth;
        auto sing = [&](const std::string& s) { return f.has_singular ? ojson(s.empty() ? "0" : s) : ojson(nullptr); };
        o["north_singularity"] = sing(f.north);
        o["east_singularity"] = sing(f.east);
        o["vertical_singularity"] = sing(f.vertical);
        o["hash_value"] = sha256_hex(canonical_term_text(t)).substr(0, 32);
        if (t.weighting != Weighting::Formula) {
            o["x_eou_weighting"] = std::string(weighting_name(t.weighting));
            if (!fs) o["x_eou_note"] = "no point-formula equivalent; the formulas above are placeholders, the weighting is x_eou_weighting";
        }
        if (t.active_inc_min || t.active_inc_max) {
            ojson a;
            if (t.active_inc_min) a["min"] = *t.active_inc_min;
            if (t.active_inc_max) a["max"] = *t.active_inc_max;
            o["x_eou_active_inc"] = a;
        }
        if (t.carry != Carry::None) o["x_eou_carry"] = t.carry == Carry::FreezeAboveMax ? "freeze_above_max" : "init_only";
        if (!t.enabled) o["x_eou_enabled"] = false;
        if (t.replaced_by_filter) o["x_eou_replaced_by_filter"] = true;
        terms.push_back(o);
    }
    root["terms"] = terms;
    ojson xp;
    xp["inc_min"] = p.inc_min;
    xp["inc_max"] = p.inc_max;
    xp["vertical_inc_limit"] = p.vertical_inc_limit;
    xp["first_station_full_interval"] = p.first_station_full_interval;
    xp["xcl_tortuosity"] = p.xcl_tortuosity;
    xp["xcla_angle_form"] = p.xcla_angle_form == XclaAngleForm::SinAbs ? "sin_abs" : "abs";
    xp["xcl_prev_vertical_limit"] = p.xcl_prev_vertical_limit;
    xp["misalignment_min_course_length"] = p.misalignment_min_course_length;
    xp["noise_reduction_factor"] = p.noise_reduction_factor;
    xp["earth_rate"] = p.earth_rate;
    auto opt = [&](const char* k, const std::optional<double>& v) { if (v) xp[k] = *v; };
    opt("latitude", p.well.latitude);
    opt("gravity", p.well.gravity);
    opt("btotal", p.well.btotal);
    opt("dip", p.well.dip);
    opt("declination", p.well.declination);
    opt("convergence", p.well.convergence);
    if (p.has_gyro) {
        const GyroParameters& g = p.gyro;
        ojson gj;
        static const char* conf[] = {"xy", "xyz", "z"};
        static const char* mode[] = {"stationary", "continuous", "hybrid"};
        static const char* init[] = {"stationary", "external"};
        static const char* rw[] = {"spe90408", "exact"};
        gj["configuration"] = conf[static_cast<int>(g.configuration)];
        gj["mode"] = mode[static_cast<int>(g.mode)];
        gj["static_end_inc"] = g.static_end_inc;
        gj["init_inc"] = g.init_inc;
        gj["continuous_end_inc"] = g.continuous_end_inc;
        if (g.running_speed) gj["running_speed"] = *g.running_speed;
        gj["stop_time"] = g.stop_time;
        if (g.station_time) gj["station_time"] = *g.station_time;
        if (g.min_distance_between_inits) gj["min_distance_between_inits"] = *g.min_distance_between_inits;
        gj["initialisation"] = init[static_cast<int>(g.initialisation)];
        gj["random_walk_propagation"] = rw[static_cast<int>(g.random_walk_propagation)];
        xp["gyro"] = gj;
    }
    root["x_eou_parameters"] = xp;
    root["hash_function"] = "eou-sha256-canonical-1";
    root["hash_value"] = hash;
    try {
        return root.dump(4) + "\n";
    } catch (const nlohmann::json::exception&) {
        // JSON text is UTF-8: a name or description with other bytes cannot be written.
        throw Error("model " + m.info.id + ": the ISCWSA JSON format cannot hold text that is not "
                    "UTF-8 (a name, description or unit of the model or a term); expected UTF-8 text");
    }
}

} // namespace eou::io
