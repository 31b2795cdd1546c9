// Which layout an image file holds. In order:
//  1. what the caller says (LayoutHints);
//  2. envmap's own metadata (envmap:layout, envmap:convention, envmap:arrangement);
//  3. OpenEXR's envmap attribute, which OpenImageIO reports as textureformat
//     "LatLong Environment" / "CubeFace Environment": the openexr convention;
//  4. the aspect ratio: 2:1 lat-long (or dual paraboloid when both halves are discs with
//     dark surroundings), 4:3 / 3:4 crosses, 6:1 / 1:6 strips, 3:2 grid; a square image is
//     circular (angular or mirror ball) when the outside of its inscribed disc is dark, else
//     octahedral. "Dark" means at least 90% of the outside texels are below 1e-3 of the
//     disc's mean, so burnt-in text outside a probe does not defeat it.
// An input that several layouts fit is an error that lists them.
#pragma once

#include <envmap/core/image.h>
#include <envmap/core/layout.h>

#include <optional>
#include <string>
#include <vector>

namespace envmap {

struct LayoutHints {
    std::optional<LayoutKind> kind;
    std::optional<Convention> convention;
    std::optional<CubeArrangement> arrangement;
};

struct Detection {
    LayoutSpec spec;
    std::string reason;  // e.g. "2:1 aspect ratio", "OpenEXR envmap attribute"
};

// Throws Error(Input) naming `path` when the size fits no layout, or Error(Input,
// Remedy::SourceLayout) when several fit (candidateLayouts).
Detection detectLayout(const Image& img, const std::string& path, const LayoutHints& hints = {});

// The layouts an image without metadata could hold when its shape does not decide: a
// square with a dark outside is angular or mirrorball, any other square octahedral or
// octahedral-equal-area. Empty when the shape decides (or fits nothing).
std::vector<LayoutKind> candidateLayouts(const Image& img);

// The shape test of detectLayout, on the header's size alone, so that a file whose size
// fits no layout (a fuzzed 4259841 x 3 header) is refused before its pixels are
// allocated. Throws Error(Input) naming `path`.
void checkLayoutShape(int width, int height, const std::string& path,
                      const LayoutHints& hints = {});

// Metadata that lets detectLayout recognize a file envmap wrote (and OpenEXR's attribute
// for openexr-convention lat-long and exr cubes, which other tools read).
void tagLayout(Image& img, const LayoutSpec& spec);

}  // namespace envmap
