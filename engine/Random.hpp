#pragma once
// A small, portable random generator (xoshiro256**, seeded by splitmix64), so that a seed gives
// the same packing with every compiler and standard library.
#include <array>
#include <cstdint>

namespace jamsweep {

class Random {
public:
    explicit Random(std::uint64_t seed) {
        for (auto& word : m_s) {
            seed += 0x9e3779b97f4a7c15ULL;
            std::uint64_t z = seed;
            z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
            z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
            word = z ^ (z >> 31);
        }
    }

    std::uint64_t next() noexcept {
        const std::uint64_t result = rotl(m_s[1] * 5, 7) * 9;
        const std::uint64_t t = m_s[1] << 17;
        m_s[2] ^= m_s[0], m_s[3] ^= m_s[1], m_s[1] ^= m_s[2], m_s[0] ^= m_s[3];
        m_s[2] ^= t;
        m_s[3] = rotl(m_s[3], 45);
        return result;
    }

    // Uniform in [0, 1) with 53 random bits.
    double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

    const std::array<std::uint64_t, 4>& state() const noexcept { return m_s; }
    void setState(const std::array<std::uint64_t, 4>& s) noexcept { m_s = s; }

private:
    static std::uint64_t rotl(std::uint64_t x, int k) noexcept {
        return (x << k) | (x >> (64 - k));
    }
    std::array<std::uint64_t, 4> m_s{};
};

} // namespace jamsweep
