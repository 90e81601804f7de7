#include "cli/app.hpp"

#include "cli/memory_limit.hpp"

#include "eou/error.hpp"
#include "eou/io/table.hpp"

#include <exception>
#include <iostream>
#include <new>
#include <stdexcept>

namespace eou::cli {

// Messages are one line each: user text in them (file names, keys) is escaped (io::line_safe).
void Context::warn(const std::string& message) const {
    err << "eou: warning: " << io::line_safe(message) << '\n';
}

namespace {

int report(std::ostream& err, const std::string& message, int code) {
    err << "eou: error: " << io::line_safe(message) << '\n';
    return code;
}

// "model check", "compare": the subcommand path that was parsed.
std::string command_name(const CLI::App& app) {
    std::string name;
    for (const CLI::App* a = &app;;) {
        const auto subs = a->get_subcommands();
        if (subs.empty()) break;
        a = subs.front();
        name += (name.empty() ? "" : " ") + a->get_name();
    }
    return name;
}

std::string bug_report(const std::string& what) {
    return "internal error: " + what +
           " -- this is a bug in eou; please report it with the command and inputs";
}

} // namespace

int run_action(const std::function<int()>& action, const std::string& command, std::ostream& err) {
    try {
        return action();
    } catch (const InternalError& e) {
        return report(err, bug_report(e.what()), kExitInternal);
    } catch (const InputErrors& e) {
        for (const auto& one : e.errors()) err << "eou: error: " << io::line_safe(one.what()) << '\n';
        return kExitBadInput;
    } catch (const Error& e) {
        // InputError, ModelError, NumericError, OutputError and option errors: bad input.
        return report(err, e.what(), kExitBadInput);
    } catch (const std::bad_alloc&) {
        // Under the start-up RLIMIT_AS (memory_limit.hpp) an oversized input lands here, after
        // the stack unwound: every AtomicFile removed its temporary and the memory is free again.
        return report(err, out_of_memory_message(command), kExitBadInput);
    } catch (const std::length_error&) {
        // A container asked for more elements than it can ever hold (reserve of a huge count).
        return report(err, out_of_memory_message(command), kExitBadInput);
    } catch (const std::exception& e) {
        return report(err, bug_report(e.what()), kExitInternal);
    }
}

int run(const std::vector<std::string>& args, std::istream& in, std::ostream& out,
        std::ostream& err) {
    Context ctx{in, out, err, {}};
    CLI::App app{"eou: wellbore position uncertainty with the ISCWSA error model "
                 "(MWD Rev 4, Rev 5.11; gyro and IMU tools)",
                 "eou"};
    app.set_version_flag("--version", std::string("eou ") + EOU_VERSION);
    app.require_subcommand(1);
    app.fallthrough(false);
    app.footer("Environment: EOU_MEMORY_LIMIT=SIZE|auto|off (e.g. 2G, 500M) caps the address space; "
               "the default 'auto' is the memory available plus " +
               std::to_string(kAddressSpaceHeadroom / kMiB) +
               " MB, so input larger than memory fails with exit 2 instead of the OOM killer.");

    add_run_command(app, ctx);
    add_overlap_command(app, ctx);
    add_clearance_command(app, ctx);
    add_report_command(app, ctx);
    add_compare_command(app, ctx);
    add_model_from_datasheet_command(app, ctx);
    add_model_tools_commands(app, ctx);
    add_batch_command(app, ctx);
    add_allan_command(app, ctx);
    add_calibrate_command(app, ctx);
    add_ekf_command(app, ctx);
    add_magref_command(app, ctx);
    add_survey_command(app, ctx);

    try {
        std::vector<std::string> reversed(args.rbegin(), args.rend());
        app.parse(reversed);
    } catch (const CLI::CallForHelp&) {
        out << app.help();
        return kExitOk;
    } catch (const CLI::CallForAllHelp&) {
        out << app.help("", CLI::AppFormatMode::All);
        return kExitOk;
    } catch (const CLI::CallForVersion&) {
        out << app.version() << '\n';
        return kExitOk;
    } catch (const CLI::ParseError& e) {
        return report(err, std::string(e.what()) + " (see 'eou --help')", kExitBadInput);
    }

    if (!ctx.action) return report(err, "no subcommand given (see 'eou --help')", kExitBadInput);
    return run_action(ctx.action, command_name(app), err);
}

void add_format_output_options(CLI::App& cmd, std::string& format, std::string& output) {
    cmd.add_option("--format,-f", format, "Output format: csv, md or json")
        ->check(CLI::IsMember({"csv", "md", "markdown", "json"}))
        ->capture_default_str();
    cmd.add_option("--output,-o", output, "Output file (written atomically); - for stdout")
        ->capture_default_str();
}

} // namespace eou::cli
