// Previews: a perfectly reflective object lit only by the environment, seen by a pinhole
// camera. A surface point shows the environment along R = D - 2 (D.N) N (the reflection
// of the view ray D; the rendering form of R = 2 N (N.V) - V with V = -D). Every pixel
// traces a stratified grid of rays (antialiased silhouettes); each ray's differentials
// are carried through every bounce (camera.h), and the environment is read with a
// filtered lookup over the resulting footprint (lookup.h), so a small distant sphere,
// whose normals change fast across a pixel, does not alias.
#pragma once

#include <envmap/camera.h>
#include <envmap/convert.h>
#include <envmap/lookup.h>
#include <envmap/scene.h>
#include <envmap/tonemap.h>

#include <array>
#include <functional>
#include <optional>
#include <string>

namespace envmap {

struct RenderSettings {
    int samplesPerAxis = 3;  // rays per pixel: the square of it
    bool background = true;  // false: rays that miss every shape give alpha 0
    int maxBounces = 8;      // interreflections (a sphere over a mirror floor)
    int threads = 0;
    std::function<void(double)> progress;  // fraction of rows done, from worker threads
};

// RGB (the environment's first three channels; one channel is repeated), plus a
// premultiplied alpha = the fraction of the pixel's rays that hit a shape when
// `background` is false. Deterministic for any thread count.
Image renderScene(const Scene& scene, const Camera& camera, const EnvironmentLookup& env,
                  const RenderSettings& settings);

enum class ObjectKind { None, Sphere, Torus, Cube, Mesh };
const char* objectName(ObjectKind k);  // "none", "sphere", "torus", "cube", "mesh"
std::optional<ObjectKind> parseObjectName(const std::string& name);

// The scene of `envmap render`: the object at the origin (unit sphere; torus of radii 1 and
// 0.4 about +Y; cube of half side 0.8; a mesh fitted into the unit sphere), and the mirror
// plane a x + b y + c z + d = 0 when given.
Scene makePreviewScene(ObjectKind object, const std::string& meshPath,
                       const std::optional<std::array<double, 4>>& mirrorPlane);

struct RenderOptions {
    std::string input, output;
    LayoutHints from;
    Orientation rotate;   // of the environment
    double exposure = 0;  // stops
    NanPolicy nan = NanPolicy::Zero;
    Filter filter = Filter::Area;
    ObjectKind object = ObjectKind::Sphere;
    std::string mesh;  // OBJ file, for ObjectKind::Mesh
    std::optional<std::array<double, 4>> mirrorPlane;
    Camera camera;
    RenderSettings settings;
    // Applied before sRGB encoding. Unset: filmic for 8/16-bit outputs, none for float.
    std::optional<ToneMap> toneMap;
    std::string colourspaceIn, colourspaceOut, ocioConfig;
    WriteOptions write;
    size_t maxBytes = 0;
};

struct RenderReport {
    Detection source;
    size_t nonFinite = 0;  // input texels with NaN/Inf (handled per RenderOptions::nan)
    PixelType outputType = PixelType::Float;
    ToneMap toneMap = ToneMap::None;
    double secondsRead = 0, secondsRender = 0, secondsWrite = 0;
};

// `envmap render` and `envmap to-perspective` (ObjectKind::None, no plane: the camera
// sees the environment itself). Throws Error; on failure nothing is written.
RenderReport renderFile(const RenderOptions& options);

}  // namespace envmap
