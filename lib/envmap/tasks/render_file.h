// `envmap render` and `envmap to-perspective` as a file task: the pipeline's read path,
// a preview scene (render.h) traced against a filtered lookup of the map, the pipeline's
// write path.
#pragma once

#include <envmap/render/render.h>
#include <envmap/tasks/pipeline.h>

#include <array>
#include <optional>
#include <string>

namespace envmap {

// FileOptions::nan defaults to Zero here (a NaN would blacken every ray it touches), and an
// unset toneMap means filmic for 8/16-bit outputs, none for float.
struct RenderOptions : FileOptions {
    RenderOptions() { nan = NanPolicy::Zero; }
    Filter filter = Filter::Area;
    ObjectKind object = ObjectKind::Sphere;
    std::string mesh;  // OBJ file, for ObjectKind::Mesh
    std::optional<std::array<double, 4>> mirrorPlane;
    Camera camera;
    RenderSettings settings;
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
