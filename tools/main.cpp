// envmap command line: each subcommand registers itself (commands/*.cpp); main parses,
// dispatches to the one given, and turns errors into messages and exit statuses.
#include <envmap/frontend/messages.h>

#include <iostream>

#include "cli.h"

int main(int argc, char** argv) {
    using namespace envmap;
    cli::installSignalCleanup();
    CLI::App app{
        "envmap: convert HDR environment maps between layouts with filtered inverse mapping"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "envmap 0.1.0");
    cli::Commands commands;
    cli::addInfo(app, commands);
    cli::addConvert(app, commands);
    cli::addRender(app, commands);
    cli::addAnalyze(app, commands);
    cli::addCompare(app, commands);
    cli::addBatch(app, commands);
    cli::addGenerate(app, commands);
    cli::addIrradiance(app, commands);
    cli::addPrefilter(app, commands);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "envmap: " << e.what() << " (see envmap --help)\n";
        return 2;
    }

    try {
        for (const cli::Command& c : commands)
            if (*c.app) return c.run();
    } catch (const Error& e) {
        std::cerr << "envmap: " << describe(e) << "\n";
        return cli::exitCode(e.kind());
    } catch (const std::bad_alloc&) {
        std::cerr << "envmap: out of memory (lower --size or raise --max-memory)\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "envmap: " << printableLine(e.what()) << "\n";
        return 1;
    }
    return 2;
}
