// Image files through OpenImageIO: OpenEXR (half/float, scanline or tiled/mip-mapped input;
// level 0 is read), Radiance .hdr, PFM, float TIFF, PNG and JPEG (8/16-bit). Pixels become
// float in memory; integer files are returned as stored (0..1); colour decoding is
// colour.h's job.
//
// Safety: dimensions and channel count are checked against a memory budget before any
// pixel buffer is allocated; outputs are written to a temporary name in the destination
// folder and renamed when complete (temporary_files.h), so a failure never leaves a partial
// file; an existing output is replaced only when asked.
#pragma once

#include <envmap/core/image.h>
#include <envmap/io/temporary_files.h>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace envmap {

enum class PixelType { Auto, Half, Float, UInt8, UInt16 };
const char* pixelTypeName(PixelType t);
std::optional<PixelType> parsePixelType(const std::string& name);  // half float uint8 uint16
std::vector<std::string> pixelTypeNames();

// Half of the machine's physical memory: the default budget for one decoded image.
size_t defaultMemoryBudget();

struct ReadOptions {
    size_t maxBytes = 0;  // 0: defaultMemoryBudget()
    // Called with the header's size before any pixel buffer is allocated; throws to refuse
    // the file (layout detection uses it to reject sizes that fit no layout).
    std::function<void(int width, int height)> checkSize;
};

struct FileInfo {
    std::string format;  // OpenImageIO format name: "openexr", "hdr", "png", ...
    PixelType type = PixelType::Float;
    int width = 0, height = 0, channels = 0;
    bool tiled = false;
    int mipLevels = 1;
};

// Throws Error(Input) naming the file and what is wrong.
Image readImage(const std::string& path, const ReadOptions& options = {}, FileInfo* info = nullptr);
FileInfo readFileInfo(const std::string& path);
// A string attribute of the file's header ("" when absent); throws Error(Input) like
// readFileInfo.
std::string readAttribute(const std::string& path, const std::string& name);

struct WriteOptions {
    PixelType type = PixelType::Auto;  // Auto: half for EXR (float if a value needs it or
                                       // the source was float), RGBE for .hdr, float for
                                       // PFM/TIFF, uint8 for PNG/JPEG
    std::string compression;           // EXR: none, zip, zips, piz, rle, pxr24, b44, dwaa...
    bool overwrite = false;
    PixelType sourceType = PixelType::Float;  // the input file's type, for Auto
    // Where temporaries in progress are registered, for the caller's signal handler
    // (temporary_files.h); null: not registered.
    TemporaryFiles* temporaries = nullptr;
    // Receives one-line notices that are not errors (a stale temporary removed); may be
    // called from worker threads, one call at a time per write.
    std::function<void(const std::string&)> notice;
};

// The pixel type writeImage would use for `path` under `options`.
PixelType resolveOutputType(const std::string& path, const Image& img, const WriteOptions& options);

// Throws Error(Output); on failure no file is left at `path` or at the temporary name.
void writeImage(const std::string& path, const Image& img, const WriteOptions& options);

// A text file (JSON, HTML, SVG) written like an image: to a temporary name, renamed when
// complete. Throws Error(Output).
void writeTextFile(const std::string& path, const std::string& content,
                   const WriteOptions& options);

// --- multi-file layouts: a pattern with "{face}" (cube) or "{half}" (paraboloid) ---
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
