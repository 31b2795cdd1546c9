#include <OpenEXR/openexr.h>
#include <envmap/core/error.h>
#include <envmap/io/detail/input_vetting.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;

namespace envmap::vetting {

std::string decoderMessage(std::string s) {
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s.empty() ? std::string("unknown error") : s;
}

// The first problem OpenEXRCore reports while parsing a header (it reports some, such as an
// attribute whose declared size exceeds the file, without failing the parse).
thread_local std::string tExrProblem;
extern "C" void quietExrError(exr_const_context_t, exr_result_t, const char* msg) {
    if (tExrProblem.empty()) tExrProblem = msg ? msg : "unknown error";
}

// OpenEXR files are vetted with OpenEXR's own header parser (OpenEXRCore) before
// OpenImageIO opens them: its tiled reader allocates a buffer for a whole tile up front,
// so a forged tile size (found by fuzzing: 69094x4616 tiles in a 64x64 image) costs
// gigabytes before any pixel is read.
void vetOpenExrHeader(const std::string& path) {
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.error_handler_fn = quietExrError;
    // Strict parsing fails on what the C++ reader would trust and allocate (a 1.35 GB
    // string attribute in a 615-byte file, found by fuzzing).
    init.flags |= EXR_CONTEXT_FLAG_STRICT_HEADER;
    exr_context_t ctx = nullptr;
    tExrProblem.clear();
    const exr_result_t rv = exr_start_read(&ctx, path.c_str(), &init);
    if (rv != EXR_ERR_SUCCESS || !tExrProblem.empty()) {
        if (ctx) exr_finish(&ctx);
        throw Error(ErrorKind::Input,
                    path + ": corrupt OpenEXR header: " +
                        (tExrProblem.empty() ? std::string(exr_get_default_error_message(rv))
                                             : tExrProblem));
    }
    std::string problem;
    exr_storage_t storage;
    exr_attr_box2i_t dw;
    const exr_attr_chlist_t* channels = nullptr;
    if (exr_get_storage(ctx, 0, &storage) == EXR_ERR_SUCCESS &&
        (storage == EXR_STORAGE_TILED || storage == EXR_STORAGE_DEEP_TILED) &&
        exr_get_data_window(ctx, 0, &dw) == EXR_ERR_SUCCESS &&
        exr_get_channels(ctx, 0, &channels) == EXR_ERR_SUCCESS) {
        uint32_t tx = 0, ty = 0;
        exr_tile_level_mode_t lm;
        exr_tile_round_mode_t rm;
        if (exr_get_tile_descriptor(ctx, 0, &tx, &ty, &lm, &rm) == EXR_ERR_SUCCESS) {
            const double w = double(dw.max.x) - dw.min.x + 1, h = double(dw.max.y) - dw.min.y + 1;
            const double nc = channels ? std::max(1, channels->num_channels) : 1;
            const double tileBytes = double(tx) * ty * nc * sizeof(float);
            if (tileBytes > std::max(w * h * nc * sizeof(float), double(64 << 20)))
                problem = std::to_string(tx) + "x" + std::to_string(ty) + " tiles for a " +
                          std::to_string(static_cast<long long>(w)) + "x" +
                          std::to_string(static_cast<long long>(h)) + " image";
        }
    }
    exr_finish(&ctx);
    if (!problem.empty()) throw Error(ErrorKind::Input, path + ": corrupt header: " + problem);
}

// The OpenImageIO reader for a file, chosen by its first bytes. OpenImageIO's own open()
// falls back to trying every plugin it has when the extension's reader fails, and some of
// those (found by fuzzing) allocate gigabytes on a 575-byte file; envmap reads only the
// formats it documents, recognised by content, so a mislabelled file still works.
const char* readerFor(const std::string& path) {
    unsigned char m[8] = {0};
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return nullptr;
    const size_t n = std::fread(m, 1, sizeof m, f);
    std::fclose(f);
    if (n >= 4 && m[0] == 0x76 && m[1] == 0x2f && m[2] == 0x31 && m[3] == 0x01) return "openexr";
    if (n >= 8 && m[0] == 0x89 && m[1] == 'P' && m[2] == 'N' && m[3] == 'G') return "png";
    if (n >= 2 && m[0] == '#' && m[1] == '?') return "hdr";
    if (n >= 2 && m[0] == 'P' && (m[1] == 'F' || m[1] == 'f')) return "pnm";
    if (n >= 3 && m[0] == 0xFF && m[1] == 0xD8 && m[2] == 0xFF) return "jpeg";
    if (n >= 4 && ((m[0] == 'I' && m[1] == 'I' && m[2] == 42 && m[3] == 0) ||
                   (m[0] == 'M' && m[1] == 'M' && m[2] == 0 && m[3] == 42)))
        return "tiff";
    return nullptr;
}

// libpng allocates a chunk's declared length before reading it; a tEXt chunk declaring
// 1.3 GB in a 575-byte file (found by fuzzing) cost 1.4 GB and 8 s. Chunk lengths are
// checked against the file size first (PNG spec section 5.3: length, type, data, CRC).
void vetPngChunks(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return;
    std::fseek(f, 0, SEEK_END);
    const long size = std::ftell(f);
    long pos = 8;
    std::string problem;
    unsigned char h[8];
    while (pos + 8 <= size) {
        std::fseek(f, pos, SEEK_SET);
        if (std::fread(h, 1, 8, f) != 8) break;
        const unsigned long len =
            (unsigned long)h[0] << 24 | (unsigned long)h[1] << 16 | (unsigned long)h[2] << 8 | h[3];
        const std::string type(reinterpret_cast<const char*>(h + 4), 4);
        if (len > static_cast<unsigned long>(size - pos)) {
            problem = "chunk " + type + " declares " + std::to_string(len) + " bytes in a " +
                      std::to_string(size) + "-byte file";
            break;
        }
        if (type == "IEND") break;
        pos += 12 + static_cast<long>(len);
    }
    std::fclose(f);
    if (!problem.empty()) throw Error(ErrorKind::Input, path + ": corrupt PNG: " + problem);
}

// OpenImageIO 2.4 reads PNG with libpng's default error handler, which prints "libpng
// error: ..." on stderr before OpenImageIO reports the failure. Redirecting the process's
// stderr around a decode is not the library's to do (concurrent decodes in `batch -j`
// restored it out of order and lost error lines), so a PNG is first decoded here, row by
// row into one discarded row, by libpng with handlers that keep the message: a file that
// passes decodes the same way again in OpenImageIO, and one that fails never reaches it.
struct PngProblem {
    char message[256] = {};
};
extern "C" void pngVetError(png_structp png, png_const_charp msg) {
    auto* p = static_cast<PngProblem*>(png_get_error_ptr(png));
    std::snprintf(p->message, sizeof p->message, "%s", msg ? msg : "unknown error");
    png_longjmp(png, 1);
}
extern "C" void pngVetWarning(png_structp, png_const_charp) {}

// Plain C state only between setjmp and the decode: libpng's longjmp skips destructors.
bool decodePng(std::FILE* f, PngProblem* problem) {
    png_structp png =
        png_create_read_struct(PNG_LIBPNG_VER_STRING, problem, pngVetError, pngVetWarning);
    if (!png) return false;
    png_infop info = png_create_info_struct(png);
    // volatile: assigned after setjmp and read after the longjmp back to it (C11 7.13.2.1).
    png_bytep volatile row = nullptr;
    if (!info || setjmp(png_jmpbuf(png))) {
        std::free(row);
        png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
        return false;
    }
    png_init_io(png, f);
    png_read_info(png, info);
    const int passes = png_set_interlace_handling(png);
    png_read_update_info(png, info);
    const png_uint_32 height = png_get_image_height(png, info);
    row = static_cast<png_bytep>(std::malloc(png_get_rowbytes(png, info)));
    if (!row) png_error(png, "out of memory for one row");
    for (int pass = 0; pass < passes; ++pass)
        for (png_uint_32 y = 0; y < height; ++y) png_read_row(png, row, nullptr);
    png_read_end(png, nullptr);
    std::free(row);
    png_destroy_read_struct(&png, &info, nullptr);
    return true;
}

void vetPngData(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return;  // openInput reports it
    PngProblem problem;
    const bool ok = decodePng(f, &problem);
    std::fclose(f);
    if (!ok)
        throw Error(ErrorKind::Input,
                    path + ": corrupt or truncated PNG: " + decoderMessage(problem.message));
}

// The budget for a decoded image: refused from the header's numbers, before any decode.
void checkDecodedBudget(const std::string& path, double width, double height, double channels,
                        size_t budget) {
    const double bytes = width * height * channels * sizeof(float);
    if (bytes > double(budget))
        throw Error(ErrorKind::Input,
                    path + ": " + std::to_string(static_cast<long long>(width)) + "x" +
                        std::to_string(static_cast<long long>(height)) + "x" +
                        std::to_string(static_cast<long long>(channels)) + " needs " +
                        std::to_string(static_cast<long long>(bytes / (1 << 20))) +
                        " MiB as float, over the memory budget of " + std::to_string(budget >> 20) +
                        " MiB",
                    Remedy::MemoryBudget);
}

// A PFM header ("PF" or "Pf", width, height, scale, each separated by white space, then one
// white-space byte and the rows: Paul Debevec's PFM description) checked against the file,
// because OpenImageIO's reader fails on a bad one without saying why.
void vetPfm(const std::string& path, size_t budget) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return;
    std::fseek(f, 0, SEEK_END);
    const long size = std::ftell(f);
    std::fseek(f, 0, SEEK_SET);
    char head[128] = {0};
    const size_t n = std::fread(head, 1, sizeof head - 1, f);
    std::fclose(f);
    auto fail = [&](const std::string& why) {
        throw Error(ErrorKind::Input, path + ": corrupt PFM: " + why);
    };
    size_t k = 2;
    auto field = [&](const char* what) {
        while (k < n && std::isspace(static_cast<unsigned char>(head[k]))) ++k;
        const size_t b = k;
        while (k < n && !std::isspace(static_cast<unsigned char>(head[k]))) ++k;
        if (b == k || k >= n) fail(std::string("the header has no ") + what);
        return std::string(head + b, k - b);
    };
    const int nc = head[1] == 'F' ? 3 : 1;
    const std::string ws = field("width"), hs = field("height"), ss = field("scale");
    char* end = nullptr;
    const double w = std::strtod(ws.c_str(), &end);
    const bool wOk = *end == '\0';
    const double h = std::strtod(hs.c_str(), &end);
    const bool hOk = *end == '\0';
    const double scale = std::strtod(ss.c_str(), &end);
    if (!wOk || !hOk || !(w >= 1) || !(h >= 1) || w != std::floor(w) || h != std::floor(h) ||
        w > 1e6 || h > 1e6)
        fail("width '" + ws.substr(0, 20) + "' and height '" + hs.substr(0, 20) +
             "' are not positive whole numbers");
    if (*end != '\0' || !std::isfinite(scale) || scale == 0)
        fail("scale '" + ss.substr(0, 20) + "' is not a non-zero number");
    checkDecodedBudget(path, w, h, nc, budget);
    const double data = w * h * nc * sizeof(float), available = double(size) - double(k + 1);
    if (data > available)
        fail(std::to_string(static_cast<long long>(w)) + "x" +
             std::to_string(static_cast<long long>(h)) + " needs " +
             std::to_string(static_cast<long long>(data)) + " bytes of pixels; the file has " +
             std::to_string(static_cast<long long>(std::max(0.0, available))));
}

// A PNG's size from its IHDR chunk (PNG spec 11.2.2), so that the budget is checked before
// the vetting decode: a 1.5 MB file may decode to 1.5 GB, which took 10 s to refuse.
void checkPngBudget(const std::string& path, size_t budget) {
    unsigned char h[26] = {0};
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return;
    const size_t n = std::fread(h, 1, sizeof h, f);
    std::fclose(f);
    if (n < sizeof h || std::memcmp(h + 12, "IHDR", 4) != 0)
        throw Error(ErrorKind::Input, path + ": corrupt PNG: no IHDR chunk first");
    auto be32 = [&](int at) {
        return double((uint32_t(h[at]) << 24) | (uint32_t(h[at + 1]) << 16) |
                      (uint32_t(h[at + 2]) << 8) | h[at + 3]);
    };
    const int colourType = h[25];
    const double channels = colourType == 0 ? 1 : colourType == 4 ? 2 : colourType == 6 ? 4 : 3;
    checkDecodedBudget(path, be32(16), be32(20), channels, budget);
}

void vetInput(const std::string& path, const std::string& format, size_t budget) {
    if (format == "openexr") vetOpenExrHeader(path);
    if (format == "png") vetPngChunks(path), checkPngBudget(path, budget), vetPngData(path);
    if (format == "pnm") vetPfm(path, budget);
}

}  // namespace envmap::vetting
