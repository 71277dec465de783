#pragma once
// Runs the built jamsweep binary as a user would, capturing its output and exit code.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace jamsweep::test {

struct Outcome {
    int exit_code = -1;
    std::string out; // stdout and stderr together
};

// The binary under test: the build's jamsweep, or $JAMSWEEP_TEST_BINARY (CTest's nompi.CliTests
// runs these tests against the front end built without the MPI backend).
inline std::string jamsweepBinary() {
    const char* b = std::getenv("JAMSWEEP_TEST_BINARY");
    return b && *b ? std::string(b) : std::string(JAMSWEEP_BINARY);
}

// Whether that binary has the MPI backend: the build's has it with JAMSWEEP_TEST_HAVE_MPI, unless
// $JAMSWEEP_TEST_WITHOUT_MPI says the binary under test lacks it.
inline bool binaryHasMpi() {
    const char* without = std::getenv("JAMSWEEP_TEST_WITHOUT_MPI");
    if (without && std::string(without) == "1") return false;
#ifdef JAMSWEEP_TEST_HAVE_MPI
    return true;
#else
    return false;
#endif
}

// Runs a shell command line, its stderr with its stdout.
inline Outcome runCommand(const std::string& command) {
    const std::string cmd = command + " 2>&1";
    Outcome o;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return o;
    std::array<char, 4096> buf{};
    while (std::fgets(buf.data(), buf.size(), p))
        o.out += buf.data();
    const int status = pclose(p);
    o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return o;
}

inline Outcome runJamsweep(const std::string& args) {
    return runCommand(jamsweepBinary() + " " + args);
}

// A new empty directory <tmp>/jamsweep-<prefix>-<name>-<pid>.
inline std::filesystem::path freshDir(const std::string& prefix, const std::string& name) {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() /
        ("jamsweep-" + prefix + "-" + name + "-" + std::to_string(getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    return d;
}

inline std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

inline int lineCount(const std::string& s) {
    int n = 0;
    for (char c : s)
        n += c == '\n';
    return n;
}

} // namespace jamsweep::test
