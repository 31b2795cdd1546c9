#include <envmap/core/error.h>
#include <envmap/frontend/convert_args.h>
#include <envmap/io/face_patterns.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>

namespace envmap {

std::vector<double> parseNumberList(const std::string& s, size_t minCount, size_t maxCount,
                                    const std::string& option, const std::string& form) {
    std::vector<double> v;
    std::stringstream ss(s);
    std::string part;
    while (std::getline(ss, part, ',')) {
        size_t used = 0;
        double x = 0;
        try {
            x = std::stod(part, &used);
        } catch (...) {
            used = 0;
        }
        if (used == 0 || part.find_first_not_of(" \t", used) != std::string::npos ||
            !std::isfinite(x))
            throw Error(ErrorKind::Usage, option + ": '" + part + "' is not a number");
        v.push_back(x);
    }
    if (v.size() < minCount || v.size() > maxCount)
        throw Error(ErrorKind::Usage, option + " takes " + form + " (got '" + s + "')");
    return v;
}

Orientation parseRotation(const std::string& s, bool flip, const std::string& option) {
    Orientation o;
    o.flip = flip;
    if (s.empty()) return o;
    const std::vector<double> v = parseNumberList(s, 1, 3, option, "yaw,pitch,roll");
    o.yawDeg = v[0];
    o.pitchDeg = v.size() > 1 ? v[1] : 0;
    o.rollDeg = v.size() > 2 ? v[2] : 0;
    return o;
}

std::vector<std::string> arrangementOptionNames() {
    std::vector<std::string> v = arrangementNames();
    v.push_back("faces");
    return v;
}

std::string joinNames(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& n : v) s += (s.empty() ? "" : ", ") + n;
    return s;
}

size_t parseByteSize(const std::string& s, const std::string& option) {
    size_t pos = 0;
    double v = 0;
    try {
        v = std::stod(s, &pos);
    } catch (...) {
        throw Error(ErrorKind::Usage, option + ": '" + s + "' is not a size (e.g. 512M, 8G)");
    }
    const std::string unit = s.substr(pos);
    double mul = 1 << 20;
    if (unit == "G" || unit == "GiB" || unit == "g")
        mul = double(1 << 30);
    else if (unit == "K" || unit == "KiB" || unit == "k")
        mul = 1 << 10;
    else if (!unit.empty() && unit != "M" && unit != "MiB" && unit != "m")
        throw Error(ErrorKind::Usage, option + ": unknown unit '" + unit + "' (use M or G)");
    if (!(v > 0)) throw Error(ErrorKind::Usage, option + " must be positive");
    // 2^60 bytes (an exbibyte): more than any machine holds, and within size_t.
    if (!(v * mul < 1152921504606846976.0))
        throw Error(ErrorKind::Usage, option + ": '" + s + "' is more memory than any machine has");
    return static_cast<size_t>(v * mul);
}

long long parseTexelCount(const std::string& s, const std::string& option) {
    const auto bad = [&] {
        return Error(ErrorKind::Usage, option + ": '" + s +
                                           "' is not a texel count (e.g. 6000000, 4M, 4Mi, "
                                           "2048x2048)");
    };
    // Digits only: std::stod would take "1e9", " 5" or "0x10".
    const auto whole = [&](const std::string& t) {
        if (t.empty() || t.size() > 12 || t.find_first_not_of("0123456789") != std::string::npos)
            throw bad();
        return std::stod(t);
    };
    double v = 0;
    if (const size_t x = s.find('x'); x != std::string::npos) {
        v = whole(s.substr(0, x)) * whole(s.substr(x + 1));
    } else {
        size_t end = s.find_first_not_of("0123456789.");
        const std::string number = s.substr(0, end),
                          unit = end == std::string::npos ? "" : s.substr(end);
        if (number.empty() || number.find_first_not_of("0123456789.") != std::string::npos ||
            std::count(number.begin(), number.end(), '.') > 1 || number == ".")
            throw bad();
        static const std::pair<const char*, double> units[] = {
            {"", 1},    {"K", 1e3},     {"k", 1e3},        {"M", 1e6},
            {"G", 1e9}, {"Ki", 1024.0}, {"Mi", 1048576.0}, {"Gi", 1073741824.0}};
        const auto u = std::find_if(std::begin(units), std::end(units),
                                    [&](const auto& e) { return unit == e.first; });
        if (u == std::end(units)) throw bad();
        v = std::stod(number) * u->second;
    }
    if (!(v >= 1)) throw Error(ErrorKind::Usage, option + " must be positive, got '" + s + "'");
    // 2^40 texels (a 1M x 1M image): past any map's budget, and exact in a double.
    if (v > 1099511627776.0)
        throw Error(ErrorKind::Usage, option + ": '" + s + "' is more texels than any map holds");
    return static_cast<long long>(std::llround(v));
}

PresetChoice parsePreset(const std::string& conv, const std::string& arr, const std::string& p) {
    PresetChoice c;
    if (!arr.empty())
        c.arrangement = parseOption<CubeArrangement>(p + "arrangement", arr, parseArrangement,
                                                     arrangementOptionNames());
    if (!conv.empty())
        c.convention =
            parseOption<Convention>(p + "convention", conv, parseConvention, conventionNames());
    if (arr.empty()) c.arrangement = defaultArrangement(c.convention);
    if (conv.empty()) c.convention = defaultConvention(c.arrangement);
    return c;
}

LayoutHints parseLayoutHints(const std::string& from, const std::string& conv,
                             const std::string& arr, const std::string& p) {
    LayoutHints h;
    if (!from.empty())
        h.kind = parseOption<LayoutKind>(p + "from", from, parseLayoutName, layoutNames());
    if (!conv.empty())
        h.convention = parseOption<Convention>(p + "from-convention", conv, parseConvention,
                                               conventionNames());
    if (!arr.empty())
        h.arrangement = parseOption<CubeArrangement>(p + "from-arrangement", arr, parseArrangement,
                                                     arrangementOptionNames());
    return h;
}

void toFileOptions(const FileArgs& a, FileOptions* f, const std::string& p) {
    FileOptions& o = *f;
    o.input = a.input;
    o.output = a.output;
    o.from = parseLayoutHints(a.from, a.fromConvention, a.fromArrangement, p);
    o.rotate = parseRotation(a.rotate, a.flip, p + "rotate");
    o.exposure = a.exposure;
    o.nan = parseOption<NanPolicy>(p + "nan", a.nan, parseNanPolicy, nanPolicyNames());
    o.colourspaceIn = a.colourIn;
    o.colourspaceOut = a.colourOut;
    o.ocioConfig = a.ocioConfig;
    // One vocabulary for both kinds of output: pixel types for image files, texel formats
    // for .ktx2 / .dds (where half and float name rgba16f and rgba32f).
    if (isTextureOutput(a.output)) {
        o.texelFormat =
            parseOption<TexelFormat>(p + "format", a.format, parseTexelFormat, texelFormatNames());
    } else {
        if (parseTexelFormat(a.format) && !parsePixelType(a.format))
            throw Error(ErrorKind::Usage, p + "format " + a.format +
                                              " is a texel format, for .ktx2 / .dds outputs only");
        o.write.type =
            parseOption<PixelType>(p + "format", a.format, parsePixelType, pixelTypeNames());
    }
    if (!a.compression.empty()) {
        // OpenEXR's compressions as OpenImageIO names them, with an optional ":level".
        static const std::vector<std::string> known = {"none",  "rle", "zips", "zip",  "piz",
                                                       "pxr24", "b44", "b44a", "dwaa", "dwab"};
        const std::string name = a.compression.substr(0, a.compression.find(':'));
        if (std::find(known.begin(), known.end(), name) == known.end())
            throw Error(ErrorKind::Usage, p + "compression '" + a.compression +
                                              "' is unknown (one of: " + joinNames(known) + ")");
    }
    o.write.compression = a.compression;
    o.write.overwrite = a.force;
    if (!a.toneMap.empty())
        o.toneMap = parseOption<ToneMap>(p + "tonemap", a.toneMap, parseToneMap, toneMapNames());
    if (!a.maxMemory.empty()) o.maxBytes = parseByteSize(a.maxMemory, p + "max-memory");
}

ConvertOptions toConvertOptions(LayoutKind to, const ConvertArgs& a, const std::string& p) {
    ConvertOptions o;
    toFileOptions(a, &o, p);
    o.to = to;
    if (to == LayoutKind::Octahedral && a.equalArea) o.to = LayoutKind::EqualAreaOctahedral;
    if (a.size < 0 || a.width < 0)
        throw Error(ErrorKind::Usage, p + "size and " + p + "width must be positive");
    o.size = a.size;
    if (a.width > 0) {
        if (a.width % 2) throw Error(ErrorKind::Usage, p + "width must be even (lat-long is 2:1)");
        o.size = a.width / 2;
    }
    if (!a.convention.empty())
        o.toConvention = parseOption<Convention>(p + "convention", a.convention, parseConvention,
                                                 conventionNames());
    if (!a.arrangement.empty() && a.arrangement != "faces")
        o.toArrangement = parseOption<CubeArrangement>(p + "arrangement", a.arrangement,
                                                       parseArrangement, arrangementOptionNames());
    if (to == LayoutKind::Cube && isFacePattern(a.output) && !a.arrangement.empty() &&
        a.arrangement != "faces")
        throw Error(ErrorKind::Usage, p + "arrangement " + a.arrangement +
                                          " writes one image, but the output " + a.output +
                                          " names six face files ({face}): drop one of them");
    if (a.arrangement == "faces" && !isFacePattern(a.output))
        throw Error(ErrorKind::Usage, p + "arrangement faces needs {face} in the output, e.g. "
                                          "out_{face}.exr");
    o.resample.filter = parseOption<Filter>(p + "filter", a.filter, parseFilter, filterNames());
    o.resample.threads = a.threads;
    return o;
}

}  // namespace envmap
