#include "eou/io/survey_csv.hpp"
#include "eou/io/table.hpp"
#include "eou/io/text.hpp"

#include "eou/geomag.hpp"
#include "eou/units.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string_view>

namespace eou::io {

namespace {

constexpr std::size_t kMaxErrors = 20;

// SurveyQc: the per-station quantities `eou survey` writes next to md/inc/azi (toolfaces, QC
// quantities and flags, docs/raw-survey.md §3): known, read past without a warning.
enum class Col { None, Md, Inc, Azi, Tvd, Time, SurveyQc, Leg };

struct ColumnInfo {
    Col col = Col::None;
    std::optional<DepthUnit> unit;               // from a _m/_ft suffix
    std::optional<AzimuthReference> reference;   // from azi_true / azi_grid / azi_mag
    bool radians = false;
};

ColumnInfo classify(const std::string& raw) {
    std::string name = lower(trim(raw));
    ColumnInfo info;
    for (const char* q : {"gtf", "mtf", "gtotal_mps2", "btotal_nt", "dip", "mag_azi", "qc"})
        if (name == q) {
            info.col = Col::SurveyQc;
            return info;
        }
    auto strip = [&](const std::string& suf) {
        if (ends_with(name, suf)) {
            name.resize(name.size() - suf.size());
            return true;
        }
        return false;
    };
    if (strip("_usft")) info.unit = DepthUnit::UsFoot;
    else if (strip("_ft")) info.unit = DepthUnit::Foot;
    else if (strip("_m")) info.unit = DepthUnit::Metre;
    else if (strip("_deg")) {
    } else if (strip("_s")) {
        if (name == "time") info.col = Col::Time;
        return info;
    }
    if (name == "leg" || name == "tool") {
        info.col = Col::Leg;
        return info;
    }
    if (name == "md" || name == "depth" || name == "measured_depth") info.col = Col::Md;
    else if (name == "inc" || name == "incl" || name == "inclination") info.col = Col::Inc;
    else if (name == "azi" || name == "azim" || name == "az" || name == "azimuth") info.col = Col::Azi;
    else if (name == "azi_true" || name == "azim_true" || name == "az_true") {
        info.col = Col::Azi;
        info.reference = AzimuthReference::True;
    } else if (name == "azi_grid" || name == "azim_grid" || name == "az_grid") {
        info.col = Col::Azi;
        info.reference = AzimuthReference::Grid;
    } else if (name == "azi_mag" || name == "azi_magnetic" || name == "az_mag") {
        info.col = Col::Azi;
        info.reference = AzimuthReference::Magnetic;
    } else if (name == "tvd") info.col = Col::Tvd;
    if ((info.col == Col::Inc || info.col == Col::Azi) && info.unit) info.col = Col::None;
    return info;
}

bool parse_field(std::string_view field, double& v) {
    std::string_view t = trim_view(field);
    if (t.find('"') != std::string_view::npos) {
        const auto r = parse_real(field_text(t));
        if (r) v = *r;
        return r.has_value();
    }
    const auto r = parse_real(t);
    if (r) v = *r;
    return r.has_value();
}

bool parse_double(const std::string& field, double& v) {
    const auto r = parse_real(trim(field));
    if (r) v = *r;
    return r.has_value();
}

bool starts_with_any(const std::string& s, std::initializer_list<const char*> prefixes) {
    for (const char* p : prefixes)
        if (s.rfind(p, 0) == 0) return true;
    return false;
}

// Fields separated by runs of blanks (space-aligned vendor listings); columns 1-based.
void split_blanks(std::string_view line, std::vector<CsvField>& out) {
    out.clear();
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && csv_blank(line[i])) ++i;
        if (i >= line.size()) break;
        const std::size_t start = i;
        while (i < line.size() && !csv_blank(line[i])) ++i;
        out.push_back({line.substr(start, i - start), static_cast<int>(start) + 1});
    }
}

// The column names of a blank-separated header line: split at runs of two or more blanks (or
// tabs) when that gives several names, else at single blanks with a "(unit)" / "[unit]" group
// joined to the name before it ("MD (m)", "Inc [deg]").
std::vector<CsvField> header_names_blanks(std::string_view line) {
    std::vector<CsvField> wide;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && csv_blank(line[i])) ++i;
        if (i >= line.size()) break;
        const std::size_t start = i;
        std::size_t end = i;
        while (i < line.size()) {
            if (line[i] == '\t') break;
            if (line[i] == ' ' && i + 1 < line.size() && csv_blank(line[i + 1])) break;
            if (line[i] == ' ' && i + 1 >= line.size()) break;
            ++i;
            end = i;
        }
        wide.push_back({line.substr(start, end - start), static_cast<int>(start) + 1});
    }
    if (wide.size() >= 3) return wide;
    std::vector<CsvField> tokens, out;
    split_blanks(line, tokens);
    for (const CsvField& f : tokens) {
        const char c = f.text.empty() ? ' ' : f.text.front();
        if ((c == '(' || c == '[') && !out.empty()) {
            const std::size_t b = static_cast<std::size_t>(out.back().column - 1);
            const std::size_t e = static_cast<std::size_t>(f.column - 1) + f.text.size();
            out.back().text = line.substr(b, e - b);
        } else {
            out.push_back(f);
        }
    }
    return out;
}

// A vendor column name ("MD (m)", "Inc [°]", "+N/-S (m)", "Azimuth (grid)") as the canonical
// name classify() knows ("md_m", "inc", "ns", "azi_grid"); `unit` gets the unit text.
std::string canonical_name(const std::string& raw, std::string& unit) {
    std::string s = trim(raw);
    unit.clear();
    for (const auto& [open, close] : {std::pair{'(', ')'}, std::pair{'[', ']'}}) {
        const auto a = s.find(open);
        const auto b = s.find(close, a == std::string::npos ? 0 : a);
        if (a != std::string::npos && b != std::string::npos && b > a) {
            unit = trim(s.substr(a + 1, b - a - 1));
            s = trim(s.substr(0, a) + " " + s.substr(b + 1));
        }
    }
    std::string name;
    for (char c : lower(s)) {
        if (c == ' ' || c == '.') {
            if (!name.empty() && name.back() != '_') name += '_';
        } else {
            name += c;
        }
    }
    while (!name.empty() && name.back() == '_') name.pop_back();
    const std::string u = lower(unit);
    if (name == "measured_depth" || name == "meas_depth") name = "md";
    if (name == "inclination") name = "inc";
    if (name == "azimuth") name = "azi";
    if (name.rfind("azimuth_", 0) == 0) name = "azi_" + name.substr(8);
    if (name == "azi_magnetic") name = "azi_mag";
    if (u.empty()) return name;
    if (u == "m" || u == "meter" || u == "meters" || u == "metre" || u == "metres") return name + "_m";
    if (u == "ft" || u == "feet" || u == "foot" || u == "ftus") return name + "_ft";
    if (u == "usft" || u == "us ft" || u == "us_ft" || u == "sft") return name + "_usft";
    if (u == "\xc2\xb0" || u == "deg" || u == "degrees" || u == "dega") return name;
    if (u == "true" || u == "grid") return name + "_" + u;
    if (u == "mag" || u == "magnetic") return name + "_mag";
    return name + "_(" + u + ")"; // a unit eou does not read: classify() does not know the name
}

// Columns a survey program computes from md/inc/azi; not used, named in one warning.
bool computed_column(const std::string& canonical) {
    std::string n = canonical;
    for (const char* suf : {"_m", "_ft", "_usft"})
        if (ends_with(n, suf)) {
            n.resize(n.size() - std::string(suf).size());
            break;
        }
    if (const auto p = n.find("_("); p != std::string::npos) n.resize(p);
    for (const char* c : {"+n/-s", "n/s", "ns", "north", "northing", "+e/-w", "e/w", "ew", "east",
                          "easting", "dls", "dogleg", "dog_leg", "vs", "v_sec", "vsec",
                          "vertical_section", "build", "br", "turn", "tr", "tf", "toolface",
                          "closure", "closure_distance", "closure_azimuth", "cl", "course_length",
                          "tvdss", "subsea", "ss_tvd", "tvd_ss", "local_n", "local_e"})
        if (n == c) return true;
    return false;
}

// "Company: ACME", "Well = X-1", "Survey Program<TAB>MWD": a preamble line of a vendor listing.
bool preamble_pair(std::string_view t, std::string& key, std::string& value) {
    std::size_t cut = t.find_first_of(":=\t");
    if (cut == std::string_view::npos || cut == 0) {
        key = trim(t);
        value.clear();
        return !key.empty() && std::isalpha(static_cast<unsigned char>(key.front()));
    }
    std::string k = trim(t.substr(0, cut));
    if (k.empty() || !std::isalpha(static_cast<unsigned char>(k.front()))) return false;
    key.clear();
    for (char c : lower(k)) key += c == ' ' ? '_' : c;
    value = trim(t.substr(cut + 1));
    return true;
}

} // namespace

std::optional<std::string> eou_table_command(std::string_view line) {
    std::string_view t = trim_view(line);
    if (t.rfind("#", 0) != 0) return std::nullopt;
    t = trim_view(t.substr(1));
    if (t.rfind("eou ", 0) != 0) return std::nullopt;
    t = trim_view(t.substr(4));
    // VERSION: digits and dots first (0.1.0, 0.1.0-dev)
    if (t.empty() || !std::isdigit(static_cast<unsigned char>(t.front()))) return std::nullopt;
    const auto sp = t.find(' ');
    if (sp == std::string_view::npos) return std::nullopt;
    const std::string cmd(trim_view(t.substr(sp + 1)));
    if (cmd.empty()) return std::nullopt;
    return cmd;
}

bool eou_station_table(const std::string& c) {
    return c == "run" || c == "batch" || c == "survey" || c.rfind("survey ", 0) == 0;
}

double depth_unit_factor(DepthUnit u) {
    switch (u) {
    case DepthUnit::Metre: return 1.0;
    case DepthUnit::Foot: return units::kFoot;
    case DepthUnit::UsFoot: return units::kUsSurveyFoot;
    }
    return 1.0;
}

std::string depth_unit_name(DepthUnit u) {
    switch (u) {
    case DepthUnit::Metre: return "m";
    case DepthUnit::Foot: return "ft";
    case DepthUnit::UsFoot: return "usft";
    }
    return "m";
}

std::optional<DepthUnit> parse_depth_unit(const std::string& s) {
    const std::string t = lower(trim(s));
    if (t == "m" || t == "metre" || t == "meter" || t == "metres" || t == "meters") return DepthUnit::Metre;
    if (t == "ft" || t == "feet" || t == "foot") return DepthUnit::Foot;
    if (t == "usft") return DepthUnit::UsFoot;
    return std::nullopt;
}

std::optional<AzimuthReference> parse_azimuth_reference(const std::string& s) {
    const std::string t = lower(trim(s));
    if (t == "true") return AzimuthReference::True;
    if (t == "grid") return AzimuthReference::Grid;
    if (t == "magnetic") return AzimuthReference::Magnetic;
    return std::nullopt;
}

struct SurveyCsvReader::Impl {
    std::istream* in = nullptr; // null with a ReadSome source
    LineReader lines;
    SurveyReadOptions options;
    Survey header;
    DepthUnit depth_unit = DepthUnit::Metre;
    std::vector<std::string> warnings;
    std::vector<InputError> errors;
    std::string_view line;
    std::vector<CsvField> fields;
    int lineno = 0; // of `line`, for SourceLocation (LineReader counts in 64 bits)
    std::vector<std::string> col_names;
    char delim = ',';
    bool blanks = false; // space-aligned columns (a vendor listing)
    bool unit_known = false; // depth unit from the command line, metadata or a column
    std::vector<double> course_sample; // first course lengths read (m), for the feet check
    std::string header_text; // the header line as read, for messages
    int idx_md = -1, idx_inc = -1, idx_azi = -1, idx_tvd = -1, idx_time = -1, idx_leg = -1;
    double md_factor = 1.0, tvd_factor = 1.0;
    bool have_last = false, done = false;
    double last_md = 0, last_time = 0;
    std::size_t count = 0;

    std::size_t preamble_lines = 0;
    std::string preamble_first;

    // Whether a non-comment line names an MD and an inclination column (a header), whatever
    // its separators.
    static bool looks_like_header(std::string_view t) {
        std::vector<CsvField> f;
        if (t.find(',') != std::string_view::npos) split_fields(t, ',', f);
        else if (t.find(';') != std::string_view::npos) split_fields(t, ';', f);
        else f = header_names_blanks(t);
        bool md = false, inc = false;
        for (const CsvField& x : f) {
            std::string unit;
            const ColumnInfo ci = classify(canonical_name(field_text(x.text), unit));
            md = md || ci.col == Col::Md;
            inc = inc || ci.col == Col::Inc;
        }
        return md && inc;
    }

    Impl(std::istream& is, std::string name, const SurveyReadOptions& opt)
        : in(&is), lines(is, name), options(opt) {
        header.source = std::move(name);
        read_header();
    }
    Impl(LineReader::ReadSome rs, std::string name, const SurveyReadOptions& opt)
        : lines(std::move(rs), name), options(opt) {
        header.source = std::move(name);
        read_header();
    }
    bool read_failed() const { return (in && in->bad()) || lines.bad(); }

    void error(int ln, int col, const std::string& field, const std::string& msg) {
        if (errors.size() < kMaxErrors)
            errors.emplace_back(SourceLocation{header.source, ln, col, field}, msg);
    }

    // The next line with the BOM and '\r' removed; false at the end of input.
    bool next_line() {
        if (!lines.next(line)) return false;
        lineno = location_line(lines.line_number());
        return true;
    }

    // '# key: value' metadata; parsed into parameters only above the header.
    void metadata(std::string_view t, bool parse) {
        const std::string body = trim(t.substr(1));
        const auto colon = body.find(':');
        if (colon == std::string::npos) return; // plain comment
        const std::string key = trim(body.substr(0, colon));
        const std::string value = trim(body.substr(colon + 1));
        header.metadata.emplace_back(key, value);
        if (!parse) return;
        auto meta_angle = [&](std::optional<double>& dst, double factor) {
            double v;
            if (!parse_double(value, v) || !std::isfinite(v))
                error(lineno, 1, key, "metadata '" + key + "': cannot parse \"" + value + "\" as a number");
            else dst = v * factor;
        };
        WellParameters& p = header.params;
        const std::string k = lower(key);
        if (k == "latitude_deg") meta_angle(p.latitude, units::kDeg);
        else if (k == "gravity_mps2") meta_angle(p.gravity, 1.0);
        else if (k == "btotal_nt") meta_angle(p.btotal, 1.0);
        else if (k == "dip_deg") meta_angle(p.dip, units::kDeg);
        else if (k == "declination_deg") meta_angle(p.declination, units::kDeg);
        else if (k == "convergence_deg") meta_angle(p.convergence, units::kDeg);
        else if (k == "vertical_inc_limit_deg") meta_angle(p.vertical_inc_limit, units::kDeg);
        else if (k == "longitude_deg") meta_angle(p.longitude, units::kDeg);
        else if (k == "altitude_m") meta_angle(p.altitude, 1.0);
        else if (k == "magnetic_model") p.magnetic_model = value;
        else if (k == "crs") p.crs = value;
        else if (k == "survey_date") {
            try {
                p.survey_year = parse_iso_date(value, "metadata 'survey_date'");
            } catch (const Error& e) {
                error(lineno, 1, key, e.what());
            }
        }
        else if (k == "depth_unit") {
            meta_unit = parse_depth_unit(value);
            if (!meta_unit) error(lineno, 1, key, "metadata 'depth_unit' = \"" + value + "\"; expected m, ft or usft");
        } else if (k == "azimuth_reference") {
            meta_ref = parse_azimuth_reference(value);
            if (!meta_ref) error(lineno, 1, key, "metadata 'azimuth_reference' = \"" + value + "\"; expected true, grid or magnetic");
        }
    }
    std::optional<DepthUnit> meta_unit;
    std::optional<AzimuthReference> meta_ref;

    // A table eou wrote: the command of its "# eou VERSION COMMAND" first line, and the unit
    // of its "# units: md, ... in UNIT;" line.
    std::optional<std::string> eou_command;
    std::string eou_units;
    bool first_line = true;

    void read_header() {
        bool have_header = false;
        while (!have_header && next_line()) {
            const std::string_view t = trim_view(line);
            if (t.empty()) continue;
            if (first_line) {
                first_line = false;
                eou_command = eou_table_command(t);
                if (eou_command && !eou_station_table(*eou_command))
                    error(lineno, 1, "",
                          "this is the table of 'eou " + *eou_command +
                              "', not a survey; expected md,inc,azi stations (the station tables "
                              "of eou run and of eou batch's <hole>.csv are read as surveys)");
            }
            if (t[0] == '#') {
                if (eou_command) {
                    const std::string body = trim(t.substr(1));
                    if (body.rfind("units: md", 0) == 0) {
                        const auto in = body.find(" in ");
                        const auto end = body.find(';');
                        if (in != std::string::npos && end != std::string::npos && in < end)
                            eou_units = trim(body.substr(in + 4, end - in - 4));
                    }
                }
                metadata(t, true);
                continue;
            }
            // A vendor listing's preamble (Company, Field, Well, Survey Program, ...) before
            // its header: carried into the metadata. A line with ',' or ';' and no "key:" is
            // always taken as the header (so a CSV header keeps its own errors).
            if (!eou_command && !looks_like_header(t)) {
                std::string key, value;
                const bool csv_like = t.find_first_of(",;") != std::string_view::npos &&
                                      t.find(':') == std::string_view::npos;
                if (!csv_like && preamble_lines < 200 && preamble_pair(t, key, value)) {
                    ++preamble_lines;
                    if (preamble_first.empty()) preamble_first = std::string(t);
                    header.metadata.emplace_back(key, value);
                    if (key == "depth_unit" || key == "depth_units" || key == "units" ||
                        key == "depth_reference_unit") {
                        if (auto u = parse_depth_unit(value)) meta_unit = u;
                    }
                    continue;
                }
            }
            have_header = true;
            header_text = std::string(t);
            if (t.find(',') == std::string_view::npos) {
                if (t.find(';') != std::string_view::npos) delim = ';';
                else if (t.find('\t') != std::string_view::npos) delim = '\t';
                else blanks = true;
            }
            if (blanks) {
                fields = header_names_blanks(line);
            } else {
                split_fields(line, delim, fields);
                if (delim == '\t') // tab-aligned: runs of tabs between names
                    for (const CsvField& f : fields)
                        if (trim_view(f.text).empty()) {
                            blanks = true;
                            fields = header_names_blanks(line);
                            break;
                        }
            }
            std::vector<std::string> computed;
            std::optional<DepthUnit> md_unit_col, tvd_unit_col;
            std::optional<AzimuthReference> col_ref;
            std::size_t unused_columns = 0;
            for (std::size_t i = 0; i < fields.size(); ++i) {
                col_names.push_back(field_text(fields[i].text));
                const std::string& cname = col_names.back();
                std::string unit;
                const std::string canon = canonical_name(cname, unit);
                ColumnInfo ci = classify(canon);
                if (ci.col == Col::None && computed_column(canon) && !eou_command) {
                    computed.push_back(cname);
                    continue;
                }
                if (ci.col == Col::None && !unit.empty() &&
                    (starts_with_any(canon, {"md_(", "inc_(", "azi_(", "tvd_(", "depth_("})))
                    error(lineno, fields[i].column, cname,
                          "column '" + cname + "': unit '" + unit +
                              "' is not one eou reads; expected m, ft or usft for depths and "
                              "degrees (deg, \xc2\xb0) for angles");
                auto set = [&](int& idx, const char* what) {
                    if (idx >= 0) error(lineno, static_cast<int>(i + 1), cname, "column '" + cname + "': a second " + what + " column; expected one");
                    idx = static_cast<int>(i);
                };
                switch (ci.col) {
                case Col::Md: set(idx_md, "MD"); md_unit_col = ci.unit; break;
                case Col::Inc: set(idx_inc, "inclination"); break;
                case Col::Azi: set(idx_azi, "azimuth"); col_ref = ci.reference; break;
                case Col::Tvd: set(idx_tvd, "TVD"); tvd_unit_col = ci.unit; break;
                case Col::Time: set(idx_time, "time"); break;
                case Col::Leg:
                    set(idx_leg, "leg");
                    header.has_leg_column = true;
                    break;
                case Col::SurveyQc: break; // eou survey's own columns (docs/raw-survey.md §3)
                case Col::None:
                    if (eou_command) break; // eou's computed columns: one note below
                    // Named up to kMaxErrors, like the row errors; the rest are counted.
                    if (++unused_columns > kMaxErrors) break;
                    warnings.push_back(header.source + ":" + std::to_string(lineno) + ": column '" + cname + "' is not used by eou (known columns: md, inc, azi, tvd, time_s, leg)");
                    break;
                }
            }
            if (unused_columns > kMaxErrors)
                warnings.push_back(header.source + ":" + std::to_string(lineno) + ": and " +
                                   std::to_string(unused_columns - kMaxErrors) +
                                   " more columns not used by eou");
            if (!computed.empty()) {
                std::string list;
                for (const auto& c : computed) list += (list.empty() ? "'" : ", '") + c + "'";
                warnings.push_back(header.source + ":" + std::to_string(lineno) +
                                   ": columns computed by the survey program are not used (eou "
                                   "computes positions from md, inc, azi): " + list);
            }
            std::string seen;
            for (const auto& c : col_names) seen += (seen.empty() ? "'" : ", '") + c + "'";
            const std::string saw = " (the header read at line " + std::to_string(lineno) + ": " +
                                    seen + (blanks ? ", columns separated by blanks" : "") + ")";
            if (eou_command && (*eou_command == "run" || *eou_command == "batch")) {
                warnings.push_back(header.source + ": a station table of 'eou " + *eou_command +
                                   "', read as a survey: md, inc, azi and tvd are used, its "
                                   "computed columns (positions, covariances, sigmas, axes) are "
                                   "not");
                if (eou_units == "ft") meta_unit = meta_unit.value_or(DepthUnit::Foot);
                else if (!eou_units.empty() && eou_units != "m")
                    error(lineno, 1, "md",
                          "the table's depths are in " + eou_units +
                              " (its '# units:' line); a survey is read in m, ft or usft: "
                              "write it with --output-unit m or ft");
            }
            if (idx_md < 0) error(lineno, 1, "md", "header has no MD column; expected one of md, md_m, md_ft, MD, depth, 'MD (m)'" + saw);
            if (idx_inc < 0) error(lineno, 1, "inc", "header has no inclination column; expected one of inc, incl, inc_deg, Inc, 'Inc (deg)'" + saw);
            if (idx_azi < 0) error(lineno, 1, "azi", "header has no azimuth column; expected one of azi, azim, az, azi_deg, Azi, 'Azi (deg)'" + saw);
            // Depth unit: CLI > metadata > column suffix > metres.
            DepthUnit du = DepthUnit::Metre;
            if (options.depth_unit) du = *options.depth_unit;
            else if (meta_unit) du = *meta_unit;
            else if (md_unit_col) du = *md_unit_col;
            unit_known = options.depth_unit || meta_unit || md_unit_col;
            depth_unit = du;
            // Legal but nearly certainly wrong: a unit suffix that the depth unit in force
            // contradicts (md_ft read as metres because of --depth-unit m or '# depth_unit: m').
            if (options.depth_unit || meta_unit) {
                const std::string by = options.depth_unit
                                           ? "--depth-unit " + depth_unit_name(du)
                                           : "'# depth_unit: " + depth_unit_name(du) + "'";
                auto contradicted = [&](int idx, const std::optional<DepthUnit>& col_unit) {
                    if (idx < 0 || !col_unit || *col_unit == du) return;
                    if (*col_unit != DepthUnit::Metre && du != DepthUnit::Metre) return; // feet
                    const std::string& cname = col_names[static_cast<std::size_t>(idx)];
                    warnings.push_back(header.source + ":" + std::to_string(lineno) + ":" +
                                       std::to_string(idx + 1) + ": column '" + cname +
                                       "' is named in " + depth_unit_name(*col_unit) +
                                       " but its values are read in " + depth_unit_name(du) +
                                       " (" + by + " wins); check the depth unit");
                };
                contradicted(idx_md, md_unit_col);
                contradicted(idx_tvd, tvd_unit_col);
            }
            md_factor = depth_unit_factor(du);
            tvd_factor = (!options.depth_unit && !meta_unit && tvd_unit_col) ? depth_unit_factor(*tvd_unit_col) : md_factor;
            header.azimuth_reference = options.azimuth_reference ? *options.azimuth_reference
                                       : meta_ref                ? *meta_ref
                                       : col_ref                 ? *col_ref
                                                                 : AzimuthReference::True;
        }
        if (read_failed()) error(lineno, 0, "", "read error");
        if (!have_header && errors.empty())
            error(lineno > 0 ? lineno : 1, 1, "",
                  "no header row; expected a header such as md,inc,azi or 'MD (m)  Inc (deg)  "
                  "Azi (deg)'" +
                      (preamble_first.empty()
                           ? std::string()
                           : " (" + std::to_string(preamble_lines) +
                                 " lines were read as a preamble, the first: '" + preamble_first +
                                 "')"));
        if (!errors.empty()) throw InputErrors(std::move(errors));
    }

    // The usual row, read in place: the fields are plain numbers (spaces or tabs around them
    // allowed) or, for columns not read, text without quotes, separated by the delimiter. False
    // for anything else, which the general path of row() reads and words the errors of.
    bool fast_fields(double& md, double& inc, double& azi, double& tvd, double& time) const {
        if (blanks || idx_leg >= 0) return false;
        const char* p = line.data();
        const char* const end = p + line.size();
        const auto n = static_cast<int>(col_names.size());
        for (int k = 0; k < n; ++k) {
            double* dst = k == idx_md     ? &md
                          : k == idx_inc  ? &inc
                          : k == idx_azi  ? &azi
                          : k == idx_tvd  ? &tvd
                          : k == idx_time ? &time
                                          : nullptr;
            if (!dst) { // a column not read: up to the next delimiter
                while (p != end && *p != delim) {
                    if (*p == '"') return false;
                    ++p;
                }
            } else {
                while (p != end && (*p == ' ' || *p == '\t')) ++p;
                const char* q = parse_number_prefix(p, end, *dst);
                if (!q || !std::isfinite(*dst)) return false;
                while (q != end && csv_blank(*q)) ++q;
                p = q;
            }
            if (k + 1 == n) return p == end;
            if (p == end || *p != delim) return false;
            ++p;
        }
        return false;
    }

    // A row's checks (inclination range, MD and time order) pass without a message to word.
    bool fast_row_ok(double md, double inc, double time) const {
        return inc >= 0 && inc <= 180 && (!have_last || md * md_factor > last_md) &&
               (idx_time < 0 || !have_last || time >= last_time);
    }

    // One data row (in `line`); appends it to `out` unless an error has been seen.
    bool row(Survey& out) {
        {
            double md, inc, azi, tvd = 0, time = 0;
            if (fast_fields(md, inc, azi, tvd, time) && fast_row_ok(md, inc, time))
                return deliver(out, md * md_factor, inc, azi, tvd, time, std::string());
        }
        if (blanks) split_blanks(line, fields);
        else split_fields(line, delim, fields);
        if (fields.size() != col_names.size()) {
            error(lineno, 1, "", "row has " + std::to_string(fields.size()) + " fields; the header has " + std::to_string(col_names.size()));
            return false;
        }
        auto column_of = [&](int idx) { return fields[static_cast<std::size_t>(idx)].column; };
        auto text_of = [&](int idx) { return field_text(fields[static_cast<std::size_t>(idx)].text); };
        auto get = [&](int idx, double& v) {
            const std::string& cname = col_names[static_cast<std::size_t>(idx)];
            if (!parse_field(fields[static_cast<std::size_t>(idx)].text, v)) {
                error(lineno, column_of(idx), cname, "column '" + cname + "': cannot parse \"" + text_of(idx) + "\" as a number");
                return false;
            }
            if (!std::isfinite(v)) {
                error(lineno, column_of(idx), cname, "column '" + cname + "': " + text_of(idx) + " is not a finite number");
                return false;
            }
            return true;
        };
        double md, inc, azi, tvd = 0, time = 0;
        bool ok = get(idx_md, md);
        ok = get(idx_inc, inc) && ok;
        ok = get(idx_azi, azi) && ok;
        if (idx_tvd >= 0) ok = get(idx_tvd, tvd) && ok;
        if (idx_time >= 0) ok = get(idx_time, time) && ok;
        std::string leg;
        if (idx_leg >= 0) {
            leg = trim(text_of(idx_leg));
            if (leg.empty()) {
                error(lineno, column_of(idx_leg), col_names[static_cast<std::size_t>(idx_leg)],
                      "column '" + col_names[static_cast<std::size_t>(idx_leg)] +
                          "' is empty; expected the name of the program leg that measured the station");
                ok = false;
            }
        }
        if (!ok) return false;
        if (inc < 0 || inc > 180) {
            error(lineno, column_of(idx_inc), "inc", "inclination = " + text_of(idx_inc) + "; must be in [0, 180] degrees");
            return false;
        }
        md *= md_factor;
        if (have_last && !(md > last_md)) {
            error(lineno, column_of(idx_md), "md", "MD = " + text_of(idx_md) + " is not greater than the previous station's; MD must be strictly increasing");
            return false;
        }
        if (idx_time >= 0 && have_last && time < last_time) {
            error(lineno, column_of(idx_time), "time_s", "time_s = " + text_of(idx_time) + " is earlier than the previous station's; elapsed time must not decrease");
            return false;
        }
        return deliver(out, md, inc, azi, tvd, time, std::move(leg));
    }

    // A checked row (md in metres): counted, and appended unless an error has been seen.
    bool deliver(Survey& out, double md, double inc, double azi, double tvd, double time,
                 std::string leg) {
        if (have_last && course_sample.size() < 1000) course_sample.push_back(md - last_md);
        have_last = true;
        last_md = md;
        last_time = time;
        ++count;
        if (!errors.empty()) return false; // checked, not delivered
        out.md.push_back(md);
        out.inc.push_back(inc * units::kDeg);
        out.azi.push_back(wrap_two_pi(azi * units::kDeg));
        if (idx_tvd >= 0) out.tvd.push_back(tvd * tvd_factor);
        if (idx_time >= 0) out.time_s.push_back(time);
        if (idx_leg >= 0) out.leg.push_back(std::move(leg));
        out.line.push_back(lineno);
        return true;
    }

    // No unit given anywhere: metres. Course lengths of about 90-100 read as metres are rare
    // (stations are usually 10-30 m apart) and are the 90-100 ft of a drill-pipe stand: warn.
    void feet_check() {
        if (unit_known || course_sample.size() < 3) return;
        std::vector<double> c = course_sample;
        std::nth_element(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(c.size() / 2), c.end());
        const double median = c[c.size() / 2];
        if (median >= 85.0 && median <= 105.0)
            warnings.push_back(header.source + ": no depth unit is given (no --depth-unit, "
                               "depth_unit metadata or unit in the MD column) and the course "
                               "lengths (median " + number_text(median, 4) +
                               ") look like feet (one 90-100 ft stand per station); the depths "
                               "are read as metres: give --depth-unit ft if they are feet");
    }

    std::size_t read(Survey& out, std::size_t max_stations) {
        std::size_t appended = 0;
        while (!done && appended < max_stations) {
            if (!next_line()) {
                done = true;
                break;
            }
            const std::string_view t = trim_view(line);
            if (t.empty()) continue;
            if (t[0] == '#') {
                metadata(t, false);
                continue;
            }
            if (row(out)) ++appended;
            if (!errors.empty() && options.row_errors == RowErrorPolicy::Stop)
                throw InputErrors(std::move(errors));
            if (!errors.empty() && options.row_errors == RowErrorPolicy::Skip) {
                for (const InputError& e : errors)
                    if (options.skipped) options.skipped(e);
                errors.clear();
                continue;
            }
            if (errors.size() >= kMaxErrors) throw InputErrors(std::move(errors));
            // After an error the rest of the input is checked (up to 20 errors) and then
            // reported; nothing more is delivered.
            if (!errors.empty()) max_stations = static_cast<std::size_t>(-1);
        }
        if (done) {
            if (read_failed()) error(lineno, 0, "", "read error");
            else if (errors.empty() && count == 0) error(lineno, 1, "", "no stations; expected at least the tie-on row");
            feet_check();
            if (!errors.empty()) throw InputErrors(std::move(errors));
        }
        return appended;
    }
};

SurveyCsvReader::SurveyCsvReader(std::istream& in, std::string name, const SurveyReadOptions& options)
    : impl_(std::make_unique<Impl>(in, std::move(name), options)) {}
SurveyCsvReader::SurveyCsvReader(ReadSome read_some, std::string name,
                                 const SurveyReadOptions& options)
    : impl_(std::make_unique<Impl>(std::move(read_some), std::move(name), options)) {}
SurveyCsvReader::~SurveyCsvReader() = default;
const Survey& SurveyCsvReader::header() const { return impl_->header; }
DepthUnit SurveyCsvReader::depth_unit() const { return impl_->depth_unit; }
const std::vector<std::string>& SurveyCsvReader::warnings() const { return impl_->warnings; }
std::size_t SurveyCsvReader::read(Survey& out, std::size_t max_stations) {
    return impl_->read(out, max_stations);
}
bool SurveyCsvReader::done() const { return impl_->done; }
std::size_t SurveyCsvReader::stations_read() const { return impl_->count; }
bool SurveyCsvReader::line_ready() const { return !impl_->done && impl_->lines.has_line(); }

SurveyCsvFile::SurveyCsvFile(const std::string& path, std::istream& stdin_stream,
                             const SurveyReadOptions& options) {
    if (path == "-") {
        reader_ = std::make_unique<SurveyCsvReader>(stdin_stream, "<stdin>", options);
        return;
    }
    file_.open(path, std::ios::binary);
    if (!file_) throw InputError({path, 0, 0, ""}, "cannot open survey file");
    std::error_code ec;
    if (std::filesystem::is_regular_file(path, ec)) {
        const auto n = std::filesystem::file_size(path, ec);
        if (!ec && n > 0) size_ = static_cast<double>(n);
    }
    reader_ = std::make_unique<SurveyCsvReader>(file_, path, options);
}

double SurveyCsvFile::fraction_read() {
    if (size_ <= 0 || !file_) return -1;
    const auto pos = file_.tellg();
    if (pos < 0) return -1;
    return std::min(1.0, static_cast<double>(pos) / size_);
}

namespace {
SurveyReadResult collect(SurveyCsvReader& reader) {
    SurveyReadResult result;
    Survey& sv = result.survey;
    while (!reader.done()) reader.read(sv, static_cast<std::size_t>(-1));
    const Survey& h = reader.header();
    sv.source = h.source;
    sv.params = h.params;
    sv.azimuth_reference = h.azimuth_reference;
    sv.metadata = h.metadata;
    sv.has_leg_column = h.has_leg_column;
    result.depth_unit = reader.depth_unit();
    result.warnings = reader.warnings();
    return result;
}
} // namespace

SurveyReadResult read_survey_csv(std::istream& in, const std::string& name,
                                 const SurveyReadOptions& options) {
    SurveyCsvReader reader(in, name, options);
    return collect(reader);
}

SurveyReadResult read_survey_csv_file(const std::string& path, std::istream& stdin_stream,
                                      const SurveyReadOptions& options) {
    SurveyCsvFile f(path, stdin_stream, options);
    return collect(f.reader());
}

} // namespace eou::io
