#pragma once
// Columns of text tables padded by characters, not bytes: printf's %-20s counts the two bytes of
// "±" or "σ" in UTF-8 as two columns and misaligns the rows that hold one.
#include <cstddef>
#include <string>

namespace jamsweep::cli {

// Characters of UTF-8 text (bytes that are not continuation bytes).
inline std::size_t displayWidth(const std::string& text) {
    std::size_t shown = 0;
    for (unsigned char c : text)
        shown += (c & 0xC0) != 0x80 ? 1 : 0;
    return shown;
}

// `text` left-aligned in `width` columns (at least `min_gap` spaces after it).
inline std::string padded(const std::string& text, std::size_t width, std::size_t min_gap = 0) {
    const std::size_t shown = displayWidth(text);
    return text + std::string(width > shown + min_gap ? width - shown : min_gap, ' ');
}

} // namespace jamsweep::cli
