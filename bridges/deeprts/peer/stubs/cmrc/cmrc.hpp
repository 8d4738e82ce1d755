// bot-host stub of CMakeRC for the Deep RTS peer. The original embeds its assets in the
// binary; this stub reads them from disk instead: `assets/NAME` is the file NAME under the
// folder in $DRTS_PEER_ASSETS (build.sh copies tile_properties.json there), and a map name
// that is an absolute path (`assets/maps//abs/path.json`) is that file.
#pragma once
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
namespace cmrc {
class file {
  public:
    explicit file(std::string data) : data_(std::move(data)) {}
    const char *begin() const { return data_.data(); }
    std::size_t size() const { return data_.size(); }

  private:
    std::string data_;
};
class embedded_filesystem {
  public:
    file open(const std::string &name) const {
        std::string path;
        const std::string maps = "assets/maps/";
        if (name.compare(0, maps.size(), maps) == 0 && name.size() > maps.size() &&
            name[maps.size()] == '/') {
            path = name.substr(maps.size());
        } else {
            const char *dir = std::getenv("DRTS_PEER_ASSETS");
            if (!dir) throw std::runtime_error("DRTS_PEER_ASSETS is not set");
            path = std::string(dir) + "/" + name.substr(std::string("assets/").size());
        }
        std::ifstream in(path, std::ios::binary);
        if (!in) throw std::runtime_error("cannot open " + path);
        std::stringstream ss;
        ss << in.rdbuf();
        return file(ss.str());
    }
};
}  // namespace cmrc
#define CMRC_DECLARE(ns)                                                                     \
    namespace cmrc {                                                                         \
    namespace ns {                                                                           \
    inline embedded_filesystem get_filesystem() { return embedded_filesystem(); }            \
    }                                                                                        \
    }
