// compass_ipm.hpp.
#include "eou/io/text.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/model_terms.hpp"

#include "eou/formula.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/iscwsa_json.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace eou::io {

namespace {

std::vector<std::string> split_tabs(const std::string& s) {
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
        const std::size_t p = s.find('\t', start);
        out.push_back(s.substr(start, p == std::string::npos ? std::string::npos : p - start));
        if (p == std::string::npos) break;
        start = p + 1;
    }
    return out;
}

std::string shortest(double v) {
    char buf[48];
    for (int prec : {15, 16, 17}) {
        std::snprintf(buf, sizeof buf, "%.*g", prec, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

struct Row {
    int line = 0;
    std::string name, vector, tie, unit, value, formula;
    int formula_col = 0;
};

struct Pending {
    ErrorTerm term;
    std::map<char, std::string> vec; // vector letter -> formula
    std::map<char, int> vec_line;
    std::string tie, unit, value;
};

class Reader {
public:
    Reader(std::string name) : name_(std::move(name)) {}

    SourceLocation at(int line, int col = 0) const { return {name_, line, col, ""}; }
    [[noreturn]] void fail(int line, int col, const std::string& msg) const { throw InputError(at(line, col), msg); }
    void warn(int line, const std::string& tag, const std::string& msg) {
        warnings_.push_back(format_location(at(line)) + ": [" + tag + "] " + msg);
    }

    ToolModel read(const std::string& text) {
        ToolModel m;
        m.file = name_;
        m.info.framework_name = "Other";
        std::vector<Row> rows;
        std::istringstream in(text);
        LineReader lines(in, name_); // the shared line rules: '\r' and a UTF-8 BOM dropped
        std::string_view view;
        std::string raw;
        int line = 0;
        bool seen_header_row = false;
        while (lines.next(view)) {
            line = location_line(lines.line_number());
            raw.assign(view);
            const std::string t = trim(raw);
            if (t.empty()) continue;
            if (t[0] == '#') {
                header(t.substr(1), line, m);
                continue;
            }
            std::vector<std::string> f = split_tabs(raw);
            if (f.size() < 5) {
                // Not tab-separated: whitespace-split the first five fields, the rest is the formula.
                std::istringstream ws(t);
                std::vector<std::string> g;
                std::string tok;
                for (int k = 0; k < 5 && ws >> tok; ++k) g.push_back(tok);
                std::string rest;
                std::getline(ws, rest);
                if (g.size() < 5) {
                    if (lower(t).rfind("name", 0) == 0) { seen_header_row = true; continue; }
                    fail(line, 1, "expected a tab-separated row Name, Vector, Tie-on, Unit, Value[, Formula]; found " + std::to_string(f.size()) + " field(s)");
                }
                g.push_back(trim(rest));
                f = g;
                if (lower(f[0]) != "name") warn(line, "not-tab-separated", "row is not tab-separated; split on whitespace (Formula = the rest of the line)");
            }
            for (auto& s : f) s = trim(s);
            if (lower(f[0]) == "name" && lower(f[1]) == "vector") {
                if (seen_header_row) warn(line, "header-row", "second column-header row");
                seen_header_row = true;
                continue;
            }
            Row r;
            r.line = line;
            r.name = f[0];
            r.vector = f[1];
            r.tie = f[2];
            r.unit = f[3];
            r.value = f[4];
            if (f.size() > 5) {
                std::string formula = f[5];
                for (std::size_t k = 6; k < f.size(); ++k)
                    if (!f[k].empty()) formula += " " + f[k];
                r.formula = formula;
                const std::size_t p = raw.find(f[5]);
                r.formula_col = p == std::string::npos ? 0 : static_cast<int>(p) + 1;
            }
            rows.push_back(r);
        }
        if (rows.empty()) fail(line > 0 ? line : 1, 0, "no term rows (expected tab-separated rows Name, Vector, Tie-on, Unit, Value, Formula)");
        if (m.info.id.empty()) m.info.id = m.info.short_name.empty() ? std::string("unnamed") : m.info.short_name;
        if (m.info.short_name.empty()) {
            m.info.short_name = m.info.id;
            warn(1, "missing-header", "no #ShortName header line");
        }
        m.parameters.first_station_full_interval = m.info.framework == Framework::Rev5;
        apply_parameters(m);
        build_terms(rows, m);
        m.load_warnings = warnings_;
        return m;
    }

private:
    void header(const std::string& body, int line, ToolModel& m) {
        std::string key, value;
        const std::size_t tab = body.find('\t');
        if (tab != std::string::npos) {
            key = trim(body.substr(0, tab));
            value = trim(body.substr(tab + 1));
        } else {
            std::size_t p = 0;
            while (p < body.size() && !std::isspace(static_cast<unsigned char>(body[p])) && body[p] != ':') ++p;
            key = trim(body.substr(0, p));
            value = trim(body.substr(p < body.size() && body[p] == ':' ? p + 1 : p));
        }
        if (!key.empty() && key.back() == ':') key.pop_back();
        if (!value.empty() && value[0] == ':') value = trim(value.substr(1));
        const std::string k = lower(key);
        ModelInfo& i = m.info;
        auto angle = [&](double& dst) {
            char* end = nullptr;
            const double v = std::strtod(value.c_str(), &end);
            if (value.empty() || *end != '\0' || !std::isfinite(v) || v < 0 || v > 180)
                fail(line, 1, "#" + key + " = \"" + value + "\"; expected an inclination in degrees, 0..180");
            dst = v * units::kDeg;
        };
        if (k == "shortname") i.short_name = value;
        else if (k == "longname" || k == "name") i.long_name = value;
        else if (k == "description" || k == "remarks" || k == "comment") i.notes += (i.notes.empty() ? "" : "; ") + value;
        else if (k == "revision" || k == "version") i.revision = value;
        else if (k == "date" || k == "revisiondate") i.revision_date = value;
        else if (k == "source") i.source = value;
        else if (k == "application") i.application = value;
        else if (k == "id" || k == "modelid") i.id = value;
        else if (k == "tooltype") {
            if (value != "Magnetic" && value != "Gyroscopic" && value != "Inertial" && value != "Unknown")
                fail(line, 1, "#ToolType = \"" + value + "\"; expected Magnetic, Gyroscopic, Inertial or Unknown");
            i.tool_type = value;
        } else if (k == "framework") {
            i.framework_name = value;
            i.framework = value == "ISCWSA Rev5" ? Framework::Rev5 : value == "ISCWSA Rev4" ? Framework::Rev4 : Framework::Other;
        } else if (k == "incmin") angle(m.parameters.inc_min);
        else if (k == "incmax") angle(m.parameters.inc_max);
        else if (k == "x-eou-weighting" || k == "x-eou-description" || k == "x-eou-active-inc" || k == "x-eou-parameter" || k == "x-eou-carry" || k == "x-eou-replaced-by-filter") {
            std::vector<std::string> f = split_tabs(value);
            for (auto& s : f) s = trim(s);
            if (f.size() < 2) fail(line, 1, "#" + key + ": expected tab-separated fields");
            ext_.push_back({k, f, line});
        } else if (k.rfind("x-", 0) == 0) {
            // other extensions: ignored
        } else if (!k.empty() && (std::isalpha(static_cast<unsigned char>(k[0])))) {
            warn(line, "unknown-header", "header line #" + key + " is not one eou knows; ignored");
        }
    }

    struct Ext {
        std::string key;
        std::vector<std::string> f;
        int line;
    };

    double number(const std::string& s, int line, const std::string& what) const {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || *end != '\0') {
            std::string hint = s.find(',') != std::string::npos ? " (use '.' as the decimal separator)" : "";
            fail(line, 0, what + ": cannot parse \"" + s + "\" as a number" + hint);
        }
        if (!std::isfinite(v)) fail(line, 0, what + " = " + s + "; must be finite");
        return v;
    }

    void apply_parameters(ToolModel& m) {
        ModelParameters& p = m.parameters;
        for (const Ext& e : ext_) {
            if (e.key != "x-eou-parameter") continue;
            const std::string& k = e.f[0];
            const std::string& v = e.f[1];
            auto d = [&]() { return number(v, e.line, "#x-eou-parameter " + k); };
            if (k == "inc_min") p.inc_min = d();
            else if (k == "inc_max") p.inc_max = d();
            else if (k == "vertical_inc_limit") p.vertical_inc_limit = d();
            else if (k == "first_station_full_interval") p.first_station_full_interval = d() != 0;
            else if (k == "xcl_tortuosity") p.xcl_tortuosity = d();
            else if (k == "xcla_angle_form") p.xcla_angle_form = v == "abs" ? XclaAngleForm::Abs : XclaAngleForm::SinAbs;
            else if (k == "xcl_prev_vertical_limit") p.xcl_prev_vertical_limit = d();
            else if (k == "misalignment_min_course_length") p.misalignment_min_course_length = d();
            else if (k == "noise_reduction_factor") p.noise_reduction_factor = d();
            else if (k == "earth_rate") p.earth_rate = d();
            else if (k == "latitude") p.well.latitude = d();
            else if (k == "gravity") p.well.gravity = d();
            else if (k == "btotal") p.well.btotal = d();
            else if (k == "dip") p.well.dip = d();
            else if (k == "declination") p.well.declination = d();
            else if (k == "convergence") p.well.convergence = d();
            else if (k.rfind("gyro.", 0) == 0) {
                p.has_gyro = true;
                GyroParameters& g = p.gyro;
                const std::string gk = k.substr(5);
                if (gk == "configuration") g.configuration = v == "xy" ? GyroConfiguration::XY : v == "z" ? GyroConfiguration::Z : GyroConfiguration::XYZ;
                else if (gk == "mode") g.mode = v == "continuous" ? GyroMode::Continuous : v == "hybrid" ? GyroMode::Hybrid : GyroMode::Stationary;
                else if (gk == "initialisation") g.initialisation = v == "external" ? GyroInitialisation::External : GyroInitialisation::Stationary;
                else if (gk == "random_walk_propagation") g.random_walk_propagation = v == "exact" ? RandomWalkPropagation::Exact : RandomWalkPropagation::Spe90408;
                else if (gk == "static_end_inc") g.static_end_inc = d();
                else if (gk == "init_inc") g.init_inc = d();
                else if (gk == "continuous_end_inc") g.continuous_end_inc = d();
                else if (gk == "running_speed") g.running_speed = d();
                else if (gk == "stop_time") g.stop_time = d();
                else if (gk == "station_time") g.station_time = d();
                else if (gk == "min_distance_between_inits") g.min_distance_between_inits = d();
                else fail(e.line, 1, "#x-eou-parameter: unknown gyro key '" + gk + "'");
            } else fail(e.line, 1, "#x-eou-parameter: unknown key '" + k + "'");
        }
        if (p.inc_min > p.inc_max) fail(1, 0, "#IncMin > #IncMax");
    }

    void build_terms(const std::vector<Row>& rows, ToolModel& m) {
        std::map<std::string, std::string> builtin, descr;
        std::map<std::string, std::pair<std::string, std::string>> gates;
        std::map<std::string, int> ext_line;
        std::map<std::string, std::vector<const Ext*>> options; // #x-eou-carry, -replaced-by-filter
        for (const Ext& e : ext_) {
            if (e.key == "x-eou-weighting") { builtin[e.f[0]] = e.f[1]; ext_line[e.f[0]] = e.line; }
            else if (e.key == "x-eou-description") descr[e.f[0]] = e.f[1];
            else if (e.key == "x-eou-active-inc") gates[e.f[0]] = {e.f[1], e.f.size() > 2 ? e.f[2] : "-"};
            else if (e.key == "x-eou-carry" || e.key == "x-eou-replaced-by-filter") {
                options[e.f[0]].push_back(&e);
                ext_line.emplace(e.f[0], e.line);
            }
        }
        std::vector<std::string> order;
        std::map<std::string, Pending> terms;
        for (const Row& r : rows) {
            const std::string v = lower(r.vector);
            if (v.size() != 1 || std::string("ialedbjmn").find(v[0]) == std::string::npos)
                fail(r.line, 0, "term " + r.name + ": vector \"" + r.vector + "\"; expected one of i, a, l, e, d, b, j, m, n");
            const char vc = v[0];
            if (vc == 'l' || vc == 'b' || vc == 'j' || vc == 'm')
                fail(r.line, 0, "term " + r.name + ": vector '" + std::string(1, vc) + "' is not supported by eou (supported: d depth, i inclination, a azimuth, n/e north/east singular vector)");
            auto it = terms.find(r.name);
            if (it == terms.end()) {
                Pending p;
                p.term.code = r.name;
                p.term.where = at(r.line, 1);
                p.tie = r.tie;
                p.unit = r.unit;
                p.value = r.value;
                it = terms.emplace(r.name, std::move(p)).first;
                order.push_back(r.name);
            } else if (it->second.tie != r.tie || it->second.unit != r.unit || it->second.value != r.value) {
                warn(r.line, "inconsistent-rows", "term " + r.name + ": Tie-on/Unit/Value differ from its first row (line " + std::to_string(it->second.term.where.line) + "); the first row's are used");
            }
            Pending& p = it->second;
            if (p.vec.count(vc)) {
                warn(r.line, "duplicate-term", "term " + r.name + " vector '" + std::string(1, vc) + "' is defined twice (first at line " + std::to_string(p.vec_line[vc]) + "); this row is ignored");
                continue;
            }
            std::string f = r.formula;
            if (f.empty()) {
                if (builtin.find(r.name) == builtin.end())
                    warn(r.line, "empty-formula", "term " + r.name + " vector '" + std::string(1, vc) + "': empty Formula taken as 1");
                f = "1";
            }
            for (const char* bad : {"tfo", "mtf"}) {
                std::string lf = lower(f);
                std::size_t pos = lf.find(bad);
                while (pos != std::string::npos) {
                    const bool lb = pos == 0 || !(std::isalnum(static_cast<unsigned char>(lf[pos - 1])) || lf[pos - 1] == '_');
                    const bool rb = pos + 3 >= lf.size() || !(std::isalnum(static_cast<unsigned char>(lf[pos + 3])) || lf[pos + 3] == '_');
                    if (lb && rb)
                        fail(r.line, r.formula_col, "term " + r.name + ": formula uses '" + std::string(bad) + "' (toolface); eou has no toolface per station, so this term cannot be evaluated");
                    pos = lf.find(bad, pos + 1);
                }
            }
            if (builtin.find(r.name) == builtin.end()) {
                FormulaVariables probe;
                Formula check(f, &probe, at(r.line, r.formula_col));
                (void)check;
            }
            p.vec[vc] = f;
            p.vec_line[vc] = r.line;
        }
        for (const std::string& name : order) {
            Pending& p = terms[name];
            ErrorTerm& t = p.term;
            const int line = t.where.line;
            const std::string tc = "term " + name;
            const std::string tie = lower(p.tie);
            if (tie == "r") t.propagation = Propagation::Random;
            else if (tie == "s") t.propagation = Propagation::Systematic;
            else if (tie == "w") t.propagation = Propagation::Well;
            else if (tie == "g") t.propagation = Propagation::Global;
            else if (tie == "n") {
                t.enabled = false;
                warn(line, "tie-on-none", tc + ": Tie-on 'n' (none): the term is loaded disabled and never propagates");
            } else fail(line, 0, tc + ": Tie-on \"" + p.tie + "\"; expected r, s, w, g or n");
            static const std::map<std::string, std::string> codes = {{"-", "-"}, {"d", "deg"}, {"m", "m"}, {"im", "1/m"}, {"nt", "nT"}, {"dnt", "deg.nT"}};
            auto c = codes.find(lower(p.unit));
            std::string unit = c != codes.end() ? c->second : p.unit;
            auto info = find_unit(unit);
            if (!info) fail(line, 0, tc + ": unknown Unit \"" + p.unit + "\"; expected -, d, m, im, nt, dnt (or a unit of docs/ipm-yaml.md §6)");
            t.unit = unit;
            t.magnitude_input = number(p.value, line, tc + ": Value");
            t.magnitude = t.magnitude_input * info->to_internal;
            if (t.magnitude_input <= 0) warn(line, "non-positive-magnitude", tc + ": Value " + p.value + " is not a positive 1-sigma magnitude");
            if (descr.count(name)) t.description = descr[name];
            if (gates.count(name)) {
                const auto& [a, b] = gates[name];
                if (a != "-") t.active_inc_min = number(a, line, tc + " active-inc min");
                if (b != "-") t.active_inc_max = number(b, line, tc + " active-inc max");
            }
            auto bi = builtin.find(name);
            if (bi != builtin.end()) {
                auto w = find_weighting(bi->second);
                if (!w) fail(ext_line[name], 1, "#x-eou-weighting: \"" + bi->second + "\" is not a built-in weighting");
                t.weighting = *w;
                set_builtin_recurrence(t);
                if (const auto want = dimension_conflict(t.weighting, info->dimension))
                    fail(line, 0, tc + ": unit \"" + p.unit + "\" is a " + std::string(dimension_name(info->dimension)) + " but built-in " + bi->second + " needs a " + std::string(dimension_name(*want)));
            } else {
                t.weighting = Weighting::Formula;
                t.formula.depth = p.vec.count('d') ? p.vec['d'] : "0";
                t.formula.inclination = p.vec.count('i') ? p.vec['i'] : "0";
                t.formula.azimuth = p.vec.count('a') ? p.vec['a'] : "0";
                if (p.vec.count('n') || p.vec.count('e')) {
                    t.formula.has_singular = true;
                    t.formula.north = p.vec.count('n') ? p.vec['n'] : "0";
                    t.formula.east = p.vec.count('e') ? p.vec['e'] : "0";
                    t.formula.vertical = "0";
                }
                // Sense checks of vector against unit (reported by `eou model check`).
                if (p.vec.count('d') && (info->dimension == Dimension::Angle || info->dimension == Dimension::AngleField))
                    warn(p.vec_line['d'], "vector-unit", tc + ": a depth (d) weight with an angular unit \"" + p.unit + "\" makes no sense");
                if ((p.vec.count('i') || p.vec.count('a')) && info->dimension == Dimension::Length)
                    warn(line, "vector-unit", tc + ": an inclination/azimuth weight with a length unit \"" + p.unit + "\" makes no sense");
                if (p.vec.count('d') && (p.vec.count('i') || p.vec.count('a')))
                    warn(line, "vector-mix", tc + ": one magnitude drives both a depth and an angular weight; check the unit");
                if ((p.vec.count('n') || p.vec.count('e')) && !p.vec.count('a') && !p.vec.count('i'))
                    warn(line, "vector-singular", tc + ": singular (n/e) rows without an i or a row");
            }
            m.terms.push_back(std::move(t));
        }
        for (const auto& [name, w] : builtin)
            if (!terms.count(name)) fail(ext_line[name], 1, "#x-eou-weighting names term '" + name + "' that has no rows");
        // Term options of eou that the COMPASS table has no column for.
        for (const auto& [name, exts] : options) {
            const std::string& code = name; // clang 14 cannot capture a structured binding
            auto it = std::find_if(m.terms.begin(), m.terms.end(), [&](const ErrorTerm& t) { return t.code == code; });
            for (const Ext* e : exts) {
                if (it == m.terms.end()) fail(e->line, 1, "#" + e->key + " names term '" + name + "' that has no rows");
                const std::string& v = e->f[1];
                if (e->key == "x-eou-carry") {
                    if (v == "none") it->carry = Carry::None;
                    else if (v == "freeze_above_max") it->carry = Carry::FreezeAboveMax;
                    else if (v == "init_only") it->carry = Carry::InitOnly;
                    else fail(e->line, 1, "#x-eou-carry " + name + " \"" + v + "\"; expected none, freeze_above_max or init_only");
                } else {
                    if (v == "1" || v == "true") it->replaced_by_filter = true;
                    else if (v == "0" || v == "false") it->replaced_by_filter = false;
                    else fail(e->line, 1, "#x-eou-replaced-by-filter " + name + " \"" + v + "\"; expected 1 or 0");
                }
            }
        }
    }

    std::string name_;
    std::vector<std::string> warnings_;
    std::vector<Ext> ext_;
};

// eou formula text -> COMPASS variable names (other identifiers unchanged).
std::string to_ipm_names(const std::string& text) {
    static const std::map<std::string, std::string> k = {
        {"md", "tmd"}, {"bfield", "mtot"}, {"btotal", "mtot"}, {"gfield", "gtot"}, {"g", "gtot"},
        {"az", "azi"}, {"earthrate", "erot"}, {"latitude", "lat"}};
    std::string out, id;
    auto flush = [&] {
        if (id.empty()) return;
        auto it = k.find(lower(id));
        out += it == k.end() ? id : it->second;
        id.clear();
    };
    for (char c : text) {
        if (std::isalpha(static_cast<unsigned char>(c)) || c == '_' || (!id.empty() && std::isdigit(static_cast<unsigned char>(c)))) {
            id += c;
            continue;
        }
        flush();
        out += c;
    }
    flush();
    return out;
}

std::string ipm_unit(const std::string& u) {
    static const std::map<std::string, std::string> k = {{"-", "-"}, {"deg", "d"}, {"m", "m"}, {"1/m", "im"}, {"nT", "nt"}, {"deg.nT", "dnt"}};
    auto it = k.find(u);
    return it == k.end() ? u : it->second;
}

} // namespace

ToolModel load_compass_ipm_string(const std::string& text, const std::string& name) {
    Reader r(name);
    return r.read(text);
}

ToolModel load_compass_ipm_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError({path, 0, 0, ""}, "cannot open model file");
    std::ostringstream ss;
    ss << in.rdbuf();
    return load_compass_ipm_string(ss.str(), path);
}

std::string write_compass_ipm(const ToolModel& m) {
    std::ostringstream o;
    const ModelInfo& i = m.info;
    auto h = [&](const char* k, const std::string& v) { if (!v.empty()) o << '#' << k << '\t' << v << '\n'; };
    h("ShortName", i.short_name.empty() ? i.id : i.short_name);
    h("LongName", i.long_name);
    h("Description", i.notes);
    h("ID", i.id);
    h("Revision", i.revision);
    h("Date", i.revision_date);
    h("Source", i.source);
    h("Application", i.application);
    h("ToolType", i.tool_type);
    h("Framework", i.framework_name.empty() ? std::string(i.framework == Framework::Rev5 ? "ISCWSA Rev5" : i.framework == Framework::Rev4 ? "ISCWSA Rev4" : "Other") : i.framework_name);
    const ModelParameters& p = m.parameters;
    h("IncMin", shortest(p.inc_min / units::kDeg));
    h("IncMax", shortest(p.inc_max / units::kDeg));
    auto par = [&](const char* k, double v) { o << "#x-eou-parameter\t" << k << '\t' << shortest(v) << '\n'; };
    par("inc_min", p.inc_min);
    par("inc_max", p.inc_max);
    par("vertical_inc_limit", p.vertical_inc_limit);
    par("first_station_full_interval", p.first_station_full_interval ? 1 : 0);
    par("xcl_tortuosity", p.xcl_tortuosity);
    o << "#x-eou-parameter\txcla_angle_form\t" << (p.xcla_angle_form == XclaAngleForm::SinAbs ? "sin_abs" : "abs") << '\n';
    par("xcl_prev_vertical_limit", p.xcl_prev_vertical_limit);
    par("misalignment_min_course_length", p.misalignment_min_course_length);
    par("noise_reduction_factor", p.noise_reduction_factor);
    par("earth_rate", p.earth_rate);
    const WellParameters& w = p.well;
    if (w.latitude) par("latitude", *w.latitude);
    if (w.gravity) par("gravity", *w.gravity);
    if (w.btotal) par("btotal", *w.btotal);
    if (w.dip) par("dip", *w.dip);
    if (w.declination) par("declination", *w.declination);
    if (w.convergence) par("convergence", *w.convergence);
    if (p.has_gyro) {
        const GyroParameters& g = p.gyro;
        static const char* conf[] = {"xy", "xyz", "z"};
        static const char* mode[] = {"stationary", "continuous", "hybrid"};
        o << "#x-eou-parameter\tgyro.configuration\t" << conf[static_cast<int>(g.configuration)] << '\n';
        o << "#x-eou-parameter\tgyro.mode\t" << mode[static_cast<int>(g.mode)] << '\n';
        o << "#x-eou-parameter\tgyro.initialisation\t" << (g.initialisation == GyroInitialisation::External ? "external" : "stationary") << '\n';
        o << "#x-eou-parameter\tgyro.random_walk_propagation\t" << (g.random_walk_propagation == RandomWalkPropagation::Exact ? "exact" : "spe90408") << '\n';
        par("gyro.static_end_inc", g.static_end_inc);
        par("gyro.init_inc", g.init_inc);
        par("gyro.continuous_end_inc", g.continuous_end_inc);
        if (g.running_speed) par("gyro.running_speed", *g.running_speed);
        par("gyro.stop_time", g.stop_time);
        if (g.station_time) par("gyro.station_time", *g.station_time);
        if (g.min_distance_between_inits) par("gyro.min_distance_between_inits", *g.min_distance_between_inits);
    }
    for (const ErrorTerm& t : m.terms) {
        if (t.weighting != Weighting::Formula) o << "#x-eou-weighting\t" << t.code << '\t' << weighting_name(t.weighting) << '\n';
        if (!t.description.empty()) o << "#x-eou-description\t" << t.code << '\t' << t.description << '\n';
        if (t.active_inc_min || t.active_inc_max)
            o << "#x-eou-active-inc\t" << t.code << '\t' << (t.active_inc_min ? shortest(*t.active_inc_min) : "-") << '\t'
              << (t.active_inc_max ? shortest(*t.active_inc_max) : "-") << '\n';
        if (t.carry != Carry::None)
            o << "#x-eou-carry\t" << t.code << '\t' << (t.carry == Carry::FreezeAboveMax ? "freeze_above_max" : "init_only") << '\n';
        if (t.replaced_by_filter) o << "#x-eou-replaced-by-filter\t" << t.code << "\t1\n";
    }
    o << "Name\tVector\tTie-on\tUnit\tValue\tFormula\n";
    for (const ErrorTerm& t : m.terms) {
        const char tie = !t.enabled ? 'n' : static_cast<char>(std::tolower(propagation_letter(t.propagation)));
        std::string unit = t.unit, value = shortest(t.magnitude_input);
        if (unit.empty()) {
            // datasheet reference: internal value and unit
            const auto dim = weighting_dimension(t.weighting);
            static const std::map<Dimension, std::string> iu = {{Dimension::Length, "m"}, {Dimension::Angle, "rad"}, {Dimension::Dimensionless, "-"}, {Dimension::PerLength, "1/m"}, {Dimension::Acceleration, "m/s2"}, {Dimension::MagneticField, "nT"}, {Dimension::AngleField, "rad.nT"}, {Dimension::AngularRate, "rad/hr"}};
            auto it = iu.find(dim ? *dim : Dimension::Dimensionless);
            unit = it == iu.end() ? "-" : it->second;
            value = shortest(t.magnitude);
        }
        std::optional<FormulaSpec> fs = t.weighting == Weighting::Formula ? std::optional<FormulaSpec>(t.formula) : builtin_formula(t.weighting);
        const FormulaSpec f = fs ? *fs : FormulaSpec{"0", "0", "0", false, "", "", ""};
        auto row = [&](char vec, const std::string& formula) {
            o << t.code << '\t' << vec << '\t' << tie << '\t' << ipm_unit(unit) << '\t' << value << '\t' << to_ipm_names(formula.empty() ? "0" : formula) << '\n';
        };
        bool any = false;
        auto nz = [](const std::string& s) { return !s.empty() && s != "0"; };
        if (nz(f.depth)) { row('d', f.depth); any = true; }
        if (nz(f.inclination)) { row('i', f.inclination); any = true; }
        if (nz(f.azimuth)) { row('a', f.azimuth); any = true; }
        if (!any) row('d', "0");
        if (f.has_singular) {
            row('n', f.north);
            row('e', f.east);
        }
    }
    return o.str();
}

ToolModel load_model_file(const std::string& path) {
    std::string ext;
    const auto dot = path.find_last_of('.');
    if (dot != std::string::npos) ext = lower(path.substr(dot + 1));
    if (ext == "yaml" || ext == "yml") return load_ipm_yaml_file(path);
    if (ext == "json") return load_iscwsa_json_file(path);
    if (ext == "ipm") return load_compass_ipm_file(path);
    throw InputError({path, 0, 0, ""}, "unknown model file type '." + ext + "'; expected .yaml/.yml (IPM YAML), .json (ISCWSA JSON) or .ipm (COMPASS)");
}

} // namespace eou::io
