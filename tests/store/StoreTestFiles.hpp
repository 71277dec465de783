#pragma once
// Files for the store tests: a fresh directory per test, a file's bytes (to show that a read-only
// access or a refusal left it as it was) and a database's schema as text (to compare two).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "store/Database.hpp"

namespace jamsweep::test {

inline std::filesystem::path freshStoreDir(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("jamsweep-store-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

inline std::string readBytes(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

inline std::string schemaText(sql::Database& d) {
    auto st = d.prepare("SELECT type || ' ' || name || ': ' || coalesce(sql, '') FROM "
                        "sqlite_master ORDER BY type, name");
    std::string out;
    while (st.step())
        out += st.getText(0) + "\n";
    return out;
}

} // namespace jamsweep::test
