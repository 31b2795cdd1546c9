// What the subcommands of the envmap CLI share: how a command registers itself, the
// process's temporary-file registry (cleaned by the signal handler main.cpp installs), the
// option groups several commands take, and printing. Each subcommand lives in
// commands/<name>.cpp: it registers its options and owns its run function, which parses
// the options into the library's terms, calls one library function and prints.
#pragma once

#include <envmap/core/parallel.h>
#include <envmap/frontend/convert_args.h>
#include <envmap/io/image_io.h>
#include <envmap/io/temporary_files.h>
#include <envmap/tasks/pipeline.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace envmap::cli {

struct Command {
    CLI::App* app;
    std::function<int()> run;  // returns the exit status; throws envmap::Error
};
using Commands = std::vector<Command>;

void addInfo(CLI::App& app, Commands& commands);
void addConvert(CLI::App& app, Commands& commands);  // to-cube, to-latlong, ...
void addRender(CLI::App& app, Commands& commands);   // render, to-perspective
void addAnalyze(CLI::App& app, Commands& commands);
void addCompare(CLI::App& app, Commands& commands);  // compare, roundtrip
void addBatch(CLI::App& app, Commands& commands);
void addGenerate(CLI::App& app, Commands& commands);
void addIrradiance(CLI::App& app, Commands& commands);
void addPrefilter(CLI::App& app, Commands& commands);  // prefilter, brdf-lut

// The process's registry of temporaries in progress; SIGINT/SIGTERM remove them.
TemporaryFiles& temporaries();
void installSignalCleanup();

// Every write of the CLI registers its temporaries and prints notices on stderr (none when
// quiet: -q prints nothing but errors).
void attach(WriteOptions& write, bool quiet);

// Exit statuses, the CLI's contract (docs/reliability.md): 1 an input could not be read
// (skip that file), 2 the request itself is wrong (change the arguments), 4 an output could
// not be written: a full disk, a folder that cannot be made, a file in the way (fix the destination
// before going on); 3 is compare's --fail-above. batch: 1 when a job failed.
int exitCode(ErrorKind kind);

// A CLI11 check for counts and sizes: a whole number from 1 ("--size: must be a positive
// whole number, got '0'").
CLI::Validator positive();

// The examples at the end of a subcommand's help: each a command line and what it does.
struct Example {
    const char* command;
    const char* does;
};
void addExamples(CLI::App* c, const std::vector<Example>& examples);

// The JSON report's opening: the input, its layout and how it was detected.
nlohmann::ordered_json sourceJson(const std::string& input, const Detection& source);

// --verbose, --quiet, --json.
struct Printing {
    bool verbose = false, quiet = false, json = false;
};
void addPrintingFlags(CLI::App* c, Printing& p, const std::string& verboseHelp);

// The file options of FileArgs (input, output and their handling) with help texts fitted to
// the command; `nanDefault` names FileArgs::nan's default in the help.
struct FileOptionsHelp {
    std::string input, output, toneMap, nanDefault = "keep";
    bool outputRequired = true;  // false: --output FILE instead of the OUTPUT argument
};
void addFileOptions(CLI::App* c, FileArgs& a, const FileOptionsHelp& help);

// Progress bars on stderr, one line per step of the work ("reading", "resampling",
// "writing", ...), only on a terminal: a step's bar shows once the command has run a
// second (quick commands print none), and ends its line at 100% or when the next step
// starts.
class Progress {
  public:
    explicit Progress(bool enabled, const char* what = "resampling");
    void operator()(const char* step, double fraction);
    void operator()(double fraction) { (*this)(what_, fraction); }
    // For the library's options (FileOptions::progress and the like); `this` must outlive it.
    StepProgress steps() {
        return [this](const char* step, double f) { (*this)(step, f); };
    }
    // Ends the line of a bar half drawn, before another message takes the terminal.
    void breakLine();
    ~Progress();

  private:
    bool enabled_, shown_ = false, done_ = false;
    const char* what_;
    std::string step_;
    double last_ = 0;
    std::mutex m_;
    std::chrono::steady_clock::time_point start_;
};

}  // namespace envmap::cli
