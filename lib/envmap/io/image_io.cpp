#include <OpenEXR/openexr.h>
#include <OpenImageIO/imageio.h>
#include <envmap/core/detail/name_table.h>
#include <envmap/core/error.h>
#include <envmap/core/parallel.h>
#include <envmap/io/detail/input_vetting.h>
#include <envmap/io/detail/output_file.h>
#include <envmap/io/face_patterns.h>
#include <envmap/io/gpu_texture.h>
#include <envmap/io/image_io.h>
#include <envmap/io/input_files.h>
#include <envmap/io/temporary_files.h>
#include <fcntl.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <system_error>

namespace fs = std::filesystem;
namespace envmap {

using vetting::checkDecodedBudget;
using vetting::decoderMessage;
using vetting::readerFor;
using vetting::vetInput;

namespace {
constexpr Named<PixelType> kPixelTypes[] = {{PixelType::Auto, "auto"},
                                            {PixelType::Half, "half"},
                                            {PixelType::Float, "float"},
                                            {PixelType::UInt8, "uint8"},
                                            {PixelType::UInt16, "uint16"}};
}  // namespace

const char* pixelTypeName(PixelType t) {
    return nameIn(kPixelTypes, t);
}
std::optional<PixelType> parsePixelType(const std::string& n) {
    return parseIn(kPixelTypes, n);
}
std::vector<std::string> pixelTypeNames() {
    return namesIn(kPixelTypes);
}

size_t defaultMemoryBudget() {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || page <= 0) return size_t(4) << 30;
    return static_cast<size_t>(pages) * static_cast<size_t>(page) / 2;
}

namespace {

// Attributes worth carrying from an input file to its conversions.
bool carried(const std::string& name) {
    static const std::set<std::string> keep = {"Artist",          "Copyright", "ImageDescription",
                                               "DocumentName",    "Software",  "DateTime",
                                               "oiio:ColorSpace", "owner",     "comments"};
    return keep.count(name) || name.rfind("envmap:", 0) == 0 || name == "textureformat" ||
           name == "oiio:sampleborder";
}

PixelType fromTypeDesc(OIIO::TypeDesc t) {
    if (t == OIIO::TypeDesc::HALF) return PixelType::Half;
    if (t == OIIO::TypeDesc::UINT8 || t == OIIO::TypeDesc::INT8) return PixelType::UInt8;
    if (t == OIIO::TypeDesc::UINT16 || t == OIIO::TypeDesc::INT16) return PixelType::UInt16;
    return PixelType::Float;
}

OIIO::TypeDesc toTypeDesc(PixelType t) {
    switch (t) {
        case PixelType::Half:
            return OIIO::TypeDesc::HALF;
        case PixelType::UInt8:
            return OIIO::TypeDesc::UINT8;
        case PixelType::UInt16:
            return OIIO::TypeDesc::UINT16;
        default:
            return OIIO::TypeDesc::FLOAT;
    }
}

std::string lowerExt(const std::string& path) {
    std::string e = fs::path(path).extension().string();
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
    return e;
}

std::unique_ptr<OIIO::ImageInput> openInput(const std::string& path, size_t budget) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(ErrorKind::Input, path + ": no such file");
    if (fs::is_directory(path, ec))
        throw Error(ErrorKind::Input, path + ": is a folder, not a file");
    const char* format = readerFor(path);
    if (!format)
        throw Error(
            ErrorKind::Input,
            path + ": not a format envmap reads (OpenEXR, Radiance HDR, PFM, TIFF, PNG, JPEG)");
    vetInput(path, format, budget);
    auto in = OIIO::ImageInput::create(format);
    OIIO::ImageSpec spec;
    bool opened = false;
    try {
        opened = in && in->open(path, spec);
    } catch (const std::system_error& e) {
        // OpenEXR starts its thread pool in open(); under a process limit (ulimit -u) that
        // throws.
        throw Error(ErrorKind::Input,
                    path + ": cannot start the decoder's threads: " + std::string(e.what()));
    }
    if (!opened) {
        const std::string why = in ? in->geterror() : OIIO::geterror();
        throw Error(ErrorKind::Input, path + ": cannot read image: " + decoderMessage(why));
    }
    return in;
}

FileInfo infoFromSpec(const OIIO::ImageInput& in, const OIIO::ImageSpec& spec) {
    FileInfo fi;
    fi.format = in.format_name();
    fi.type = fromTypeDesc(spec.format);
    fi.width = spec.width;
    fi.height = spec.height;
    fi.channels = spec.nchannels;
    fi.tiled = spec.tile_width > 0;
    return fi;
}

// A temporary in progress: its name and its slot in the caller's registry (if any).
struct Temp {
    std::string path;
    TemporaryFiles* registry = nullptr;
    int slot = -1;
    void untrack() {
        if (registry) registry->remove(slot);
        slot = -1;
    }
    void discard() {
        std::error_code e;
        fs::remove(path, e);
        untrack();
    }
};

// The folders on the way to `path` that do not exist yet, made (as mkdir -p does; a
// folder another writer makes at the same moment is no error).
void makeFolders(const std::string& path, const WriteOptions& opt) {
    const fs::path dir = fs::path(path).parent_path();
    std::error_code ec;
    if (dir.empty() || fs::is_directory(dir, ec)) return;
    fs::path first = dir;  // the outermost missing one, for the notice
    while (!first.parent_path().empty() && first.parent_path() != first &&
           !fs::exists(first.parent_path(), ec))
        first = first.parent_path();
    const bool made = fs::create_directories(dir, ec);
    std::error_code ignored;
    if (!made && !fs::is_directory(dir, ignored))
        throw Error(ErrorKind::Output, path + ": cannot make folder " + dir.string() + ": " +
                                           (ec ? ec.message() : std::string("not a folder")));
    if (made && opt.notice) opt.notice("made folder " + first.string() + "/ for " + path);
}

// Makes the folders of `path` and reserves its temporary name, first removing stale ones
// of it (left by a killed process of this host); says both through options.notice.
Temp beginTemp(const std::string& path, const WriteOptions& opt) {
    makeFolders(path, opt);
    for (const std::string& stale : removeStaleTemporaries(path))
        if (opt.notice)
            opt.notice(stale + ": removed a temporary left by a process that no longer exists");
    Temp t;
    t.path = reserveTemporaryName(path);
    t.registry = opt.temporaries;
    if (t.registry) t.slot = t.registry->add(t.path);
    return t;
}

// Portable float map (PFM): OpenImageIO 2.4 reads PFM but its PNM writer only writes
// integer PNM, so envmap writes PFM itself: "PF" (RGB) or "Pf" (grey), the size, a negative
// scale for little-endian, then float rows bottom to top.
void writePfm(Temp& tmp, const std::string& path, const Image& img, int nc, int x0, int w) {
    OutputFile f(tmp.path);
    const bool little = [] {
        const uint16_t one = 1;
        return *reinterpret_cast<const uint8_t*>(&one) == 1;
    }();
    char header[64];
    const int n = std::snprintf(header, sizeof header, "%s\n%d %d\n%s\n", nc == 3 ? "PF" : "Pf", w,
                                img.height, little ? "-1.0" : "1.0");
    f.write(header, static_cast<size_t>(n));
    std::vector<float> row(static_cast<size_t>(w) * nc);
    for (int j = img.height - 1; j >= 0 && f.failure().empty(); --j) {
        for (int i = 0; i < w; ++i)
            for (int c = 0; c < nc; ++c) row[size_t(i) * nc + c] = img.at(x0 + i, j)[c];
        f.write(row.data(), row.size() * sizeof(float));
    }
    const std::string why = f.finish();
    if (!why.empty()) {
        tmp.discard();
        throw Error(ErrorKind::Output, path + ": " + why);
    }
}

// OpenImageIO's progress callback, forwarding to a std::function<void(double)>; false: go on.
bool reportProgress(void* progress, float done) {
    (*static_cast<std::function<void(double)>*>(progress))(done);
    return false;
}

// Writes columns [x0, x0 + w) of img (all of it when w < 0) as one file to a temporary
// name; returns that name (not yet renamed). A region is written in place, with OpenImageIO's
// strides: a copy of each cube face would cost its size in fresh pages.
Temp writeTemp(const std::string& path, const Image& img, const WriteOptions& opt, int x0 = 0,
               int w = -1) {
    if (w < 0) w = img.width;
    const std::string ext = lowerExt(path);
    checkOutput(path, opt);

    // Formats that cannot hold every channel take the first ones that fit.
    int nc = img.channels;
    if (ext == ".hdr" || ext == ".rgbe" || ext == ".pfm") nc = img.channels >= 3 ? 3 : 1;
    if (ext == ".jpg" || ext == ".jpeg") nc = img.channels >= 3 ? 3 : 1;
    if ((ext == ".png") && nc > 4) nc = 4;
    const PixelType type = resolveOutputType(path, img, opt);

    if (ext == ".pfm") {
        Temp tmp = beginTemp(path, opt);
        writePfm(tmp, path, img, nc, x0, w);
        return tmp;
    }
    if (!OIIO::ImageOutput::create(path))
        throw Error(ErrorKind::Output,
                    path + ": no writer for this file type: " + decoderMessage(OIIO::geterror()));
    OIIO::ImageSpec spec(w, img.height, nc, toTypeDesc(type));
    spec.channelnames.assign(img.channelNames.begin(), img.channelNames.begin() + nc);
    spec.alpha_channel = -1;
    for (int c = 0; c < nc; ++c)
        if (spec.channelnames[c] == "A") spec.alpha_channel = c;
    for (const auto& [k, v] : img.metadata) {
        if (!carried(k)) continue;
        if (k == "oiio:sampleborder")
            spec.attribute(k, std::atoi(v.c_str()));
        else
            spec.attribute(k, v);
    }
    // Straight (not premultiplied) colour in the buffer: OpenImageIO must not divide again.
    if (img.metadata.count("oiio:UnassociatedAlpha")) spec.attribute("oiio:UnassociatedAlpha", 1);
    if (!opt.compression.empty()) spec.attribute("compression", opt.compression);
    Temp tmp = beginTemp(path, opt);
    // Declared before the encoder, so that it outlives it.
    OutputFile file(tmp.path);
    std::unique_ptr<OIIO::ImageOutput> out;
    auto fail = [&](const std::string& why) {
        out.reset();
        file.finish();
        tmp.discard();
        throw Error(ErrorKind::Output, path + ": " + decoderMessage(why));
    };
    // The file's own error first: what an encoder says of a failed write is often vaguer.
    auto failWith = [&](const std::string& encoderSays) {
        fail(file.failure().empty() ? encoderSays : file.failure());
    };
    if (!file.failure().empty()) fail(file.failure());
    out = OIIO::ImageOutput::create(path, &file);
    if (!out) fail("no writer for this file type: " + OIIO::geterror());
    bool opened = false;
    try {
        opened = out->open(tmp.path, spec);
    } catch (const std::system_error& e) {
        fail(std::string("cannot start the encoder's threads: ") + e.what());
    }
    if (!opened) failWith("cannot write: " + out->geterror());
    const OIIO::stride_t xstride = img.channels * sizeof(float);
    if (w == img.width) {
        if (!out->write_image(OIIO::TypeDesc::FLOAT, img.at(x0, 0), xstride, xstride * img.width,
                              OIIO::AutoStride, opt.progress ? reportProgress : nullptr,
                              const_cast<std::function<void(double)>*>(&opt.progress)))
            failWith("write failed: " + out->geterror());
    } else {
        // OpenImageIO encodes a region that is not contiguous (a face of a cube strip) from a
        // zero-filled copy of the whole region (ImageOutput::to_native_rectangle): its size in
        // fresh pages, 6% of a 4096 lat-long -> six 1024 faces run. Bands of rows copied into
        // one reused buffer avoid that; 256 rows hold several line buffers of every EXR
        // compression (16 to 256 rows), so OpenEXR still compresses them in parallel.
        const int rows = std::min(img.height, 256);
        const size_t rowFloats = size_t(w) * img.channels;
        std::vector<float> band(rowFloats * rows);
        for (int y0 = 0; y0 < img.height; y0 += rows) {
            const int y1 = std::min(img.height, y0 + rows);
            for (int j = y0; j < y1; ++j)
                std::copy(img.at(x0, j), img.at(x0, j) + rowFloats,
                          band.data() + size_t(j - y0) * rowFloats);
            if (!out->write_scanlines(y0, y1, 0, OIIO::TypeDesc::FLOAT, band.data()))
                failWith("write failed: " + out->geterror());
            if (opt.progress) opt.progress(double(y1) / img.height);
        }
    }
    if (!out->close()) failWith("write failed: " + out->geterror());
    out.reset();
    // Every byte the encoder wrote, and the close: some encoders report neither.
    if (const std::string why = file.finish(); !why.empty()) fail(why);
    return tmp;
}

// Renames the finished temporary into place. Without overwrite the rename itself refuses an
// existing file (RENAME_NOREPLACE, or link(2) where the filesystem lacks it): of two
// processes writing the same new output, one succeeds and the other is told it exists.
void commit(Temp& tmp, const std::string& path, const WriteOptions& opt) {
    int rc = 0;
    if (opt.overwrite) {
        rc = ::rename(tmp.path.c_str(), path.c_str());
    } else {
        rc = ::renameat2(AT_FDCWD, tmp.path.c_str(), AT_FDCWD, path.c_str(), RENAME_NOREPLACE);
        if (rc != 0 && (errno == EINVAL || errno == ENOSYS)) {
            rc = ::link(tmp.path.c_str(), path.c_str());
            if (rc == 0) ::unlink(tmp.path.c_str());
        }
    }
    if (rc != 0) {
        const int err = errno;
        tmp.discard();
        if (err == EEXIST)
            throw Error(ErrorKind::Output, path + ": exists (written by another process meanwhile)",
                        Remedy::Overwrite);
        throw Error(ErrorKind::Output,
                    path + ": cannot rename the finished file into place: " + std::strerror(err));
    }
    tmp.untrack();
}

// The end of one file's write: renamed into place, or handed to its group.
void finish(Temp& tmp, const std::string& path, const WriteOptions& opt) {
    if (!opt.group) return commit(tmp, path, opt);
    opt.group->add({tmp.path, path, opt.overwrite, tmp.registry, tmp.slot});
}

}  // namespace

OutputGroup::~OutputGroup() {
    for (const Finished& f : files_) {
        Temp t{f.temporary, f.registry, f.slot};
        t.discard();
    }
}

void OutputGroup::add(Finished file) {
    files_.push_back(std::move(file));
}

void OutputGroup::commit() {
    while (!files_.empty()) {
        const Finished f = files_.front();
        files_.erase(files_.begin());
        Temp t{f.temporary, f.registry, f.slot};
        WriteOptions o;
        o.overwrite = f.overwrite;
        envmap::commit(t, f.path, o);
    }
}

namespace {

// .ktx2 / .dds inputs (gpu_texture.h): level 0 as envmap holds a map.
Image readTextureImage(const std::string& path, const ReadOptions& opt, FileInfo* info) {
    TexelFormat f = TexelFormat::Auto;
    const size_t budget = opt.maxBytes ? opt.maxBytes : defaultMemoryBudget();
    const GpuTexture t = readTexture(path, &f, 1, budget);
    Image img = textureLevel0AsImage(t);
    if (opt.checkSize) opt.checkSize(img.width, img.height);
    if (info) {
        info->format = textureContainerOf(path) == TextureContainer::Ktx2 ? "ktx2" : "dds";
        info->type = f == TexelFormat::RGBA16F ? PixelType::Half : PixelType::Float;
        info->width = img.width;
        info->height = img.height;
        info->channels = img.channels;
        info->tiled = false;
        info->mipLevels = std::max(1, t.levelsInFile);
    }
    return img;
}

}  // namespace

FileInfo readFileInfo(const std::string& path) {
    if (textureContainerOf(path)) {
        FileInfo fi;
        readTextureImage(path, {}, &fi);
        return fi;
    }
    auto in = openInput(path, defaultMemoryBudget());
    FileInfo fi = infoFromSpec(*in, in->spec());
    int levels = 1;
    while (in->seek_subimage(0, levels)) ++levels;
    fi.mipLevels = levels;
    return fi;
}

std::string readAttribute(const std::string& path, const std::string& name) {
    if (textureContainerOf(path)) {
        // KTX2 key/value data, without decoding any texel (DDS files have none).
        if (textureContainerOf(path) != TextureContainer::Ktx2) return "";
        const GpuTexture t = readTexture(path, nullptr, -1);
        const auto it = t.metadata.find(name);
        return it == t.metadata.end() ? "" : it->second;
    }
    auto in = openInput(path, defaultMemoryBudget());
    return in->spec().get_string_attribute(name);
}

namespace {

// A thread that OpenEXR's or OpenImageIO's pools cannot start (a process limit: ulimit -u)
// throws std::system_error from inside the codec; it becomes the one error type, naming
// the file.
template <class Work>
auto namingThreadFailures(const std::string& path, ErrorKind kind, Work&& work) {
    try {
        return work();
    } catch (const std::system_error& e) {
        throw Error(kind, path + ": cannot start the codec's threads: " + std::string(e.what()));
    }
}

Image readImageUnguarded(const std::string& path, const ReadOptions& opt, FileInfo* info) {
    if (textureContainerOf(path)) return readTextureImage(path, opt, info);
    const size_t budget = opt.maxBytes ? opt.maxBytes : defaultMemoryBudget();
    auto in = openInput(path, budget);
    const OIIO::ImageSpec spec = in->spec();
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw Error(ErrorKind::Input, path + ": empty image (" + std::to_string(spec.width) + "x" +
                                          std::to_string(spec.height) + ", " +
                                          std::to_string(spec.nchannels) + " channels)");
    if (spec.nchannels > 64)
        throw Error(ErrorKind::Input, path + ": " + std::to_string(spec.nchannels) +
                                          " channels (at most 64 supported)");
    if (opt.checkSize) opt.checkSize(spec.width, spec.height);
    checkDecodedBudget(path, spec.width, spec.height, spec.nchannels, budget);
    const double bytes = double(spec.width) * spec.height * spec.nchannels * sizeof(float);
    // The decoder allocates a whole tile at a time: a forged tile size (a 64x64 image with
    // 69094x4616 tiles, found by fuzzing) would make it allocate gigabytes.
    if (spec.tile_width > 0) {
        const double tileBytes = double(spec.tile_width) * std::max(1, spec.tile_height) *
                                 std::max(1, spec.tile_depth) * spec.nchannels * sizeof(float);
        if (tileBytes > std::max(bytes, double(64 << 20)))
            throw Error(ErrorKind::Input,
                        path + ": corrupt header: " + std::to_string(spec.tile_width) + "x" +
                            std::to_string(spec.tile_height) + " tiles for a " +
                            std::to_string(spec.width) + "x" + std::to_string(spec.height) +
                            " image");
    }
    // (The decoder writes every pixel, in parallel: no zero-filling pass first.)
    Image img = Image::uninitialized(spec.width, spec.height, spec.nchannels);
    for (int c = 0; c < spec.nchannels && c < static_cast<int>(spec.channelnames.size()); ++c)
        if (!spec.channelnames[c].empty()) img.channelNames[c] = spec.channelnames[c];
    for (const auto& p : spec.extra_attribs) {
        const std::string name = p.name().string();
        if (carried(name)) img.metadata[name] = p.get_string();
    }
    // Float files are read as they are stored (TypeDesc::UNKNOWN): asked for FLOAT,
    // OpenImageIO decodes into a 64 MB buffer of its own and copies from there.
    const OIIO::TypeDesc as = spec.format == OIIO::TypeDesc::FLOAT && spec.channelformats.empty()
                                  ? OIIO::TypeDesc::UNKNOWN
                                  : OIIO::TypeDesc::FLOAT;
    // The first of the reader's errors: libtiff reports one per strip it could not read.
    auto corrupt = [&](const OIIO::ImageInput& r) {
        const std::string all = r.geterror();
        return Error(ErrorKind::Input, path + ": corrupt or truncated: " +
                                           decoderMessage(all.substr(0, all.find('\n'))));
    };
    const int bands =
        std::string(in->format_name()) == "openexr" && spec.tile_width == 0 && !spec.deep
            ? std::max(1, std::min({resolveThreads(0), 4, spec.height / 128}))
            : 1;
    if (bands > 1) {
        // OpenEXR decompresses one file's chunks on its thread pool, but the calling thread
        // reads and hands them out alone: bands of rows, each read through its own handle
        // on the file, keep both cores busy (0.56 -> 0.51 s for a 4096x2048 float zip file).
        const size_t rowFloats = size_t(spec.width) * spec.nchannels;
        std::atomic<int> rowsRead{0};
        parallelFor(bands, bands, [&](int b) {
            const int y0 = spec.height * b / bands, y1 = spec.height * (b + 1) / bands;
            std::unique_ptr<OIIO::ImageInput> own = b == 0 ? nullptr : openInput(path, budget);
            OIIO::ImageInput& r = b == 0 ? *in : *own;
            const OIIO::ImageSpec& rs = r.spec();
            if (rs.width != spec.width || rs.height != spec.height || rs.x != spec.x ||
                rs.y != spec.y || rs.nchannels != spec.nchannels || rs.format != spec.format ||
                rs.channelformats != spec.channelformats || rs.tile_width != 0)
                throw Error(ErrorKind::Input, path + ": the file changed while it was read");
            // With a progress bar to feed, in steps of 256 rows (a multiple of every EXR
            // compression's line block, so that no block is decompressed twice).
            const int step = opt.progress ? 256 : y1 - y0;
            for (int a = y0; a < y1;) {
                const int b = std::min(y1, opt.progress ? (a / step + 1) * step : y1);
                if (!r.read_scanlines(0, 0, spec.y + a, spec.y + b, spec.z, 0, spec.nchannels, as,
                                      img.pixels.data() + a * rowFloats))
                    throw corrupt(r);
                if (opt.progress) opt.progress(double(rowsRead += b - a) / spec.height);
                a = b;
            }
        });
    } else if (!in->read_image(0, 0, 0, spec.nchannels, as, img.pixels.data(), OIIO::AutoStride,
                               OIIO::AutoStride, OIIO::AutoStride,
                               opt.progress ? reportProgress : nullptr,
                               const_cast<std::function<void(double)>*>(&opt.progress))) {
        throw corrupt(*in);
    }
    // Some decoders fill what a truncated file lacks (libjpeg: grey, libtiff: zeros), say so
    // only through the reader's error, and return success.
    if (in->has_error()) throw corrupt(*in);
    if (info) *info = infoFromSpec(*in, spec);
    return img;
}

}  // namespace

Image readImage(const std::string& path, const ReadOptions& opt, FileInfo* info) {
    return namingThreadFailures(path, ErrorKind::Input,
                                [&] { return readImageUnguarded(path, opt, info); });
}

namespace {
// The pixel types of the formats that hold only some: a request for another would be
// written as one of these without a word.
struct HeldTypes {
    const char* extensions[2];
    std::vector<PixelType> types;
};
const HeldTypes kHeldTypes[] = {
    {{".png", nullptr}, {PixelType::UInt8, PixelType::UInt16}},
    {{".jpg", ".jpeg"}, {PixelType::UInt8}},
    {{".exr", nullptr}, {PixelType::Half, PixelType::Float}},
    {{".hdr", ".rgbe"}, {PixelType::Float}},  // RGBE: a shared exponent, read as float
    {{".pfm", nullptr}, {PixelType::Float}},
};
}  // namespace

void checkOutput(const std::string& path, const WriteOptions& opt) {
    if (path.empty()) throw Error(ErrorKind::Usage, "an output path is empty");
    if (opt.type != PixelType::Auto) {
        const std::string ext = lowerExt(path);
        for (const HeldTypes& h : kHeldTypes) {
            if (ext != h.extensions[0] && (!h.extensions[1] || ext != h.extensions[1])) continue;
            if (std::find(h.types.begin(), h.types.end(), opt.type) != h.types.end()) break;
            std::string names;
            for (PixelType t : h.types)
                names += (names.empty() ? "" : " or ") + std::string(pixelTypeName(t));
            throw Error(ErrorKind::Usage, path + ": a " + ext.substr(1) + " file holds " + names +
                                              " pixels, not " + pixelTypeName(opt.type));
        }
    }
    std::error_code ec;
    // The nearest folder on the way that exists must be a folder (the write makes the rest).
    for (fs::path dir = fs::path(path).parent_path(); !dir.empty(); dir = dir.parent_path()) {
        const fs::file_status st = fs::status(dir, ec);
        if (fs::exists(st)) {
            if (!fs::is_directory(st))
                throw Error(ErrorKind::Output,
                            path + ": " + dir.string() + " is a file, not a folder");
            break;
        }
        if (dir == dir.parent_path()) break;
    }
    if (opt.inputs) {
        const std::string input = opt.inputs->find(path);
        if (!input.empty())
            throw Error(ErrorKind::Usage,
                        path + ": " +
                            (input == path ? std::string("is an input")
                                           : "is the same file as the input " + input) +
                            " of this run; envmap never overwrites its inputs");
    }
    const fs::file_status st = fs::symlink_status(path, ec);
    if (ec || !fs::exists(st)) return;
    if (fs::is_directory(fs::status(path, ec)))
        throw Error(ErrorKind::Output, path + ": is a folder");
    if (!opt.overwrite) throw Error(ErrorKind::Output, path + ": exists", Remedy::Overwrite);
    if (opt.replaceOnlyOwnFiles && !madeByEnvmap(path))
        throw Error(ErrorKind::Output, path + ": exists and was not made by envmap; not replaced",
                    Remedy::Overwrite);
}

bool madeByEnvmap(const std::string& path) {
    if (lowerExt(path) == ".json") {
        // A batch report: an object with its "summary" and its "jobs" (tasks/batch.h).
        std::ifstream f(path);
        const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
        return j.is_object() && j.contains("summary") && j.contains("jobs") && j["jobs"].is_array();
    }
    try {
        if (!readAttribute(path, "envmap:batch_options_hash").empty()) return true;
        const std::string ext = lowerExt(path);
        if (ext == ".hdr" || ext == ".rgbe" || ext == ".pfm" || ext == ".jpg" || ext == ".jpeg" ||
            ext == ".dds") {
            readFileInfo(path);
            return true;
        }
    } catch (const Error&) {
    }
    return false;
}

PixelType resolveOutputType(const std::string& path, const Image& img, const WriteOptions& opt) {
    const std::string ext = lowerExt(path);
    if (ext == ".hdr" || ext == ".rgbe" || ext == ".pfm") return PixelType::Float;
    if (ext == ".jpg" || ext == ".jpeg") return PixelType::UInt8;
    if (opt.type != PixelType::Auto) return opt.type;
    if (ext == ".png") return PixelType::UInt8;
    if (ext == ".exr") {
        if (opt.sourceType == PixelType::Float) return PixelType::Float;
        // Half tops out at 65504: keep float when a value (a bright sun) would overflow.
        for (float v : img.pixels)
            if (std::abs(v) > 65504.0f) return PixelType::Float;
        return PixelType::Half;
    }
    return PixelType::Float;
}

void writeImage(const std::string& path, const Image& img, const WriteOptions& opt) {
    Temp tmp =
        namingThreadFailures(path, ErrorKind::Output, [&] { return writeTemp(path, img, opt); });
    finish(tmp, path, opt);
}

void writeTextFile(const std::string& path, const std::string& content, const WriteOptions& opt) {
    checkOutput(path, opt);
    Temp tmp = beginTemp(path, opt);
    OutputFile f(tmp.path);
    f.write(content.data(), content.size());
    if (const std::string why = f.finish(); !why.empty()) {
        tmp.discard();
        throw Error(ErrorKind::Output, path + ": " + why);
    }
    finish(tmp, path, opt);
}

void writeSideBySide(const std::vector<std::string>& files, const Image& img,
                     const WriteOptions& opt) {
    const int n = img.width / static_cast<int>(files.size());
    // Files are encoded in parallel (EXR compression dominates writing), all with the same
    // pixel type, and renamed into place only when all of them are complete.
    WriteOptions each = opt;
    each.type = resolveOutputType(files[0], img, opt);
    std::vector<Temp> temps(files.size());
    // The progress of all the files: the sum of each one's fraction.
    std::vector<double> done(files.size(), 0.0);
    std::mutex doneLock;
    try {
        parallelFor(static_cast<int>(files.size()), 0, [&](int k) {
            WriteOptions mine = each;
            if (opt.progress)
                mine.progress = [&, k](double f) {
                    std::lock_guard<std::mutex> hold(doneLock);
                    done[k] = f;
                    double sum = 0;
                    for (double d : done) sum += d;
                    opt.progress(sum / files.size());
                };
            temps[k] = namingThreadFailures(files[k], ErrorKind::Output, [&] {
                return writeTemp(files[k], img, mine, k * n, n);
            });
        });
    } catch (...) {
        for (Temp& t : temps)
            if (!t.path.empty()) t.discard();
        throw;
    }
    // Six faces are one output: finished together, then renamed (or handed to the caller's
    // group) together.
    OutputGroup faces;
    WriteOptions each2 = opt;
    each2.group = opt.group ? opt.group : &faces;
    for (size_t k = 0; k < files.size(); ++k) finish(temps[k], files[k], each2);
    if (!opt.group) faces.commit();
}

}  // namespace envmap
