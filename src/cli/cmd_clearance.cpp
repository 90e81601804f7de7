// eou clearance -- the ISCWSA separation rule between a reference well and its offsets
// (docs/clearance.md). Options -> eou::evaluate_pair per offset -> one table.
#include "cli/app.hpp"
#include "cli/clearance_run.hpp"
#include "cli/option_range.hpp"
#include "cli/program_options.hpp"
#include "cli/well_options.hpp"

#include "cli/parallel.hpp"
#include "eou/clearance.hpp"
#include "eou/error.hpp"
#include "eou/io/atomic_file.hpp"
#include "eou/io/clearance_inputs.hpp"
#include "eou/io/clearance_shards.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/io/table.hpp"
#include "eou/model_hash.hpp"
#include "eou/sidetrack.hpp"
#include "eou/units.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <glob.h>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace eou::cli {

namespace {

using Threshold = ClearanceThreshold;
using OffsetResult = ClearanceOffsetResult;

std::string num(double v, int digits = 10) {
    return io::number_text(v, digits);
}

// Slot, hole diameter and policy: io/clearance_inputs.hpp (shared with the Python module).

// The table: the rule, `rule` (σ combination, covariance), `wells` (models, files), the policy,
// one summary per offset and the rows. Exit 1 when a minimum SF is below `stop`.
int write_clearance(const ClearanceCliOptions &o, Context &ctx, io::Format format,
                    const std::vector<std::string> &rule, const std::vector<std::string> &wells,
                    const std::vector<std::string> &offsets,
                    const std::vector<OffsetResult> &results, const std::vector<Threshold> &policy,
                    double stop) {
    io::Table t;
    t.title = "Clearance (ISCWSA separation rule)";
    auto &h = t.comments;
    h.push_back(std::string("eou ") + EOU_VERSION + " clearance");
    h.push_back(clearance_rule_line());
    h.push_back("parameters: " + o.parameters_text() + ", scan " + o.scan +
                (o.step > 0 ? ", step " + num(o.step) + " m" : ", reference stations only") +
                (o.sf_cutoff > 0 ? ", rows only for offsets with SF < " + num(o.sf_cutoff) : ""));
    h.insert(h.end(), rule.begin(), rule.end());
    h.insert(h.end(), wells.begin(), wells.end());
    h.push_back(clearance_policy_line(policy));
    h.push_back("units: md, tvd, north, east, cc_distance, ref_pcr, offset_pcr, calc_hole, masd, "
                "separation in m; horiz_bearing in deg (grid, of the offset point from the "
                "reference point); sf dimensionless; PCR 1 sigma");
    bool fail = false;
    for (std::size_t i = 0; i < offsets.size(); ++i) {
        const auto &r = results[i];
        std::string s = "summary: " + offsets[i] + ": ";
        if (r.pair.beyond_cutoff) {
            s += "SF >= " + num(o.sf_cutoff) + " everywhere (no rows)";
        } else if (r.pair.rows.empty()) {
            s += "no offset point in any scan plane";
        } else {
            const auto &m = r.pair.rows[r.pair.min_row];
            const std::string st = io::clearance_status(m.sf, policy);
            fail = fail || m.sf < stop;
            s += "min SF " + num(m.sf, 6) + " at ref MD " + num(m.ref_md, 8) + " m, offset MD " +
                 num(m.offset_md, 8) + " m: " + st;
        }
        s += "; hole radius " + num(r.radius, 6) + " m";
        if (r.pair.no_point > 0)
            s += "; " + std::to_string(r.pair.no_point) +
                 " reference points without an offset point in their scan plane";
        h.push_back(s);
    }
    t.columns = {"offset",      "ref_md",     "ref_tvd",      "ref_north",   "ref_east",
                 "offset_md",   "offset_tvd", "offset_north", "offset_east", "horiz_bearing",
                 "cc_distance", "ref_pcr",    "offset_pcr",   "calc_hole",   "sf",
                 "masd",        "separation", "status"};
    for (std::size_t i = 0; i < offsets.size(); ++i) {
        for (const auto &r : results[i].pair.rows) {
            t.rows.push_back({offsets[i], r.ref_md, r.ref_tvd, r.ref_north, r.ref_east, r.offset_md,
                              r.offset_tvd, r.offset_north, r.offset_east, r.bearing / units::kDeg,
                              r.distance, r.ref_pcr, r.offset_pcr, r.calc_hole, r.sf, r.masd,
                              r.separation, io::clearance_status(r.sf, policy)});
        }
    }
    if (o.capture) {
        ClearanceOutcome &c = *o.capture;
        c.table = std::move(t);
        c.offsets = offsets;
        c.results = results;
        c.policy = policy;
        c.stop = stop;
        c.below_stop = fail;
        return fail ? kExitCheckFailed : kExitOk;
    }
    io::AtomicFile file(o.output, ctx.out);
    io::write_table(file.stream(), t, format);
    file.commit();
    return fail ? kExitCheckFailed : kExitOk;
}

int execute_sidetrack(const ClearanceCliOptions &o, Context &ctx, io::Format format,
                      const ClearanceOptions &co, const std::vector<Threshold> &policy,
                      double stop);
bool is_program_file(const std::string &path);
bool same_file(const std::string &a, const std::string &b);
OffsetResult sidetrack_pair(const ClearanceCliOptions &o, Context &ctx, const ClearanceOptions &co,
                            const std::string &ref_program, const ProgramSpec &ref_spec,
                            const std::string &off_program, const ProgramSpec &off_spec, bool named,
                            std::vector<std::string> &rule, std::vector<std::string> &wells);

int execute(const ClearanceCliOptions &o, Context &ctx) {
    const io::Format format = io::parse_format(o.format);
    const bool programs = !o.reference_program.empty() || !o.offset_program.empty();
    if (programs && (!o.reference.empty() || !o.offsets.empty()))
        throw InputError({"--reference-program", 0, 0, ""},
                         "give either --reference/--offset surveys or --reference-program and "
                         "--offset-program (a well and its sidetrack), not both");
    if (programs && (o.reference_program.empty() || o.offset_program.empty()))
        throw InputError(
            {o.reference_program.empty() ? "--reference-program" : "--offset-program", 0, 0, ""},
            "is required with the other (a well and its sidetrack)");
    // Not CLI11-required: `eou clearance merge` is a subcommand of this command.
    if (o.reference.empty() && !programs)
        throw InputError({"--reference", 0, 0, ""}, "is required (the reference survey CSV)");
    if (o.offsets.empty() && !programs)
        throw InputError({"--offset", 0, 0, ""}, "is required (offset surveys, folders or globs)");
    ClearanceOptions co = o.options(); // --k, --sigma-pa, --surface-margin, range-checked
    if (!(o.step >= 0))
        throw InputError({"--step", 0, 0, ""}, "must be ≥ 0 (m)");
    check_range("--step", o.step, {0, 1e5, "m"});
    check_range("--sf-cutoff", o.sf_cutoff, {0, 1e6});
    co.step = o.step;
    co.correlated = o.correlated;
    co.sf_cutoff = o.sf_cutoff;
    co.prune = !o.no_prune;
    co.scan = o.scan == "horizontal"     ? ScanMode::Horizontal
              : o.scan == "normal-plane" ? ScanMode::NormalPlane
                                         : ScanMode::ThreeD;
    const std::vector<Threshold> policy = io::read_clearance_policy(o.policy);
    const double stop = io::clearance_stop(policy);
    if (o.correlated && o.independent)
        throw InputError({"--independent", 0, 0, ""},
                         "given with --correlated; expected one sigma combination");
    if (programs)
        return execute_sidetrack(o, ctx, format, co, policy, stop);

    // A survey program as the reference (docs/clearance.md §1): its survey, and for the survey
    // offsets its one leg's model; program offsets must be sidetracks of it (§2.3).
    const bool ref_is_program = is_program_file(o.reference);
    ProgramSpec ref_spec;
    std::string reference = o.reference; // the reference survey
    if (ref_is_program) {
        ref_spec = read_program_spec(o.reference, {});
        if (ref_spec.file.survey.empty())
            throw InputError({o.reference, 0, 0, "survey"},
                             "no survey: key; expected the reference program to name its survey");
        if (!o.reference_model.empty())
            throw InputError({"--reference-model", 0, 0, ""},
                             "the reference program " + o.reference +
                                 " names its model; expected no --reference-model");
        reference = ref_spec.file.survey;
    }
    std::vector<std::string> from_pattern;
    std::vector<std::string> offsets = expand_offsets(o.offsets, &from_pattern);
    {
        // A folder or pattern that also holds the reference, or the survey a program among the
        // inputs names, gives that file too: it is the reference (or the program's survey),
        // not an offset, and is left out with a warning. Named explicitly it stays an error.
        std::vector<std::string> program_surveys;
        if (ref_is_program)
            program_surveys.push_back(ref_spec.file.survey);
        for (const auto &f : offsets)
            if (is_program_file(f))
                program_surveys.push_back(read_program_spec(f, {}).file.survey);
        std::vector<std::string> kept;
        for (std::size_t i = 0; i < offsets.size(); ++i) {
            bool drop = false;
            if (!from_pattern[i].empty()) {
                if (same_file(offsets[i], o.reference) || same_file(offsets[i], reference)) {
                    ctx.warn(offsets[i] + ": the reference itself, left out of the offsets of " +
                             from_pattern[i]);
                    drop = true;
                } else {
                    for (const auto &ps : program_surveys)
                        if (same_file(offsets[i], ps)) {
                            ctx.warn(offsets[i] +
                                     ": the survey of a program given, left out "
                                     "of the offsets of " +
                                     from_pattern[i]);
                            drop = true;
                            break;
                        }
                }
            }
            if (!drop)
                kept.push_back(offsets[i]);
        }
        offsets = std::move(kept);
        if (offsets.empty())
            throw InputError({o.offsets.front(), 0, 0, ""},
                             "no offset left besides the reference and the programs' surveys; "
                             "expected offset surveys or sidetrack programs");
    }
    std::vector<ProgramSpec> side_spec(offsets.size());
    std::vector<char> is_side(offsets.size(), 0);
    std::size_t n_side = 0;
    for (std::size_t i = 0; i < offsets.size(); ++i) {
        if (!is_program_file(offsets[i]))
            continue;
        if (same_file(offsets[i], o.reference))
            throw InputError({offsets[i], 0, 0, ""}, "offset is the reference program itself");
        ProgramSpec sp = read_program_spec(offsets[i], {});
        if (sp.file.parent.empty())
            throw InputError({offsets[i], 0, 0, "parent"},
                             "a survey program that is not a sidetrack; expected as an offset a "
                             "survey CSV (with --offset-model) or a sidetrack program whose "
                             "parent: is the reference program");
        if (!ref_is_program || !same_file(sp.file.parent, o.reference))
            throw InputError(sp.file.parent_where,
                             "a sidetrack of " + sp.file.parent + ", not of the reference " +
                                 o.reference +
                                 "; expected the sidetrack's parent program as --reference (a "
                                 "sidetrack of another well: give its whole survey as a CSV)");
        side_spec[i] = std::move(sp);
        is_side[i] = 1;
        ++n_side;
    }
    const std::size_t n_plain = offsets.size() - n_side;
    if (n_side > 0) {
        const std::string &first = offsets[static_cast<std::size_t>(
            std::find(is_side.begin(), is_side.end(), 1) - is_side.begin())];
        if (!o.shard.empty() || o.step > 0 || o.scan != "3d" || o.sf_cutoff > 0)
            throw InputError({first, 0, 0, ""},
                             "a sidetrack of the reference is evaluated at stations in 3-D "
                             "only; expected no --shard, --step, --scan or --sf-cutoff");
    }
    if (n_plain == 0) { // sidetracks of the reference only: no survey offset needs a model
        // The programs name their models; a --model (--offset-model) is accepted only as the
        // same model as every leg's (by model hash), so that it cannot silently not apply.
        for (const std::string *given : {&o.model, &o.offset_model}) {
            if (given->empty())
                continue;
            const char *option = given == &o.model ? "--model" : "--offset-model";
            const std::string want = model_hash(io::load_model_file(*given));
            std::vector<const ProgramSpec *> specs = {&ref_spec};
            for (const auto &sp : side_spec)
                specs.push_back(&sp);
            for (const ProgramSpec *sp : specs)
                for (const auto &leg : sp->file.legs)
                    if (model_hash(io::load_model_file(leg.model)) != want)
                        throw InputError(leg.where,
                                         "this leg's model " + leg.model + " is not the " + option +
                                             " " + *given +
                                             " (different model hash); every offset is a "
                                             "sidetrack program naming its models, so expected "
                                             "no " +
                                             option + " or the same model");
        }
        std::vector<std::string> rule, wells;
        std::vector<OffsetResult> results;
        for (std::size_t i = 0; i < offsets.size(); ++i)
            results.push_back(sidetrack_pair(o, ctx, co, o.reference, ref_spec, offsets[i],
                                             side_spec[i], n_side > 1, rule, wells));
        return write_clearance(o, ctx, format, rule, wells, offsets, results, policy, stop);
    }
    if (ref_is_program &&
        (ref_spec.file.legs.size() != 1 || ref_spec.file.tie_on.has_cov ||
         ref_spec.file.tie_on.north || ref_spec.file.tie_on.east || ref_spec.file.tie_on.tvd))
        throw InputError({o.reference, 0, 0, "legs"},
                         "against survey offsets the reference program must be one leg without "
                         "a tie_on: block (one model over the whole survey); expected its survey "
                         "as --reference with --reference-model, or only its sidetracks as "
                         "offsets");
    const std::string ref_model_path = ref_is_program              ? ref_spec.file.legs[0].model
                                       : o.reference_model.empty() ? o.model
                                                                   : o.reference_model;
    const std::string off_model_path = !o.offset_model.empty() ? o.offset_model
                                       : !o.model.empty()      ? o.model
                                       : ref_is_program        ? ref_model_path
                                                               : std::string();
    if (ref_model_path.empty() || off_model_path.empty())
        throw InputError({"--model", 0, 0, ""},
                         "no error model: give --model, or --reference-model and --offset-model");
    ToolModel ref_model = io::load_model_file(ref_model_path);
    for (const auto &w : ref_model.load_warnings)
        ctx.warn(w);
    std::unique_ptr<ToolModel> off_model_own;
    const ToolModel *off_model = &ref_model;
    if (off_model_path != ref_model_path) {
        off_model_own = std::make_unique<ToolModel>(io::load_model_file(off_model_path));
        for (const auto &w : off_model_own->load_warnings)
            ctx.warn(w);
        off_model = off_model_own.get();
    }

    // --shard I/N: the I-th of N contiguous parts of the (sorted, expanded) offset list, so the
    // rows of shards 1..N concatenated are the rows of one run over all offsets.
    std::string shard_note;
    if (!o.shard.empty()) {
        // Digits only: ">>" into an unsigned read "1/-1" as 1 of 2^64-1 parts (an empty shard,
        // every offset silently dropped). N is at most 1e6, so (I - 1) * offsets cannot wrap.
        std::size_t si = 0, sn = 0;
        const std::size_t slash = o.shard.find('/');
        auto digits = [](std::string_view t, std::size_t &v) {
            const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
            return !t.empty() && t[0] != '+' && t[0] != '-' && ec == std::errc() &&
                   p == t.data() + t.size();
        };
        const std::string_view text(o.shard);
        if (slash == std::string::npos || !digits(text.substr(0, slash), si) ||
            !digits(text.substr(slash + 1), sn) || sn == 0 || si == 0 || si > sn || sn > 1000000)
            throw InputError({"--shard", 0, 0, ""},
                             "\"" + o.shard +
                                 "\" is not a shard; expected I/N with 1 <= I <= N <= 1000000");
        const std::size_t m = offsets.size();
        const std::size_t a = (si - 1) * m / sn, b = si * m / sn;
        shard_note = "shard " + std::to_string(si) + "/" + std::to_string(sn) + ": offsets " +
                     std::to_string(a + 1) + "-" + std::to_string(b) + " of " + std::to_string(m);
        offsets = std::vector<std::string>(offsets.begin() + static_cast<std::ptrdiff_t>(a),
                                           offsets.begin() + static_cast<std::ptrdiff_t>(b));
    }
    LoadedWell ref = load_clearance_well(reference, ref_model, o.well, o.reference_diameter,
                                         "--reference-diameter", ctx.in,
                                         ref_is_program ? &ref_spec.file.well : nullptr);
    for (const auto &w : ref.warnings)
        ctx.warn(w);
    std::ifstream no_stdin;
    for (const auto &path : offsets) {
        if (path == "-")
            throw InputError({"--offset", 0, 0, ""}, "offsets cannot come from stdin");
        std::error_code ec;
        if (reference != "-" && std::filesystem::equivalent(path, reference, ec))
            throw InputError({path, 0, 0, ""}, "offset is the reference survey itself");
    }

    io::check_reference_step(*ref.well, o.step, "--step");
    const std::vector<PathPoint> points = reference_points(*ref.well, o.step);
    std::vector<Cov6> ref_cov(points.size());
    std::vector<std::vector<Vec3>> ref_g(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        ref_cov[i] = ref.well->covariance(points[i], o.correlated ? &ref_g[i] : nullptr);

    std::vector<OffsetResult> results(offsets.size());
    const unsigned threads =
        o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
    parallel_for(offsets.size(), threads, [&](std::size_t i) {
        if (is_side[i])
            return;
        LoadedWell off =
            load_clearance_well(offsets[i], *off_model, o.well, o.offset_diameter,
                                "--offset-diameter", no_stdin);
        OffsetResult &r = results[i];
        r.warnings = std::move(off.warnings);
        r.diameter_source = off.diameter_source;
        r.radius = off.well->hole_radius();
        r.stations = off.well->size();
        if (o.capture)
            for (std::size_t k = 0; k < off.well->size(); ++k)
                r.path.push_back(off.well->position(k));
        const ClearanceWell &a = *ref.well;
        const ClearanceWell &b = *off.well;
        io::check_offset(a, reference, b, offsets[i]);
        r.pair = evaluate_pair(a, points, ref_cov, ref_g, b, co);
    });
    for (const auto &r : results)
        for (const auto &w : r.warnings)
            ctx.warn(w);

    std::vector<std::string> rule = {
        o.correlated ? "sigma combination: correlated, sigma_S^2 = u' C_rel u, C_rel = C_ref + "
                       "C_off - (X + X'), X = sum over shared global (G) terms of v_ref v_off'"
                     : independent_sigma_line(),
        clearance_covariance_line()};
    if (o.capture)
        for (std::size_t k = 0; k < ref.well->size(); ++k)
            o.capture->reference_path.push_back(ref.well->position(k));
    const std::string ref_name =
        ref_is_program ? o.reference + " (program; survey " + reference + ")" : o.reference;
    std::vector<std::string> wells = {"reference: " + ref_name + ", model " +
                                      ref_model.info.short_name + " (" + ref_model_path +
                                      ", sha256 " + model_hash(ref_model) + "), hole radius " +
                                      num(ref.well->hole_radius(), 6) + " m"};
    if (!shard_note.empty())
        wells.push_back(shard_note);
    wells.push_back("offset model: " + off_model->info.short_name + " (" + off_model_path +
                    ", sha256 " + model_hash(*off_model) + ")" +
                    (n_side > 0 ? " for the survey offsets" : ""));
    for (std::size_t i = 0; i < offsets.size(); ++i)
        if (is_side[i])
            results[i] = sidetrack_pair(o, ctx, co, o.reference, ref_spec, offsets[i], side_spec[i],
                                        true, rule, wells);
    return write_clearance(o, ctx, format, rule, wells, offsets, results, policy, stop);
}


// A program file (docs/survey-program.md §3) rather than a survey: a .yaml/.yml name, or a
// first line (after blank and '#' lines) that starts with "program_format:".
bool is_program_file(const std::string &path) {
    if (path == "-")
        return false;
    const std::string ext = std::filesystem::path(path).extension().string();
    if (ext == ".yaml" || ext == ".yml")
        return true;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        const auto first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#')
            continue;
        return line.compare(first, 15, "program_format:") == 0;
    }
    return false;
}

bool same_file(const std::string &a, const std::string &b) {
    std::error_code ec;
    return !a.empty() && !b.empty() && std::filesystem::equivalent(a, b, ec);
}

// How σ_S is combined for a well and its sidetrack (docs/clearance.md §2.3).
PairSigma pair_sigma(const ClearanceCliOptions &o) {
    return o.correlated    ? PairSigma::Shared
           : o.independent ? PairSigma::Independent
                           : PairSigma::DeepestCommonPoint;
}

// One well (reference program) and its sidetrack (offset program, parent: the reference):
// stations only; σ_S by the deepest common point (default), as independent wells, or with the
// shared sources removed (SharedWellPair). `rule` and `wells` receive the header lines.
OffsetResult sidetrack_pair(const ClearanceCliOptions &o, Context &ctx, const ClearanceOptions &co,
                            const std::string &ref_program, const ProgramSpec &ref_spec,
                            const std::string &off_program, const ProgramSpec &off_spec, bool named,
                            std::vector<std::string> &rule, std::vector<std::string> &wells) {
    if (!ref_spec.file.parent.empty())
        throw InputError({ref_program, 0, 0, "parent"},
                         "the reference is itself a sidetrack; expected the well the offset "
                         "kicks off from to start at its own tie-on");
    for (const ProgramSpec *p : {&ref_spec, &off_spec})
        if (p->file.survey.empty())
            throw InputError({p->file.file, 0, 0, "survey"},
                             "no survey: key; expected the program to name its survey");
    const io::SurveyReadOptions ro = o.well.read_options();
    // The offset with its parent: the parent's tools (owners[1]) are the ones the sidetrack's
    // upper legs point to, as SharedWellPair requires.
    const LoadedSidetrack off = load_sidetrack(off_spec, off_spec.file.survey, ro, ctx);
    io::SurveyReadResult ref_read = io::read_survey_csv_file(ref_spec.file.survey, ctx.in, ro);
    const Survey &ref_survey = ref_read.survey;
    const WellTools &ref_tools = off.owners.at(1).tools;
    const Vec3 slot = io::survey_slot(ref_survey);
    const double ref_d = io::hole_diameter(ref_survey, ref_spec.file.survey,
                                           o.reference_diameter, "--reference-diameter")
                             .metres;
    const double off_d = io::hole_diameter(off.well.survey, off_spec.file.survey,
                                           o.offset_diameter, "--offset-diameter")
                             .metres;
    const double kop_md = off.well.survey.md[off.well.kop_index];
    // The last station the two wells share (the parent station at or above the KOP).
    const std::size_t m = off.well.kop_interpolated ? off.well.kop_index - 1 : off.well.kop_index;
    RunSettings rs;
    rs.cli = o.well.parameters();
    rs.propagation.time = o.well.time_base();
    OffsetResult r;
    const PairSigma mode = pair_sigma(o);
    SidetrackPairRows pr = sidetrack_pair_rows(ref_tools, ref_survey, off.well, rs, slot,
                                               0.5 * ref_d, 0.5 * off_d, mode,
                                               off_spec.file.kop_where, co);
    for (const auto &w : pr.warnings)
        ctx.warn(w);
    r.pair.rows = std::move(pr.rows);
    r.pair.min_row = pr.min_row;
    if (o.capture && o.capture->reference_path.empty())
        for (const StationRow &a : pr.path_a)
            o.capture->reference_path.push_back(
                {slot[0] + a.north, slot[1] + a.east, slot[2] + a.tvd});
    if (o.capture)
        for (const StationRow &b : pr.path_b)
            r.path.push_back({slot[0] + b.north, slot[1] + b.east, slot[2] + b.tvd});
    r.radius = 0.5 * off_d;
    r.stations = off.well.survey.size();
    const std::string who = named ? " (sidetrack " + off_program + ")" : "";
    switch (mode) {
    case PairSigma::DeepestCommonPoint:
        rule.push_back("sigma combination" + who +
                       ": deepest common point, both wells' covariance zero at the kick-off "
                       "and propagated from there (each well below it as if tied on at the "
                       "kick-off with zero covariance); sigma_S^2 = PCR_ref^2 + PCR_off^2");
        rule.push_back(
            "covariance" + who + ": 1 sigma NEV from the kick-off; " +
            (pr.interpolated
                 ? std::string("the kick-off and the reference stations below it against the "
                               "closest point of the offset below the kick-off, its covariance "
                               "there as if it were a station inserted there; offset path by "
                               "minimum curvature")
                 : std::string("the kick-off and the reference stations below it against the "
                               "nearest offset station at or below the kick-off (stations only: "
                               "a well with several tool runs below the kick-off)")));
        break;
    case PairSigma::Independent:
        rule.push_back("sigma combination" + who +
                       ": independent wells, sigma_S^2 = PCR_ref^2 + PCR_off^2 (the sources "
                       "shared above the kick-off counted twice)");
        break;
    case PairSigma::Shared:
        rule.push_back("sigma combination" + who +
                       ": shared sources removed, sigma_S^2 = u' C_rel u, C_rel = C_ref + C_off "
                       "- (X + X'), X = sum over the sources the well and its sidetrack share "
                       "(tie-on, W, G, S of the shared tool runs, random errors of the shared "
                       "stations) of v_ref v_off'");
        break;
    }
    if (mode != PairSigma::DeepestCommonPoint)
        rule.push_back("covariance" + who +
                       ": 1 sigma NEV; a well and its sidetrack: reference stations at and below "
                       "the last shared station against the nearest offset station (stations "
                       "only)");
    if (wells.empty())
        wells.push_back("reference: " + ref_program + " (survey " + ref_spec.file.survey +
                        "), hole radius " + num(0.5 * ref_d, 6) + " m");
    wells.push_back("offset: " + off_program + ", sidetrack of the reference at MD " +
                    num(kop_md, 8) + " m; last shared station MD " + num(ref_survey.md[m], 8) +
                    " m");
    return r;
}

// --reference-program P --offset-program S: a well and its sidetrack alone.
int execute_sidetrack(const ClearanceCliOptions &o, Context &ctx, io::Format format,
                      const ClearanceOptions &co, const std::vector<Threshold> &policy,
                      double stop) {
    if (!o.model.empty() || !o.reference_model.empty() || !o.offset_model.empty())
        throw InputError({"--model", 0, 0, ""},
                         "the programs name their models; expected no --model with "
                         "--reference-program");
    if (!o.shard.empty() || o.step > 0 || o.scan != "3d" || o.sf_cutoff > 0)
        throw InputError({"--reference-program", 0, 0, ""},
                         "a well and its sidetrack are evaluated at stations in 3-D only; "
                         "expected no --shard, --step, --scan or --sf-cutoff");
    const ProgramSpec ref_spec = read_program_spec(o.reference_program, {});
    const ProgramSpec off_spec = read_program_spec(o.offset_program, {});
    if (!same_file(off_spec.file.parent, o.reference_program))
        throw InputError({o.offset_program, 0, 0, "parent"},
                         "not a sidetrack of the reference program " + o.reference_program +
                             "; expected 'parent:' naming it");
    std::vector<std::string> rule, wells;
    std::vector<OffsetResult> results;
    results.push_back(sidetrack_pair(o, ctx, co, o.reference_program, ref_spec, o.offset_program,
                                     off_spec, false, rule, wells));
    return write_clearance(o, ctx, format, rule, wells, {o.offset_program}, results, policy, stop);
}

struct MergeCliOptions {
    std::vector<std::string> shards;
    std::string output = "-", format = "csv";
};

// eou clearance merge: the shards' CSV tables -> the table of one unsharded run.
int execute_merge(const MergeCliOptions &o, Context &ctx) {
    const io::Format format = io::parse_format(o.format);
    std::vector<std::unique_ptr<std::ifstream>> files;
    std::vector<io::ClearanceShardInput> inputs;
    bool used_stdin = false;
    for (const auto &path : o.shards) {
        if (path == "-") {
            if (used_stdin)
                throw InputError({"-", 0, 0, ""}, "stdin given twice as a shard");
            used_stdin = true;
            inputs.push_back({"<stdin>", &ctx.in});
            continue;
        }
        auto f = std::make_unique<std::ifstream>(path, std::ios::binary);
        if (!*f)
            throw InputError({path, 0, 0, ""}, "cannot open the shard file");
        inputs.push_back({path, f.get()});
        files.push_back(std::move(f));
    }
    const io::MergedClearance m = io::merge_clearance_shards(inputs);
    io::AtomicFile file(o.output, ctx.out);
    io::write_table(file.stream(), m.table, format);
    file.commit();
    return m.below_stop ? kExitCheckFailed : kExitOk;
}

} // namespace

int run_clearance(const ClearanceCliOptions &o, Context &ctx) {
    return execute(o, ctx);
}

void add_clearance_command(CLI::App &app, Context &ctx) {
    auto o = std::make_shared<ClearanceCliOptions>();
    auto *cmd = app.add_subcommand(
        "clearance",
        "Separation factor between a reference well and its offsets (ISCWSA separation rule); "
        "exit 1 if any SF is below the policy's stop threshold");
    cmd->add_option("--reference", o->reference,
                    "Reference survey CSV (- for stdin) or survey program (YAML); required "
                    "unless --reference-program");
    cmd->add_option("--offset", o->offsets,
                    "Offset survey CSV, sidetrack program (YAML, parent: the reference "
                    "program), folder or glob (repeatable); required unless --offset-program");
    cmd->add_option("--model,-m", o->model, "Error model of every well (YAML, ISCWSA JSON, .IPM)");
    cmd->add_option("--reference-model", o->reference_model, "Error model of the reference");
    cmd->add_option("--reference-program", o->reference_program,
                    "A well's survey program (YAML with survey:); with --offset-program");
    cmd->add_option("--offset-program", o->offset_program,
                    "Its sidetrack's program (parent: the reference program)");
    cmd->add_option("--offset-model", o->offset_model, "Error model of the offsets");
    o->add_diameters(*cmd);
    o->add_rule(*cmd);
    cmd->add_option("--scan", o->scan,
                    "Offset point: 3d (closest), horizontal (same TVD) or "
                    "normal-plane (travelling cylinder)")
        ->check(CLI::IsMember({"3d", "horizontal", "normal-plane"}))
        ->capture_default_str();
    cmd->add_option("--step", o->step,
                    "Also evaluate the reference every STEP m of MD (0: stations)")
        ->capture_default_str();
    cmd->add_flag("--correlated", o->correlated,
                  "Remove shared error sources from sigma_S: global (G) terms, or for a "
                  "sidetrack every source above its kick-off (default: independent wells; a "
                  "sidetrack: deepest common point)");
    cmd->add_flag("--independent", o->independent,
                  "A sidetrack of the reference as an independent well (default: deepest "
                  "common point, both covariances zero at the kick-off)");
    cmd->add_option("--policy", o->policy,
                    "Thresholds file, lines 'name: SF' (default: stop 1.0, caution 1.5)");
    cmd->add_option("--sf-cutoff", o->sf_cutoff,
                    "Leave out rows of offsets whose SF is >= this everywhere (pruned without "
                    "evaluation when a bound proves it); 0: all rows")
        ->capture_default_str();
    cmd->add_flag("--no-prune", o->no_prune,
                  "Evaluate every offset even when a bound proves SF >= --sf-cutoff");
    cmd->add_option("--shard", o->shard,
                    "I/N: only the I-th of N contiguous parts of the offset list (batch jobs)");
    cmd->add_option("--jobs,-j", o->jobs, "Worker threads over the offsets (default: all cores)")
        ->check(unsigned_in(0, kMaxJobs));
    o->well.add(*cmd);
    add_format_output_options(*cmd, o->format, o->output);
    auto m = std::make_shared<MergeCliOptions>();
    auto *merge = cmd->add_subcommand(
        "merge", "Combine the CSV outputs of 'eou clearance --shard I/N' (every I of one N) into "
                 "the table one unsharded run writes; exit 1 if any SF is below the stop "
                 "threshold");
    merge->add_option("shards", m->shards, "Shard CSV files (any order; - for stdin once)")
        ->required();
    add_format_output_options(*merge, m->format, m->output);
    merge->callback([m, &ctx] { ctx.action = [m, &ctx] { return execute_merge(*m, ctx); }; });
    cmd->callback([o, merge, &ctx] {
        if (!merge->parsed())
            ctx.action = [o, &ctx] { return execute(*o, ctx); };
    });
}

} // namespace eou::cli
