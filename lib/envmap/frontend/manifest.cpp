// Batch manifests: JSON -> validated BatchJobs (schema in docs/batch.md).
#include <envmap/core/detail/hash.h>
#include <envmap/core/error.h>
#include <envmap/core/parallel.h>
#include <envmap/frontend/convert_args.h>
#include <envmap/frontend/manifest.h>
#include <envmap/frontend/suggest.h>
#include <envmap/io/face_patterns.h>
#include <envmap/io/image_io.h>
#include <glob.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace envmap {
namespace {

enum class Kind { String, Int, Number, Bool, Rotation, Bytes };

// The long options of the to-X subcommands, without their dashes.
const std::map<std::string, Kind>& jobFields() {
    static const std::map<std::string, Kind> f = {{"input", Kind::String},
                                                  {"output", Kind::String},
                                                  {"to", Kind::String},
                                                  {"from", Kind::String},
                                                  {"from-convention", Kind::String},
                                                  {"from-arrangement", Kind::String},
                                                  {"size", Kind::Int},
                                                  {"width", Kind::Int},
                                                  {"arrangement", Kind::String},
                                                  {"equal-area", Kind::Bool},
                                                  {"convention", Kind::String},
                                                  {"rotate", Kind::Rotation},
                                                  {"flip", Kind::Bool},
                                                  {"exposure", Kind::Number},
                                                  {"filter", Kind::String},
                                                  {"threads", Kind::Int},
                                                  {"format", Kind::String},
                                                  {"compression", Kind::String},
                                                  {"nan", Kind::String},
                                                  {"colorspace-in", Kind::String},
                                                  {"colorspace-out", Kind::String},
                                                  {"ocio-config", Kind::String},
                                                  {"max-memory", Kind::Bytes}};
    return f;
}

struct Where {
    std::string manifest;
    int job;  // -1: defaults
    std::string prefix() const {
        return manifest + ": " + (job < 0 ? std::string("defaults") : "job " + std::to_string(job));
    }
    [[noreturn]] void fail(const std::string& field, const std::string& what) const {
        throw Error(ErrorKind::Usage, prefix() + ": " + field + ": " + what);
    }
};

const char* kindName(Kind k) {
    switch (k) {
        case Kind::String:
            return "a string";
        case Kind::Int:
            return "an integer";
        case Kind::Number:
            return "a number";
        case Kind::Bool:
            return "true or false";
        case Kind::Rotation:
            return "\"yaw,pitch,roll\" or [yaw, pitch, roll]";
        case Kind::Bytes:
            return "a size such as \"512M\" or \"8G\"";
    }
    return "?";
}

// A value as the one-line error shows it: at most 60 characters of its JSON.
std::string brief(const json& v) {
    std::string s = v.dump(-1, ' ', false, json::error_handler_t::replace);
    return s.size() > 60 ? s.substr(0, 57) + "..." : s;
}

// Field values as the text/number form ConvertArgs holds; checks the JSON type.
void checkField(const Where& w, const std::string& key, const json& v) {
    const auto& fields = jobFields();
    auto it = fields.find(key);
    if (it == fields.end()) {
        std::string names;
        std::vector<std::string> keys;
        for (const auto& [k, kind] : fields) {
            names += (names.empty() ? "" : ", ") + k;
            keys.push_back(k);
        }
        const std::string near = nearestName(key, keys);
        w.fail(key, "unknown field" + (near.empty() ? "" : "; did you mean '" + near + "'?") +
                        " (fields: " + names + ")");
    }
    bool ok = false;
    switch (it->second) {
        case Kind::String:
            ok = v.is_string();
            break;
        case Kind::Int:
            ok = v.is_number_integer();
            break;
        case Kind::Number:
            ok = v.is_number();
            break;
        case Kind::Bool:
            ok = v.is_boolean();
            break;
        case Kind::Rotation:
            ok = v.is_string() || (v.is_array() && v.size() == 3 && v[0].is_number() &&
                                   v[1].is_number() && v[2].is_number());
            break;
        case Kind::Bytes:
            ok = v.is_string() || v.is_number();
            break;
    }
    if (!ok) w.fail(key, "must be " + std::string(kindName(it->second)) + ", got " + brief(v));
}

ConvertArgs toArgs(const json& j) {
    ConvertArgs a;
    auto str = [&](const char* k, std::string* dst) {
        if (j.contains(k)) *dst = j[k].get<std::string>();
    };
    str("input", &a.input);
    str("output", &a.output);
    str("from", &a.from);
    str("from-convention", &a.fromConvention);
    str("from-arrangement", &a.fromArrangement);
    str("convention", &a.convention);
    str("arrangement", &a.arrangement);
    str("filter", &a.filter);
    str("format", &a.format);
    str("compression", &a.compression);
    str("nan", &a.nan);
    str("colorspace-in", &a.colourIn);
    str("colorspace-out", &a.colourOut);
    str("ocio-config", &a.ocioConfig);
    if (j.contains("rotate")) {
        const json& r = j["rotate"];
        if (r.is_string()) {
            a.rotate = r.get<std::string>();
        } else {
            std::ostringstream s;
            s.precision(17);
            s << r[0].get<double>() << "," << r[1].get<double>() << "," << r[2].get<double>();
            a.rotate = s.str();
        }
    }
    if (j.contains("max-memory"))
        a.maxMemory = j["max-memory"].is_string() ? j["max-memory"].get<std::string>()
                                                  : std::to_string(j["max-memory"].get<double>());
    if (j.contains("size")) a.size = j["size"].get<int>();
    if (j.contains("width")) a.width = j["width"].get<int>();
    if (j.contains("threads")) a.threads = j["threads"].get<int>();
    if (j.contains("exposure")) a.exposure = j["exposure"].get<double>();
    if (j.contains("flip")) a.flip = j["flip"].get<bool>();
    if (j.contains("equal-area")) a.equalArea = j["equal-area"].get<bool>();
    return a;
}

bool hasGlob(const std::string& s) {
    return s.find_first_of("*?[") != std::string::npos;
}

std::vector<std::string> expandInput(const Where& w, const std::string& pattern) {
    if (isFacePattern(pattern) || isHalfPattern(pattern)) return {pattern};
    if (!hasGlob(pattern)) {
        std::error_code ec;
        if (!fs::exists(pattern, ec)) w.fail("input", pattern + ": no such file");
        return {pattern};
    }
    glob_t g{};
    const int rc = ::glob(pattern.c_str(), 0, nullptr, &g);
    std::vector<std::string> files;
    if (rc == 0)
        for (size_t k = 0; k < g.gl_pathc; ++k) files.push_back(g.gl_pathv[k]);
    globfree(&g);
    if (files.empty()) w.fail("input", "'" + pattern + "' matches no file");
    return files;  // glob(3) sorts them
}

std::string expandOutput(const Where& w, const std::string& tmpl, const std::string& input,
                         LayoutKind to, int size) {
    const fs::path in(input);
    std::string stem = in.stem().string(), dir = in.parent_path().string();
    if (isFacePattern(input) || isHalfPattern(input)) {
        // "sky_{face}.exr" -> stem "sky_"; trim the separator the pattern leaves.
        stem = expandPattern(expandPattern(stem, "face", ""), "half", "");
        while (!stem.empty() && (stem.back() == '_' || stem.back() == '-' || stem.back() == '.'))
            stem.pop_back();
    }
    if (dir.empty()) dir = ".";
    std::string out;
    for (size_t k = 0; k < tmpl.size(); ++k) {
        if (tmpl[k] != '{') {
            out += tmpl[k];
            continue;
        }
        const size_t e = tmpl.find('}', k);
        if (e == std::string::npos) w.fail("output", "unclosed '{' in '" + tmpl + "'");
        const std::string token = tmpl.substr(k + 1, e - k - 1);
        if (token == "stem")
            out += stem;
        else if (token == "dir")
            out += dir;
        else if (token == "layout")
            out += layoutName(to);
        else if (token == "size") {
            if (size <= 0) w.fail("output", "uses {size} but the job sets no size or width");
            out += std::to_string(size);
        } else if (token == "face" && to == LayoutKind::Cube)
            out += "{face}";
        else if (token == "half" && to == LayoutKind::Paraboloid)
            out += "{half}";
        else
            w.fail("output", "unknown or misplaced {" + token +
                                 "} (tokens: {stem} {dir} {layout} {size}, {face} for cubes, "
                                 "{half} for paraboloids)");
        k = e;
    }
    return out;
}

std::string hex(uint64_t v) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
    return buf;
}

size_t estimateBytes(const std::string& input, const ConvertOptions& o) {
    try {
        std::string probe = input;
        double factor = 1;
        if (isFacePattern(input)) probe = expandPattern(input, "face", "px"), factor = 6;
        if (isHalfPattern(input)) probe = expandPattern(input, "half", "front"), factor = 2;
        const FileInfo fi = readFileInfo(probe);
        const double in = factor * fi.width * fi.height * fi.channels * 4.0;
        double out = in;  // the default size keeps the angular resolution: about as many texels
        if (o.size > 0) {
            const LayoutSpec s = LayoutSpec::withSize(o.to, o.size);
            out = double(s.width) * s.height * fi.channels * 4.0;
        }
        return static_cast<size_t>(in * 4.0 / 3.0 + out);  // + the pyramid
    } catch (const Error&) {
        return 0;  // an unreadable input fails its job when it runs
    }
}

}  // namespace

namespace {

// Limits on what a manifest may be: far above any real one, far below what costs memory or
// stack (nlohmann's serialiser recurses: a value nested 100,000 deep in an error message
// overflows the stack).
constexpr size_t kMaxManifestBytes = size_t(64) << 20;
constexpr int kMaxManifestDepth = 32;

std::string readManifestText(const std::string& path) {
    std::error_code ec;
    const auto st = fs::status(path, ec);
    if (ec || !fs::exists(st)) throw Error(ErrorKind::Input, path + ": no such file");
    if (!fs::is_regular_file(st)) throw Error(ErrorKind::Input, path + ": not a regular file");
    const auto size = fs::file_size(path, ec);
    if (!ec && size > kMaxManifestBytes)
        throw Error(ErrorKind::Usage, path + ": " + std::to_string(size >> 20) +
                                          " MiB; a manifest may hold at most " +
                                          std::to_string(kMaxManifestBytes >> 20) + " MiB");
    std::ifstream f(path, std::ios::binary);
    if (!f) throw Error(ErrorKind::Input, path + ": cannot open the manifest");
    std::ostringstream text;
    text << f.rdbuf();
    return text.str();
}

// The deepest nesting of arrays and objects, outside strings; stops counting past the limit.
int nestingDepth(const std::string& text) {
    int depth = 0, deepest = 0;
    bool inString = false;
    for (size_t k = 0; k < text.size() && deepest <= kMaxManifestDepth; ++k) {
        const char c = text[k];
        if (inString) {
            if (c == '\\')
                ++k;
            else if (c == '"')
                inString = false;
        } else if (c == '"') {
            inString = true;
        } else if (c == '[' || c == '{') {
            deepest = std::max(deepest, ++depth);
        } else if (c == ']' || c == '}') {
            --depth;
        }
    }
    return deepest;
}

// Parses the manifest; a key given twice in one object (JSON keeps the last, silently) is
// an error.
json parseManifest(const std::string& path) {
    const std::string text = readManifestText(path);
    if (nestingDepth(text) > kMaxManifestDepth)
        throw Error(ErrorKind::Usage, path + ": nested more than " +
                                          std::to_string(kMaxManifestDepth) +
                                          " levels deep; a manifest needs 4");
    std::vector<std::set<std::string>> keys;
    std::string duplicate;
    const json::parser_callback_t noteKeys = [&](int, json::parse_event_t event, json& parsed) {
        if (event == json::parse_event_t::object_start) {
            keys.emplace_back();
        } else if (event == json::parse_event_t::object_end) {
            if (!keys.empty()) keys.pop_back();
        } else if (event == json::parse_event_t::key && !keys.empty() && duplicate.empty()) {
            const std::string k = parsed.get<std::string>();
            if (!keys.back().insert(k).second) duplicate = k;
        }
        return true;
    };
    json m;
    try {
        m = json::parse(text, noteKeys);
    } catch (const json::exception& e) {
        // parse_error, and out_of_range for a number no double holds (1e309).
        std::string why = e.what();
        for (char& c : why)
            if (static_cast<unsigned char>(c) < 0x20) c = ' ';
        throw Error(ErrorKind::Usage, path + ": not valid JSON: " + why.substr(0, 200));
    }
    if (!duplicate.empty())
        throw Error(ErrorKind::Usage, path + ": the key \"" + duplicate.substr(0, 60) +
                                          "\" is given twice in one object");
    return m;
}

}  // namespace

std::vector<BatchJob> loadManifest(const std::string& path) {
    json m = parseManifest(path);
    if (!m.is_object()) throw Error(ErrorKind::Usage, path + ": the manifest must be an object");
    for (const auto& [k, v] : m.items())
        if (k != "defaults" && k != "jobs")
            throw Error(ErrorKind::Usage,
                        path + ": unknown top-level field '" + k + "' (fields: defaults, jobs)");
    const json defaults = m.value("defaults", json::object());
    if (!defaults.is_object()) throw Error(ErrorKind::Usage, path + ": defaults must be an object");
    if (!m.contains("jobs") || !m["jobs"].is_array() || m["jobs"].empty())
        throw Error(ErrorKind::Usage, path + ": jobs must be a non-empty array");
    for (const auto& [k, v] : defaults.items()) checkField({path, -1}, k, v);

    std::vector<BatchJob> jobs;
    std::map<std::string, std::string> owner;  // output -> "job N"
    const json& list = m["jobs"];
    for (size_t n = 0; n < list.size(); ++n) {
        const Where w{path, static_cast<int>(n)};
        if (!list[n].is_object()) w.fail("(job)", "must be an object");
        json merged = defaults;
        for (const auto& [k, v] : list[n].items()) {
            checkField(w, k, v);
            merged[k] = v;
        }
        for (const char* req : {"input", "output", "to"})
            if (!merged.contains(req)) w.fail(req, "missing");
        for (const char* named : {"input", "output"})
            if (merged[named].get<std::string>().empty()) w.fail(named, "is empty");
        for (const char* n : {"size", "width"})
            if (merged.contains(n) && merged[n].get<double>() < 1)
                w.fail(n, brief(merged[n]) + ": must be positive");
        if (merged.contains("threads")) {
            const long long t = merged["threads"].get<long long>();
            if (t < 0 || t > kMaxThreads)
                w.fail("threads", std::to_string(t) + ": give 0 (all cores) up to " +
                                      std::to_string(kMaxThreads));
        }
        const std::string toName = merged["to"].get<std::string>();
        auto to = parseLayoutName(toName);
        if (!to)
            w.fail("to",
                   "unknown layout '" + toName + "' (one of: " + joinNames(layoutNames()) + ")");
        ConvertArgs args = toArgs(merged);
        const int size = args.width > 0 ? args.width / 2 : args.size;
        LayoutKind effective = *to;
        if (*to == LayoutKind::Octahedral && args.equalArea)
            effective = LayoutKind::EqualAreaOctahedral;
        for (const std::string& input : expandInput(w, args.input)) {
            BatchJob job;
            job.manifestIndex = static_cast<int>(n);
            job.input = input;
            job.output = expandOutput(w, args.output, input, effective, size);
            ConvertArgs a = args;
            a.input = input;
            a.output = job.output;
            try {
                job.convert = toConvertOptions(*to, a, "");
            } catch (const Error& e) {
                throw Error(ErrorKind::Usage, w.prefix() + ": " + e.what());
            }
            // The files convertFile will write, by the same rule.
            job.outputs = outputFiles(job.output, job.convert.to);
            for (const std::string& o : job.outputs) {
                const std::string key = fs::weakly_canonical(o).string();
                auto [it, fresh] = owner.emplace(key, "job " + std::to_string(n));
                if (!fresh)
                    w.fail("output", o + " is also the output of " + it->second +
                                         " (every output must be made by one job only)");
            }
            // Everything that determines the pixels: the input and the merged options.
            json identity = merged;
            identity.erase("output");
            identity.erase("threads");     // the output is bit-identical for any count
            identity.erase("max-memory");  // a budget, not a result
            identity["input"] = fs::absolute(input).lexically_normal().string();
            job.optionsHash = hex(fnv1a(
                "envmap-batch-1 " + identity.dump(-1, ' ', false, json::error_handler_t::replace)));
            job.convert.metadata["envmap:batch_options_hash"] = job.optionsHash;
            job.estimatedBytes = estimateBytes(input, job.convert);
            jobs.push_back(std::move(job));
        }
    }
    return jobs;
}

}  // namespace envmap
