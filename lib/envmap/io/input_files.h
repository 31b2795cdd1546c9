// The files a run reads, which none of its outputs may replace. A path names an input when
// it is the same file: the same path once symlinks are resolved, or the same inode (a hard
// link, or a symlink anywhere on the way). Writes consult it through WriteOptions::inputs
// (image_io.h), so one rule guards every file envmap writes, with or without overwrite.
#pragma once

#include <sys/types.h>

#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace envmap {

class InputFiles {
  public:
    // Records `path`: a file, or a {face} / {half} pattern (every file it may name, the
    // alternative face names readCubeFaces accepts included). A path that does not exist
    // yet is recorded by name.
    void add(const std::string& path);
    void add(const std::vector<std::string>& paths);

    // The recorded input that `output` would replace, or "" when it is none of them.
    std::string find(const std::string& output) const;

    bool empty() const { return byName_.empty(); }

  private:
    void addOne(const std::string& path);
    // Canonical name -> the path as given; (device, inode) -> the path as given.
    std::unordered_map<std::string, std::string> byName_;
    std::map<std::pair<dev_t, ino_t>, std::string> byInode_;
};

}  // namespace envmap
