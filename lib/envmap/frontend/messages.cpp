#include <envmap/frontend/messages.h>

namespace envmap {

std::string describe(const Error& e, Vocabulary v) {
    const bool cli = v == Vocabulary::CommandLine;
    const std::string what = e.what();
    switch (e.remedy()) {
        case Remedy::None:
            return what;
        case Remedy::Overwrite:
            // A batch replaces its jobs' outputs itself; --force is the batch command's too.
            return what + " (use --force to replace it)";
        case Remedy::MemoryBudget:
            return what + (cli ? " (raise --max-memory)" : " (raise the job's \"max-memory\")");
        case Remedy::SourceLayout:
            return what +
                   (cli ? " (name the layout with --from)" : " (name the layout in \"from\")");
        case Remedy::OcioConfig:
            return what + (cli ? " (pass --ocio-config or set $OCIO)"
                               : " (give \"ocio-config\" or set $OCIO)");
        case Remedy::NonFinite:
            return what + (cli ? " (replace them with --nan zero or --nan neighbors, or use "
                                 "--filter area)"
                               : " (replace them with \"nan\": \"zero\" or \"neighbors\", or "
                                 "use \"filter\": \"area\")");
    }
    return what;
}

}  // namespace envmap
