#pragma once
// Files for the store tests: a fresh directory per test, a task to store, a file's bytes (to show
// that a read-only access or a refusal left it as it was) and a database's schema as text (to
// compare two).
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "store/Database.hpp"
#include "store/ResultStore.hpp"

namespace jamsweep::test {

inline std::filesystem::path freshStoreDir(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                      ("jamsweep-store-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// The names in a directory, sorted: to show that nothing was created beside a file.
inline std::vector<std::string> directoryNames(const std::filesystem::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(dir))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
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

// A constant-volume task of key `key` (hash "h" + key, run file <hash>.h5) at (nu, gamma).
inline TaskSpec taskSpec(const std::string& key, double nu, double gamma) {
    TaskSpec s;
    s.key = key;
    s.hash = "h" + key;
    s.config.nu = nu;
    s.config.shear_rate = gamma;
    s.config.dt = 0.05;
    s.cost = 1e6;
    s.run_file = s.hash + ".h5";
    return s;
}

} // namespace jamsweep::test
