// Triangle meshes: a bounding-volume hierarchy (median split on the longest axis of the
// centroids' box, four triangles per leaf) and Moller-Trumbore intersection. Written here
// rather than taken from Embree: the renderer needs the hit's barycentrics in double and
// one mesh of at most a few hundred thousand triangles, and the whole is ~150 lines.
#include <envmap/core/error.h>
#include <envmap/render/scene.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace envmap {
namespace {

struct Box {
    Vec3 lo{HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    void grow(Vec3 p) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    // Slab test against a ray with precomputed inverse direction.
    bool hit(Vec3 o, Vec3 inv, double tmin, double tmax) const {
        for (int a = 0; a < 3; ++a) {
            double t0 = (lo[a] - o[a]) * inv[a], t1 = (hi[a] - o[a]) * inv[a];
            if (t0 > t1) std::swap(t0, t1);
            tmin = std::max(tmin, t0);
            tmax = std::min(tmax, t1);
            if (tmin > tmax) return false;
        }
        return true;
    }
};

struct Node {
    Box box;
    int first = 0, count = 0;  // leaf: triangles order_[first, first + count)
    int right = -1;            // inner: left child is the next node
};

class Mesh final : public Shape {
  public:
    explicit Mesh(TriangleMesh m) : m_(std::move(m)) {
        const int nt = static_cast<int>(m_.indices.size() / 3);
        order_.resize(nt);
        std::iota(order_.begin(), order_.end(), 0);
        centroids_.resize(nt);
        for (int t = 0; t < nt; ++t)
            centroids_[t] = (1.0 / 3) * (vertex(t, 0) + vertex(t, 1) + vertex(t, 2));
        nodes_.reserve(2 * nt / 4 + 2);
        if (nt > 0) build(0, nt);
    }

    bool intersect(Vec3 o, Vec3 d, double tmin, double tmax, Hit* hit) const override {
        if (nodes_.empty()) return false;
        const Vec3 inv{1 / d.x, 1 / d.y, 1 / d.z};
        int stack[64], sp = 0;
        stack[sp++] = 0;
        bool any = false;
        while (sp > 0) {
            const Node& n = nodes_[stack[--sp]];
            if (!n.box.hit(o, inv, tmin, tmax)) continue;
            if (n.count > 0) {
                for (int k = n.first; k < n.first + n.count; ++k)
                    if (triangle(order_[k], o, d, tmin, tmax, hit)) {
                        tmax = hit->t;
                        any = true;
                    }
                continue;
            }
            const int self = static_cast<int>(&n - nodes_.data());
            if (sp + 2 > 64) continue;  // depth is bounded by log2(n) + 1 by construction
            stack[sp++] = n.right;
            stack[sp++] = self + 1;
        }
        if (any) {
            hit->p = o + hit->t * d;
            hit->n = shadingNormal(*hit);
        }
        return any;
    }

    // The interpolated normal's derivative: barycentric steps (db1, db2) of dp in the
    // triangle's plane, then the projection that keeps N unit.
    Vec3 normalDerivative(const Hit& h, Vec3 dp) const override {
        const int t = h.primitive;
        const Vec3 e1 = vertex(t, 1) - vertex(t, 0), e2 = vertex(t, 2) - vertex(t, 0);
        const double g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2);
        const double det = g11 * g22 - g12 * g12;
        if (!(det > 0)) return {};
        const double r1 = dot(e1, dp), r2 = dot(e2, dp);
        const double db1 = (g22 * r1 - g12 * r2) / det, db2 = (g11 * r2 - g12 * r1) / det;
        const Vec3 n0 = normal(t, 0);
        const Vec3 dn = db1 * (normal(t, 1) - n0) + db2 * (normal(t, 2) - n0);
        const double len = length(interpolated(h));
        return (1 / len) * (dn - dot(dn, h.n) * h.n);
    }

  private:
    Vec3 vertex(int t, int k) const { return m_.positions[m_.indices[3 * t + k]]; }
    Vec3 normal(int t, int k) const { return m_.normals[m_.indices[3 * t + k]]; }
    Vec3 interpolated(const Hit& h) const {
        const int t = h.primitive;
        return (1 - h.b1 - h.b2) * normal(t, 0) + h.b1 * normal(t, 1) + h.b2 * normal(t, 2);
    }
    Vec3 shadingNormal(const Hit& h) const {
        const Vec3 n = interpolated(h);
        const double len = length(n);
        if (len > 1e-12) return (1 / len) * n;
        const int t = h.primitive;  // opposite vertex normals cancel: the face normal
        return normalize(cross(vertex(t, 1) - vertex(t, 0), vertex(t, 2) - vertex(t, 0)));
    }

    // Moller and Trumbore 1997.
    bool triangle(int t, Vec3 o, Vec3 d, double tmin, double tmax, Hit* hit) const {
        const Vec3 v0 = vertex(t, 0);
        const Vec3 e1 = vertex(t, 1) - v0, e2 = vertex(t, 2) - v0;
        const Vec3 pv = cross(d, e2);
        const double det = dot(e1, pv);
        if (std::abs(det) < 1e-300) return false;
        const double inv = 1 / det;
        const Vec3 tv = o - v0;
        const double u = dot(tv, pv) * inv;
        if (u < 0 || u > 1) return false;
        const Vec3 qv = cross(tv, e1);
        const double v = dot(d, qv) * inv;
        if (v < 0 || u + v > 1) return false;
        const double tt = dot(e2, qv) * inv;
        if (!(tt > tmin && tt < tmax)) return false;
        hit->t = tt;
        hit->primitive = t;
        hit->b1 = u;
        hit->b2 = v;
        return true;
    }

    int build(int first, int count) {
        const int self = static_cast<int>(nodes_.size());
        nodes_.emplace_back();
        Box box, cbox;
        for (int k = first; k < first + count; ++k) {
            for (int v = 0; v < 3; ++v) box.grow(vertex(order_[k], v));
            cbox.grow(centroids_[order_[k]]);
        }
        nodes_[self].box = box;
        const Vec3 ext = cbox.hi - cbox.lo;
        const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
        if (count <= 4 || !(ext[axis] > 0)) {
            nodes_[self].first = first;
            nodes_[self].count = count;
            return self;
        }
        const int mid = first + count / 2;
        std::nth_element(order_.begin() + first, order_.begin() + mid,
                         order_.begin() + first + count,
                         [&](int a, int b) { return centroids_[a][axis] < centroids_[b][axis]; });
        build(first, mid - first);
        const int right = build(mid, first + count - mid);
        nodes_[self].right = right;
        return self;
    }

    TriangleMesh m_;
    std::vector<int> order_;
    std::vector<Vec3> centroids_;
    std::vector<Node> nodes_;
};

}  // namespace

std::unique_ptr<Shape> makeMesh(TriangleMesh mesh) {
    if (mesh.normals.size() != mesh.positions.size())
        throw Error(ErrorKind::Usage, "mesh needs one normal per vertex");
    for (int i : mesh.indices)
        if (i < 0 || i >= static_cast<int>(mesh.positions.size()))
            throw Error(ErrorKind::Usage, "mesh index out of range");
    return std::make_unique<Mesh>(std::move(mesh));
}

}  // namespace envmap
