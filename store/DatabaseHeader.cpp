#include "store/DatabaseHeader.hpp"

#include <array>
#include <cstring>
#include <fstream>

namespace jamsweep {

namespace {

std::uint32_t bigEndian32(const unsigned char* p) {
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
           std::uint32_t{p[3]};
}

} // namespace

std::optional<DatabaseHeader> readDatabaseHeader(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::array<unsigned char, 100> h{};
    if (!in.read(reinterpret_cast<char*>(h.data()), h.size())) return std::nullopt;
    DatabaseHeader header;
    header.sqlite = std::memcmp(h.data(), "SQLite format 3", 16) == 0; // with its '\0'
    header.wal = h[18] == 2 && h[19] == 2;
    header.user_version = bigEndian32(&h[60]);
    header.application_id = bigEndian32(&h[68]);
    return header;
}

} // namespace jamsweep
