#include "graph/atomic_file.h"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <unistd.h>

namespace soma::graph {

namespace fs = std::filesystem;

fs::path uniqueTempName(const fs::path& dir, const std::string& stem) {
    static std::atomic<unsigned long> counter{0};
    return dir / (stem + "." + std::to_string(::getpid()) + "." + std::to_string(counter++) + ".tmp");
}

void syncToDisk(const fs::path& path) {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw std::runtime_error(path.string() + ": cannot open to sync: " + std::strerror(errno));
    int rc = ::fsync(fd);
    ::close(fd);
    if (rc != 0) throw std::runtime_error(path.string() + ": fsync failed: " + std::strerror(errno));
}

void writeFileAtomically(const fs::path& path, const std::string& content) {
    fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
    fs::create_directories(dir);
    fs::path temp = uniqueTempName(dir, path.filename().string());
    std::FILE* file = std::fopen(temp.c_str(), "wb");
    if (!file) throw std::runtime_error(temp.string() + ": cannot create: " + std::strerror(errno));
    bool ok = std::fwrite(content.data(), 1, content.size(), file) == content.size();
    ok = std::fflush(file) == 0 && ok;
    ok = ::fsync(::fileno(file)) == 0 && ok;
    ok = std::fclose(file) == 0 && ok;
    std::error_code ec;
    if (ok) fs::rename(temp, path, ec);
    if (!ok || ec) {
        fs::remove(temp, ec);
        throw std::runtime_error(path.string() + ": write failed: " + std::strerror(errno));
    }
}

} // namespace soma::graph
