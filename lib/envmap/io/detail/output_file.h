// The bytes of one output file, every write checked. Encoders report some failures of the
// file under them and not others: OpenImageIO 2.4's PNG writer, for one, returns success on
// a full disk, leaving a truncated file that would be renamed over a good one. Every encoder
// envmap uses therefore writes through this proxy (OpenImageIO's IOProxy, which all of its writers
// for envmap's formats accept), which keeps the first error that write(2), pwrite(2) or close(2)
// returned; the caller asks for it before renaming the temporary into place.
//
// What is checked is what the kernel reports, at every write and at the close. A power
// loss after the rename is not covered: that would need an fsync per file (0.28 s for a
// 75 MB output on the project's VM, against 0.07 s without), which envmap does not pay.
#pragma once

#include <OpenImageIO/filesystem.h>

#include <mutex>
#include <string>
#include <vector>

namespace envmap {

class OutputFile final : public OIIO::Filesystem::IOProxy {
  public:
    // Opens `path` for writing (truncating it); on failure error() says why.
    explicit OutputFile(const std::string& path);
    ~OutputFile() override;
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    const char* proxytype() const override { return "envmap-output"; }
    void close() override;
    bool opened() const override { return fd_ >= 0; }
    int64_t tell() override;
    bool seek(int64_t offset) override;
    size_t read(void* buf, size_t size) override;
    size_t write(const void* buf, size_t size) override;
    size_t pread(void* buf, size_t size, int64_t offset) override;
    size_t pwrite(const void* buf, size_t size, int64_t offset) override;
    size_t size() const override;
    void flush() const override;

    // Writes the buffer out and closes the file; returns the first error of the file's
    // life ("" when every byte reached the kernel and the close succeeded).
    std::string finish();
    // The first error so far ("" when none).
    std::string failure() const;

  private:
    bool flushLocked() const;  // mutex_ held
    void fail(const char* what, int err) const;
    bool writeAll(const char* p, size_t n, int64_t at) const;

    int fd_ = -1;
    int64_t pos_ = 0;
    // Sequential writes are gathered: encoders write headers and CRCs a few bytes at a time.
    mutable std::vector<char> buffer_;
    mutable int64_t bufferStart_ = 0;
    mutable std::string error_;
    mutable std::mutex mutex_;
};

}  // namespace envmap
