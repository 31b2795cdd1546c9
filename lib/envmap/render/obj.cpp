#include <envmap/core/error.h>
#include <envmap/render/scene.h>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <vector>

namespace envmap {

namespace {

// tinyobjloader parses numbers leniently: "nan" and "inf" become other values, and an index
// of 10^20 overflows into some other vertex. Every number of the lines envmap uses is
// therefore checked here first, against the OBJ grammar (Wavefront's Appendix B1), with a
// line number; the corner count of a face is bounded, because triangulation (ear clipping)
// is quadratic in it.
constexpr size_t kMaxFaceCorners = 4096;

struct ObjCounts {
    long long vertices = 0, normals = 0, texcoords = 0, faces = 0;
};

[[noreturn]] void badLine(const std::string& path, size_t line, const std::string& what) {
    throw Error(ErrorKind::Input, path + ": line " + std::to_string(line) + ": " + what);
}

std::string shown(const std::string& token) {
    std::string t = token.substr(0, 32);
    for (char& c : t)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    return t + (token.size() > 32 ? "..." : "");
}

void checkNumbers(const std::string& path, size_t line, const std::vector<std::string>& tok,
                  size_t least, size_t most) {
    if (tok.size() - 1 < least || tok.size() - 1 > most)
        badLine(path, line,
                "'" + tok[0] + "' takes " + std::to_string(least) + " to " + std::to_string(most) +
                    " numbers");
    for (size_t k = 1; k < tok.size(); ++k) {
        char* end = nullptr;
        const double v = std::strtod(tok[k].c_str(), &end);
        if (end == tok[k].c_str() || *end != '\0' || !std::isfinite(v))
            badLine(path, line, "'" + shown(tok[k]) + "' is not a finite number");
    }
}

// One index of a face corner: 1-based, or negative (relative to the elements read so far).
void checkIndex(const std::string& path, size_t line, const std::string& text, long long defined,
                const char* what, long long* highest) {
    const char* p = text.c_str();
    const bool negative = *p == '-';
    if (*p == '-' || *p == '+') ++p;
    if (!*p || std::strspn(p, "0123456789") != std::strlen(p) || std::strlen(p) > 12)
        badLine(path, line, "'" + shown(text) + "' is not a " + what + " index");
    const long long v = std::stoll(p);
    if (v == 0 || (negative && v > defined))
        badLine(path, line, std::string(what) + " index " + shown(text) + " refers to no " + what);
    if (!negative) *highest = std::max(*highest, v);
}

ObjCounts checkObjText(const std::string& path, const std::string& text) {
    ObjCounts n;
    long long highV = 0, highT = 0, highN = 0;
    size_t line = 0;
    std::vector<std::string> tok;
    for (size_t pos = 0; pos < text.size();) {
        size_t end = text.find('\n', pos);
        if (end == std::string::npos) end = text.size();
        ++line;
        tok.clear();
        for (size_t k = pos; k < end;) {
            while (k < end && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
            const size_t b = k;
            while (k < end && !std::isspace(static_cast<unsigned char>(text[k]))) ++k;
            if (k > b) tok.emplace_back(text, b, k - b);
            if (tok.size() > kMaxFaceCorners + 1) break;
        }
        pos = end + 1;
        if (tok.empty() || tok[0][0] == '#') continue;
        const std::string& kind = tok[0];
        if (kind == "v") {
            checkNumbers(path, line, tok, 3, 6);  // x y z [w], or x y z r g b
            ++n.vertices;
        } else if (kind == "vn") {
            checkNumbers(path, line, tok, 3, 3);
            ++n.normals;
        } else if (kind == "vt") {
            checkNumbers(path, line, tok, 1, 3);
            ++n.texcoords;
        } else if (kind == "f") {
            if (tok.size() > kMaxFaceCorners + 1)
                badLine(path, line,
                        "a face with more than " + std::to_string(kMaxFaceCorners) + " corners");
            if (tok.size() < 4) badLine(path, line, "a face needs at least 3 corners");
            for (size_t k = 1; k < tok.size(); ++k) {
                const std::string& c = tok[k];
                const size_t s1 = c.find('/');
                const size_t s2 = s1 == std::string::npos ? s1 : c.find('/', s1 + 1);
                checkIndex(path, line, c.substr(0, s1), n.vertices, "vertex", &highV);
                if (s1 != std::string::npos) {
                    const std::string t =
                        c.substr(s1 + 1, s2 == std::string::npos ? s2 : s2 - s1 - 1);
                    if (!t.empty()) checkIndex(path, line, t, n.texcoords, "texture", &highT);
                    if (s2 != std::string::npos)
                        checkIndex(path, line, c.substr(s2 + 1), n.normals, "normal", &highN);
                }
            }
            n.faces += static_cast<long long>(tok.size()) - 3;  // triangles
        }
    }
    if (highV > n.vertices || highT > n.texcoords || highN > n.normals)
        throw Error(ErrorKind::Input, path + ": a face refers to a " +
                                          std::string(highV > n.vertices    ? "vertex"
                                                      : highT > n.texcoords ? "texture coordinate"
                                                                            : "normal") +
                                          " that the file does not define");
    return n;
}

// The OBJ text, from a regular file only (a FIFO or a device would block or never end),
// within the budget: the parse holds about 10 bytes per byte of text.
std::string readObjText(const std::string& path, size_t maxBytes) {
    std::error_code ec;
    const auto st = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(st)) throw Error(ErrorKind::Input, path + ": no such file");
    if (!std::filesystem::is_regular_file(st))
        throw Error(ErrorKind::Input, path + ": not a regular file");
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) throw Error(ErrorKind::Input, path + ": cannot read: " + ec.message());
    if (double(size) * 10 > double(maxBytes))
        throw Error(ErrorKind::Input,
                    path + ": a " + std::to_string(size >> 20) + " MiB OBJ file needs about " +
                        std::to_string((size * 10) >> 20) + " MiB to read, over the budget of " +
                        std::to_string(maxBytes >> 20) + " MiB",
                    Remedy::MemoryBudget);
    std::ifstream f(path, std::ios::binary);
    std::string text(static_cast<size_t>(size), '\0');
    if (!f.read(text.data(), static_cast<std::streamsize>(text.size())))
        throw Error(ErrorKind::Input, path + ": cannot read the OBJ file");
    return text;
}

}  // namespace

TriangleMesh readObj(const std::string& path, size_t maxBytes) {
    const std::string text = readObjText(path, maxBytes);
    checkObjText(path, text);
    tinyobj::ObjReaderConfig cfg;
    cfg.triangulate = true;
    cfg.vertex_color = false;
    tinyobj::ObjReader reader;
    // From the text, with an empty material library: materials are not used, and `mtllib`
    // must not open files the OBJ names.
    if (!reader.ParseFromString(text, "", cfg)) {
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
