#include <dirent.h>
#include <envmap/core/detail/hash.h>
#include <envmap/core/error.h>
#include <envmap/io/temporary_files.h>
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

namespace fs = std::filesystem;
namespace envmap {

namespace {

constexpr const char* kMarker = ".envmap-tmp-";

std::string hostName() {
    char buf[256] = {};
    if (::gethostname(buf, sizeof buf - 1) != 0 || !buf[0]) return "localhost";
    std::string h(buf);
    for (char& c : h)
        if (c == '/' || c == '.') c = '_';  // one path component; '.' would confuse parsing
    return h;
}

// ".NAME.envmap-tmp-" for `path`. The temporary's name adds about 40 bytes and the host
// name to NAME, and must stay within NAME_MAX (255 bytes on Linux filesystems): a longer
// NAME is cut, on a UTF-8 character boundary, and followed by a hash of the whole name so
// that two long names sharing a beginning keep distinct temporaries.
std::string prefixFor(const fs::path& p) {
    std::string name = p.filename().string();
    const size_t room = 255 - (1 + std::strlen(kMarker) + hostName().size() + 1 + 10 + 1 + 8 +
                               p.extension().string().size());
    if (name.size() > room) {
        size_t cut = room > 17 ? room - 17 : 0;
        while (cut > 0 && (static_cast<unsigned char>(name[cut]) & 0xC0) == 0x80) --cut;
        char hash[18];
        std::snprintf(hash, sizeof hash, "~%016llx", static_cast<unsigned long long>(fnv1a(name)));
        name = name.substr(0, cut) + hash;
    }
    return "." + name + kMarker;
}

}  // namespace

int TemporaryFiles::add(const std::string& p) noexcept {
    if (p.size() >= kMaxPath) return -1;
    for (int k = 0; k < kCapacity; ++k) {
        bool expected = false;
        if (!claimed_[k].compare_exchange_strong(expected, true)) continue;
        std::memcpy(paths_[k], p.c_str(), p.size() + 1);
        ready_[k].store(true);
        return k;
    }
    return -1;
}

void TemporaryFiles::remove(int k) noexcept {
    if (k < 0 || k >= kCapacity) return;
    ready_[k].store(false);
    claimed_[k].store(false);
}

void TemporaryFiles::removeAll() noexcept {
    for (int k = 0; k < kCapacity; ++k)
        if (ready_[k].load()) ::unlink(paths_[k]);
}

bool isTemporaryName(const std::string& name) {
    return name.size() > 1 && name[0] == '.' && name.find(kMarker) != std::string::npos;
}

std::string reserveTemporaryName(const std::string& path) {
    const fs::path p(path);
    const std::string stem = prefixFor(p) + hostName() + "-" + std::to_string(::getpid()) + "-";
    std::random_device rd;
    for (int attempt = 0; attempt < 16; ++attempt) {
        char hex[9];
        std::snprintf(hex, sizeof hex, "%08x", static_cast<unsigned>(rd()));
        const std::string tmp = (p.parent_path() / (stem + hex + p.extension().string())).string();
        const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
        if (fd >= 0) {
            ::close(fd);
            return tmp;
        }
        if (errno != EEXIST)
            throw Error(ErrorKind::Output, path + ": cannot write: " + std::strerror(errno));
    }
    throw Error(ErrorKind::Output, path + ": cannot reserve a temporary name");
}

std::vector<std::string> removeStaleTemporaries(const std::string& path) {
    std::vector<std::string> removed;
    const fs::path p(path);
    const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
    const std::string prefix = prefixFor(p) + hostName() + "-";
    const std::string ext = p.extension().string();
    // readdir with a prefix test on the raw name: every write pays this scan, and in a
    // folder of 10000 files std::filesystem's iterator (a path object per entry) took
    // 5.4 ms per scan, this 2.6 ms (the directory read itself is most of it).
    DIR* d = ::opendir(dir.c_str());
    if (!d) return removed;
    while (const dirent* e = ::readdir(d)) {
        if (std::strncmp(e->d_name, prefix.c_str(), prefix.size()) != 0) continue;
        const std::string name = e->d_name;
        if (name.size() < prefix.size() + ext.size() ||
            name.compare(name.size() - ext.size(), ext.size(), ext) != 0)
            continue;
        // PID-XXXXXXXX between the prefix and the extension.
        const std::string rest =
            name.substr(prefix.size(), name.size() - prefix.size() - ext.size());
        const size_t dash = rest.find('-');
        if (dash == std::string::npos || dash == 0 || rest.size() != dash + 9) continue;
        long pid = 0;
        try {
            size_t used = 0;
            pid = std::stol(rest.substr(0, dash), &used);
            if (used != dash) continue;
        } catch (...) {
            continue;
        }
        if (pid <= 0 || pid == ::getpid()) continue;
        // kill(pid, 0) fails with ESRCH only when no such process exists (EPERM: it exists
        // but is someone else's). A recycled PID keeps a stale file: harmless, and rare.
        if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
        const fs::path path = dir / name;
        std::error_code rm;
        if (fs::remove(path, rm)) removed.push_back(path.string());
    }
    ::closedir(d);
    return removed;
}

}  // namespace envmap
