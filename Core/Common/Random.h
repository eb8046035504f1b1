// Deterministic random numbers.
//
// std::uniform_real_distribution is not specified bit-for-bit by the C++
// standard, so results could differ between standard libraries. The engine
// (std::mt19937_64) is fully specified; we derive doubles from its bits here
// so that the same seed gives the same sites everywhere.
#ifndef CVT_COMMON_RANDOM_H
#define CVT_COMMON_RANDOM_H

#include <cstdint>
#include <random>

namespace cvt
{

class RandomGenerator
{
public:
  explicit RandomGenerator(std::uint64_t seed) : Engine(seed) {}

  /// Uniform double in [0, 1), 53 random bits.
  double uniform() { return static_cast<double>(Engine() >> 11) * 0x1.0p-53; }

  /// Uniform double in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }

  /// Uniform integer in [0, n), n > 0 (rejection, no modulo bias).
  std::uint64_t index(std::uint64_t n)
  {
    const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
    std::uint64_t r;
    do
    {
      r = Engine();
    } while (r >= limit);
    return r % n;
  }

private:
  std::mt19937_64 Engine;
};

} // namespace cvt

#endif
