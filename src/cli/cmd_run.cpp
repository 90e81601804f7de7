// eou run -- docs/cli.md "eou run". Streams the station table block by block; --follow writes
// each row as its station arrives (follow.hpp, docs/cli.md "Following a survey").
#include "cli/app.hpp"
#include "cli/follow.hpp"
#include "cli/program_options.hpp"
#include "cli/option_range.hpp"
#include "cli/progress.hpp"
#include "cli/well_options.hpp"

#include "eou/error.hpp"
#include "eou/filtered_azimuth.hpp"
#include "eou/io/atomic_file.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/ipm_yaml.hpp"
#include "eou/io/station_table.hpp"
#include "eou/io/survey_csv.hpp"
#include "eou/io/table.hpp"
#include "eou/run.hpp"
#include "eou/units.hpp"
#include "eou/validity.hpp"
#include "eou/well.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <iostream>
#include <memory>
#include <mutex>
#include <optional>
#include <ostream>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <unistd.h>

namespace eou::cli {

namespace {

struct RunOptions {
    std::string model, survey, output = "-", format = "csv", method = "min-curvature",
                                             output_unit = "m";
    double sigma = 2.0;
    bool per_term = false;
    bool strict = false; // refuse stations outside the model's validity (validity.hpp)
    std::string filtered_azimuth;
    std::string program;              // --program FILE
    std::vector<std::string> legs;    // --leg MODEL:TO_MD
    std::string columns, stations = "all"; // --columns, --stations (docs/cli.md "eou run")
    int precision = 10;                    // significant digits
    unsigned jobs = 0;                     // --jobs: 1 computes and writes on one thread
    WellOptions well;
    FollowOptions live; // --follow, --idle-timeout, --on-error, --tolerance, --alert-exec
};

// The survey CSV reader as the façade's station source; draws the progress bar between chunks.
class CsvStations : public StationSource {
public:
    CsvStations(io::SurveyCsvFile& file, Progress& bar) : file_(file), bar_(bar) {}
    const Survey& header() const override { return file_.reader().header(); }
    std::size_t read(Survey& chunk, std::size_t max) override {
        io::SurveyCsvReader& r = file_.reader();
        if (r.stations_read() > 0) bar_.update(r.stations_read(), 0, file_.fraction_read());
        return r.read(chunk, max);
    }
    bool done() const override { return file_.reader().done(); }

private:
    io::SurveyCsvFile& file_;
    Progress& bar_;
};

// The legs of a resolved sidetrack with the model file of each, for the header.
LoadedTools sidetrack_header_tools(const LoadedSidetrack& side, const ProgramSpec& spec) {
    LoadedTools t;
    t.tools = side.well.tools;
    t.program_name = !spec.file.name.empty() ? spec.file.name : spec.file.file;
    t.program_name += " (sidetrack of " + spec.file.parent + ")";
    for (const ToolLeg& leg : t.tools.legs) {
        std::string path = "?";
        for (const LoadedTools& o : side.owners)
            for (std::size_t l = 0; l < o.tools.legs.size(); ++l)
                if (o.tools.legs[l].model == leg.model) path = o.model_paths[l];
        t.model_paths.push_back(path);
    }
    return t;
}

// A followed survey's reader as the façade's station source (no progress bar): gives the
// stations that have arrived, waiting only for the first, so a burst of lines is computed in
// blocks and a trickle one station at a time (RunSettings::follow gives the newest eagerly).
class FollowedStations : public StationSource {
public:
    FollowedStations(io::SurveyCsvReader& r, const FollowInput& in) : r_(r), in_(in) {}
    const Survey& header() const override { return r_.header(); }
    std::size_t read(Survey& chunk, std::size_t max) override {
        if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
        std::size_t got = r_.read(chunk, 1);
        try {
            while (got > 0 && got < max && !r_.done() && (r_.line_ready() || in_.input_ready()))
                got += r_.read(chunk, 1);
        } catch (...) {
            // A bad line after good ones: the good ones are computed and written first.
            pending_ = std::current_exception();
        }
        return got;
    }
    bool done() const override { return !pending_ && r_.done(); }

private:
    io::SurveyCsvReader& r_;
    const FollowInput& in_;
    std::exception_ptr pending_;
};

// The batch run on two threads. The calling thread computes block k+1 (WellRun::next) while
// the rows of block k are formatted and written. With `split`, a block's rows are formatted in
// kPieces pieces, each into its own TableWriter part, by whichever thread is free (the worker,
// or the calling thread while it waits for a free block), and the worker appends the parts to
// the writer in block order; without it (rows that depend on the rows before them) the worker
// formats each block into the writer itself, in order. kSlots blocks are in flight at most, so
// memory stays constant. A failure while formatting stops the run at that piece: the rows
// before it are written, and the calling thread sees no free block and rethrows it after
// finish().
class BlockPipeline {
public:
    // format(block, first, last, out): rows [first, last) of block into out.
    using Format = std::function<void(WellRun::Block&, std::size_t, std::size_t, io::TableWriter&)>;
    BlockPipeline(io::TableWriter& writer, Format format, bool split)
        : writer_(writer), format_(std::move(format)), split_(split) {
        for (Slot& s : slots_)
            for (Piece& p : s.pieces) p.part.emplace(writer.part());
    }
    BlockPipeline(const BlockPipeline&) = delete;
    BlockPipeline& operator=(const BlockPipeline&) = delete;
    ~BlockPipeline() { finish(); }
    // std::system_error when the system refuses the thread (the caller then runs on one).
    void start() { worker_ = std::thread([this] { work(); }); }
    // The block to compute next once one is free (formatting pieces meanwhile); null after a
    // failure.
    WellRun::Block* free_block() {
        std::unique_lock<std::mutex> lock(mu_);
        for (;;) {
            if (error_) return nullptr;
            if (submitted_ - written_ < kSlots) return &slots_[submitted_ % kSlots].block;
            if (!split_ || !format_one(lock)) cv_.wait(lock);
        }
    }
    void submit() {
        own_per_term(slots_[submitted_ % kSlots]);
        {
            std::lock_guard<std::mutex> lock(mu_);
            Slot& s = slots_[submitted_ % kSlots];
            const std::size_t n = s.block.rows.size();
            for (std::size_t i = 0; i < kPieces; ++i) {
                s.pieces[i].first = n * i / kPieces;
                s.pieces[i].last = n * (i + 1) / kPieces;
                s.pieces[i].state = Piece::Todo;
                s.pieces[i].error = nullptr;
            }
            ++submitted_;
        }
        cv_.notify_all();
    }
    // Blocks written so far (the calling thread's bookkeeping of deferred warnings).
    std::size_t written() {
        std::lock_guard<std::mutex> lock(mu_);
        return written_;
    }
    std::size_t submitted() const { return submitted_; } // the calling thread's own count
    // Waits until every submitted block is written (or formatting failed) and joins the worker.
    void finish() {
        if (!worker_.joinable()) return;
        {
            std::lock_guard<std::mutex> lock(mu_);
            stop_ = true;
        }
        cv_.notify_all();
        worker_.join();
    }
    std::exception_ptr error() const { return error_; } // after finish()

private:
    static constexpr std::size_t kSlots = 4, kPieces = 4;
    struct Piece {
        enum State { Todo, Busy, Done } state = Done;
        std::size_t first = 0, last = 0;
        std::optional<io::TableWriter> part;
        std::exception_ptr error;
    };
    struct Slot {
        WellRun::Block block;
        Piece pieces[kPieces];
        std::vector<double> per_term; // the block's own copy of raw.per_term
    };

    // A block's per-term covariances point into the propagator's buffers, which the next
    // block reuses: a block handed to the other thread gets its own copy (before submit).
    static void own_per_term(Slot& s) {
        auto& pt = s.block.raw.per_term;
        const std::size_t n = s.block.raw.count;
        s.per_term.resize(pt.size() * 6 * n);
        double* dst = s.per_term.data();
        for (auto& term : pt)
            for (const double*& c : term) {
                std::copy(c, c + n, dst);
                c = dst;
                dst += n;
            }
    }

    // Formats the first piece nobody has taken (oldest block first); false when there is none.
    // Called with the lock held; releases it while formatting.
    bool format_one(std::unique_lock<std::mutex>& lock) {
        for (std::size_t k = written_; k < submitted_; ++k) {
            Slot& s = slots_[k % kSlots];
            for (Piece& p : s.pieces) {
                if (p.state != Piece::Todo) continue;
                p.state = Piece::Busy;
                lock.unlock();
                try {
                    format_(s.block, p.first, p.last, *p.part);
                } catch (...) {
                    p.error = std::current_exception();
                }
                lock.lock();
                p.state = Piece::Done;
                cv_.notify_all();
                return true;
            }
        }
        return false;
    }
    bool oldest_done() const {
        if (written_ == submitted_) return false;
        for (const Piece& p : slots_[written_ % kSlots].pieces)
            if (p.state != Piece::Done) return false;
        return true;
    }
    // Appends the pieces of the oldest block in order; the error of the first failed one.
    std::exception_ptr commit(Slot& s) {
        for (Piece& p : s.pieces) {
            writer_.append(*p.part);
            if (p.error) return p.error;
        }
        return nullptr;
    }
    void work() noexcept {
        std::unique_lock<std::mutex> lock(mu_);
        for (;;) {
            if (written_ == submitted_ && stop_) return;
            if (written_ < submitted_ && !split_) {
                Slot& s = slots_[written_ % kSlots];
                lock.unlock();
                std::exception_ptr e;
                try {
                    format_(s.block, 0, s.block.rows.size(), writer_);
                } catch (...) {
                    e = std::current_exception();
                }
                lock.lock();
                if (!finish_block(e)) return;
            } else if (oldest_done()) {
                Slot& s = slots_[written_ % kSlots];
                lock.unlock();
                std::exception_ptr e;
                try {
                    e = commit(s);
                } catch (...) {
                    e = std::current_exception(); // the stream refused the bytes
                }
                lock.lock();
                if (!finish_block(e)) return;
            } else if (!format_one(lock)) {
                cv_.wait(lock);
            }
        }
    }
    // The oldest block is written (e: its failure). False when the worker stops. Lock held.
    bool finish_block(std::exception_ptr e) {
        if (e) {
            error_ = e;
            cv_.notify_all();
            return false;
        }
        ++written_;
        cv_.notify_all();
        return true;
    }

    io::TableWriter& writer_;
    Format format_;
    bool split_;
    Slot slots_[kSlots];
    std::mutex mu_;
    std::condition_variable cv_;
    std::size_t submitted_ = 0, written_ = 0;
    bool stop_ = false;
    std::exception_ptr error_;
    std::thread worker_;
};

std::string deg_text(double rad) { return io::number_text(rad / units::kDeg, 10); }

std::string num_text(double v) { return io::number_text(v, 10); }

int execute(const RunOptions& o, Context& ctx) {
    const io::Format format = io::parse_format(o.format);
    const OutputUnit ou = parse_output_unit(o.output_unit);
    if (!(o.sigma > 0) || !std::isfinite(o.sigma)) throw Error("--sigma must be a positive number");
    check_range("--sigma", o.sigma, kSigmaScale);
    if (o.precision < 1 || o.precision > 17)
        throw Error("--precision " + std::to_string(o.precision) +
                    ": expected 1 to 17 significant digits");
    io::StationSelection selection(o.stations, ou.metres);
    const PositionMethod method = o.method == "balanced-tangential" ? PositionMethod::BalancedTangential
                                                                    : PositionMethod::MinimumCurvature;
    const WellParameters cli_params = o.well.parameters();

    const ProgramSpec spec = read_program_spec(o.program, o.legs);
    if (spec.given == !o.model.empty())
        throw Error(spec.given ? "--model and a survey program (--program/--leg) both given; "
                                 "expected one of them"
                               : "no tool model; expected --model FILE, --program FILE or --leg "
                                 "MODEL:TO_MD");
    std::string survey_path = o.survey;
    if (survey_path.empty()) survey_path = spec.file.survey;
    if (survey_path.empty())
        throw Error("no survey; expected --survey FILE (or survey: in the program file)");
    if (spec.given && !o.filtered_azimuth.empty())
        throw Error("--filtered-azimuth applies to one model; with a survey program, put the "
                    "filtered-azimuth model in the program's leg instead");

    std::optional<ToolModel> single;
    if (!spec.given) {
        single.emplace(io::load_model_file(o.model)); // YAML, ISCWSA JSON or COMPASS .IPM by extension
        for (const auto& w : single->load_warnings) ctx.warn(w);
    }
    std::vector<std::string> replaced;
    std::optional<FilteredAzimuth> filtered;
    if (!o.filtered_azimuth.empty()) {
        filtered = parse_filtered_azimuth(o.filtered_azimuth);
        *single = apply_filtered_azimuth(*single, *filtered, replaced);
    }
    // Streaming: the survey is read, prepared and propagated in chunks (run.hpp), and rows are
    // written as they are computed, so memory does not grow with the number of stations. A
    // sidetrack (docs/survey-program.md §5) is combined with its parents in memory first.
    // Following (--follow, or stdin on a terminal): read as it arrives, one row per station.
    const bool sidetrack = spec.given && !spec.file.parent.empty();
    const bool follow =
        o.live.follow || (survey_path == "-" && &ctx.in == &std::cin && ::isatty(0));
    if (sidetrack && o.live.follow)
        throw Error("--follow reads one survey as it arrives; a sidetrack is combined with its "
                    "parent's survey first, so it cannot be followed (follow its own survey with "
                    "--leg, tied on at the kick-off, instead)");
    LiveTolerance live(o.live);
    if (live.active() && o.per_term)
        throw Error("--tolerance judges the station table; it cannot be combined with --per-term");
    if (!o.live.offsets.empty() && o.per_term)
        throw Error("--offset adds clearance columns to the station table; it cannot be combined "
                    "with --per-term");
    if (!o.live.alert_exec.empty() && !live.active() && o.live.offsets.empty())
        throw Error("--alert-exec requires --tolerance or --offset (the alerts it is started at)");
    io::SurveyReadOptions ro = o.well.read_options();
    Progress* progress = nullptr; // the bar below, once it exists
    if (o.live.on_error == "skip") {
        ro.row_errors = io::RowErrorPolicy::Skip;
        ro.skipped = [&ctx, &progress](const InputError& e) {
            if (progress) progress->finish(); // a warning starts its own line
            ctx.warn(std::string(e.what()) + " (row skipped: --on-error skip)");
        };
    } else if (o.live.on_error == "stop" || follow) {
        ro.row_errors = io::RowErrorPolicy::Stop;
    }
    std::optional<LoadedSidetrack> side;
    if (sidetrack) side = load_sidetrack(spec, survey_path, ro, ctx);
    std::optional<io::SurveyCsvFile> source;
    std::unique_ptr<FollowInput> input;
    std::unique_ptr<io::SurveyCsvReader> followed;
    if (sidetrack) {
    } else if (follow) {
        input = std::make_unique<FollowInput>(survey_path, ctx.in, o.live.idle_timeout);
        FollowInput* in = input.get();
        followed = std::make_unique<io::SurveyCsvReader>(
            [in](char* dst, std::size_t n) { return in->read_some(dst, n); }, in->name(), ro);
    } else {
        source.emplace(survey_path, ctx.in, ro);
    }
    io::SurveyCsvReader* reader =
        sidetrack ? nullptr : follow ? followed.get() : &source->reader();
    if (reader)
        for (const auto& w : reader->warnings()) ctx.warn(w);
    const Survey& survey = sidetrack ? side->well.survey : reader->header();
    const double depth_factor =
        sidetrack ? side->depth_factor : io::depth_unit_factor(reader->depth_unit());
    const std::string depth_unit =
        sidetrack ? side->depth_unit_name : io::depth_unit_name(reader->depth_unit());
    LoadedTools loaded;
    if (spec.given && !sidetrack) loaded = load_program_tools(spec, depth_factor, ctx);
    if (sidetrack) loaded = sidetrack_header_tools(*side, spec);
    // A leg column (docs/survey-program.md §3) places the legs: the survey is read whole first.
    bool by_column = false;
    for (const auto& l : spec.file.legs) by_column = by_column || !l.to_md_given;
    std::optional<Survey> whole;
    if (reader && reader->header().has_leg_column && !spec.given)
        ctx.warn(survey.source + ": the leg column names survey-program legs; with --model it is "
                 "not used");
    if (by_column && !(reader && reader->header().has_leg_column))
        throw Error("the program has legs without to_md, placed by name by a 'leg' column, but "
                    "survey " + survey_path + " has no leg column; expected a leg (or tool) "
                    "column, or to_md on every leg");
    if (spec.given && !sidetrack && reader && reader->header().has_leg_column) {
        if (follow)
            throw Error("--follow: a survey with a leg column is read whole to place the legs; "
                        "expected to_md on the legs instead of a leg column when following");
        whole = reader->header();
        while (reader->read(*whole, std::size_t{1} << 16) > 0) {
        }
        set_legs_from_column(loaded.tools, *whole);
    }
    const WellTools tools = sidetrack ? side->well.tools : spec.given ? loaded.tools : WellTools(*single);
    // --offset: the offsets are loaded (and any of them refused) before the first row.
    LiveClearance clearance(o.live, o.well, survey, survey_path, spec.given ? "" : o.model,
                            single ? &*single : nullptr, ctx);
    const ToolModel& model = tools.first_model();
    const std::size_t header_warnings = reader ? reader->warnings().size() : 0;
    Progress bar(ctx.err, "stations"); // long surveys only: drawn from the second chunk on
    progress = &bar;
    std::unique_ptr<StationSource> stations;
    if (sidetrack) stations = std::make_unique<SurveyStations>(survey);
    else if (whole) stations = std::make_unique<SurveyStations>(*whole);
    else if (follow) stations = std::make_unique<FollowedStations>(*reader, *input);
    else stations = std::make_unique<CsvStations>(*source, bar);
    RunSettings rs;
    rs.cli = cli_params;
    rs.method = method;
    rs.sigma = o.sigma;
    rs.propagation.per_term = o.per_term;
    rs.ellipsoid = !o.per_term; // the long format has no axis columns
    rs.propagation.time = o.well.time_base();
    rs.follow = follow;
    // Computing and writing overlap on two threads (BlockPipeline) in a batch run whose rows
    // need nothing but the writer; follow mode, --tolerance and --offset stay on one.
    const unsigned cores = std::thread::hardware_concurrency();
    const bool parallel = (o.jobs == 0 ? cores != 1 : o.jobs > 1) && !follow && !live.active() &&
                          !clearance.active();
    // Rows that depend only on their station are formatted in pieces on both threads, and
    // their K-sigma values derived there too (most of a row's cost after the engine's); a
    // --stations selection (which holds a row until the next) is formatted in order.
    const bool split = parallel && selection.all();
    // The per-term table prints no K-sigma value: nothing derives one for it.
    rs.derive_rows = !split && !o.per_term;
    std::unique_ptr<BlockPipeline> pipeline; // while it runs, warnings wait for the rows before them
    std::vector<std::pair<std::size_t, std::string>> deferred; // (blocks written first, warning)
    auto warn = [&ctx, &bar](const std::string& w) {
        bar.finish(); // a warning starts its own line
        ctx.warn(w);
    };
    WellRun run(tools, *stations, rs, [&](const std::string& w) {
        if (pipeline) deferred.emplace_back(pipeline->submitted(), w);
        else warn(w);
    });
    const WellParameters& params = run.params();
    const double azimuth_offset = run.azimuth_offset();

    // Header (docs/cli.md: version, model, survey, sigma, units, method).
    std::vector<std::string> header;
    header.push_back(std::string("eou ") + EOU_VERSION + " run");
    if (spec.given) {
        for (auto& line : program_header(loaded, depth_unit, depth_factor))
            header.push_back(std::move(line));
    } else {
        header.push_back("model: " + model.info.short_name + " (id " + model.info.id +
                         (model.info.revision.empty() ? "" : ", revision " + model.info.revision) +
                         ", " + std::to_string(run.terms().size()) + " terms) from " + o.model);
    }
    if (sidetrack) {
        const SidetrackWell& w = side->well;
        header.push_back("survey: " + survey.source + " (sidetrack: " +
                         std::to_string(w.kop_index) + " parent stations above the KOP, the KOP at MD " +
                         num_text(survey.md[w.kop_index] / depth_factor) + " " + depth_unit +
                         (w.kop_interpolated ? " (interpolated on the parent by minimum curvature)" : "") +
                         ", " + std::to_string(survey.size() - w.kop_index - 1) +
                         " own stations below it" +
                         (w.own_dropped ? "; " + std::to_string(w.own_dropped) +
                                              " own station(s) at or above the KOP replaced by the parent's"
                                        : std::string()) +
                         "; depths read in " + depth_unit + ")");
    } else {
        header.push_back("survey: " + survey.source + " (" +
                         (follow ? std::string("followed: one row per station as it arrives")
                          : reader->done()
                              ? std::to_string(reader->stations_read()) + " stations"
                              : "more than " + std::to_string(reader->stations_read()) +
                                    " stations, streamed") +
                         ", depths read in " + depth_unit + ")");
    }
    if (filtered) {
        std::string codes;
        for (const auto& c : replaced) codes += (codes.empty() ? "" : ", ") + c;
        header.push_back("filtered azimuth: " + codes + " replaced by AZ-FILTERED, random, 1 sigma " +
                         num_text(filtered->sigma / units::kDeg) + " deg (from " + filtered->source + ")");
    }
    for (const auto& [k, v] : survey.metadata)
        if (k == "well" || k == "hole" || k == "site") header.push_back(k + ": " + v);
    const char* ref = survey.azimuth_reference == AzimuthReference::True       ? "true"
                      : survey.azimuth_reference == AzimuthReference::Grid     ? "grid"
                                                                               : "magnetic";
    std::string wp = "well parameters:";
    auto add_param = [&](const char* name, const std::optional<double>& v, double f, const char* unit) {
        if (v) wp += std::string(" ") + name + " " + num_text(*v / f) + " " + unit + ",";
    };
    add_param("latitude", params.latitude, units::kDeg, "deg");
    add_param("gravity", params.gravity, 1.0, "m/s2");
    add_param("btotal", params.btotal, 1.0, "nT");
    add_param("dip", params.dip, units::kDeg, "deg");
    add_param("declination", params.declination, units::kDeg, "deg");
    add_param("convergence", params.convergence, units::kDeg, "deg");
    if (wp.back() == ',') wp.pop_back();
    else wp += " none";
    header.push_back(wp);
    if (!params.magnetic_source.empty()) header.push_back("magnetic reference: " + params.magnetic_source);
    if (!params.convergence_source.empty()) header.push_back("grid convergence: " + params.convergence_source);
    header.push_back("frame: NEV, true north, V down; survey azimuths " + std::string(ref) +
                     (azimuth_offset != 0 ? " (true = survey + " + deg_text(azimuth_offset) + " deg)" : ""));
    header.push_back(std::string("method: ") +
                     (method == PositionMethod::MinimumCurvature ? "minimum curvature" : "balanced tangential") +
                     " positions; ISCWSA balanced-tangential derivatives for the covariance");
    // Covariances in the output unit squared (m2 by default), named in the units line.
    if (o.per_term) {
        header.push_back("units: md in " + ou.name + "; cov_* in " + ou.name + "2 (1 sigma)");
        header.push_back("rows: one per station and term, then TOTAL");
    } else {
        header.push_back("sigma: " + sigma_label(o.sigma));
        header.push_back(io::station_units_line(ou.name, true, ou.name));
        for (const auto& line : live.header_lines(num_text(o.sigma))) header.push_back(line);
        for (const auto& line : clearance.header_lines(ou.name)) header.push_back(line);
    }
    if (!selection.all()) header.push_back("stations: " + selection.description());
    if (o.precision != 10)
        header.push_back("precision: " + std::to_string(o.precision) + " significant digits");

    std::vector<std::string> columns;
    if (o.per_term) {
        columns = {"md", "term", "cov_nn", "cov_ee", "cov_vv", "cov_ne", "cov_nv", "cov_ev"};
        if (spec.given) {
            columns.insert(columns.begin() + 1, "leg");
            header.push_back("leg: the leg of an R or S term's source (1 = first), 'well' for W "
                             "and G terms (one error over all legs), empty for TOTAL");
        }
    } else {
        columns = io::station_columns(true);
        if (spec.given) {
            columns.push_back("leg");
            header.push_back("leg: the program leg that measured the station (1 = first; the "
                             "tie-on is in leg 1)");
        }
        columns.push_back("flags");
        header.push_back("flags: validity rules a station breaks (inc-range, xy-gyrocompass, "
                         "gyro-continuous; docs/gyro-model.md §6), empty when valid");
        if (live.active()) columns.push_back("status");
        for (const auto& c : clearance.columns()) columns.push_back(c);
    }
    std::vector<ValidityCheck> validity; // per leg, for the --strict message
    for (const ToolLeg& leg : tools.legs) validity.emplace_back(*leg.model);

    // A followed run writes -o FILE in place, row by row (docs/cli.md "Following a survey"):
    // the rows written before an error or an interrupt stay. Otherwise the file is atomic.
    TableOutput file(o.output, ctx.out, follow);
    std::ostream& os = file.stream();
    io::TableWriter::Options wo;
    wo.reject_non_finite = true;
    wo.significant_digits = o.precision;
    wo.select = io::split_list(o.columns);
    if (!o.columns.empty() && wo.select.empty()) throw Error("--columns: no column named");
    wo.aliases = io::station_column_aliases();
    io::TableWriter rw(os, format, header, columns, wo);
    if (input) input->before_wait = [&rw] { rw.flush_rows(); };
    AlertExec alert_exec(o.live.alert_exec, ctx);
    std::vector<LiveTolerance::Alert> alerts;
    std::vector<LiveClearance::Alert> clearance_alerts;
    bool exceeded = false;
    const double lu = ou.metres, cu2 = ou.metres * ou.metres;
    // One station's rows; terms: 6 per term then the 6 of TOTAL (per-term format only).
    // The term column's text and the leg column's (per-term format), made once: the rows are
    // formatted on two threads while the run goes on.
    std::vector<std::string> term_code, term_leg;
    for (std::size_t t = 0; t < run.terms().size(); ++t) {
        term_code.push_back(run.terms()[t]->code);
        const std::size_t leg = run.term_leg(t);
        term_leg.push_back(leg == WellRun::kWholeWell ? std::string("well") : std::to_string(leg + 1));
    }
    term_code.emplace_back("TOTAL");
    term_leg.emplace_back();
    const std::vector<std::string> leg_text = [&] {
        std::vector<std::string> v;
        for (std::size_t l = 0; l < tools.legs.size(); ++l) v.push_back(std::to_string(l + 1));
        return v;
    }();
    auto write = [&](io::TableWriter& rw, const StationRow& r, std::uint8_t vf,
                     const std::string& status, const LiveClearance::Cells& cl,
                     const std::vector<double>& terms) {
        if (o.per_term) {
            const std::size_t nt = term_code.size() - 1;
            const io::TableWriter::Formatted md = rw.format(r.md / lu); // the same in every row
            for (std::size_t t = 0; t <= nt; ++t) {
                if (t == nt && tools.tie_on.has_cov) {
                    const Cov6& c = tools.tie_on.cov;
                    rw.begin_row();
                    rw.number(md);
                    if (spec.given) rw.text("");
                    rw.text("TIE-ON");
                    const double v[6] = {c.nn / cu2, c.ee / cu2, c.vv / cu2,
                                         c.ne / cu2, c.nv / cu2, c.ev / cu2};
                    rw.numbers(v, 6);
                    rw.end_row();
                }
                rw.begin_row();
                rw.number(md);
                if (spec.given) rw.text(term_leg[t]);
                rw.text(term_code[t]);
                double v[6];
                for (int comp = 0; comp < 6; ++comp) v[comp] = terms[6 * t + comp] / cu2;
                rw.numbers(v, 6);
                rw.end_row();
            }
            return;
        }
        rw.begin_row();
        io::write_station_cells(rw, r, lu, true, lu);
        if (spec.given) rw.text(leg_text[r.leg]);
        rw.text(ValidityCheck::names(vf));
        if (live.active()) rw.text(status);
        if (clearance.active()) {
            for (double sf : cl.sf) rw.number(sf);
            rw.number(cl.sf[cl.min_offset]);
            rw.text(clearance.offset_name(cl.min_offset));
            rw.number(cl.offset_md / lu);
            rw.number(cl.distance / lu);
            rw.text(cl.status);
        }
        rw.end_row();
    };
    // --stations: a row is written once the next one has arrived (the last is known only at
    // the end of the input).
    StationRow held;
    std::uint8_t held_flags = 0;
    std::string held_status;
    LiveClearance::Cells cur_cl, held_cl;
    bool holding = false;
    std::vector<double> cur_terms, held_terms;
    // --strict: a station outside its model's validity stops the run.
    auto check_strict = [&](const StationRow& r) {
        const std::uint8_t vf = r.validity; // validity[r.leg]'s rules, evaluated by WellRun
        if (!vf || !o.strict) return;
        const ValidityCheck& vc = validity[r.leg];
        throw InputError({survey.source, r.line, 0, ""},
                         "station at MD " + num_text(r.md) + " m, inclination " + deg_text(r.inc) +
                             " deg, is outside the validity of " + "model " +
                             tools.legs[r.leg].model->info.short_name + " (" + vc.rule_text(vf) +
                             "; rules broken: " + ValidityCheck::names(vf) +
                             "); expected stations the model covers, or run without "
                             "--strict to get them flagged in the flags column");
    };
    // --per-term: the station's 6 covariances per term, then the 6 of TOTAL.
    auto fill_terms = [&](const WellRun::Block& b, const StationRow& r, std::vector<double>& terms) {
        if (!o.per_term) return;
        const std::size_t j = r.index - b.raw.first;
        const std::size_t nt = b.raw.per_term.size();
        terms.resize(6 * (nt + 1));
        for (std::size_t t = 0; t < nt; ++t)
            for (int comp = 0; comp < 6; ++comp) terms[6 * t + comp] = b.raw.per_term[t][comp][j];
        const double tot[6] = {r.cov.nn, r.cov.ee, r.cov.vv, r.cov.ne, r.cov.nv, r.cov.ev};
        for (int comp = 0; comp < 6; ++comp) terms[6 * nt + comp] = tot[comp];
    };
    // Rows [first, last) of a block into `out`, for a run whose rows depend on nothing but their
    // station (no --stations selection, tolerance or offsets): the pieces of the pipeline.
    auto format_rows = [&](WellRun::Block& b, std::size_t first, std::size_t last,
                           io::TableWriter& out) {
        std::vector<double> terms;
        const LiveClearance::Cells no_cells;
        for (std::size_t i = first; i < last; ++i) {
            StationRow& r = b.rows[i];
            // RunSettings::derive_rows off; the per-term table prints no K-sigma value
            if (!o.per_term) r.k_sigma = derive(r.cov, rs.sigma, rs.ellipsoid);
            check_strict(r);
            fill_terms(b, r, terms);
            write(out, r, r.validity, std::string(), no_cells, terms);
        }
    };
    // One block's rows: checked, judged and written in order (on the pipeline's worker when
    // there is one).
    auto write_block = [&](WellRun::Block& b, std::size_t first, std::size_t last,
                           io::TableWriter& rw) {
        for (std::size_t i = first; i < last; ++i) {
            StationRow& r = b.rows[i];
            // (a split run whose second thread the system refused comes here on one)
            if (!rs.derive_rows && !o.per_term) r.k_sigma = derive(r.cov, rs.sigma, rs.ellipsoid);
            const std::uint8_t vf = r.validity;
            check_strict(r);
            fill_terms(b, r, cur_terms);
            alerts.clear();
            clearance_alerts.clear();
            std::string status;
            if (live.active()) {
                status = live.status(r, survey.source, alerts);
                exceeded = exceeded || !status.empty();
            }
            if (clearance.active())
                clearance.evaluate(r, azimuth_offset, survey.source, cur_cl, clearance_alerts);
            if (selection.all()) {
                write(rw, r, vf, status, cur_cl, cur_terms);
            } else {
                if (holding && selection.keep(held))
                    write(rw, held, held_flags, held_status, held_cl, held_terms);
                held = r;
                held_flags = vf;
                held_status = status;
                std::swap(held_cl, cur_cl);
                held_terms.swap(cur_terms);
                holding = true;
            }
            if (alerts.empty() && clearance_alerts.empty()) continue;
            if (follow) rw.flush_rows(); // the row before its alert
            for (const auto& a : alerts) {
                ctx.err << "eou: alert: " << a.message << std::endl;
                alert_exec.run({"EOU_ALERT_MESSAGE=" + a.message,
                                "EOU_ALERT_MD_M=" + io::number_text(r.md, 10),
                                "EOU_ALERT_TOLERANCE=" + a.tolerance,
                                "EOU_ALERT_LINE=" + std::to_string(r.line)});
            }
            for (auto& a : clearance_alerts) {
                ctx.err << "eou: alert: " << a.message << std::endl;
                a.environment.push_back("EOU_ALERT_MESSAGE=" + a.message);
                alert_exec.run(a.environment);
            }
        }
    };
    // Warnings given while a block was computed, once the rows before that block are written
    // (those after a failing block are never given, as on one thread).
    auto give_deferred = [&](std::size_t written) {
        std::size_t i = 0;
        for (; i < deferred.size() && deferred[i].first <= written; ++i) warn(deferred[i].second);
        deferred.erase(deferred.begin(), deferred.begin() + static_cast<long>(i));
    };
    WellRun::Block b;
    try {
    if (parallel) {
        if (split)
            pipeline = std::make_unique<BlockPipeline>(rw, format_rows, true);
        else
            pipeline = std::make_unique<BlockPipeline>(
                rw,
                [&](WellRun::Block& blk, std::size_t first, std::size_t last,
                    io::TableWriter& out) { write_block(blk, first, last, out); },
                false);
        try {
            pipeline->start();
        } catch (const std::system_error&) {
            pipeline.reset(); // no second thread: one does both
        }
    }
    if (pipeline) {
        std::exception_ptr failure;
        try {
            for (WellRun::Block* pb; (pb = pipeline->free_block()) != nullptr;) {
                give_deferred(pipeline->written());
                if (!run.next(*pb)) break;
                pipeline->submit();
            }
        } catch (...) {
            failure = std::current_exception();
        }
        pipeline->finish();
        give_deferred(pipeline->written());
        // The first error in input order: a row's (earlier block) before the computing one's.
        if (pipeline->error()) std::rethrow_exception(pipeline->error());
        if (failure) std::rethrow_exception(failure);
        pipeline.reset();
    } else {
        while (run.next(b)) write_block(b, 0, b.rows.size(), rw);
    }
    if (holding && selection.keep_last(held))
        write(rw, held, held_flags, held_status, held_cl, held_terms);
    selection.finish();
    } catch (...) {
        pipeline.reset(); // its worker uses the writer: joined before the writer goes
        // Followed: the rows computed before the error are written out, not dropped with it.
        if (follow) {
            rw.flush_rows();
            file.keep_written();
        }
        throw;
    }
    bar.finish();
    // Warnings the reader can give only once it has seen the stations (depths that look like feet).
    if (reader)
        for (std::size_t i = header_warnings; i < reader->warnings().size(); ++i)
            ctx.warn(reader->warnings()[i]);
    rw.finish();
    file.commit();
    if (input && input->timed_out())
        ctx.err << "eou: no input for " << io::number_text(o.live.idle_timeout, 6)
                << " s (--idle-timeout): the run ends here\n";
    alert_exec.reap();
    return exceeded || clearance.below_stop() ? kExitCheckFailed : kExitOk;
}

} // namespace

void add_run_command(CLI::App& app, Context& ctx) {
    auto o = std::make_shared<RunOptions>();
    auto* cmd = app.add_subcommand("run", "Propagate an IPM along a survey and write the covariance table");
    cmd->add_option("--model,-m", o->model, "Model file: IPM YAML, ISCWSA JSON (.json) or COMPASS (.ipm)");
    cmd->add_option("--program", o->program,
                    "Survey program YAML: legs (a model per MD range), well parameters, tie-on "
                    "(docs/survey-program.md); instead of --model");
    cmd->add_option("--leg", o->legs,
                    "A leg of a survey program, MODEL:TO_MD (inclusive, survey depth unit) or "
                    "MODEL:end; repeat in order down the hole; instead of --model");
    cmd->add_option("--survey,-s", o->survey, "Survey CSV (md, inc, azi[, tvd, time_s]); - for stdin (default: the program's survey)");
    cmd->add_option("--sigma", o->sigma, "Scale K of the reported sigmas and semi-axes (covariances stay 1 sigma)")->capture_default_str();
    add_format_output_options(*cmd, o->format, o->output);
    cmd->add_flag("--strict", o->strict,
                  "Refuse (exit 2) a survey with a station outside the model's validity instead "
                  "of flagging it in the flags column");
    cmd->add_flag("--per-term", o->per_term, "Long format: one row per station and term plus TOTAL (cov_* only)");
    cmd->add_option("--method", o->method, "Position method: min-curvature or balanced-tangential")->check(CLI::IsMember({"min-curvature", "balanced-tangential"}))->capture_default_str();
    cmd->add_option("--output-unit", o->output_unit, "Unit of md, positions, sigmas and semi-axes (covariances in its square): m, cm, mm or ft")->check(CLI::IsMember({"m", "cm", "mm", "ft"}))->capture_default_str();
    cmd->add_option("--columns", o->columns,
                    "Columns to write, in this order, comma-separated (e.g. md,north,east,sigma_n; "
                    "short names n, e, v, sn, se, sv, major, minor, major_azi and the groups "
                    "position, cov, sigma, ellipse)");
    cmd->add_option("--precision", o->precision, "Significant digits of the numbers (1 to 17)")
        ->capture_default_str();
    cmd->add_option("--stations", o->stations,
                    "Stations to write: all, td, every:N (every Nth), every:30m (every 30 m of "
                    "MD; m, cm, mm, ft, in) or md:LIST (MDs of stations, in the output unit)")
        ->capture_default_str();
    cmd->add_option("--filtered-azimuth", o->filtered_azimuth,
                    "Replace the gyro drift/random-walk terms by a random azimuth term of this 1-sigma "
                    "(e.g. 0.25deg) or of an 'eou ekf --result' JSON file (thesis 4.2.4)");
    cmd->add_option("--jobs,-j", o->jobs,
                    "Threads (default 0: two when there are two cores): one computes the next "
                    "block of stations while both format the rows of the last ones; 1 does all")
        ->check(unsigned_in(0, kMaxJobs))
        ->capture_default_str();
    o->well.add(*cmd);
    o->live.add(*cmd);
    cmd->callback([o, &ctx] { ctx.action = [o, &ctx] { return execute(*o, ctx); }; });
}

} // namespace eou::cli
