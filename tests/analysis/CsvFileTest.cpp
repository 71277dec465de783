// A file the report cannot write is a storage error that says why, and leaves nothing behind.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "analysis/CsvFile.hpp"
#include "engine/Error.hpp"

using namespace jamsweep;
namespace fs = std::filesystem;

TEST(CsvFile, AFileThatCannotBeWrittenSaysWhy) {
    const fs::path dir =
        fs::temp_directory_path() / ("jamsweep-csvfile-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    // Its directory does not exist: the reason is the system's, not only "cannot write".
    try {
        analysis::writeFileAtomically(dir / "missing" / "x.csv", "a,b\n");
        ADD_FAILURE() << "written into a directory that does not exist";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::Storage);
        EXPECT_NE(std::string(e.what()).find("x.csv: cannot write (No such file or directory)"),
                  std::string::npos)
            << e.what();
    }
    analysis::writeFileAtomically(dir / "x.csv", "a,b\n");
    EXPECT_EQ(fs::file_size(dir / "x.csv"), 4u);
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir))
        ++files;
    EXPECT_EQ(files, 1u) << "no temporary file left beside it";
    fs::remove_all(dir);
}
