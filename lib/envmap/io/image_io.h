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
#include <envmap/io/input_files.h>
#include <envmap/io/temporary_files.h>

#include <cstddef>
#include <functional>
#include <memory>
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
    // Called with the fraction of the pixels decoded, for a caller's progress bar; may be
    // called from several threads at once.
    std::function<void(double)> progress;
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

class OutputGroup;

struct WriteOptions {
    PixelType type = PixelType::Auto;  // Auto: half for EXR (float if a value needs it or
                                       // the source was float), RGBE for .hdr, float for
                                       // PFM/TIFF, uint8 for PNG/JPEG
    std::string compression;           // EXR: none, zip, zips, piz, rle, pxr24, b44, dwaa...
    bool overwrite = false;
    // With overwrite: replace only files that envmap made (madeByEnvmap), as batch does
    // unless forced; another file in the way is refused.
    bool replaceOnlyOwnFiles = false;
    // The files the run reads: an output that resolves to one of them is refused, with or
    // without overwrite (input_files.h). Null: none known.
    std::shared_ptr<const InputFiles> inputs;
    PixelType sourceType = PixelType::Float;  // the input file's type, for Auto
    // Where temporaries in progress are registered, for the caller's signal handler
    // (temporary_files.h); null: not registered.
    TemporaryFiles* temporaries = nullptr;
    // Non-null: the write finishes its file under the temporary name and leaves the rename
    // to the group's commit() (OutputGroup).
    OutputGroup* group = nullptr;
    // Receives one-line notices that are not errors (a stale temporary removed); may be
    // called from worker threads, one call at a time per write.
    std::function<void(const std::string&)> notice;
    // Called with the fraction of the pixels encoded (of all the files of a writeSideBySide),
    // for a caller's progress bar; may be called from several threads at once.
    std::function<void(double)> progress;
};

// Outputs written together (the levels of a chain, a map and its JSON): each is finished
// under its temporary name before any is renamed into place, so that a failure in the last
// one (a full disk) leaves every file that was there as it was. Pass it to the writes
// through WriteOptions::group, then commit(); destroyed uncommitted, it removes the
// temporaries.
class OutputGroup {
  public:
    struct Finished {
        std::string temporary, path;
        bool overwrite = false;
        TemporaryFiles* registry = nullptr;
        int slot = -1;
    };
    OutputGroup() = default;
    OutputGroup(const OutputGroup&) = delete;
    OutputGroup& operator=(const OutputGroup&) = delete;
    ~OutputGroup();
    void add(Finished file);
    // Renames every finished file into place. Throws Error(Output) when one cannot be; the
    // files renamed before it stay (each is complete), the rest are removed.
    void commit();

  private:
    std::vector<Finished> files_;
};

// The one rule for every file envmap writes, checked before any work and again by every
// write: its folder exists or can be made (its nearest existing ancestor is a folder; the
// write makes the missing ones, as mkdir -p does, and says so through
// WriteOptions::notice); the path is not a folder and does not resolve to an input
// (Error(Usage)); an existing file is replaced only with overwrite (Error(Output,
// Remedy::Overwrite)), and with replaceOnlyOwnFiles only if madeByEnvmap.
void checkOutput(const std::string& path, const WriteOptions& options);

// True if `path` is a file a batch job of envmap wrote: it carries the batch options hash,
// or, in a format that keeps no metadata (.hdr, .pfm, .jpg, .dds), it reads as an image;
// a .json file: a batch report (an object with "summary" and "jobs").
bool madeByEnvmap(const std::string& path);

// The pixel type writeImage would use for `path` under `options`.
PixelType resolveOutputType(const std::string& path, const Image& img, const WriteOptions& options);

// Throws Error(Output); on failure no file is left at `path` or at the temporary name, and
// a file that was at `path` is untouched. Every byte written and the close are checked
// (output_file.h). Without overwrite the rename refuses a file that appeared meanwhile.
void writeImage(const std::string& path, const Image& img, const WriteOptions& options);

// A text file (JSON, HTML, SVG) written like an image: to a temporary name, renamed when
// complete. Throws Error(Output).
void writeTextFile(const std::string& path, const std::string& content,
                   const WriteOptions& options);

// The n equal side-by-side cells of `img` as n files (n = files.size(): six cube faces, two
// paraboloid halves), encoded in parallel with one pixel type, all finished before any is
// renamed (or handed to options.group). Throws Error(Output).
void writeSideBySide(const std::vector<std::string>& files, const Image& img,
                     const WriteOptions& options);

}  // namespace envmap
