// Perfect mirrors for previews: shapes a camera ray can hit, each with its normal and the
// normal's derivative along the surface (its shape operator), which carries ray
// differentials through a reflection (Igehy 1999, eq. 14-15). Shapes are in world space,
// where the environment is at infinity.
#pragma once

#include <envmap/core/vec.h>

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

namespace envmap {

struct Hit {
    double t = 0;
    Vec3 p, n;              // point and unit normal (outward; the tracer flips it to face the ray)
    int primitive = -1;     // triangle of a mesh
    double b1 = 0, b2 = 0;  // barycentrics of a mesh hit
};

class Shape {
  public:
    virtual ~Shape() = default;
    // The nearest hit with t in (tmin, tmax); false if none.
    virtual bool intersect(Vec3 o, Vec3 d, double tmin, double tmax, Hit* hit) const = 0;
    // dN for a step dp of the hit point along the surface (unnormalized normal's change
    // projected to keep N unit: the shape operator applied to dp).
    virtual Vec3 normalDerivative(const Hit& hit, Vec3 dp) const = 0;
};

std::unique_ptr<Shape> makeSphere(Vec3 centre, double radius);
// A ring torus about the +Y axis through `centre`: major radius R, minor radius r < R.
std::unique_ptr<Shape> makeTorus(Vec3 centre, double majorRadius, double minorRadius);
// An axis-aligned cube of half side `half`: flat faces, so each face is a planar mirror.
std::unique_ptr<Shape> makeCube(Vec3 centre, double half);
// The infinite plane dot(n, p) + offset = 0, mirror on both sides.
std::unique_ptr<Shape> makePlane(Vec3 normal, double offset);

// A triangle mesh; `normals` per vertex (same count as positions), unit.
struct TriangleMesh {
    std::vector<Vec3> positions, normals;
    std::vector<int> indices;  // 3 per triangle
};
// Reads a Wavefront OBJ (through tinyobjloader; polygons are triangulated). Vertex normals
// come from the file when every face has them, else they are the area-weighted mean of the
// faces around each vertex (smooth shading). Only a regular file is read, within
// `maxBytes` (about 10 bytes per byte of text), every number checked (finite, indices in
// range) and at most 4096 corners per face; `mtllib` is ignored. Throws Error(Input) naming
// the file and the line.
TriangleMesh readObj(const std::string& path, size_t maxBytes = size_t(4) << 30);
// Moves and scales the mesh so that its bounding box is centred on the origin and its
// farthest vertex is at distance `radius` (the unit sphere's framing for a default camera).
void fitMesh(TriangleMesh& mesh, double radius = 1.0);
// A bounding-volume hierarchy over the triangles, smooth-shaded by the vertex normals.
std::unique_ptr<Shape> makeMesh(TriangleMesh mesh);

// A set of shapes; the nearest hit wins.
struct Scene {
    std::vector<std::unique_ptr<Shape>> shapes;
    bool intersect(Vec3 o, Vec3 d, double tmin, double tmax, Hit* hit, const Shape** which) const;
};

}  // namespace envmap
