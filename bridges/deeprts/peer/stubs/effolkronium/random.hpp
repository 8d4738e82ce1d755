// bot-host stub of effolkronium/random for the Deep RTS peer. The original draws its combat
// damage from a std::mt19937 seeded by std::random_device, so no two runs agree. This stub
// draws from a SplitMix64 stream that the runner seeds per game (drts_peer_seed_rolls), and
// bot-host's lockstep module draws the same numbers the same way (src/lockstep.rs):
//   get(int lo, int hi)       = lo + next() % (hi - lo + 1)
//   get(double lo, double hi) = lo + (next() >> 11) * 2^-53 * (hi - lo)
#pragma once
#include <cstdint>
namespace drts_peer {
inline std::uint64_t &roll_state() {
    static std::uint64_t s = 0;
    return s;
}
inline std::uint64_t next_roll() {
    std::uint64_t z = (roll_state() += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}
}  // namespace drts_peer
inline void drts_peer_seed_rolls(std::uint64_t seed) { drts_peer::roll_state() = seed; }
namespace effolkronium {
struct random_static {
    static int get(int lo, int hi) {
        return lo + (int)(drts_peer::next_roll() % (std::uint64_t)(hi - lo + 1));
    }
    static double get(double lo, double hi) {
        return lo + (double)(drts_peer::next_roll() >> 11) * (1.0 / 9007199254740992.0) * (hi - lo);
    }
};
}  // namespace effolkronium
