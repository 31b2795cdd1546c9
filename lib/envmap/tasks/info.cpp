#include <envmap/core/error.h>
#include <envmap/core/flux.h>
#include <envmap/tasks/info.h>
#include <envmap/tasks/pipeline.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

namespace envmap {

FileReport describeFile(const std::string& path, const LayoutHints& hints, size_t maxBytes,
                        const StepProgress& progress) {
    FileReport r;
    r.path = path;
    std::function<void(double)> reading;
    if (progress) reading = [&](double f) { progress("reading", f); };
    Image img;
    try {
        img = readEnvironment(path, hints, maxBytes, &r.layout, &r.file, reading);
    } catch (const Error& e) {
        // Several layouts fit: the image is still described, with the candidates, so that
        // the user can pick one for --from.
        if (e.remedy() != Remedy::SourceLayout) throw;
        ReadOptions ro;
        ro.maxBytes = maxBytes;
        ro.progress = reading;
        img = readImage(path, ro, &r.file);
        r.candidates = candidateLayouts(img);
        if (r.candidates.empty()) throw;
        r.undecided = e.what();
    }
    r.metadata = img.metadata;
    std::unique_ptr<Layout> layout;
    if (r.candidates.empty()) layout = makeLayout(r.layout.spec);
    const std::vector<double> flux =
        layout ? computeFlux(img, *layout) : std::vector<double>(img.channels, 0.0);
    // The range and mean are the map's: over the texels that hold part of the sphere (a
    // cross's empty cells and a probe's corners hold none), so that one map stored in two
    // layouts, or in a cross and in six faces, reads alike. NaN and Inf are counted
    // everywhere: a conversion refuses them wherever they are.
    std::vector<unsigned char> inside(img.pixels.size() / std::max(img.channels, 1));
    std::vector<double> om(img.width);
    for (int j = 0; j < img.height; ++j) {
        if (layout)
            layout->rowSolidAngles(j, om.data());
        else
            std::fill(om.begin(), om.end(), 1.0);
        for (int i = 0; i < img.width; ++i)
            inside[static_cast<size_t>(j) * img.width + i] = om[i] > 0;
    }
    for (int c = 0; c < img.channels; ++c) {
        ChannelStats s;
        s.name = img.channelNames[c];
        s.min = std::numeric_limits<double>::infinity();
        s.max = -s.min;
        double sum = 0;
        size_t n = 0;
        for (size_t t = 0; t < inside.size(); ++t) {
            const float v = img.pixels[t * img.channels + c];
            if (std::isnan(v)) {
                ++s.nan;
                continue;
            }
            if (std::isinf(v)) {
                ++s.inf;
                continue;
            }
            if (!inside[t]) continue;
            s.min = std::min(s.min, double(v));
            s.max = std::max(s.max, double(v));
            sum += v;
            ++n;
        }
        if (n == 0) s.min = s.max = 0;
        s.mean = n ? sum / n : 0;
        s.flux = flux[c];
        r.channels.push_back(s);
    }
    return r;
}

std::string toJson(const FileReport& r) {
    nlohmann::ordered_json j;
    j["path"] = r.path;
    j["format"] = r.file.format;
    j["type"] = pixelTypeName(r.file.type);
    j["width"] = r.file.width;
    j["height"] = r.file.height;
    j["mip_levels"] = r.file.mipLevels;
    if (!r.candidates.empty()) {
        j["layout"] = nullptr;
        j["candidates"] = nlohmann::ordered_json::array();
        for (LayoutKind k : r.candidates) j["candidates"].push_back(layoutName(k));
        j["undecided"] = r.undecided;
    } else {
        j["layout"] = layoutName(r.layout.spec.kind);
        j["convention"] = conventionName(r.layout.spec.convention);
        if (r.layout.spec.kind == LayoutKind::Cube)
            j["arrangement"] = arrangementName(r.layout.spec.arrangement);
        j["size"] = r.layout.spec.size();
        j["detected_by"] = r.layout.reason;
    }
    j["channels"] = nlohmann::ordered_json::array();
    size_t nan = 0, inf = 0;
    for (const auto& c : r.channels) {
        j["channels"].push_back({{"name", c.name},
                                 {"min", c.min},
                                 {"max", c.max},
                                 {"mean", c.mean},
                                 {"nan", c.nan},
                                 {"inf", c.inf},
                                 {"flux", r.candidates.empty() ? nlohmann::ordered_json(c.flux)
                                                               : nlohmann::ordered_json()}});
        nan += c.nan, inf += c.inf;
    }
    j["nan"] = nan;
    j["inf"] = inf;
    j["metadata"] = r.metadata;
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string toText(const FileReport& r, bool withMetadata) {
    std::ostringstream os;
    os << r.path << "\n";
    if (r.candidates.empty()) {
        os << "  layout    " << r.layout.spec.describe() << "  [" << r.layout.reason << "]\n";
    } else {
        std::string names;
        for (LayoutKind k : r.candidates)
            names += (names.empty() ? "" : " or ") + std::string(layoutName(k));
        os << "  layout    not decided by its shape: " << names
           << " (name one to read it as a map)\n";
    }
    os << "  image     " << r.file.width << "x" << r.file.height << ", " << r.channels.size()
       << " channels, " << pixelTypeName(r.file.type) << " " << r.file.format << "\n";
    auto meta = [&](const char* key) {
        const auto it = r.metadata.find(key);
        return it == r.metadata.end() ? std::string() : it->second;
    };
    if (r.file.mipLevels > 1) {
        os << "  mip levels " << r.file.mipLevels;
        if (const std::string rough = meta("envmap:roughnessPerLevel"); !rough.empty())
            os << ", roughness per level " << rough;
        os << "\n";
    }
    if (const std::string lut = meta("envmap:brdfLut"); !lut.empty())
        os << "  holds     a BRDF table: " << lut << "\n";
    if (const std::string q = meta("envmap:quantity"); !q.empty())
        os << "  holds     " << q << "\n";
    size_t nan = 0, inf = 0;
    for (const auto& c : r.channels) {
        os << "  " << c.name << std::string(c.name.size() < 9 ? 9 - c.name.size() : 1, ' ')
           << "min " << c.min << "  max " << c.max << "  mean " << c.mean;
        if (r.candidates.empty())
            os << "  flux " << c.flux << " (sr-weighted)";
        else
            os << " (over every texel)";
        os << "\n";
        nan += c.nan, inf += c.inf;
    }
    os << "  non-finite " << nan << " NaN, " << inf << " Inf\n";
    if (withMetadata)
        for (const auto& [k, v] : r.metadata) os << "  " << k << " = " << printableLine(v) << "\n";
    return os.str();
}

}  // namespace envmap
