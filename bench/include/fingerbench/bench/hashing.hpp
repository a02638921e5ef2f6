#pragma once
// Stable 64-bit hashing and seed mixing: FNV-1a for identities (trial ids, plan hashes) and
// splitmix64 for deriving independent seeds. Both are fully specified here, so ids and seeds are
// the same on every platform and library version.
#include <cstdint>
#include <string>
#include <string_view>

namespace fingerbench::bench {

inline constexpr std::uint64_t kFnvOffsetBasis = 14695981039346656037ULL;

constexpr std::uint64_t fnv1a64(std::string_view bytes, std::uint64_t hash = kFnvOffsetBasis) {
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ULL;
  }
  return hash;
}

// One step of splitmix64 (Steele, Lea & Flood 2014) as a pure function of its input.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A seed for stream `stream`, element `index`, derived from a sweep seed; distinct streams give
// unrelated sequences.
constexpr std::uint64_t derive_seed(std::uint64_t sweep_seed, std::uint64_t stream,
                                    std::uint64_t index) {
  return splitmix64(splitmix64(splitmix64(sweep_seed) ^ stream) ^ index);
}

// 16 lower-case hex digits.
std::string to_hex(std::uint64_t value);

}  // namespace fingerbench::bench
