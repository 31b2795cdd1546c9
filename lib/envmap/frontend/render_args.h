// The options of `envmap render` and `envmap to-perspective` as text and numbers, and their
// translation into RenderOptions (render.h): one translation for the command line and any
// other front end.
#pragma once

#include <envmap/frontend/convert_args.h>
#include <envmap/tasks/render_file.h>

#include <string>

namespace envmap {

struct RenderArgs : FileArgs {
    RenderArgs() { nan = "zero"; }  // RenderOptions' default (render_file.h)
    // render
    std::string object = "sphere", mesh, mirrorPlane, eye = "0,1,4", target = "0,0,0", up = "0,1,0";
    bool mirrorFloor = false, noBackground = false;
    int samples = 3, bounces = 8;
    double fov = 40;
    // to-perspective: the view direction
    double yaw = 0, pitch = 0, roll = 0;
    // both
    std::string size = "512";
};

// `render`: the object (or --mesh), an optional mirror plane, the camera from eye, target,
// up, fov and size. Throws Error(Usage) naming the option.
RenderOptions toRenderOptions(const RenderArgs& args);
// `to-perspective`: no object, a camera at the centre looking along yaw, pitch, roll (see
// Camera::looking) with a horizontal fov, one ray per pixel (the filtered lookup covers
// the pixel).
RenderOptions toPerspectiveOptions(const RenderArgs& args);

// "512" (square) or "640x480".
void parseImageSize(const std::string& text, int* width, int* height, const std::string& option);

}  // namespace envmap
