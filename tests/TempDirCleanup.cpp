// Linked into every test binary: once the binary's tests have run, it removes the directories they
// made under the temporary directory (the helpers name them jamsweep-<...>-<pid>), unless a test
// failed, when it keeps them for the post-mortem as kept-jamsweep-<...>-<pid> (a name no later
// test process that draws the same pid removes) and says where. Without it each run of the suite
// left about 1000 directories behind (2.5 GB in /tmp after a week of sessions).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace {

namespace fs = std::filesystem;

class TempDirCleanup : public ::testing::Environment {
public:
    void TearDown() override {
        const std::string suffix = "-" + std::to_string(::getpid());
        std::error_code ec;
        std::vector<fs::path> ours;
        for (fs::directory_iterator it(fs::temp_directory_path(ec), ec), end; !ec && it != end;
             it.increment(ec)) {
            const std::string name = it->path().filename().string();
            if (name.rfind("jamsweep-", 0) == 0 && name.size() > suffix.size() &&
                name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
                ours.push_back(it->path());
        }
        const bool passed = ::testing::UnitTest::GetInstance()->Passed();
        for (const fs::path& p : ours) {
            if (passed) {
                fs::remove_all(p, ec);
                continue;
            }
            const fs::path kept = p.parent_path() / ("kept-" + p.filename().string());
            fs::remove_all(kept, ec);
            fs::rename(p, kept, ec);
            std::fprintf(stderr, "kept %s\n", (ec ? p : kept).string().c_str());
        }
    }
};

// gtest_main runs the tests; this registers the environment before it does. The environment is
// gtest's to delete.
const ::testing::Environment* const kRegistered =
    ::testing::AddGlobalTestEnvironment(new TempDirCleanup);

} // namespace
