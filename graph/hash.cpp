#include "graph/hash.h"

#include <xxhash.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

namespace soma::graph {

std::string Hash128::hex() const {
    char text[33];
    std::snprintf(text, sizeof text, "%016llx%016llx", static_cast<unsigned long long>(high),
                  static_cast<unsigned long long>(low));
    return text;
}

bool Hash128::fromHex(std::string_view text, Hash128& out) {
    if (text.size() != 32) return false;
    auto parse = [](std::string_view part, std::uint64_t& value) {
        value = 0;
        for (char c : part) {
            int digit = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
            if (digit < 0) return false;
            value = value << 4 | static_cast<std::uint64_t>(digit);
        }
        return true;
    };
    return parse(text.substr(0, 16), out.high) && parse(text.substr(16), out.low);
}

Hasher::Hasher() : state_(XXH3_createState()) {
    if (!state_) throw std::bad_alloc();
    XXH3_128bits_reset(static_cast<XXH3_state_t*>(state_));
}

Hasher::~Hasher() { XXH3_freeState(static_cast<XXH3_state_t*>(state_)); }

Hasher& Hasher::bytes(const void* data, std::size_t size) {
    XXH3_128bits_update(static_cast<XXH3_state_t*>(state_), data, size);
    return *this;
}

Hasher& Hasher::field(std::uint64_t value) { return bytes(&value, sizeof value); }

Hasher& Hasher::field(std::string_view text) {
    field(static_cast<std::uint64_t>(text.size()));
    return bytes(text.data(), text.size());
}

Hasher& Hasher::field(const Hash128& value) { return field(value.high).field(value.low); }

Hash128 Hasher::digest() const {
    XXH128_hash_t h = XXH3_128bits_digest(static_cast<XXH3_state_t*>(state_));
    return {h.high64, h.low64};
}

Hash128 hashBytes(const void* data, std::size_t size) {
    XXH128_hash_t h = XXH3_128bits(data, size);
    return {h.high64, h.low64};
}

Hash128 hashFile(const std::filesystem::path& path) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!file) throw std::runtime_error(path.string() + ": cannot open for hashing");
    Hasher hasher;
    std::vector<char> buffer(1 << 20);
    while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), file.get())) hasher.bytes(buffer.data(), n);
    if (std::ferror(file.get())) throw std::runtime_error(path.string() + ": read error while hashing");
    return hasher.digest();
}

} // namespace soma::graph
