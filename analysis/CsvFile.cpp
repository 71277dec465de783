#include "analysis/CsvFile.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include "engine/Error.hpp"

namespace jamsweep::analysis {

std::string formatFull(double v) {
    if (!std::isfinite(v)) return "";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return buf;
}

void writeFileAtomically(const std::filesystem::path& path, const std::string& text) {
    const std::filesystem::path tmp =
        path.string() + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
    {
        errno = 0;
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        const int open_errno = out ? 0 : errno; // why it did not open: a read-only directory, say
        out << text;
        out.flush();
        if (!out) {
            const int why = open_errno ? open_errno : errno;
            std::error_code ec;
            std::filesystem::remove(tmp, ec);
            throw Error(ErrorCode::Storage,
                        path.string() + ": cannot write" +
                            (why ? " (" + std::string(std::strerror(why)) + ")" : std::string()));
        }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw Error(ErrorCode::Storage, path.string() + ": cannot write (" + ec.message() + ")");
    }
}

CsvFile::CsvFile(std::filesystem::path path, const std::vector<std::string>& header)
    : m_path(std::move(path)) {
    for (const std::string& h : header)
        add(h);
    endRow();
}

CsvFile& CsvFile::add(double v) {
    return add(formatFull(v));
}

CsvFile& CsvFile::add(const std::string& text) {
    std::string cell = text;
    if (cell.find_first_of(",\"\n") != std::string::npos) {
        std::string q = "\"";
        for (char c : cell)
            q += c == '"' ? std::string("\"\"") : std::string(1, c);
        cell = q + "\"";
    }
    m_row += (m_cells == 0 ? "" : ",") + cell;
    ++m_cells;
    return *this;
}

CsvFile& CsvFile::addEmpty() {
    return add(std::string());
}

void CsvFile::endRow() {
    m_text += m_row + "\n";
    m_row.clear();
    m_cells = 0;
}

std::filesystem::path CsvFile::commit() {
    writeFileAtomically(m_path, m_text);
    return m_path;
}

} // namespace jamsweep::analysis
