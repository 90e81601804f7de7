// Python module `eou` (pybind11): numpy arrays in, numpy arrays (or a pandas DataFrame) out.
// A thin layer over the library façade (src/eou/run.hpp): model loading (io::load_model_file),
// survey reading (io::read_survey_csv_file), one well run (WellRun) and the K-sigma quantities
// of each station (src/eou/station_row.hpp, docs/error-model.md §5). No computation of its own:
// it converts units at the boundary (deg <-> rad, depth unit -> m), checks the arrays it is given
// the way the survey CSV reader checks rows (docs/cli.md "Survey CSV (input)"), and copies the
// engine's results out of its reused buffers into numpy arrays that Python owns.
// The other entry points wrap one library call each, as the CLI command of the same name does:
// survey programs (io::read_program_file, WellTools legs, set_legs_from_column, make_sidetrack;
// docs/survey-program.md), clearance (io::clearance_well, evaluate_pair; src/eou/clearance.hpp,
// src/eou/io/clearance_inputs.hpp, docs/clearance.md), compare_all
// (src/eou/compare.hpp), allan::analyse (src/eou/allan.hpp, NIST SP 1065), ekf::simulate
// (src/eou/ekf_sim.hpp) and datasheet_to_ipm_yaml (src/eou/datasheet.hpp, docs/datasheet.md).
// Units as in the CLI (docs/cli.md "eou run"): m, m² (1σ covariance), degrees; K = sigma scales
// the derived lengths only. Library exceptions map to eou.InputError / ModelError / NumericError.
// Nothing prints; warnings are returned as lists of strings. pandas is optional: the module
// imports without it, and only the DataFrame paths (to_pandas) need it.
#include "eou/allan.hpp"
#include "eou/compare.hpp"
#include "eou/datasheet.hpp"
#include "eou/clearance.hpp"
#include "eou/ekf_sim.hpp"
#include "eou/error.hpp"
#include "eou/io/clearance_inputs.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/datasheet_yaml.hpp"
#include "eou/io/station_table.hpp"
#include "eou/io/ekf_scenario.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/program_yaml.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/model.hpp"
#include "eou/model_hash.hpp"
#include "eou/run.hpp"
#include "eou/sidetrack.hpp"
#include "eou/station_row.hpp"
#include "eou/survey.hpp"
#include "eou/units.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace py = pybind11;

namespace {

using eou::units::kDeg;

PyObject* g_error = nullptr;         // eou.Error (every library error not listed below)
PyObject* g_input_error = nullptr;   // eou.InputError
PyObject* g_model_error = nullptr;   // eou.ModelError
PyObject* g_numeric_error = nullptr; // eou.NumericError

// Raises `type(message)` with the location attributes of an input error set on the instance.
void raise_input_error(const std::string& message, const eou::SourceLocation& where,
                       const std::vector<eou::InputError>& all, std::optional<std::size_t> station) {
    py::object type = py::reinterpret_borrow<py::object>(g_input_error);
    py::object exc = type(message);
    exc.attr("file") = where.file;
    exc.attr("line") = where.line;
    exc.attr("column") = where.column;
    exc.attr("field") = where.field;
    exc.attr("station") = station ? py::object(py::int_(*station)) : py::object(py::none());
    py::list errors;
    for (const auto& e : all)
        errors.append(py::make_tuple(e.where().file, e.where().line, e.where().column, e.message()));
    exc.attr("errors") = errors;
    PyErr_SetObject(g_input_error, exc.ptr());
}

// An input error found by this module in a numpy array: no file, the station index instead.
struct ArrayInputError {
    std::size_t station;
    std::string field, message;
};

void translate(std::exception_ptr p) {
    try {
        if (p) std::rethrow_exception(p);
    } catch (const ArrayInputError& e) {
        eou::SourceLocation where{"", 0, 0, e.field};
        raise_input_error(e.message, where, {}, e.station);
    } catch (const eou::InputError& e) {
        raise_input_error(e.what(), e.where(), {e}, std::nullopt);
    } catch (const eou::InputErrors& e) {
        const eou::SourceLocation where = e.errors().empty() ? eou::SourceLocation{} : e.errors()[0].where();
        raise_input_error(e.what(), where, e.errors(), std::nullopt);
    } catch (const eou::ModelError& e) {
        PyErr_SetString(g_model_error, e.what());
    } catch (const eou::NumericError& e) {
        PyErr_SetString(g_numeric_error, e.what());
    } catch (const eou::Error& e) {
        PyErr_SetString(g_error, e.what());
    }
}

struct Model {
    std::shared_ptr<const eou::ToolModel> model;
    std::string hash;
};

Model load_model(const std::string& path) {
    auto m = std::make_shared<eou::ToolModel>(eou::io::load_model_file(path));
    Model out{m, eou::model_hash(*m)};
    return out;
}

struct Survey {
    std::shared_ptr<const eou::Survey> survey;
    std::string depth_unit = "m"; // unit the depths were given in
    std::vector<std::string> warnings;
};

py::array_t<double> to_numpy(const std::vector<double>& v, double scale = 1.0) {
    py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
    double* d = a.mutable_data();
    for (std::size_t i = 0; i < v.size(); ++i) d[i] = v[i] / scale;
    return a;
}

std::optional<double> angle(const std::optional<double>& deg) {
    if (!deg) return std::nullopt;
    return *deg * kDeg;
}

void require_finite_param(const char* name, const std::optional<double>& v) {
    if (v && !std::isfinite(*v))
        throw eou::Error(std::string(name) + " = " + std::to_string(*v) + "; expected a finite number");
}

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// The same checks as the survey CSV reader (src/eou/io/survey_csv.cpp), reported by station
// index (0 = tie-on) instead of file line.
Survey make_survey(const Array& md, const Array& inc, const Array& azi, const std::string& depth_unit,
                   const std::string& azimuth_reference, std::optional<double> latitude,
                   std::optional<double> gravity, std::optional<double> btotal,
                   std::optional<double> dip, std::optional<double> declination,
                   std::optional<double> convergence, std::optional<Array> time_s,
                   std::optional<Array> tvd) {
    if (md.ndim() != 1 || inc.ndim() != 1 || azi.ndim() != 1)
        throw eou::Error("md, inc and azi must be one-dimensional arrays");
    const auto n = static_cast<std::size_t>(md.shape(0));
    if (static_cast<std::size_t>(inc.shape(0)) != n || static_cast<std::size_t>(azi.shape(0)) != n)
        throw eou::Error("md, inc and azi must have the same length (md has " + std::to_string(n) +
                         ", inc " + std::to_string(inc.shape(0)) + ", azi " +
                         std::to_string(azi.shape(0)) + ")");
    if (time_s && (time_s->ndim() != 1 || static_cast<std::size_t>(time_s->shape(0)) != n))
        throw eou::Error("time_s must be a one-dimensional array as long as md");
    if (tvd && (tvd->ndim() != 1 || static_cast<std::size_t>(tvd->shape(0)) != n))
        throw eou::Error("tvd must be a one-dimensional array as long as md");
    const auto du = eou::io::parse_depth_unit(depth_unit);
    if (!du) throw eou::Error("depth_unit = \"" + depth_unit + "\"; expected m, ft or usft");
    const auto ref = eou::io::parse_azimuth_reference(azimuth_reference);
    if (!ref)
        throw eou::Error("azimuth_reference = \"" + azimuth_reference +
                         "\"; expected true, grid or magnetic");
    require_finite_param("latitude", latitude);
    require_finite_param("gravity", gravity);
    require_finite_param("btotal", btotal);
    require_finite_param("dip", dip);
    require_finite_param("declination", declination);
    require_finite_param("convergence", convergence);

    auto s = std::make_shared<eou::Survey>();
    s->source = "<arrays>";
    s->azimuth_reference = *ref;
    s->params.latitude = angle(latitude);
    s->params.gravity = gravity;
    s->params.btotal = btotal;
    s->params.dip = angle(dip);
    s->params.declination = angle(declination);
    s->params.convergence = angle(convergence);
    const double f = eou::io::depth_unit_factor(*du);
    const double* pm = md.data();
    const double* pi = inc.data();
    const double* pa = azi.data();
    const double* pt = time_s ? time_s->data() : nullptr;
    s->md.resize(n);
    s->inc.resize(n);
    s->azi.resize(n);
    if (pt) s->time_s.resize(n);
    const double* pv = tvd ? tvd->data() : nullptr;
    if (pv) s->tvd.resize(n);
    auto finite = [](std::size_t k, const char* field, double v) {
        if (!std::isfinite(v))
            throw ArrayInputError{k, field,
                                  "station " + std::to_string(k) + ": " + field + " = " +
                                      std::to_string(v) + " is not a finite number"};
    };
    for (std::size_t k = 0; k < n; ++k) {
        finite(k, "md", pm[k]);
        finite(k, "inc", pi[k]);
        finite(k, "azi", pa[k]);
        if (pt) finite(k, "time_s", pt[k]);
        if (pv) finite(k, "tvd", pv[k]);
        if (pi[k] < 0 || pi[k] > 180)
            throw ArrayInputError{k, "inc",
                                  "station " + std::to_string(k) + ": inclination = " +
                                      std::to_string(pi[k]) + "; must be in [0, 180] degrees"};
        const double m = pm[k] * f;
        if (k > 0 && !(m > s->md[k - 1]))
            throw ArrayInputError{k, "md",
                                  "station " + std::to_string(k) + ": MD = " + std::to_string(pm[k]) +
                                      " is not greater than the previous station's; MD must be "
                                      "strictly increasing"};
        if (pt && k > 0 && pt[k] < pt[k - 1])
            throw ArrayInputError{k, "time_s",
                                  "station " + std::to_string(k) + ": time_s = " +
                                      std::to_string(pt[k]) + " is earlier than the previous "
                                      "station's; elapsed time must not decrease"};
        s->md[k] = m;
        s->inc[k] = pi[k] * kDeg;
        s->azi[k] = eou::wrap_two_pi(pa[k] * kDeg);
        if (pt) s->time_s[k] = pt[k];
        if (pv) s->tvd[k] = pv[k] * f;
    }
    return Survey{s, depth_unit, {}};
}

Survey read_survey(const std::string& path, std::optional<std::string> depth_unit,
                   std::optional<std::string> azimuth_reference) {
    eou::io::SurveyReadOptions o;
    if (depth_unit) {
        o.depth_unit = eou::io::parse_depth_unit(*depth_unit);
        if (!o.depth_unit) throw eou::Error("depth_unit = \"" + *depth_unit + "\"; expected m, ft or usft");
    }
    if (azimuth_reference) {
        o.azimuth_reference = eou::io::parse_azimuth_reference(*azimuth_reference);
        if (!o.azimuth_reference)
            throw eou::Error("azimuth_reference = \"" + *azimuth_reference +
                             "\"; expected true, grid or magnetic");
    }
    if (path == "-") throw eou::Error("read_survey: '-' (stdin) is not supported; give a file path");
    eou::io::SurveyReadResult r = eou::io::read_survey_csv_file(path, std::cin, o);
    auto s = std::make_shared<eou::Survey>(std::move(r.survey));
    return Survey{s, eou::io::depth_unit_name(r.depth_unit), std::move(r.warnings)};
}

// A survey program (docs/survey-program.md): legs of models over MD ranges. to_md is kept in the
// survey's depth unit, as in a program file, and converted to m for the survey it runs with (as
// `eou run --program` does, src/cli/program_options.cpp).
struct Program {
    struct Leg {
        std::shared_ptr<const eou::ToolModel> model;
        std::optional<double> to_md; // survey depth unit; unset: to the end
        std::string name;
        eou::SourceLocation where;
        bool to_md_given = true; // false: placed by the survey's leg column (by name)
    };
    std::string name, file, survey;
    eou::WellParameters well;
    eou::TieOn tie_on;
    std::vector<Leg> legs;
    std::vector<std::string> warnings;
    // A sidetrack (docs/survey-program.md §5): the parent program with the survey it names
    // (read when the program is read), and the kick-off MD in the sidetrack survey's unit.
    std::shared_ptr<const Program> parent;
    std::shared_ptr<const eou::Survey> parent_survey;
    double parent_depth_factor = 1;
    std::string parent_depth_unit;
    std::optional<double> kop_md;
    eou::SourceLocation kop_where;
    bool by_column() const {
        return std::any_of(legs.begin(), legs.end(), [](const Leg& l) { return !l.to_md_given; });
    }
};

void check_legs(const Program& p) {
    std::vector<eou::io::ProgramLegSpec> specs;
    for (const auto& l : p.legs) {
        eou::io::ProgramLegSpec spec;
        spec.to_md = l.to_md;
        spec.name = l.name;
        spec.where = l.where;
        specs.push_back(spec);
    }
    if (specs.empty()) throw eou::Error("a program needs at least one leg");
    eou::io::check_program_legs(specs);
}

Program make_program(const py::sequence& legs, const std::string& name,
                     std::optional<Array> tie_on_cov) {
    Program p;
    p.name = name;
    for (std::size_t i = 0; i < legs.size(); ++i) {
        const py::sequence item = legs[i].cast<py::sequence>();
        if (item.size() < 2 || item.size() > 3)
            throw eou::Error("legs[" + std::to_string(i) + "]: expected (model, to_md) or "
                             "(model, to_md, name) with to_md None for the last leg");
        Program::Leg l;
        l.model = item[0].cast<const Model&>().model;
        if (!item[1].is_none()) {
            l.to_md = item[1].cast<double>();
            require_finite_param("to_md", l.to_md);
        }
        if (item.size() == 3) l.name = item[2].cast<std::string>();
        l.where = {"legs", 0, 0, "legs[" + std::to_string(i) + "]"};
        p.legs.push_back(std::move(l));
    }
    if (tie_on_cov) {
        const Array& c = *tie_on_cov;
        if (c.ndim() != 2 || c.shape(0) != 3 || c.shape(1) != 3)
            throw eou::Error("tie_on_cov must be a 3x3 array (NEV, 1-sigma, m2)");
        const double* d = c.data();
        for (int k = 0; k < 9; ++k)
            if (!std::isfinite(d[k])) throw eou::Error("tie_on_cov has a non-finite element");
        p.tie_on.cov = {d[0], d[4], d[8], d[1], d[2], d[5]};
        p.tie_on.has_cov = true;
    }
    check_legs(p);
    return p;
}

std::string canonical_path(const std::string& p) {
    std::error_code ec;
    const auto c = std::filesystem::weakly_canonical(p, ec);
    return ec ? p : c.string();
}

// read_program_file, then the models of the legs, each file loaded once (as load_program_tools
// in src/cli/program_options.cpp). A sidetrack's parents are read with it, each with the survey
// its program names, in the order and with the refusals of `eou run --program`
// (program_options.cpp resolve: a parent without survey:, a cycle of parents).
Program read_program_chain(const std::string& path, std::vector<std::string>& chain) {
    const eou::io::ProgramFile f = eou::io::read_program_file(path);
    Program p;
    p.name = !f.name.empty() ? f.name : f.file;
    p.file = f.file;
    p.survey = f.survey;
    p.well = f.well;
    p.tie_on = f.tie_on;
    p.kop_md = f.kop_md;
    p.kop_where = f.kop_where;
    std::map<std::string, std::shared_ptr<const eou::ToolModel>> by_path;
    for (const eou::io::ProgramLegSpec& s : f.legs) {
        auto it = by_path.find(s.model);
        if (it == by_path.end()) {
            std::shared_ptr<eou::ToolModel> m;
            try {
                m = std::make_shared<eou::ToolModel>(eou::io::load_model_file(s.model));
            } catch (const eou::InputError& e) {
                if (e.where().file == s.model && e.where().line == 0)
                    throw eou::InputError(s.where, "model '" + s.model + "' of this leg: " + e.message());
                throw;
            }
            for (const auto& w : m->load_warnings) p.warnings.push_back(w);
            it = by_path.emplace(s.model, m).first;
        }
        p.legs.push_back({it->second, s.to_md, s.name, s.where, s.to_md_given});
    }
    if (f.parent.empty()) return p;
    const std::string key = canonical_path(f.parent);
    for (const auto& c : chain)
        if (c == key)
            throw eou::InputError(f.parent_where,
                                  "parent '" + f.parent + "' is already in this chain of "
                                  "sidetracks (a cycle of parents); expected each program's "
                                  "parent to be an earlier well");
    chain.push_back(key);
    auto parent = std::make_shared<Program>(read_program_chain(f.parent, chain));
    if (parent->survey.empty())
        throw eou::InputError(f.parent_where,
                              "parent '" + f.parent + "' has no survey: key; a sidetrack's "
                              "parent program must name its survey");
    const Survey ps = read_survey(parent->survey, std::nullopt, std::nullopt);
    for (const auto& w : ps.warnings) p.warnings.push_back(w);
    for (const auto& w : parent->warnings) p.warnings.push_back(w);
    p.parent_survey = ps.survey;
    p.parent_depth_unit = ps.depth_unit;
    const auto du = eou::io::parse_depth_unit(ps.depth_unit);
    p.parent_depth_factor = du ? eou::io::depth_unit_factor(*du) : 1.0;
    p.parent = std::move(parent);
    return p;
}

Program read_program(const std::string& path) {
    std::vector<std::string> chain = {canonical_path(path)};
    return read_program_chain(path, chain);
}

double depth_factor(const Survey& s) {
    const auto du = eou::io::parse_depth_unit(s.depth_unit);
    return du ? eou::io::depth_unit_factor(*du) : 1.0;
}

eou::WellTools program_tools(const Program& p, double factor) {
    eou::WellTools t;
    t.program = true;
    t.well = p.well;
    t.well_source = p.file;
    t.tie_on = p.tie_on;
    for (const auto& l : p.legs) {
        eou::ToolLeg leg;
        leg.model = l.model.get();
        leg.to_md = l.to_md ? *l.to_md * factor : std::numeric_limits<double>::infinity();
        leg.name = l.name;
        leg.where = l.where;
        t.legs.push_back(leg);
    }
    return t;
}

// Result of one run: numpy arrays owned by Python (copied out of the engine's blocks).
struct Result {
    double sigma = 2.0;
    std::vector<std::string> terms;
    std::vector<std::string> term_legs; // programs: the leg of each term as `eou run --per-term`
    std::vector<std::string> warnings;  // prints it: "well" (W, G) or the 1-based leg
    bool program = false;
    py::dict timing; // seconds: engine, convert (numpy arrays out)
    py::object md, inc, azi, north, east, tvd, cov, sigma_nev, horiz_major, horiz_minor,
        horiz_major_azi, axes, axes_azi, axes_inc, per_term;
    py::object leg = py::none(); // programs: leg of each station, 1-based (StationRow::leg + 1)
};

// Plain C++ buffers filled with the GIL released.
struct Buffers {
    std::size_t n = 0;
    std::vector<double> md, inc, azi, north, east, tvd, cov, sigma_nev, hmaj, hmin, hazi, axes,
        axes_azi, axes_inc;
    std::vector<std::vector<double>> per_term; // [t][k*9 + i*3 + j]
    std::vector<std::int64_t> leg;
    std::vector<std::string> terms, term_legs, warnings;
    std::vector<std::size_t> kept; // stations= : the stations kept, in order (empty: all)
};

void put_cov(double* d, const eou::Cov6& c) {
    d[0] = c.nn; d[1] = c.ne; d[2] = c.nv;
    d[3] = c.ne; d[4] = c.ee; d[5] = c.ev;
    d[6] = c.nv; d[7] = c.ev; d[8] = c.vv;
}

void run_engine(const eou::WellTools& tools, const eou::Survey& survey, double sigma, bool per_term,
                Buffers& b, eou::io::StationSelection& selection) {
    const std::size_t n = survey.size();
    b.n = n;
    for (auto* v : {&b.md, &b.inc, &b.azi, &b.north, &b.east, &b.tvd, &b.hmaj, &b.hmin, &b.hazi})
        v->assign(n, 0.0);
    b.cov.assign(n * 9, 0.0);
    for (auto* v : {&b.sigma_nev, &b.axes, &b.axes_azi, &b.axes_inc}) v->assign(n * 3, 0.0);

    eou::RunSettings rs;
    rs.sigma = sigma;
    rs.propagation.per_term = per_term;
    rs.ellipsoid = true;
    eou::WellRun run(tools, survey, rs, {});
    if (tools.program) b.leg.assign(n, 0);
    // Term names: the model's codes; for a program with several legs, R and S terms (one source
    // per leg) as CODE@legN and W and G terms (one per well) as CODE, as in `eou compare --budget`.
    for (std::size_t t = 0; t < run.terms().size(); ++t) {
        std::string code = run.terms()[t]->code;
        if (tools.program && tools.legs.size() > 1 && run.term_leg(t) != eou::WellRun::kWholeWell)
            code += "@leg" + std::to_string(run.term_leg(t) + 1);
        b.terms.push_back(std::move(code));
        b.term_legs.push_back(run.term_leg(t) == eou::WellRun::kWholeWell
                                  ? std::string("well")
                                  : std::to_string(run.term_leg(t) + 1));
    }
    if (per_term) b.per_term.assign(b.terms.size(), std::vector<double>(n * 9, 0.0));
    eou::WellRun::Block block;
    std::size_t seen = 0;
    while (run.next(block)) {
        for (const eou::StationRow& r : block.rows) {
            const std::size_t k = r.index;
            if (k >= n) throw eou::InternalError("well run produced station " + std::to_string(k) +
                                                 " of a survey of " + std::to_string(n));
            ++seen;
            if (!selection.all() && (k + 1 < n ? selection.keep(r) : selection.keep_last(r)))
                b.kept.push_back(k);
            b.md[k] = r.md;
            b.inc[k] = r.inc / kDeg;
            b.azi[k] = r.azi / kDeg;
            b.north[k] = r.north;
            b.east[k] = r.east;
            b.tvd[k] = r.tvd;
            if (tools.program) b.leg[k] = static_cast<std::int64_t>(r.leg) + 1;
            put_cov(&b.cov[k * 9], r.cov);
            const eou::StationUncertainty& u = r.k_sigma;
            b.sigma_nev[k * 3 + 0] = u.sigma_n;
            b.sigma_nev[k * 3 + 1] = u.sigma_e;
            b.sigma_nev[k * 3 + 2] = u.sigma_v;
            b.hmaj[k] = u.horizontal.major;
            b.hmin[k] = u.horizontal.minor;
            b.hazi[k] = u.horizontal.major_azi / kDeg;
            for (int a = 0; a < 3; ++a) {
                b.axes[k * 3 + a] = u.ellipsoid.axis[a];
                b.axes_azi[k * 3 + a] = u.ellipsoid.azimuth[a] / kDeg;
                b.axes_inc[k * 3 + a] = u.ellipsoid.inclination[a] / kDeg;
            }
            if (per_term) {
                const std::size_t j = r.index - block.raw.first;
                for (std::size_t t = 0; t < block.raw.per_term.size(); ++t) {
                    const auto& p = block.raw.per_term[t];
                    put_cov(&b.per_term[t][k * 9],
                            {p[0][j], p[1][j], p[2][j], p[3][j], p[4][j], p[5][j]});
                }
            }
        }
    }
    if (seen != n)
        throw eou::InternalError("well run produced " + std::to_string(seen) + " rows for " +
                                 std::to_string(n) + " stations");
    b.warnings = run.warnings();
    if (selection.all()) return;
    selection.finish(); // a listed MD without a station is an error, as in `eou run --stations`
    // Keep the selected stations only (the same rule as `eou run --stations`).
    auto gather = [&](std::vector<double>& v, std::size_t w) {
        std::vector<double> o;
        o.reserve(b.kept.size() * w);
        for (std::size_t k : b.kept) o.insert(o.end(), v.begin() + static_cast<long>(k * w),
                                              v.begin() + static_cast<long>((k + 1) * w));
        v.swap(o);
    };
    for (auto* v : {&b.md, &b.inc, &b.azi, &b.north, &b.east, &b.tvd, &b.hmaj, &b.hmin, &b.hazi})
        gather(*v, 1);
    gather(b.cov, 9);
    for (auto* v : {&b.sigma_nev, &b.axes, &b.axes_azi, &b.axes_inc}) gather(*v, 3);
    for (auto& v : b.per_term) gather(v, 9);
    if (!b.leg.empty()) {
        std::vector<std::int64_t> o;
        for (std::size_t k : b.kept) o.push_back(b.leg[k]);
        b.leg.swap(o);
    }
    b.n = b.kept.size();
}

py::array_t<double> move_out(const std::vector<double>& v, std::vector<py::ssize_t> shape) {
    py::array_t<double> a(shape);
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

Result run_tools(const eou::WellTools& tools, const eou::Survey& survey, double sigma,
                 bool per_term, const std::string& stations) {
    if (!(sigma > 0) || !std::isfinite(sigma)) throw eou::Error("sigma must be a positive number");
    // stations= as `eou run --stations` (td, every:N, every:30m, md:LIST; MDs in metres here).
    eou::io::StationSelection selection(stations, 1.0);
    Buffers b;
    const auto t0 = std::chrono::steady_clock::now();
    {
        py::gil_scoped_release release;
        run_engine(tools, survey, sigma, per_term, b, selection);
    }
    const auto t1 = std::chrono::steady_clock::now();
    const auto n = static_cast<py::ssize_t>(b.n);
    Result r;
    r.sigma = sigma;
    r.terms = b.terms;
    r.term_legs = b.term_legs;
    r.program = tools.program;
    r.warnings = b.warnings;
    r.md = move_out(b.md, {n});
    r.inc = move_out(b.inc, {n});
    r.azi = move_out(b.azi, {n});
    r.north = move_out(b.north, {n});
    r.east = move_out(b.east, {n});
    r.tvd = move_out(b.tvd, {n});
    r.cov = move_out(b.cov, {n, 3, 3});
    r.sigma_nev = move_out(b.sigma_nev, {n, 3});
    r.horiz_major = move_out(b.hmaj, {n});
    r.horiz_minor = move_out(b.hmin, {n});
    r.horiz_major_azi = move_out(b.hazi, {n});
    r.axes = move_out(b.axes, {n, 3});
    r.axes_azi = move_out(b.axes_azi, {n, 3});
    r.axes_inc = move_out(b.axes_inc, {n, 3});
    if (tools.program) {
        py::array_t<std::int64_t> leg(n);
        std::copy(b.leg.begin(), b.leg.end(), leg.mutable_data());
        r.leg = leg;
    }
    if (per_term) {
        py::dict d;
        for (std::size_t t = 0; t < b.terms.size(); ++t)
            d[py::str(b.terms[t])] = move_out(b.per_term[t], {n, 3, 3});
        r.per_term = d;
    } else {
        r.per_term = py::none();
    }
    const auto t2 = std::chrono::steady_clock::now();
    r.timing["engine_s"] = std::chrono::duration<double>(t1 - t0).count();
    r.timing["convert_s"] = std::chrono::duration<double>(t2 - t1).count();
    return r;
}

Result run(const Model& model, const Survey& survey, double sigma, bool per_term,
           const std::string& stations) {
    Result r = run_tools(eou::WellTools(*model.model), *survey.survey, sigma, per_term, stations);
    if (survey.survey->has_leg_column) // as `eou run --model` warns (src/cli/cmd_run.cpp)
        r.warnings.insert(r.warnings.begin(),
                          survey.survey->source + ": the leg column names survey-program legs; "
                                                  "with a single model it is not used");
    return r;
}

// The well a program measures along `survey` (`factor` m per unit of its depths): its own legs,
// or for a sidetrack the well make_sidetrack combines with its parents (src/eou/sidetrack.hpp),
// as `eou run --program` does (program_options.cpp resolve).
eou::SidetrackWell program_well(const Program& p, const eou::Survey& survey, double factor,
                                const std::string& unit) {
    eou::WellTools own = program_tools(p, factor);
    eou::SidetrackWell w;
    if (!p.parent) {
        w.survey = survey;
        w.tools = std::move(own);
        return w;
    }
    const eou::SidetrackWell parent =
        program_well(*p.parent, *p.parent_survey, p.parent_depth_factor, p.parent_depth_unit);
    if (p.parent_depth_factor != factor)
        throw eou::InputError(p.kop_where, "the parent's survey is in " + p.parent_depth_unit +
                                               " and the sidetrack's in " + unit +
                                               "; expected both in one depth unit");
    return eou::make_sidetrack(parent.survey, parent.tools, *p.kop_md * factor, survey, own,
                               p.kop_where);
}

// A program along a survey: a sidetrack combined with its parents first; legs placed by the
// survey's leg column when it has one (eou::set_legs_from_column, docs/survey-program.md §3), as
// `eou run --program` (src/cli/cmd_run.cpp).
Result run_program(const Program& program, const Survey& survey, double sigma, bool per_term,
                   const std::string& stations) {
    const double f = depth_factor(survey);
    const eou::Survey& s = *survey.survey;
    if (program.parent) {
        if (program.by_column())
            throw eou::Error("the sidetrack program has legs without to_md, but a sidetrack's "
                             "legs are not placed by a leg column; expected to_md on every leg");
        const eou::SidetrackWell w = program_well(program, s, f, survey.depth_unit);
        return run_tools(w.tools, w.survey, sigma, per_term, stations);
    }
    eou::WellTools tools = program_tools(program, f);
    if (program.by_column() && !s.has_leg_column)
        throw eou::Error("the program has legs without to_md, placed by name by a 'leg' column, "
                         "but survey " + s.source + " has no leg column; expected a leg (or "
                         "tool) column, or to_md on every leg");
    if (s.has_leg_column) eou::set_legs_from_column(tools, s);
    return run_tools(tools, s, sigma, per_term, stations);
}

// pandas, or an ImportError that says what needs it and how to get it (the module itself
// imports without pandas; only the DataFrame paths need it).
py::module_ import_pandas(const char* what) {
    try {
        return py::module_::import("pandas");
    } catch (const py::error_already_set& e) {
        if (!e.matches(PyExc_ImportError)) throw;
    }
    throw py::import_error(std::string(what) + " needs pandas, which does not import; install it "
                           "(Debian: apt-get install python3-pandas) or use the numpy arrays");
}

// The unit of each station-table column (the units line of `eou run`,
// io::station_units_line): lengths m, angles deg, covariances m2 (1 sigma).
std::string column_unit(const std::string& c) {
    if (c.rfind("cov_", 0) == 0) return "m2";
    if (c == "inc" || c == "azi" || c == "horiz_major_azi" ||
        (c.rfind("axis_", 0) == 0 && c.size() > 6))
        return "deg";
    if (c == "leg" || c == "term") return "";
    return "m";
}

py::dict frame_attrs(const std::vector<std::string>& columns, const py::object& sigma,
                     const std::string& note) {
    py::dict units;
    for (const auto& c : columns) units[py::str(c)] = column_unit(c);
    py::dict attrs;
    attrs["units"] = units;
    attrs["sigma"] = sigma;
    attrs["note"] = note;
    return attrs;
}

// Result.to_pandas(): the columns of the `eou run` table (io::station_columns(true), then leg
// for a program), in its order; float64 columns, leg int64. per_term=True: the long table of
// `eou run --per-term` (md, [leg,] term, cov_*), one row per station and term then TOTAL; leg
// is "well" for W and G terms, the 1-based leg for R and S terms, "" for TOTAL, as printed.
// attrs: units (column -> unit), sigma (K of the K-sigma columns; None for per_term).
py::object to_pandas(const Result& r, bool per_term) {
    py::module_ pd = import_pandas("Result.to_pandas()");
    py::module_ np = py::module_::import("numpy");
    const int ij[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
    const char* cov_names[6] = {"cov_nn", "cov_ee", "cov_vv", "cov_ne", "cov_nv", "cov_ev"};
    py::dict cols;
    std::vector<std::string> names;
    auto add = [&](const std::string& name, py::object v) {
        cols[py::str(name)] = np.attr("ascontiguousarray")(v);
        names.push_back(name);
    };
    if (per_term) {
        if (r.per_term.is_none())
            throw eou::Error("to_pandas(per_term=True): this result has no per-term "
                             "covariances; run with per_term=True");
        const py::dict pt = r.per_term.cast<py::dict>();
        const auto n = static_cast<std::size_t>(py::len(r.md));
        const std::size_t nt = r.terms.size() + 1; // the terms, then TOTAL
        const auto rows = static_cast<py::ssize_t>(n * nt);
        py::array_t<double> md(rows);
        std::vector<py::array_t<double>> c(6, py::array_t<double>(0));
        for (auto& a : c) a = py::array_t<double>(rows);
        py::list term(rows), leg(rows);
        const auto mdv = r.md.cast<py::array_t<double>>();
        std::vector<py::array_t<double>> covs;
        for (const auto& t : r.terms) covs.push_back(pt[py::str(t)].cast<py::array_t<double>>());
        covs.push_back(r.cov.cast<py::array_t<double>>());
        for (std::size_t k = 0; k < n; ++k)
            for (std::size_t t = 0; t < nt; ++t) {
                const std::size_t row = k * nt + t;
                md.mutable_data()[row] = mdv.data()[k];
                const bool total = t + 1 == nt;
                std::string code = total ? "TOTAL" : r.terms[t];
                if (!total && r.program) code = code.substr(0, code.find('@'));
                term[row] = code;
                leg[row] = total ? std::string() : r.program ? r.term_legs[t] : std::string();
                const double* d = covs[t].data() + k * 9;
                for (int q = 0; q < 6; ++q) c[q].mutable_data()[row] = d[ij[q][0] * 3 + ij[q][1]];
            }
        add("md", md);
        if (r.program) add("leg", np.attr("array")(leg, "object"));
        add("term", np.attr("array")(term, "object"));
        for (int q = 0; q < 6; ++q) add(cov_names[q], c[q]);
        py::object df = pd.attr("DataFrame")(cols);
        df.attr("attrs").attr("update")(frame_attrs(
            names, py::none(), "one row per station and term, then TOTAL; cov_* 1-sigma NEV"));
        return df;
    }
    py::object cov = r.cov, s = r.sigma_nev, ax = r.axes, az = r.axes_azi, ai = r.axes_inc;
    auto col = [](const py::object& a, int j) { return a[py::make_tuple(py::ellipsis(), j)]; };
    for (const std::string& c : eou::io::station_columns(true)) {
        if (c == "md") add(c, r.md);
        else if (c == "inc") add(c, r.inc);
        else if (c == "azi") add(c, r.azi);
        else if (c == "north") add(c, r.north);
        else if (c == "east") add(c, r.east);
        else if (c == "tvd") add(c, r.tvd);
        else if (c == "sigma_n") add(c, col(s, 0));
        else if (c == "sigma_e") add(c, col(s, 1));
        else if (c == "sigma_v") add(c, col(s, 2));
        else if (c == "horiz_major") add(c, r.horiz_major);
        else if (c == "horiz_minor") add(c, r.horiz_minor);
        else if (c == "horiz_major_azi") add(c, r.horiz_major_azi);
        else if (c.rfind("cov_", 0) == 0) {
            int q = 0;
            while (q < 6 && c != cov_names[q]) ++q;
            if (q == 6) throw eou::InternalError("station column " + c + " unknown to to_pandas");
            add(c, cov[py::make_tuple(py::ellipsis(), ij[q][0], ij[q][1])]);
        } else if (c.rfind("axis_", 0) == 0) {
            const int a = c[5] - '1';
            if (c.size() == 6) add(c, col(ax, a));
            else if (c.substr(6) == "_azi") add(c, col(az, a));
            else if (c.substr(6) == "_inc") add(c, col(ai, a));
            else throw eou::InternalError("station column " + c + " unknown to to_pandas");
        } else {
            throw eou::InternalError("station column " + c + " unknown to to_pandas");
        }
    }
    if (!r.leg.is_none()) add("leg", r.leg);
    py::object df = pd.attr("DataFrame")(cols);
    df.attr("attrs").attr("update")(frame_attrs(
        names, py::float_(r.sigma),
        "cov_* 1-sigma NEV covariance; sigma_*, horiz_*, axis_1..3 K-sigma (K = attrs['sigma'])"));
    return df;
}

// A list of dicts, or a DataFrame of them when pandas imports.
py::object rows_or_frame(const py::list& rows) {
    try {
        py::module_ pd = py::module_::import("pandas");
        return pd.attr("DataFrame")(rows);
    } catch (const py::error_already_set& e) {
        if (!e.matches(PyExc_ImportError)) throw;
    }
    return rows;
}

// eou.compare: compare_all (src/eou/compare.hpp) over models and/or programs × surveys. Rows are
// dicts keyed as the `eou compare` columns (docs/cli.md), best first; a DataFrame when pandas
// imports.
py::object compare(const py::sequence& candidates, const py::sequence& surveys_in,
                   const std::vector<std::string>& tolerances, double sigma,
                   const std::string& policy, const std::string& metric, bool budget) {
    if (!(sigma > 0) || !std::isfinite(sigma)) throw eou::Error("sigma must be a positive number");
    eou::CompareOptions opt;
    opt.sigma = sigma;
    if (policy == "as-built") opt.policy = eou::TolerancePolicy::AsBuilt;
    else if (policy == "capability") opt.policy = eou::TolerancePolicy::Capability;
    else throw eou::Error("policy = \"" + policy + "\"; expected as-built or capability");
    if (metric == "semi-major") opt.metric = eou::HorizontalMetric::SemiMajor;
    else if (metric == "axis") opt.metric = eou::HorizontalMetric::Axis;
    else throw eou::Error("metric = \"" + metric + "\"; expected semi-major or axis");
    opt.budget = budget;
    std::vector<eou::Tolerance> tol;
    for (const auto& t : tolerances) tol.push_back(eou::parse_tolerance(t));
    if (tol.empty()) throw eou::Error("no tolerances; expected e.g. [\"h=1%\"]");

    std::vector<Survey> wrapped;
    std::vector<eou::Survey> surveys;
    for (const auto& h : surveys_in) {
        wrapped.push_back(h.cast<Survey>());
        surveys.push_back(*wrapped.back().survey);
    }
    if (surveys.empty()) throw eou::Error("no surveys to compare");
    std::vector<Model> models;
    std::vector<Program> programs;
    std::vector<std::string> labels;
    std::vector<bool> is_program;
    for (const auto& h : candidates) {
        if (py::isinstance<Model>(h)) {
            models.push_back(h.cast<Model>());
            labels.push_back(models.back().model->info.short_name);
            is_program.push_back(false);
        } else {
            programs.push_back(h.cast<Program>());
            if (programs.back().parent || programs.back().by_column())
                throw eou::Error("compare: program '" + programs.back().name + "' is a sidetrack "
                                 "or places its legs by a leg column; compare takes programs "
                                 "with to_md on every leg (run it with eou.run)");
            labels.push_back(programs.back().name.empty() ? "program" : programs.back().name);
            is_program.push_back(true);
        }
    }
    if (labels.empty()) throw eou::Error("nothing to compare; expected models or programs");
    // A program's to_md is in the survey's depth unit: one unit for all surveys (as `eou compare`).
    double factor = depth_factor(wrapped[0]);
    if (!programs.empty())
        for (const auto& w : wrapped)
            if (w.depth_unit != wrapped[0].depth_unit)
                throw eou::Error("the surveys are in different depth units (" +
                                 wrapped[0].depth_unit + ", " + w.depth_unit +
                                 "), but a program's to_md is in the survey's unit; expected one "
                                 "unit");
    std::vector<eou::WellTools> tools;
    std::size_t mi = 0, pi = 0;
    for (bool prog : is_program)
        tools.push_back(prog ? program_tools(programs[pi++], factor) : eou::WellTools(*models[mi++].model));
    std::vector<eou::CompareRow> rows;
    {
        py::gil_scoped_release release;
        rows = eou::compare_all(tools, labels, surveys, tol, opt);
    }
    py::list out;
    for (const auto& r : rows) {
        if (!std::isfinite(r.worst))
            throw eou::NumericError(r.model + " / " + r.survey + ": utilisation is infinite (a "
                                    "depth-proportional limit of 0 at the tie-on with a non-zero "
                                    "error)");
        py::dict d;
        d["model"] = r.model;
        d["survey"] = r.survey;
        d["model_index"] = r.model_index;
        d["survey_index"] = r.survey_index;
        d["td"] = r.td;
        d["n"] = r.n;
        d["e"] = r.e;
        d["tvd"] = r.tvd;
        d["horiz_major"] = r.horiz;
        d["worst_utilisation"] = r.worst;
        d["worst_tolerance"] = r.worst_tolerance;
        d["first_exceeded_md"] = r.first_exceeded_md ? py::object(py::float_(*r.first_exceeded_md))
                                                     : py::object(py::none());
        d["verdict"] = r.pass ? "PASS" : "FAIL";
        d["policy"] = std::string(eou::policy_name(opt.policy));
        if (budget) d["budget"] = r.budget;
        d["warnings"] = r.warnings;
        out.append(d);
    }
    return rows_or_frame(out);
}

// eou.allan: allan::analyse (src/eou/allan.hpp) on one record, as `eou allan` does per column:
// rate samples integrated to phase (allan::rate_to_phase), or angle samples used as the phase.
py::dict allan(const Array& samples, double rate, const std::string& type, const py::object& taus,
               bool integrated, std::optional<int> alpha, double confidence) {
    if (samples.ndim() != 1) throw eou::Error("samples must be a one-dimensional array");
    if (!(rate > 0) || !std::isfinite(rate)) throw eou::Error("rate must be a positive number (Hz)");
    if (!(confidence > 0 && confidence < 1)) throw eou::Error("confidence must be in (0, 1)");
    if (alpha && (*alpha < -2 || *alpha > 2)) throw eou::Error("alpha must be in [-2, 2]");
    const auto e = eou::allan::parse_estimator(type);
    if (!e) throw eou::Error("type = \"" + type + "\"; expected adev, oadev or mdev");
    const auto n = static_cast<std::size_t>(samples.shape(0));
    const double* p = samples.data();
    for (std::size_t k = 0; k < n; ++k)
        if (!std::isfinite(p[k]))
            throw ArrayInputError{k, "samples", "sample " + std::to_string(k) + " = " +
                                                    std::to_string(p[k]) + " is not a finite number"};
    const double tau0 = 1.0 / rate;
    std::vector<double> phase = integrated
                                    ? std::vector<double>(p, p + n)
                                    : eou::allan::rate_to_phase(std::span<const double>(p, n), tau0);
    const auto n_phase = static_cast<std::int64_t>(phase.size());
    std::vector<std::int64_t> factors;
    if (py::isinstance<py::str>(taus)) {
        const auto name = taus.cast<std::string>();
        if (name == "octave") factors = eou::allan::averaging_factors(eou::allan::TauSet::Octave, n_phase);
        else if (name == "decade") factors = eou::allan::averaging_factors(eou::allan::TauSet::Decade, n_phase);
        else if (name == "all") factors = eou::allan::averaging_factors(eou::allan::TauSet::All, n_phase);
        else throw eou::Error("taus = \"" + name + "\"; expected octave, decade, all or averaging factors");
    } else {
        for (const auto& h : taus.cast<py::sequence>()) {
            const double v = h.cast<double>();
            const auto m = static_cast<std::int64_t>(v);
            if (!(v >= 1) || static_cast<double>(m) != v)
                throw eou::Error("taus: " + std::to_string(v) + " is not an averaging factor (an "
                                 "integer >= 1)");
            if (eou::allan::term_count(*e, n_phase, m) < 1)
                throw eou::Error("taus: averaging factor " + std::to_string(m) + " is too long for " +
                                 std::string(eou::allan::estimator_name(*e)) + " of " +
                                 std::to_string(n) + " samples");
            factors.push_back(m);
        }
        std::sort(factors.begin(), factors.end());
        factors.erase(std::unique(factors.begin(), factors.end()), factors.end());
    }
    if (factors.empty())
        throw eou::Error(std::to_string(n) + " samples are too few for an Allan deviation (need at "
                         "least 4)");
    std::vector<eou::allan::Row> rows;
    {
        py::gil_scoped_release release;
        rows = eou::allan::analyse(phase, tau0, *e, factors, alpha, confidence);
    }
    const auto k = static_cast<py::ssize_t>(rows.size());
    py::array_t<std::int64_t> m(k), terms(k), al(k);
    py::array_t<double> tau(k), dev(k), edf(k), lo(k), hi(k), vlo(k), vhi(k);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (py::ssize_t i = 0; i < k; ++i) {
        const auto& r = rows[static_cast<std::size_t>(i)];
        m.mutable_data()[i] = r.point.m;
        terms.mutable_data()[i] = r.point.terms;
        al.mutable_data()[i] = r.alpha;
        tau.mutable_data()[i] = r.point.tau;
        dev.mutable_data()[i] = r.point.deviation;
        edf.mutable_data()[i] = r.edf > 0 ? r.edf : nan;
        lo.mutable_data()[i] = r.edf > 0 ? r.chi2.lo : nan;
        hi.mutable_data()[i] = r.edf > 0 ? r.chi2.hi : nan;
        vlo.mutable_data()[i] = r.v30.lo;
        vhi.mutable_data()[i] = r.v30.hi;
    }
    py::dict d;
    d["m"] = m;
    d["tau"] = tau;
    d["deviation"] = dev;
    d["terms"] = terms;
    d["alpha"] = al;
    d["edf"] = edf;
    d["ci_lo"] = lo;
    d["ci_hi"] = hi;
    d["v30_lo"] = vlo;
    d["v30_hi"] = vhi;
    return d;
}

// eou.ekf: ekf::simulate (src/eou/ekf_sim.hpp) on a scenario file, one row per node and fusion
// method with the columns of the `eou ekf` summary (src/cli/cmd_ekf.cpp): angles in degrees,
// times in s; NaN where the CLI prints an empty cell (no convergence). The work is bounded
// before it runs, as --max-work does.
py::object ekf(const std::string& scenario, const std::string& schedule, int runs,
               std::uint64_t seed, const std::string& fusion, double max_work) {
    if (runs < 1) throw eou::Error("runs = " + std::to_string(runs) + "; must be >= 1");
    if (!(max_work > 0)) throw eou::Error("max_work must be a positive number");
    const eou::ekf::Scenario sc = eou::io::read_ekf_scenario_file(scenario);
    eou::ekf::RunOptions ro;
    ro.schedule = eou::ekf::parse_schedule(schedule);
    ro.runs = runs;
    ro.seed = seed;
    if (fusion == "naive") ro.fusions = {eou::ekf::Fusion::Naive};
    else if (fusion == "ci") ro.fusions = {eou::ekf::Fusion::CovarianceIntersection};
    else if (fusion == "both")
        ro.fusions = {eou::ekf::Fusion::Naive, eou::ekf::Fusion::CovarianceIntersection};
    else throw eou::Error("fusion = \"" + fusion + "\"; expected naive, ci or both");
    const double steps = eou::ekf::simulation_steps(sc, ro);
    if (steps > max_work)
        throw eou::InputError({scenario, 0, 0, "max_work"},
                              "this simulation takes " + std::to_string(steps) +
                                  " filter steps (samples per run x runs x nodes), more than "
                                  "max_work = " + std::to_string(max_work));
    eou::ekf::SimResult r;
    {
        py::gil_scoped_release release;
        r = eou::ekf::simulate(sc, ro);
    }
    py::list out;
    for (const auto& n : r.nodes) {
        py::dict d;
        d["schedule"] = schedule;
        d["node"] = n.node;
        d["fusion"] = std::string(eou::ekf::fusion_name(n.fusion));
        d["runs"] = n.runs;
        d["scored_samples"] = n.evaluated_samples;
        d["rms_yaw_deg"] = n.rms_yaw / kDeg;
        d["rms_yaw_all_deg"] = n.rms_yaw_all / kDeg;
        d["rms_inclination_deg"] = n.rms_inclination / kDeg;
        d["rms_azimuth_deg"] = n.rms_azimuth / kDeg;
        d["azimuth_p05_deg"] = n.azimuth_p05 / kDeg;
        d["azimuth_p50_deg"] = n.azimuth_p50 / kDeg;
        d["azimuth_p95_deg"] = n.azimuth_p95 / kDeg;
        d["yaw_p05_deg"] = n.yaw_p05 / kDeg;
        d["yaw_p50_deg"] = n.yaw_p50 / kDeg;
        d["yaw_p95_deg"] = n.yaw_p95 / kDeg;
        d["predicted_yaw_sigma_deg"] = n.predicted_yaw_sigma / kDeg;
        d["bias_convergence_p05_s"] = n.convergence_p05;
        d["bias_convergence_p50_s"] = n.convergence_p50;
        d["bias_convergence_p95_s"] = n.convergence_p95;
        d["converged_fraction"] = n.converged_fraction;
        d["nees"] = n.anees;
        d["nees_lo95"] = n.anees_lo;
        d["nees_hi95"] = n.anees_hi;
        d["nees_in_bounds"] = n.in_bounds_fraction;
        d["nees_scored"] = n.anees_scored;
        d["nees_yaw"] = n.anees_yaw;
        d["nees_yaw_lo95"] = n.anees_yaw_lo;
        d["nees_yaw_hi95"] = n.anees_yaw_hi;
        out.append(d);
    }
    return rows_or_frame(out);
}

// eou.clearance: the ISCWSA separation rule between a reference well and its offsets, as
// `eou clearance --reference R --offset O... --model M` (src/cli/cmd_clearance.cpp): the wells
// from io::clearance_well (slot and hole diameter from the survey metadata or the given
// diameters, src/eou/io/clearance_inputs.hpp), reference_points and the reference covariances
// once, then per offset io::check_offset and evaluate_pair (src/eou/clearance.hpp), status from
// the policy thresholds (io::clearance_status). Offsets are evaluated one after the other with
// the GIL released. Columns as the CLI's rows; summaries as its "summary:" lines.
struct ClearanceResult {
    std::vector<std::string> columns; // the CLI's column order
    py::dict data;                    // column -> numpy array
    py::list summaries;               // one dict per offset
    std::vector<std::string> offsets, warnings;
    py::dict parameters;
};

const std::vector<std::string>& clearance_columns() {
    static const std::vector<std::string> c = {
        "offset",      "ref_md",     "ref_tvd",      "ref_north",   "ref_east",
        "offset_md",   "offset_tvd", "offset_north", "offset_east", "horiz_bearing",
        "cc_distance", "ref_pcr",    "offset_pcr",   "calc_hole",   "sf",
        "masd",        "separation", "status"};
    return c;
}

std::string clearance_unit(const std::string& c) {
    if (c == "offset" || c == "status" || c == "sf") return "";
    if (c == "horiz_bearing") return "deg";
    return "m";
}

// A well argument of eou.clearance: an eou.Survey (its metadata as read by eou.read_survey) or a
// path (str or os.PathLike) read as the CLI reads it. The name is the path as given, else the
// survey's source.
struct ClearanceSurvey {
    std::shared_ptr<const eou::Survey> survey;
    std::string name;
};

ClearanceSurvey clearance_survey(const py::handle& h, std::vector<std::string>& warnings) {
    if (py::isinstance<Survey>(h)) {
        const Survey& s = h.cast<const Survey&>();
        return {s.survey, s.survey->source};
    }
    const std::string path = py::module_::import("os").attr("fspath")(h).cast<std::string>();
    Survey s = read_survey(path, std::nullopt, std::nullopt);
    for (auto& w : s.warnings) warnings.push_back(w);
    return {s.survey, path};
}

// One offset evaluated: its rows and what its summary says.
struct Evaluated {
    eou::ClearancePair pair;
    double radius = 0;
    std::string diameter_source;
    std::vector<std::string> warnings;
};

// The rows of every offset as numpy columns (status from the policy) and one summary per offset.
void fill_table(ClearanceResult& out, const std::vector<std::string>& names,
                const std::vector<Evaluated>& results,
                const std::vector<eou::io::ClearanceThreshold>& policy) {
    std::size_t n = 0;
    for (const auto& e : results) {
        n += e.pair.rows.size();
        for (const auto& w : e.warnings) out.warnings.push_back(w);
    }
    const auto rows = static_cast<py::ssize_t>(n);
    py::list offset_col(rows), status_col(rows);
    std::vector<py::array_t<double>> num;
    for (std::size_t c = 1; c + 1 < clearance_columns().size(); ++c) num.emplace_back(rows);
    std::size_t j = 0;
    const double stop = eou::io::clearance_stop(policy);
    for (std::size_t i = 0; i < names.size(); ++i) {
        const auto& e = results[i];
        for (const eou::ClearanceRow& r : e.pair.rows) {
            const double v[16] = {r.ref_md,       r.ref_tvd,      r.ref_north,    r.ref_east,
                                  r.offset_md,    r.offset_tvd,   r.offset_north, r.offset_east,
                                  r.bearing / kDeg, r.distance,   r.ref_pcr,      r.offset_pcr,
                                  r.calc_hole,    r.sf,           r.masd,         r.separation};
            for (std::size_t c = 0; c < 16; ++c) {
                if (!std::isfinite(v[c]))
                    throw eou::NumericError("clearance of " + names[i] + ": " +
                                            clearance_columns()[c + 1] + " is not finite at "
                                            "reference MD " + eou::io::number_text(r.ref_md, 10));
                num[c].mutable_data()[j] = v[c];
            }
            offset_col[j] = names[i];
            status_col[j] = eou::io::clearance_status(r.sf, policy);
            ++j;
        }
        py::dict d;
        d["offset"] = names[i];
        d["rows"] = e.pair.rows.size();
        if (e.pair.rows.empty()) {
            d["min_sf"] = py::none();
            d["ref_md"] = py::none();
            d["offset_md"] = py::none();
            d["status"] = py::none();
        } else {
            const auto& m = e.pair.rows[e.pair.min_row];
            d["min_sf"] = m.sf;
            d["ref_md"] = m.ref_md;
            d["offset_md"] = m.offset_md;
            d["status"] = eou::io::clearance_status(m.sf, policy);
        }
        d["below_stop"] = !e.pair.rows.empty() && e.pair.rows[e.pair.min_row].sf < stop;
        d["hole_radius"] = e.radius;
        d["diameter_source"] = e.diameter_source;
        d["beyond_cutoff"] = e.pair.beyond_cutoff;
        d["pruned"] = e.pair.pruned;
        d["no_point"] = e.pair.no_point;
        out.summaries.append(d);
        out.offsets.push_back(names[i]);
    }
    py::module_ np = py::module_::import("numpy");
    out.columns = clearance_columns();
    out.data["offset"] = np.attr("array")(offset_col, "object");
    for (std::size_t c = 0; c < num.size(); ++c) out.data[py::str(out.columns[c + 1])] = num[c];
    out.data["status"] = np.attr("array")(status_col, "object");
}

// A well and its sidetrack (docs/clearance.md §2.3), as `eou clearance --reference R.yaml
// --offset S.yaml`: `off` kicks off from `ref`; σ_S per `mode` (eou::sidetrack_pair_rows,
// src/eou/clearance.hpp, the function the CLI calls).
Evaluated clearance_sidetrack(const Program& ref, const Program& off,
                              const eou::ClearanceOptions& co, eou::PairSigma mode, const std::string& ref_diameter, const std::string& off_diameter,
                              double& ref_radius) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!off.parent || !fs::equivalent(off.parent->file, ref.file, ec))
        throw eou::InputError({off.file, 0, 0, "parent"},
                              "not a sidetrack of the reference program " + ref.file +
                                  "; expected 'parent:' naming it");
    if (ref.parent)
        throw eou::InputError({ref.file, 0, 0, "parent"},
                              "the reference is itself a sidetrack; expected the well the offset "
                              "kicks off from to start at its own tie-on");
    if (off.survey.empty())
        throw eou::InputError({off.file, 0, 0, "survey"},
                              "no survey: key; expected the program to name its survey");
    const Survey own = read_survey(off.survey, std::nullopt, std::nullopt);
    Evaluated e;
    e.warnings = own.warnings;
    py::gil_scoped_release release;
    const eou::SidetrackWell w = program_well(off, *own.survey, depth_factor(own), own.depth_unit);
    // The parent as read with the sidetrack: its tools point to the models the sidetrack's upper
    // legs point to, as SharedWellPair requires.
    const eou::Survey& ref_survey = *off.parent_survey;
    const eou::WellTools ref_tools = program_tools(*off.parent, off.parent_depth_factor);
    const eou::Vec3 slot = eou::io::survey_slot(ref_survey);
    const double ref_d =
        eou::io::hole_diameter(ref_survey, off.parent->survey, ref_diameter, "reference_diameter")
            .metres;
    const eou::io::HoleDiameter off_d =
        eou::io::hole_diameter(w.survey, off.survey, off_diameter, "offset_diameter");
    const eou::RunSettings rs;
    eou::SidetrackPairRows pr = eou::sidetrack_pair_rows(
        ref_tools, ref_survey, w, rs, slot, 0.5 * ref_d, 0.5 * off_d.metres, mode, off.kop_where, co);
    for (auto& x : pr.warnings) e.warnings.push_back(std::move(x));
    e.pair.rows = std::move(pr.rows);
    e.pair.min_row = pr.min_row;
    e.radius = 0.5 * off_d.metres;
    e.diameter_source = off_d.source;
    ref_radius = 0.5 * ref_d;
    return e;
}

std::shared_ptr<const eou::ToolModel> model_arg(const py::object& m) {
    return m.is_none() ? nullptr : m.cast<const Model&>().model;
}

// The CLI's bounds of the rule's constants (cmd_clearance.cpp), located at the keyword.
void check_param(const char* name, double v, double lo, bool lo_open, double hi) {
    const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
    if (!ok)
        throw eou::InputError({name, 0, 0, name},
                              std::string(name) + " = " + eou::io::number_text(v, 10) +
                                  " is outside the accepted range " + (lo_open ? "(" : "[") +
                                  eou::io::number_text(lo, 10) + ", " +
                                  eou::io::number_text(hi, 10) + "]");
}

ClearanceResult clearance(const py::object& reference, const py::object& offsets_in,
                          const py::object& model, const py::object& reference_model,
                          const py::object& offset_model, double k, double sigma_pa,
                          double surface_margin, std::optional<std::string> reference_diameter,
                          std::optional<std::string> offset_diameter, const std::string& scan,
                          double step, bool correlated, bool independent, double sf_cutoff,
                          bool prune, const py::object& policy_in) {
    check_param("k", k, 0, true, 100);
    check_param("sigma_pa", sigma_pa, 0, true, 1000);
    check_param("surface_margin", surface_margin, 0, false, 1000);
    check_param("step", step, 0, false, 1e5);
    check_param("sf_cutoff", sf_cutoff, 0, false, 1e6);
    eou::ClearanceOptions co;
    co.k = k;
    co.sigma_pa = sigma_pa;
    co.surface_margin = surface_margin;
    co.step = step;
    co.correlated = correlated;
    co.sf_cutoff = sf_cutoff;
    co.prune = prune;
    if (scan == "3d") co.scan = eou::ScanMode::ThreeD;
    else if (scan == "horizontal") co.scan = eou::ScanMode::Horizontal;
    else if (scan == "normal-plane") co.scan = eou::ScanMode::NormalPlane;
    else
        throw eou::InputError({"scan", 0, 0, "scan"},
                              "scan = \"" + scan + "\"; expected 3d, horizontal or normal-plane");
    std::vector<eou::io::ClearanceThreshold> policy;
    if (policy_in.is_none()) {
        policy = eou::io::read_clearance_policy("");
    } else if (py::isinstance<py::dict>(policy_in)) {
        for (const auto& [name, v] : policy_in.cast<py::dict>())
            policy.push_back({name.cast<std::string>(), v.cast<double>()});
        policy = eou::io::clearance_policy(std::move(policy), "policy");
    } else {
        policy = eou::io::read_clearance_policy(
            py::module_::import("os").attr("fspath")(policy_in).cast<std::string>());
    }
    // The result's .parameters: the rule's constants, the scan and the policy, as run.
    auto parameters = [&](const std::string& reference_name, double ref_radius) {
        py::dict p;
        p["k"] = k;
        p["sigma_pa"] = sigma_pa;
        p["surface_margin"] = surface_margin;
        p["scan"] = scan;
        p["step"] = step;
        p["correlated"] = correlated;
        p["sf_cutoff"] = sf_cutoff;
        p["reference"] = reference_name;
        p["reference_hole_radius"] = ref_radius;
        py::dict pol;
        for (const auto& t : policy) pol[py::str(t.name)] = t.below;
        p["policy"] = pol;
        return p;
    };
    if (py::isinstance<Program>(reference) || py::isinstance<Program>(offsets_in)) {
        if (!py::isinstance<Program>(reference) || !py::isinstance<Program>(offsets_in))
            throw eou::InputError({"reference", 0, 0, "reference"},
                                  "a well and its sidetrack are given as two programs (reference "
                                  "and its sidetrack); expected both to be eou.Program");
        if (!model.is_none() || !reference_model.is_none() || !offset_model.is_none())
            throw eou::InputError({"model", 0, 0, "model"},
                                  "the programs name their models; expected no model with "
                                  "programs");
        if (step > 0 || scan != "3d" || sf_cutoff > 0)
            throw eou::InputError({"reference", 0, 0, "reference"},
                                  "a well and its sidetrack are evaluated at stations in 3-D "
                                  "only; expected no step, scan or sf_cutoff");
        if (correlated && independent)
            throw eou::InputError({"independent", 0, 0, "independent"},
                                  "correlated and independent exclude each other; expected at "
                                  "most one (neither: the deepest common point)");
        const eou::PairSigma mode = correlated    ? eou::PairSigma::Shared
                                    : independent ? eou::PairSigma::Independent
                                                  : eou::PairSigma::DeepestCommonPoint;
        const Program& rp = reference.cast<const Program&>();
        const Program& op = offsets_in.cast<const Program&>();
        ClearanceResult out;
        double ref_radius = 0;
        const std::vector<Evaluated> results = {clearance_sidetrack(
            rp, op, co, mode, reference_diameter.value_or(""), offset_diameter.value_or(""),
            ref_radius)};
        fill_table(out, {op.file}, results, policy);
        out.parameters = parameters(rp.file, ref_radius);
        out.parameters["sigma_combination"] =
            mode == eou::PairSigma::Shared        ? "shared sources removed"
            : mode == eou::PairSigma::Independent ? "independent wells"
                                                  : "deepest common point";
        return out;
    }
    auto ref_model = model_arg(reference_model);
    auto off_model = model_arg(offset_model);
    if (!ref_model) ref_model = model_arg(model);
    if (!off_model) off_model = model_arg(model);
    if (!ref_model || !off_model)
        throw eou::InputError({"model", 0, 0, "model"},
                              "no error model: give model=, or reference_model= and offset_model=");

    ClearanceResult out;
    const ClearanceSurvey ref = clearance_survey(reference, out.warnings);
    std::vector<ClearanceSurvey> offs;
    if (py::isinstance<py::str>(offsets_in) || py::isinstance<Survey>(offsets_in) ||
        py::hasattr(offsets_in, "__fspath__")) {
        offs.push_back(clearance_survey(offsets_in, out.warnings));
    } else {
        for (const auto& h : offsets_in) offs.push_back(clearance_survey(h, out.warnings));
    }
    if (offs.empty()) throw eou::InputError({"offsets", 0, 0, "offsets"}, "no offsets; expected "
                                                                          "offset surveys");
    std::vector<Evaluated> results(offs.size());
    double ref_radius = 0;
    {
        py::gil_scoped_release release;
        const eou::WellParameters none;
        const eou::TimeBase time;
        eou::io::ClearanceWellInput r = eou::io::clearance_well(
            *ref.survey, ref.name, *ref_model, none, time, reference_diameter.value_or(""),
            "reference_diameter");
        for (auto& w : r.warnings) out.warnings.push_back(std::move(w));
        ref_radius = r.well->hole_radius();
        eou::io::check_reference_step(*r.well, step, "step");
        const std::vector<eou::PathPoint> points = eou::reference_points(*r.well, step);
        std::vector<eou::Cov6> ref_cov(points.size());
        std::vector<std::vector<eou::Vec3>> ref_g(points.size());
        for (std::size_t i = 0; i < points.size(); ++i)
            ref_cov[i] = r.well->covariance(points[i], correlated ? &ref_g[i] : nullptr);
        for (std::size_t i = 0; i < offs.size(); ++i) {
            eou::io::ClearanceWellInput o = eou::io::clearance_well(
                *offs[i].survey, offs[i].name, *off_model, none, time,
                offset_diameter.value_or(""), "offset_diameter");
            eou::io::check_offset(*r.well, ref.name, *o.well, offs[i].name);
            results[i].radius = o.well->hole_radius();
            results[i].diameter_source = o.diameter_source;
            results[i].warnings = std::move(o.warnings);
            results[i].pair = eou::evaluate_pair(*r.well, points, ref_cov, ref_g, *o.well, co);
        }
    }
    std::vector<std::string> names;
    for (const auto& o : offs) names.push_back(o.name);
    fill_table(out, names, results, policy);
    out.parameters = parameters(ref.name, ref_radius);
    return out;
}

py::object clearance_to_pandas(const ClearanceResult& r, bool summary) {
    py::module_ pd = import_pandas("ClearanceResult.to_pandas()");
    py::dict units;
    py::object df;
    if (summary) {
        df = pd.attr("DataFrame")(r.summaries);
        for (const char* c : {"ref_md", "offset_md", "hole_radius"}) units[c] = "m";
    } else {
        py::dict cols;
        for (const auto& c : r.columns) {
            cols[py::str(c)] = r.data[py::str(c)];
            units[py::str(c)] = clearance_unit(c);
        }
        df = pd.attr("DataFrame")(cols);
    }
    df.attr("attrs")["units"] = units;
    df.attr("attrs")["parameters"] = r.parameters;
    df.attr("attrs")["note"] = "PCR 1 sigma; sf dimensionless; horiz_bearing grid, of the offset "
                               "point from the reference point";
    return df;
}

// eou.model_from_datasheet: the model `eou model from-datasheet` writes
// (src/cli/cmd_model_datasheet.cpp), loaded from the generated IPM YAML in memory.
Model model_from_datasheet(const std::string& path) {
    const eou::Datasheet d = eou::io::load_datasheet_yaml_file(path);
    std::vector<std::string> warnings;
    const std::string text = eou::datasheet_to_ipm_yaml(d, &warnings);
    std::shared_ptr<eou::ToolModel> m;
    try {
        m = std::make_shared<eou::ToolModel>(eou::io::load_ipm_yaml_string(text, path + " (generated model)"));
    } catch (const eou::InputError& e) {
        throw eou::InputError({path, 0, 0, e.where().field},
                              "the model built from this datasheet does not load: " + e.message() +
                                  " (line " + std::to_string(e.where().line) +
                                  " of the generated model)");
    }
    for (const auto& w : warnings) m->load_warnings.push_back(w);
    return Model{m, eou::model_hash(*m)};
}

PyObject* new_exception(py::module_& m, const char* name, PyObject* base, const char* doc) {
    const std::string full = std::string("eou.") + name;
    PyObject* e = PyErr_NewExceptionWithDoc(full.c_str(), doc, base, nullptr);
    if (!e) throw py::error_already_set();
    m.add_object(name, py::handle(e));
    return e;
}

} // namespace

PYBIND11_MODULE(eou, m) {
    m.doc() = "Wellbore position uncertainty (ISCWSA error model): numpy in, numpy/pandas out. "
              "Units: m, m2 (1 sigma covariance), degrees.";
    m.attr("__version__") = EOU_VERSION;

    g_error = new_exception(m, "Error", PyExc_Exception, "Any error reported by the eou library.");
    g_input_error = new_exception(m, "InputError", g_error,
                                  "Bad input: .file, .line, .column (0 = unknown), .field, "
                                  ".station (index into the arrays, or None), .errors "
                                  "(file, line, column, message) tuples.");
    g_model_error = new_exception(m, "ModelError", g_error, "A model that cannot be used.");
    g_numeric_error = new_exception(m, "NumericError", g_error,
                                    "A computation that would give a non-finite number.");
    py::register_exception_translator(&translate);

    py::class_<Model>(m, "Model", "A tool model (IPM) loaded by eou.load_model.")
        .def_property_readonly("id", [](const Model& x) { return x.model->info.id; })
        .def_property_readonly("short_name", [](const Model& x) { return x.model->info.short_name; })
        .def_property_readonly("revision", [](const Model& x) { return x.model->info.revision; })
        .def_property_readonly("file", [](const Model& x) { return x.model->file; })
        .def_property_readonly("hash", [](const Model& x) { return x.hash; },
                               "Content hash (src/eou/model_hash.hpp), stable across formats")
        .def_property_readonly("terms",
                               [](const Model& x) {
                                   std::vector<std::string> codes;
                                   for (const auto& t : x.model->terms) codes.push_back(t.code);
                                   return codes;
                               })
        .def_property_readonly("warnings", [](const Model& x) { return x.model->load_warnings; })
        .def("__repr__", [](const Model& x) {
            return "<eou.Model " + x.model->info.short_name + " (id " + x.model->info.id + ", " +
                   std::to_string(x.model->terms.size()) + " terms)>";
        });

    m.def("load_model", &load_model, py::arg("path"),
          "Loads a tool model: IPM YAML, ISCWSA JSON (.json) or COMPASS (.ipm), by extension.");

    py::class_<Survey>(m, "Survey",
                       "Survey stations; station 0 is the tie-on. md in depth_unit, inc and azi "
                       "in degrees; latitude, dip, declination, convergence in degrees, gravity "
                       "in m/s2, btotal in nT; time_s elapsed seconds and tvd listed TVD in depth_unit (optional).")
        .def(py::init(&make_survey), py::arg("md"), py::arg("inc"), py::arg("azi"), py::kw_only(),
             py::arg("depth_unit") = "m", py::arg("azimuth_reference") = "true",
             py::arg("latitude") = py::none(), py::arg("gravity") = py::none(),
             py::arg("btotal") = py::none(), py::arg("dip") = py::none(),
             py::arg("declination") = py::none(), py::arg("convergence") = py::none(),
             py::arg("time_s") = py::none(), py::arg("tvd") = py::none())
        .def("__len__", [](const Survey& s) { return s.survey->size(); })
        .def_property_readonly("source", [](const Survey& s) { return s.survey->source; })
        .def_property_readonly("md", [](const Survey& s) { return to_numpy(s.survey->md); },
                               "MD, m")
        .def_property_readonly("inc", [](const Survey& s) { return to_numpy(s.survey->inc, kDeg); },
                               "inclination, deg")
        .def_property_readonly("azi", [](const Survey& s) { return to_numpy(s.survey->azi, kDeg); },
                               "azimuth as surveyed, deg")
        .def_property_readonly("tvd",
                               [](const Survey& s) {
                                   return s.survey->tvd.empty() ? py::object(py::none())
                                                                : py::object(to_numpy(s.survey->tvd));
                               },
                               "listed TVD, m (None when not given)")
        .def_property_readonly("depth_unit", [](const Survey& s) { return s.depth_unit; })
        .def_property_readonly("warnings", [](const Survey& s) { return s.warnings; })
        .def("__repr__", [](const Survey& s) {
            return "<eou.Survey " + s.survey->source + " (" + std::to_string(s.survey->size()) +
                   " stations)>";
        });

    m.def("read_survey", &read_survey, py::arg("path"), py::kw_only(),
          py::arg("depth_unit") = py::none(), py::arg("azimuth_reference") = py::none(),
          "Reads a survey CSV (docs/cli.md \"Survey CSV (input)\"), metadata included.");

    py::class_<Result>(m, "Result",
                       "One well run. Arrays: md, north, east, tvd (m), inc, azi (deg), cov "
                       "(n,3,3) 1-sigma NEV covariance (m2), sigma_nev (n,3) K-sigma (m), "
                       "horiz_major/horiz_minor (m, K-sigma), horiz_major_azi (deg), axes (n,3) "
                       "K-sigma ellipsoid semi-axes (m) with axes_azi/axes_inc (deg); per_term: "
                       "dict code -> (n,3,3) when run with per_term=True, else None.")
        .def_readonly("sigma", &Result::sigma)
        .def_readonly("terms", &Result::terms)
        .def_readonly("warnings", &Result::warnings)
        .def_readonly("timing", &Result::timing)
        .def_readonly("md", &Result::md)
        .def_readonly("inc", &Result::inc)
        .def_readonly("azi", &Result::azi)
        .def_readonly("north", &Result::north)
        .def_readonly("east", &Result::east)
        .def_readonly("tvd", &Result::tvd)
        .def_readonly("cov", &Result::cov)
        .def_readonly("sigma_nev", &Result::sigma_nev)
        .def_readonly("horiz_major", &Result::horiz_major)
        .def_readonly("horiz_minor", &Result::horiz_minor)
        .def_readonly("horiz_major_azi", &Result::horiz_major_azi)
        .def_readonly("axes", &Result::axes)
        .def_readonly("axes_azi", &Result::axes_azi)
        .def_readonly("axes_inc", &Result::axes_inc)
        .def_readonly("per_term", &Result::per_term)
        .def_readonly("leg", &Result::leg,
                      "programs: leg of each station (1-based, int64; the tie-on is in leg 1); "
                      "None for a single model")
        .def("__len__", [](const Result& r) { return py::len(r.md); })
        .def("to_pandas", &to_pandas, py::arg("per_term") = false,
             "DataFrame with the columns of the `eou run` table, or with per_term=True the "
             "long table of `eou run --per-term`; attrs['units'] names each column's unit and "
             "attrs['sigma'] the K of the K-sigma columns. Needs pandas (ImportError without).");

    m.def("run", &run, py::arg("model"), py::arg("survey"), py::arg("sigma") = 2.0,
          py::arg("per_term") = false, py::arg("stations") = "all",
          "Propagates the model along the survey (the GIL is released while the engine runs). "
          "stations: all, td, every:N, every:30m or md:LIST (metres), as eou run --stations.");
    m.def("run", &run_program, py::arg("program"), py::arg("survey"), py::arg("sigma") = 2.0,
          py::arg("per_term") = false, py::arg("stations") = "all",
          "Propagates a survey program along the survey (docs/survey-program.md): result.leg "
          "holds each station's leg; per_term keys are CODE for W and G terms (one per well) "
          "and CODE@legN for R and S terms when the program has several legs.");

    py::class_<Program>(m, "Program",
                        "A survey program (docs/survey-program.md): legs [(model, to_md), ...] or "
                        "[(model, to_md, name), ...], to_md in the survey's depth unit, None on "
                        "the last leg for 'to the end'; tie_on_cov a 3x3 1-sigma NEV covariance "
                        "(m2) of the tie-on, added to every station.")
        .def(py::init(&make_program), py::arg("legs"), py::kw_only(), py::arg("name") = "",
             py::arg("tie_on_cov") = py::none())
        .def_property_readonly("name", [](const Program& p) { return p.name; })
        .def_property_readonly("file", [](const Program& p) { return p.file; })
        .def_property_readonly("survey", [](const Program& p) { return p.survey; },
                               "the program's survey: path (resolved), or '' when not given")
        .def_property_readonly("warnings", [](const Program& p) { return p.warnings; })
        .def_property_readonly("parent",
                               [](const Program& p) {
                                   return p.parent ? py::cast(*p.parent) : py::object(py::none());
                               },
                               "a sidetrack's parent program (read with it), else None")
        .def_property_readonly("kop_md",
                               [](const Program& p) {
                                   return p.kop_md ? py::object(py::float_(*p.kop_md))
                                                   : py::object(py::none());
                               },
                               "a sidetrack's kick-off MD in its survey's depth unit, else None")
        .def_property_readonly("by_column", &Program::by_column,
                               "True when legs without to_md are placed by the survey's leg column")
        .def_property_readonly("legs",
                               [](const Program& p) {
                                   py::list out;
                                   for (const auto& l : p.legs)
                                       out.append(py::make_tuple(
                                           Model{l.model, eou::model_hash(*l.model)},
                                           l.to_md ? py::object(py::float_(*l.to_md)) : py::object(py::none()),
                                           l.name));
                                   return out;
                               })
        .def("__len__", [](const Program& p) { return p.legs.size(); })
        .def("__repr__", [](const Program& p) {
            return "<eou.Program " + p.name + " (" + std::to_string(p.legs.size()) + " legs)>";
        });
    m.def("read_program", &read_program, py::arg("path"),
          "Reads a survey program file (program_format: 1, docs/survey-program.md) and its models.");

    m.def("compare", &compare, py::arg("models"), py::arg("surveys"), py::arg("tolerances"),
          py::kw_only(), py::arg("sigma") = 2.0, py::arg("policy") = "as-built",
          py::arg("metric") = "semi-major", py::arg("budget") = false,
          "Every model or program x survey against tolerances (\"h=1%\", \"tvd=5m\", ...), as "
          "`eou compare`: rows best first, as dicts with its columns (m, K-sigma) or a pandas "
          "DataFrame when pandas imports; budget=True adds the top five (term, share) pairs.");
    m.def("allan", &allan, py::arg("samples"), py::arg("rate"), py::kw_only(),
          py::arg("type") = "oadev", py::arg("taus") = "octave", py::arg("integrated") = false,
          py::arg("alpha") = py::none(), py::arg("confidence") = 0.683,
          "Allan deviation of a record sampled at `rate` Hz, as `eou allan` (NIST SP 1065): "
          "type adev|oadev|mdev; taus octave|decade|all or a list of averaging factors m "
          "(tau = m / rate); integrated=True when the samples are angles, not rates. Returns a "
          "dict of arrays m, tau (s), deviation, terms, alpha, edf, ci_lo, ci_hi (chi-square "
          "interval at `confidence`; NaN when edf is unknown), v30_lo, v30_hi.");
    m.def("ekf", &ekf, py::arg("scenario"), py::kw_only(), py::arg("schedule") = "continuous",
          py::arg("runs") = 100, py::arg("seed") = 1, py::arg("fusion") = "naive",
          py::arg("max_work") = 2e8,
          "Monte-Carlo simulation of the on-device EKF (Odei-Lartey 2018 ch. 3-4), as `eou ekf "
          "--scenario FILE`: schedule continuous | burst:20s/10s | single:0.2Hz | chain:N[,...]; "
          "fusion naive | ci | both. Rows (one per node and fusion) with the columns of the "
          "`eou ekf` summary, angles in degrees; a DataFrame when pandas imports.");
    py::class_<ClearanceResult> cr(
        m, "ClearanceResult",
        "Rows of eou.clearance, one per reference point and offset, as numpy columns named as "
        "the `eou clearance` table: offset, status (str); ref_/offset_ md, tvd, north, east, "
        "cc_distance, ref_pcr, offset_pcr (1 sigma), calc_hole, masd, separation (m); "
        "horiz_bearing (deg); sf. summaries: one dict per offset (min_sf, ref_md, offset_md, "
        "status, below_stop, hole_radius, rows, ...).");
    cr.def_readonly("columns", &ClearanceResult::columns)
        .def_readonly("summaries", &ClearanceResult::summaries)
        .def_readonly("offsets", &ClearanceResult::offsets)
        .def_readonly("warnings", &ClearanceResult::warnings)
        .def_readonly("parameters", &ClearanceResult::parameters)
        .def("__getitem__", [](const ClearanceResult& r, const std::string& c) -> py::object {
            if (!r.data.contains(c)) throw py::key_error(c);
            return r.data[py::str(c)];
        })
        .def("__len__", [](const ClearanceResult& r) { return py::len(r.data["sf"]); })
        .def("to_pandas", &clearance_to_pandas, py::arg("summary") = false,
             "DataFrame of the rows (summary=True: of the per-offset summaries); attrs['units'] "
             "names each column's unit. Needs pandas (ImportError without).");
    for (const std::string& c : clearance_columns())
        cr.def_property_readonly(c.c_str(), [c](const ClearanceResult& r) -> py::object {
            return r.data[py::str(c)];
        });
    m.def("clearance", &clearance, py::arg("reference"), py::arg("offsets"),
          py::arg("model") = py::none(), py::kw_only(), py::arg("reference_model") = py::none(),
          py::arg("offset_model") = py::none(), py::arg("k") = 3.5, py::arg("sigma_pa") = 0.5,
          py::arg("surface_margin") = 0.3, py::arg("reference_diameter") = py::none(),
          py::arg("offset_diameter") = py::none(), py::arg("scan") = "3d", py::arg("step") = 0.0,
          py::arg("correlated") = false, py::arg("independent") = false,
          py::arg("sf_cutoff") = 0.0, py::arg("prune") = true, py::arg("policy") = py::none(),
          "ISCWSA separation factor between a reference well and its offsets, as `eou "
          "clearance` (docs/clearance.md): reference and offsets are survey CSV paths or "
          "eou.Survey objects read by eou.read_survey (metadata slot_north_m, slot_east_m, "
          "hole_diameter); diameters as text with unit ('8.5in', '216mm') override the "
          "metadata; scan 3d | horizontal | normal-plane; step m (0: reference stations); "
          "policy None (stop 1.0, caution 1.5), a dict {name: SF} with 'stop', or a policy "
          "file. A program and its sidetrack (two eou.Program): the deepest common point by "
          "default, independent=True or correlated=True as --independent / --correlated. The GIL is released while the wells are evaluated.");
    m.def("model_from_datasheet", &model_from_datasheet, py::arg("path"),
          "The model `eou model from-datasheet` builds from a datasheet YAML (datasheet_format: 1).");
}
