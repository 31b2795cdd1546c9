#include <envmap/core/error.h>
#include <envmap/render/scene.h>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

namespace envmap {

TriangleMesh readObj(const std::string& path) {
    if (!std::filesystem::exists(path)) throw Error(ErrorKind::Input, path + ": no such file");
    tinyobj::ObjReaderConfig cfg;
    cfg.triangulate = true;
    cfg.vertex_color = false;
    cfg.mtl_search_path = std::filesystem::path(path).parent_path().string();
    tinyobj::ObjReader reader;
    if (!reader.ParseFromFile(path, cfg)) {
        std::string why = reader.Error();
        std::replace(why.begin(), why.end(), '\n', ' ');
        throw Error(ErrorKind::Input, path + ": not a readable OBJ file: " + why);
    }
    const tinyobj::attrib_t& a = reader.GetAttrib();
    bool fileNormals = !a.normals.empty();
    size_t corners = 0;
    for (const auto& s : reader.GetShapes()) {
        corners += s.mesh.indices.size();
        for (const auto& ix : s.mesh.indices) fileNormals = fileNormals && ix.normal_index >= 0;
    }
    if (corners < 3) throw Error(ErrorKind::Input, path + ": OBJ file has no faces");
    const int nv = static_cast<int>(a.vertices.size() / 3);
    auto position = [&](int v) {
        if (v < 0 || v >= nv)
            throw Error(ErrorKind::Input, path + ": face refers to a missing vertex");
        return Vec3{a.vertices[3 * v], a.vertices[3 * v + 1], a.vertices[3 * v + 2]};
    };
    TriangleMesh m;
    if (fileNormals) {
        // One mesh vertex per distinct (position, normal) pair.
        std::map<std::pair<int, int>, int> ids;
        const int nn = static_cast<int>(a.normals.size() / 3);
        for (const auto& s : reader.GetShapes())
            for (const auto& ix : s.mesh.indices) {
                auto [it, fresh] = ids.try_emplace({ix.vertex_index, ix.normal_index},
                                                   static_cast<int>(m.positions.size()));
                if (fresh) {
                    const int k = ix.normal_index;
                    if (k >= nn)
                        throw Error(ErrorKind::Input, path + ": face refers to a missing normal");
                    m.positions.push_back(position(ix.vertex_index));
                    const Vec3 n{a.normals[3 * k], a.normals[3 * k + 1], a.normals[3 * k + 2]};
                    const double len = length(n);
                    m.normals.push_back(len > 0 ? (1 / len) * n : Vec3{0, 0, 0});
                }
                m.indices.push_back(it->second);
            }
    } else {
        for (int v = 0; v < nv; ++v) m.positions.push_back(position(v));
        for (const auto& s : reader.GetShapes())
            for (const auto& ix : s.mesh.indices) {
                position(ix.vertex_index);  // range check
                m.indices.push_back(ix.vertex_index);
            }
        // Smooth shading: the cross product of a face's edges is twice its area along
        // its normal, so summing them weights each face by its area.
        m.normals.assign(nv, Vec3{});
        for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
            const int i0 = m.indices[t], i1 = m.indices[t + 1], i2 = m.indices[t + 2];
            const Vec3 fn =
                cross(m.positions[i1] - m.positions[i0], m.positions[i2] - m.positions[i0]);
            for (int i : {i0, i1, i2}) m.normals[i] = m.normals[i] + fn;
        }
        for (Vec3& n : m.normals) {
            const double len = length(n);
            if (len > 0) n = (1 / len) * n;
        }
    }
    for (const Vec3& p : m.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error(ErrorKind::Input, path + ": OBJ file has a non-finite vertex");
    return m;
}

void fitMesh(TriangleMesh& m, double radius) {
    if (m.positions.empty()) return;
    Vec3 lo = m.positions[0], hi = lo;
    for (const Vec3& p : m.positions) {
        lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
        hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
    }
    const Vec3 c = 0.5 * (lo + hi);
    double far = 0;
    for (const Vec3& p : m.positions) far = std::max(far, length(p - c));
    const double s = far > 0 ? radius / far : 1.0;
    for (Vec3& p : m.positions) p = s * (p - c);
}

}  // namespace envmap
