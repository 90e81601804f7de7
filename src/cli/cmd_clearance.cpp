// eou clearance -- the ISCWSA separation rule between a reference well and its offsets
// (docs/clearance.md). Options -> eou::evaluate_pair per offset -> one table.
#include "cli/app.hpp"
#include "cli/clearance_options.hpp"
#include "cli/option_range.hpp"
#include "cli/program_options.hpp"
#include "cli/well_options.hpp"

#include "cli/parallel.hpp"
#include "eou/clearance.hpp"
#include "eou/error.hpp"
#include "eou/io/atomic_file.hpp"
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

// k, sigma_pa, surface_margin and the diameters: ClearanceRuleOptions (shared with eou run).
struct ClearanceCliOptions : ClearanceRuleOptions {
    std::string reference;
    std::vector<std::string> offsets;
    std::string model, reference_model, offset_model;
    std::string reference_program, offset_program; // a well and its sidetrack
    double step = 0, sf_cutoff = 0;
    std::string scan = "3d", policy, output = "-", format = "csv", shard;
    bool correlated = false, no_prune = false;
    unsigned jobs = 0;
    WellOptions well;
};

using Threshold = ClearanceThreshold;

std::string num(double v, int digits = 10) {
    return io::number_text(v, digits);
}

constexpr double kMaxReferencePoints = 1e7;

struct OffsetResult {
    ClearancePair pair;
    std::vector<std::string> warnings;
    std::string diameter_source;
    double radius = 0;
    std::size_t stations = 0;
};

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
            const std::string st = clearance_status(m.sf, policy);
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
                              r.separation, clearance_status(r.sf, policy)});
        }
    }
    io::AtomicFile file(o.output, ctx.out);
    io::write_table(file.stream(), t, format);
    file.commit();
    return fail ? kExitCheckFailed : kExitOk;
}

int execute_sidetrack(const ClearanceCliOptions &o, Context &ctx, io::Format format,
                      const ClearanceOptions &co, const std::vector<Threshold> &policy,
                      double stop);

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
    ClearanceOptions co = o.options(); // --k, --sigma-pa, --surface-margin checked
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
    const std::vector<Threshold> policy = read_clearance_policy(o.policy);
    const double stop = stop_threshold(policy);
    if (programs)
        return execute_sidetrack(o, ctx, format, co, policy, stop);

    const std::string ref_model_path = o.reference_model.empty() ? o.model : o.reference_model;
    const std::string off_model_path = o.offset_model.empty() ? o.model : o.offset_model;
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

    std::vector<std::string> offsets = expand_offsets(o.offsets);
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
    LoadedWell ref = load_clearance_well(o.reference, ref_model, o.well, o.reference_diameter,
                                         "--reference-diameter", ctx.in);
    for (const auto &w : ref.warnings)
        ctx.warn(w);
    std::ifstream no_stdin;
    for (const auto &path : offsets) {
        if (path == "-")
            throw InputError({"--offset", 0, 0, ""}, "offsets cannot come from stdin");
        std::error_code ec;
        if (o.reference != "-" && std::filesystem::equivalent(path, o.reference, ec))
            throw InputError({path, 0, 0, ""}, "offset is the reference survey itself");
    }

    if (o.step > 0 && ref.well->size() > 1) {
        // Work bound: --step 1e-300 asked for 1e303 reference points.
        const double span = ref.well->md(ref.well->size() - 1) - ref.well->md(0);
        if (span / o.step > kMaxReferencePoints)
            throw InputError({"--step", 0, 0, ""},
                             num(o.step) + " m over the reference's " + num(span) +
                                 " m of MD gives more than " + num(kMaxReferencePoints) +
                                 " reference points; use a step of at least " +
                                 num(span / kMaxReferencePoints) + " m");
    }
    const std::vector<PathPoint> points = reference_points(*ref.well, o.step);
    std::vector<Cov6> ref_cov(points.size());
    std::vector<std::vector<Vec3>> ref_g(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        ref_cov[i] = ref.well->covariance(points[i], o.correlated ? &ref_g[i] : nullptr);

    std::vector<OffsetResult> results(offsets.size());
    const unsigned threads =
        o.jobs > 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
    parallel_for(offsets.size(), threads, [&](std::size_t i) {
        LoadedWell off = load_clearance_well(offsets[i], *off_model, o.well, o.offset_diameter,
                                             "--offset-diameter", no_stdin);
        OffsetResult &r = results[i];
        r.warnings = std::move(off.warnings);
        r.diameter_source = off.diameter_source;
        r.radius = off.well->hole_radius();
        r.stations = off.well->size();
        // Identical path and slot: every D is 0 (a copy of the reference under another name).
        const ClearanceWell &a = *ref.well;
        const ClearanceWell &b = *off.well;
        if (a.size() == b.size()) {
            bool same = true;
            for (std::size_t k = 0; k < a.size() && same; ++k) {
                const Vec3 pa = a.position(k), pb = b.position(k);
                same = a.md(k) == b.md(k) && std::abs(pa[0] - pb[0]) < 1e-9 &&
                       std::abs(pa[1] - pb[1]) < 1e-9 && std::abs(pa[2] - pb[2]) < 1e-9;
            }
            if (same)
                throw InputError({offsets[i], 0, 0, ""},
                                 "offset is identical to the reference " + o.reference +
                                     " (same stations and slot); expected a different well");
        }
        if (b.md(b.size() - 1) < a.md(0) || b.md(0) > a.md(a.size() - 1))
            throw InputError({offsets[i], 0, 0, ""}, "no common depth with the reference " +
                                                         o.reference + ": MD " + num(b.md(0), 6) +
                                                         "-" + num(b.md(b.size() - 1), 6) +
                                                         " m against " + num(a.md(0), 6) + "-" +
                                                         num(a.md(a.size() - 1), 6) + " m");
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
    std::vector<std::string> wells = {"reference: " + o.reference + ", model " +
                                      ref_model.info.short_name + " (" + ref_model_path +
                                      ", sha256 " + model_hash(ref_model) + "), hole radius " +
                                      num(ref.well->hole_radius(), 6) + " m"};
    if (!shard_note.empty())
        wells.push_back(shard_note);
    wells.push_back("offset model: " + off_model->info.short_name + " (" + off_model_path +
                    ", sha256 " + model_hash(*off_model) + ")");
    return write_clearance(o, ctx, format, rule, wells, offsets, results, policy, stop);
}

// A well (reference program) and its sidetrack (offset program, parent: the reference):
// stations only, with SharedWellPair's relative covariance under --correlated
// (docs/clearance.md §2.3).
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
    namespace fs = std::filesystem;
    std::error_code ec;
    if (off_spec.file.parent.empty() ||
        !fs::equivalent(off_spec.file.parent, o.reference_program, ec))
        throw InputError({o.offset_program, 0, 0, "parent"},
                         "not a sidetrack of the reference program " + o.reference_program +
                             "; expected 'parent:' naming it");
    if (!ref_spec.file.parent.empty())
        throw InputError({o.reference_program, 0, 0, "parent"},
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
    const Vec3 slot{meta_number(ref_survey, "slot_north_m", true),
                    meta_number(ref_survey, "slot_east_m", true),
                    meta_number(ref_survey, "slot_tvd_m", false)};
    const double ref_d = hole_diameter(ref_survey, ref_spec.file.survey, o.reference_diameter,
                                       "--reference-diameter");
    const double off_d = hole_diameter(off.well.survey, off_spec.file.survey, o.offset_diameter,
                                       "--offset-diameter");
    const std::size_t m = off.well.kop_interpolated ? off.well.kop_index - 1 : off.well.kop_index;
    if (m < 1)
        throw InputError(off_spec.file.kop_where,
                         "the kick-off is above the parent's first station below its tie-on; "
                         "expected a KOP at or below it");
    RunSettings rs;
    rs.cli = o.well.parameters();
    rs.propagation.time = o.well.time_base();
    const SharedWellPair pair(ref_tools, ref_survey, off.well.tools, off.well.survey, m, rs);
    std::vector<OffsetResult> results(1);
    OffsetResult &r = results[0];
    r.pair.rows = shared_pair_rows(pair, slot, 0.5 * ref_d, 0.5 * off_d, o.correlated, co);
    r.radius = 0.5 * off_d;
    for (std::size_t i = 0; i < r.pair.rows.size(); ++i)
        if (r.pair.rows[i].sf < r.pair.rows[r.pair.min_row].sf)
            r.pair.min_row = i;
    const std::vector<std::string> rule = {
        o.correlated ? "sigma combination: shared sources removed, sigma_S^2 = u' C_rel u, C_rel = "
                       "C_ref + C_off - (X + X'), X = sum over the sources the well and its "
                       "sidetrack share (tie-on, W, G, S of the shared tool runs, random errors of "
                       "the shared stations) of v_ref v_off'"
                     : "sigma combination: independent wells, sigma_S^2 = PCR_ref^2 + PCR_off^2 "
                       "(the sources shared above the kick-off counted twice)",
        "covariance: 1 sigma NEV; a well and its sidetrack: reference stations at and below the "
        "last shared station against the nearest offset station (stations only)"};
    const std::vector<std::string> wells = {
        "reference: " + o.reference_program + " (survey " + ref_spec.file.survey +
            "), hole radius " + num(0.5 * ref_d, 6) + " m",
        "offset: " + o.offset_program + ", sidetrack of the reference at MD " +
            num(off.well.survey.md[off.well.kop_index], 8) + " m; last shared station MD " +
            num(ref_survey.md[m], 8) + " m"};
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

void add_clearance_command(CLI::App &app, Context &ctx) {
    auto o = std::make_shared<ClearanceCliOptions>();
    auto *cmd = app.add_subcommand(
        "clearance",
        "Separation factor between a reference well and its offsets (ISCWSA separation rule); "
        "exit 1 if any SF is below the policy's stop threshold");
    cmd->add_option("--reference", o->reference,
                    "Reference survey CSV (- for stdin); required unless --reference-program");
    cmd->add_option(
        "--offset", o->offsets,
        "Offset survey CSV, folder of CSVs or glob (repeatable); required unless --offset-program");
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
                  "Remove shared global (G) error terms from sigma_S (default: independent wells)");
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
