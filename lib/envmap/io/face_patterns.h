// Multi-file layouts: a path with "{face}" names a cube's six face files, one with
// "{half}" a dual paraboloid's two halves. Read into and written from the one image of the
// layout (a horizontal strip, a 2N x N pair) through image_io.h.
#pragma once

#include <envmap/io/image_io.h>

#include <string>
#include <vector>

namespace envmap {

bool isFacePattern(const std::string& path);
bool isHalfPattern(const std::string& path);
// The files a path names: the six faces of a {face} pattern, the front and back of a
// {half} pattern, else the path itself.
std::vector<std::string> patternFiles(const std::string& path);
const char* faceFileName(int face);  // px nx py ny pz nz (OpenGL face order)
// Six files -> one horizontal strip (+X -X +Y -Y +Z -Z). On input the face names
// px.., posx.., +x.. (and upper case) are accepted.
Image readCubeFaces(const std::string& pattern, const ReadOptions& options = {},
                    FileInfo* info = nullptr);
void writeCubeFaces(const std::string& pattern, const Image& hstrip, const WriteOptions& options);
// Two files (front, back) <-> one 2N x N image.
Image readParaboloidHalves(const std::string& pattern, const ReadOptions& options = {},
                           FileInfo* info = nullptr);
void writeParaboloidHalves(const std::string& pattern, const Image& img,
                           const WriteOptions& options);
std::string expandPattern(const std::string& pattern, const std::string& token,
                          const std::string& value);

}  // namespace envmap
