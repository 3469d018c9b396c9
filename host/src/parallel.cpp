#include "hycol/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace hycol {

unsigned thread_count(unsigned requested, std::uint64_t useful) {
  const unsigned wanted = requested ? requested : std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::max<std::uint64_t>(1, std::min<std::uint64_t>(wanted, useful)));
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

std::mt19937_64 chunk_generator(std::uint64_t seed, std::uint64_t chunk) {
  return std::mt19937_64(splitmix64(seed ^ splitmix64(chunk)));
}

void run_parallel(unsigned threads, const std::function<void(unsigned)>& worker, const std::function<void()>& tick) {
  std::mutex mutex;
  std::condition_variable finished;
  unsigned running = threads;
  std::vector<std::thread> pool;
  for (unsigned i = 0; i < threads; ++i)
    pool.emplace_back([&, i]() {
      worker(i);
      std::lock_guard<std::mutex> lock(mutex);
      if (--running == 0) finished.notify_one();
    });
  {
    // Ticks every 100 ms, but returns as soon as the last worker is done.
    std::unique_lock<std::mutex> lock(mutex);
    while (running > 0) {
      lock.unlock();
      if (tick) tick();
      lock.lock();
      finished.wait_for(lock, std::chrono::milliseconds(100), [&] { return running == 0; });
    }
  }
  for (auto& t : pool) t.join();
}

}  // namespace hycol
