// Constructors of the concrete layouts, one per file in this folder.
#pragma once

#include <envmap/core/layout.h>

#include <memory>

namespace envmap::detail {

std::unique_ptr<Layout> makeLatLong(const LayoutSpec& spec);
std::unique_ptr<Layout> makeCube(const LayoutSpec& spec);
std::unique_ptr<Layout> makeAngular(const LayoutSpec& spec);
std::unique_ptr<Layout> makeMirrorBall(const LayoutSpec& spec);
std::unique_ptr<Layout> makeParaboloid(const LayoutSpec& spec);
std::unique_ptr<Layout> makeOctahedral(const LayoutSpec& spec);
std::unique_ptr<Layout> makeEqualAreaOctahedral(const LayoutSpec& spec);

}  // namespace envmap::detail
