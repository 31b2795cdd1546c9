#include <envmap/core/error.h>
#include <envmap/core/irradiance_map.h>
#include <envmap/core/parallel.h>
#include <envmap/tasks/irradiance.h>

#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

namespace envmap {

IrradianceReport irradianceFile(const IrradianceOptions& given) {
    IrradianceOptions o = given;
    o.write = guardingInputs(o.write, {o.input});
    if (o.order < 1 || o.order > kMaxShOrder)
        throw Error(ErrorKind::Usage, "the order must be 1 to " + std::to_string(kMaxShOrder));
    LayoutSpec mapSpec = LayoutSpec::withSize(o.mapLayout.kind, o.mapSize, o.mapLayout.convention,
                                              o.mapLayout.arrangement);
    const bool texture = !o.output.empty() && isTextureOutput(o.output);
    if (texture) {
        mapSpec = textureLayout(mapSpec, o.output);
        mapSpec =
            LayoutSpec::withSize(mapSpec.kind, o.mapSize, mapSpec.convention, mapSpec.arrangement);
    }
    std::vector<std::string> outputs;
    if (!o.output.empty()) outputs = outputFiles(o.output, mapSpec.kind);
    if (!o.json.empty()) outputs.push_back(o.json);
    checkOutputPaths(outputs, o.write);
    if (!o.output.empty()) checkImageBudget(mapSpec.width, mapSpec.height, 3, o.maxBytes, o.output);

    PreparedSource src = prepareSource(o);
    IrradianceReport r;
    r.source = src.detection;
    r.sourceSpec = src.spec;
    r.nonFinite = src.nonFinite;
    r.channels = src.image.channelNames;
    auto layout = makeLayout(src.spec);
    std::function<void(double)> projecting;
    if (o.progress) projecting = [&o](double f) { o.progress("projecting", f); };
    r.radiance = projectSH(src.image, *layout, o.order, o.threads, projecting);
    r.irradiance = irradianceSH(r.radiance);

    // The map and the JSON are finished before either replaces what was there.
    OutputGroup group;
    o.write.group = &group;
    if (!o.output.empty()) {
        auto map = makeLayout(mapSpec);
        const int nc = static_cast<int>(r.irradiance.coefficients.size());
        Image img;
        if (o.mapFromSH) {
            img = Image(mapSpec.width, mapSpec.height, nc, src.image.channelNames);
            parallelFor(img.height, o.threads, [&](int j) {
                for (int i = 0; i < img.width; ++i) {
                    Vec3 d;
                    if (!map->direction({i + 0.5, j + 0.5}, &d)) continue;
                    float* p = img.at(i, j);
                    evaluateSH(r.irradiance, d, p);
                    for (int c = 0; c < nc; ++c) p[c] = static_cast<float>(p[c] / kPi);
                }
            });
        } else {
            IrradianceMapOptions mo;
            mo.threads = o.threads;
            if (o.progress) mo.progress = [&o](double f) { o.progress("convolving", f); };
            img = irradianceMap(std::move(src.image), *layout, *map, mo);
        }
        tagLayout(img, mapSpec);
        img.metadata["envmap:quantity"] = "irradiance/pi";
        if (o.mapFromSH)
            img.metadata["envmap:shOrder"] = std::to_string(o.order);
        else
            img.metadata["envmap:irradiance"] = "exact cosine convolution";
        img.metadata["Software"] = "envmap irradiance";
        if (texture) {
            std::vector<Image> levels{std::move(img)};
            writeTextureOutput(levels, o, mapSpec.kind);
        } else {
            writeOutput(img, o, PixelType::Float, src.integerFile(), o.toneMap, mapSpec.kind);
        }
    }
    if (!o.json.empty()) {
        WriteOptions wo = o.write;
        writeTextFile(o.json, toJson(r, o.input) + "\n", wo);
    }
    group.commit();
    r.outputs = outputs;
    return r;
}

std::string toJson(const IrradianceReport& r, const std::string& input) {
    nlohmann::ordered_json j;
    j["input"] = input;
    j["source_layout"] = r.sourceSpec.describe();
    j["source_convention"] = conventionName(r.sourceSpec.convention);
    if (!r.computedFrom.empty()) j["computed_from"] = r.computedFrom;
    j["frame"] =
        "envmap's world frame: right-handed, +Y up; directions as the source's convention "
        "preset maps them (docs/conventions.md)";
    j["basis"] =
        "real orthonormal spherical harmonics without the Condon-Shortley sign, index k = "
        "l(l+1)+m: 0.282095; 0.488603 (y, z, x); 1.092548 xy, 1.092548 yz, "
        "0.315392 (3z^2-1), 1.092548 xz, 0.546274 (x^2-y^2); l = 3 likewise (three.js "
        "SphericalHarmonics3 order and signs for l <= 2), l = 4 likewise (Sloan 2008, signs "
        "dropped)";
    j["radiance_normalisation"] = "L_k = integral over the sphere of L(w) Y_k(w) dw";
    j["irradiance_normalisation"] =
        "E_k = A_l L_k, A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4, A_3 = 0, A_4 = -pi / 24 "
        "(Ramamoorthi and Hanrahan 2001); E(n) = sum_k E_k Y_k(n); a Lambertian surface of albedo "
        "a reflects "
        "a E(n) / pi";
    j["order"] = r.radiance.order;
    j["channels"] = r.channels;
    j["radiance"] = r.radiance.coefficients;
    j["irradiance"] = r.irradiance.coefficients;
    return j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string toText(const IrradianceReport& r) {
    std::ostringstream s;
    s << r.sourceSpec.describe() << ", order " << r.radiance.order
      << " (irradiance E_k = A_l L_k; E(n) = sum E_k Y_k(n))\n";
    char line[160];
    const int nk = r.radiance.order * r.radiance.order;
    for (int k = 0; k < nk; ++k) {
        int l = 0;
        while ((l + 1) * (l + 1) <= k) ++l;
        std::snprintf(line, sizeof line, "  l=%d m=%+d ", l, k - l * (l + 1));
        s << line;
        for (size_t c = 0; c < r.irradiance.coefficients.size(); ++c) {
            std::snprintf(line, sizeof line, " %12.6g", r.irradiance.coefficients[c][k]);
            s << line;
        }
        s << "\n";
    }
    return s.str();
}

}  // namespace envmap
