// The pieces shared by the host's parallel, seeded jobs (triage, surface
// sampling): thread count, per-chunk seeds, uniform numbers that are the same
// on every standard library, and a worker pool with a progress tick.
#pragma once

#include <cstdint>
#include <functional>
#include <random>

namespace hycol {

// `requested` threads, or one per core when 0; never more than `useful`, never 0.
unsigned thread_count(unsigned requested, std::uint64_t useful);

// SplitMix64: decorrelated generator seeds from (seed, chunk).
std::uint64_t splitmix64(std::uint64_t x);
std::mt19937_64 chunk_generator(std::uint64_t seed, std::uint64_t chunk);

// Uniform in [0, 1) from 53 random bits (std::uniform_real_distribution is
// implementation-defined; this is not).
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

// Runs worker(0) ... worker(threads - 1) on their own threads and calls tick()
// on this thread about every 100 ms until they are all done. Workers report
// their own failures (they must not throw).
void run_parallel(unsigned threads, const std::function<void(unsigned)>& worker, const std::function<void()>& tick);

}  // namespace hycol
