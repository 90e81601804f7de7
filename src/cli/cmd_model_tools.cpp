// eou model check | show | convert | hash -- model interchange and lint.
#include "cli/app.hpp"

#include "eou/error.hpp"
#include "eou/io/atomic_file.hpp"
#include "eou/io/compass_ipm.hpp"
#include "eou/io/ipm_yaml_writer.hpp"
#include "eou/io/iscwsa_json.hpp"
#include "eou/io/table.hpp"
#include "eou/model_check.hpp"
#include "eou/model_hash.hpp"

#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace eou::cli {

namespace {

struct ToolOptions {
    std::vector<std::string> files;
    std::string file, output = "-", to, format = "md";
};

std::string weighting_text(const ErrorTerm& t) {
    if (t.weighting != Weighting::Formula) return std::string(weighting_name(t.weighting));
    std::string s = "formula";
    if (t.formula.depth != "0" && !t.formula.depth.empty()) s += " d=" + t.formula.depth;
    if (t.formula.inclination != "0" && !t.formula.inclination.empty()) s += " i=" + t.formula.inclination;
    if (t.formula.azimuth != "0" && !t.formula.azimuth.empty()) s += " a=" + t.formula.azimuth;
    if (t.formula.has_singular) s += " [singular]";
    return s;
}

int do_check(const ToolOptions& o, Context& ctx) {
    std::size_t total = 0;
    for (const std::string& f : o.files) {
        const ToolModel m = io::load_model_file(f);
        const std::vector<Finding> findings = check_model(m);
        std::size_t notes = 0;
        for (const Finding& x : findings) {
            ctx.out << io::line_safe(x.location) << ": [" << x.tag << "] " << (x.note ? "note: " : "")
                    << io::line_safe(x.message) << '\n';
            notes += x.note;
        }
        ctx.out << "# " << io::line_safe(f) << ": " << findings.size() - notes << " finding(s), ";
        if (notes) ctx.out << notes << " note(s), ";
        ctx.out << m.terms.size() << " terms\n";
        total += findings.size() - notes;
    }
    return total ? kExitCheckFailed : kExitOk;
}

int do_show(const ToolOptions& o, Context& ctx) {
    const ToolModel m = io::load_model_file(o.file);
    for (const auto& w : m.load_warnings) ctx.warn(w);
    io::Table t;
    t.title = "model " + m.info.short_name;
    t.comments = {"model: " + m.info.id + " (" + m.info.short_name + ")", "framework: " + m.info.framework_name,
                  "revision: " + m.info.revision, "file: " + o.file, "hash: " + model_hash(m),
                  "magnitudes: 1 sigma, as written (unit column)"};
    t.columns = {"code", "description", "weighting", "magnitude", "unit", "mode"};
    for (const ErrorTerm& e : m.terms) {
        std::string mode(1, propagation_letter(e.propagation));
        if (!e.enabled) mode += " (disabled)";
        t.rows.push_back({e.code, e.description, weighting_text(e), e.unit.empty() ? e.magnitude : e.magnitude_input,
                          e.unit.empty() ? std::string("internal") : e.unit, mode});
    }
    io::AtomicFile out(o.output, ctx.out);
    io::write_table(out.stream(), t, io::parse_format(o.format));
    out.commit();
    return kExitOk;
}

int do_convert(const ToolOptions& o, Context& ctx) {
    const ToolModel m = io::load_model_file(o.file);
    for (const auto& w : m.load_warnings) ctx.warn(w);
    std::string text;
    if (o.to == "yaml") text = io::write_ipm_yaml(m);
    else if (o.to == "json") text = io::write_iscwsa_json(m);
    else if (o.to == "ipm") text = io::write_compass_ipm(m);
    else throw Error("--to " + o.to + ": expected yaml, json or ipm");
    io::AtomicFile out(o.output, ctx.out);
    out.stream() << text;
    out.commit();
    return kExitOk;
}

int do_hash(const ToolOptions& o, Context& ctx) {
    for (const std::string& f : o.files) {
        const ToolModel m = io::load_model_file(f);
        ctx.out << model_hash(m) << "  " << io::line_safe(f) << '\n';
    }
    return kExitOk;
}

} // namespace

void add_model_tools_commands(CLI::App& app, Context& ctx) {
    CLI::App* model = model_command(app);
    auto opts = std::make_shared<ToolOptions>();

    auto* check = model->add_subcommand("check", "Lint model files (.yaml, .json, .ipm); exit 1 on findings");
    check->add_option("files", opts->files, "Model files")->required()->check(CLI::ExistingFile);
    check->callback([opts, &ctx] { ctx.action = [opts, &ctx] { return do_check(*opts, ctx); }; });

    auto* show = model->add_subcommand("show", "Print the term table of a model: code, description, weighting, magnitude, unit, mode");
    show->add_option("file", opts->file, "Model file (.yaml, .json, .ipm)")->required()->check(CLI::ExistingFile);
    show->add_option("--format", opts->format, "md (default), csv or json");
    show->add_option("--output,-o", opts->output, "Output file or - for stdout");
    show->callback([opts, &ctx] { ctx.action = [opts, &ctx] { return do_show(*opts, ctx); }; });

    auto* convert = model->add_subcommand("convert", "Convert a model between IPM YAML, ISCWSA JSON and COMPASS .IPM");
    convert->add_option("input", opts->file, "Model file (.yaml, .json, .ipm)")->required()->check(CLI::ExistingFile);
    convert->add_option("--to", opts->to, "Target format: yaml, json or ipm")->required()->check(CLI::IsMember({"yaml", "json", "ipm"}));
    convert->add_option("--output,-o", opts->output, "Output file or - for stdout")->required();
    convert->callback([opts, &ctx] { ctx.action = [opts, &ctx] { return do_convert(*opts, ctx); }; });

    auto* hash = model->add_subcommand("hash", "SHA-256 content hash of the resolved model (same across formats; see model_hash.hpp)");
    hash->add_option("files", opts->files, "Model files")->required()->check(CLI::ExistingFile);
    hash->callback([opts, &ctx] { ctx.action = [opts, &ctx] { return do_hash(*opts, ctx); }; });
}

} // namespace eou::cli
