// envmap command line: each subcommand registers itself (commands/*.cpp); main parses,
// dispatches to the one given, and turns errors into messages and exit statuses.
#include <envmap/frontend/messages.h>
#include <envmap/frontend/suggest.h>

#include <algorithm>
#include <iostream>

#include "cli.h"

int main(int argc, char** argv) {
    using namespace envmap;
    cli::installSignalCleanup();
    CLI::App app{
        "envmap: convert HDR environment maps between layouts with filtered inverse mapping"};
    app.name("envmap");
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

    std::vector<std::string> names;
    for (const cli::Command& c : commands) names.push_back(c.app->get_name());
    auto command = [&](const std::string& name) -> CLI::App* {
        for (const cli::Command& c : commands)
            if (c.app->get_name() == name) return c.app;
        return nullptr;
    };
    auto notACommand = [&](const std::string& word) {
        std::cerr << "envmap: '" << printableLine(word) << "' is not an envmap command"
                  << didYouMean(word, names) << "; envmap --help lists them\n";
        return 2;
    };
    // `envmap help [COMMAND]`, as git's; a mistyped command, named before CLI11 would say
    // only that one is required.
    if (argc >= 2 && std::string(argv[1]) == "help") {
        if (argc == 2) {
            std::cout << app.help();
            return 0;
        }
        if (CLI::App* c = command(argv[2])) {
            std::cout << c->help("envmap");
            return 0;
        }
        return notACommand(argv[2]);
    }
    if (argc >= 2 && argv[1][0] != '-' && !command(argv[1])) return notACommand(argv[1]);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ExtrasError& e) {
        // An option the command does not have, or one argument too many: name it, and the
        // nearest option the command has.
        CLI::App* c = argc >= 2 ? command(argv[1]) : nullptr;
        if (!c) {
            std::cerr << "envmap: " << printableLine(e.what()) << " (see envmap --help)\n";
            return 2;
        }
        std::vector<std::string> options;
        for (const CLI::Option* o : c->get_options()) {
            for (const std::string& n : o->get_lnames()) options.push_back("--" + n);
            for (const std::string& n : o->get_snames()) options.push_back("-" + n);
        }
        const std::vector<std::string> extras = c->remaining();
        const auto flag = std::find_if(extras.begin(), extras.end(), [](const std::string& x) {
            return x.size() > 1 && x[0] == '-';
        });
        const std::string sub = c->get_name();
        if (flag != extras.end()) {
            const std::string name = flag->substr(0, flag->find('='));
            std::cerr << "envmap: " << sub << ": unknown option " << printableLine(name)
                      << didYouMean(name, options) << "; envmap " << sub
                      << " --help lists its options\n";
        } else {
            // An argument after a flag was often meant as the flag's value.
            const std::string extra = extras.empty() ? e.what() : extras.front();
            std::string hint;
            for (int k = 2; k < argc; ++k)
                if (argv[k] == extra && argv[k - 1][0] == '-') {
                    const CLI::Option* o = c->get_option_no_throw(argv[k - 1]);
                    if (o && o->get_expected_max() == 0)
                        hint = std::string(" (") + argv[k - 1] + " takes no value)";
                    break;
                }
            std::cerr << "envmap: " << sub << ": unexpected argument '" << printableLine(extra)
                      << "'" << printableLine(hint) << "; envmap " << sub
                      << " --help shows what it takes\n";
        }
        return 2;
    } catch (const CLI::ParseError& e) {
        const std::string sub = argc >= 2 && command(argv[1]) ? std::string(" ") + argv[1] : "";
        std::cerr << "envmap: " << printableLine(e.what()) << " (see envmap" << sub << " --help)\n";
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
