// Previews: a perfectly reflective object lit only by the environment, seen by a pinhole
// camera. A surface point shows the environment along R = D - 2 (D.N) N (the reflection
// of the view ray D; the rendering form of R = 2 N (N.V) - V with V = -D). Every pixel
// traces a stratified grid of rays (antialiased silhouettes); each ray's differentials
// are carried through every bounce (camera.h), and the environment is read with a
// filtered lookup over the resulting footprint (lookup.h), so a small distant sphere,
// whose normals change fast across a pixel, does not alias.
#pragma once

#include <envmap/core/lookup.h>
#include <envmap/render/camera.h>
#include <envmap/render/scene.h>

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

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
std::vector<std::string> objectNames();

// The scene of `envmap render`: the object at the origin (unit sphere; torus of radii 1 and
// 0.4 about +Y; cube of half side 0.8; a mesh fitted into the unit sphere), and the mirror
// plane a x + b y + c z + d = 0 when given.
// `maxBytes` bounds the mesh file's reading (readObj).
Scene makePreviewScene(ObjectKind object, const std::string& meshPath,
                       const std::optional<std::array<double, 4>>& mirrorPlane,
                       size_t maxBytes = size_t(4) << 30);

}  // namespace envmap
