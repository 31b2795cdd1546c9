#include <envmap/io/detail/output_file.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace envmap {

namespace {
constexpr size_t kBufferBytes = size_t(1) << 20;
}

OutputFile::OutputFile(const std::string& path) : IOProxy(path, IOProxy::Write) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) fail("cannot write", errno);
    buffer_.reserve(kBufferBytes);
}

OutputFile::~OutputFile() {
    if (fd_ >= 0) ::close(fd_);
}

void OutputFile::fail(const char* what, int err) const {
    if (error_.empty()) error_ = std::string(what) + ": " + std::strerror(err);
}

bool OutputFile::writeAll(const char* p, size_t n, int64_t at) const {
    while (n > 0) {
        const ssize_t w = ::pwrite(fd_, p, n, at);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
            fail("write failed", w < 0 ? errno : ENOSPC);
            return false;
        }
        p += w;
        n -= static_cast<size_t>(w);
        at += w;
    }
    return true;
}

bool OutputFile::flushLocked() const {
    if (buffer_.empty()) return error_.empty();
    const bool ok =
        fd_ >= 0 && error_.empty() && writeAll(buffer_.data(), buffer_.size(), bufferStart_);
    buffer_.clear();
    return ok;
}

void OutputFile::flush() const {
    std::lock_guard<std::mutex> lock(mutex_);
    flushLocked();
}

void OutputFile::close() {
    finish();
}

std::string OutputFile::finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fd_ >= 0) {
        flushLocked();
        // close(2) is where network filesystems report deferred write errors.
        if (::close(fd_) != 0) fail("write failed at close", errno);
        fd_ = -1;
        m_mode = Closed;
    }
    return error_;
}

std::string OutputFile::failure() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
}

int64_t OutputFile::tell() {
    std::lock_guard<std::mutex> lock(mutex_);
    return pos_;
}

bool OutputFile::seek(int64_t offset) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (offset < 0) return false;
    pos_ = offset;
    return true;
}

size_t OutputFile::write(const void* buf, size_t n) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fd_ < 0 || !error_.empty()) return 0;
    const char* p = static_cast<const char*>(buf);
    const bool contiguous = pos_ == bufferStart_ + static_cast<int64_t>(buffer_.size());
    if (!contiguous || buffer_.size() + n > kBufferBytes)
        if (!flushLocked()) return 0;
    if (buffer_.empty()) bufferStart_ = pos_;
    if (n >= kBufferBytes) {
        if (!writeAll(p, n, pos_)) return 0;
    } else {
        buffer_.insert(buffer_.end(), p, p + n);
    }
    pos_ += static_cast<int64_t>(n);
    return n;
}

size_t OutputFile::pwrite(const void* buf, size_t n, int64_t offset) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fd_ < 0 || !flushLocked()) return 0;
    return writeAll(static_cast<const char*>(buf), n, offset) ? n : 0;
}

size_t OutputFile::pread(void* buf, size_t n, int64_t offset) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (fd_ < 0 || !flushLocked()) return 0;
    size_t got = 0;
    char* p = static_cast<char*>(buf);
    while (got < n) {
        const ssize_t r = ::pread(fd_, p + got, n - got, offset + static_cast<int64_t>(got));
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) break;
        got += static_cast<size_t>(r);
    }
    return got;
}

size_t OutputFile::read(void* buf, size_t n) {
    const int64_t at = tell();
    const size_t got = pread(buf, n, at);
    std::lock_guard<std::mutex> lock(mutex_);
    pos_ = at + static_cast<int64_t>(got);
    return got;
}

size_t OutputFile::size() const {
    std::lock_guard<std::mutex> lock(mutex_);
    struct stat st {};
    const int64_t onDisk = fd_ >= 0 && ::fstat(fd_, &st) == 0 ? st.st_size : 0;
    return static_cast<size_t>(
        std::max(onDisk, bufferStart_ + static_cast<int64_t>(buffer_.size())));
}

}  // namespace envmap
