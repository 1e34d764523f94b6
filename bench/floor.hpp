// The arithmetic floor of a benchmark's call: the bytes it must move and the arithmetic it must
// do, turned into time by this machine's rates, measured in the same process (a roofline:
// Williams, Waterman & Patterson 2009, "Roofline: an insightful visual performance model").
//
//   floor = max(bytes / bandwidth(footprint), ops / peak)
//
// * ops: multiplies, adds and multiply-adds, one each (the floating-point pipes of the machines
//   ALM runs on issue any of them at the rate of a multiply-add); divisions, square roots and
//   transcendental functions are not counted, so the floor is below what they cost.
// * peak: the measured rate of independent 4-wide double multiply-adds (AVX2 + FMA where the CPU
//   has them, else 2-wide SSE2 multiplies and adds), all operands in registers.
// * bandwidth: the measured rate of a vectorised sum over a buffer of `footprint` bytes, read
//   over and over — the cache level a benchmark's working set of that size lives in. A floor
//   reads its bytes at that rate once.
//
// What each call must move and do is counted by the benchmark from the model it runs on (see
// lwpr_bench.cpp and ssgp_bench.cpp); it is a floor for the algorithm as specified, not for any
// other (an index over LWPR's centres, say, would read fewer of them).
#pragma once

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <map>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace alm::bench {

struct Work {
  double bytes = 0;      ///< read plus written, per call
  double ops = 0;        ///< multiplies, adds, multiply-adds, per call
  double footprint = 0;  ///< the bytes the calls of the stream touch over its pass (the working set)
  Work& operator+=(const Work& o) {
    bytes += o.bytes;
    ops += o.ops;
    return *this;
  }
};

namespace detail {

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

#if defined(__x86_64__)
__attribute__((target("avx2,fma"))) inline double fma_rate_avx2() {
  // 12 independent chains: enough to cover the multiply-add latency on two pipes
  __m256d a[12];
  for (int i = 0; i < 12; ++i) a[i] = _mm256_set1_pd(1.0 + 1e-9 * i);
  const __m256d m = _mm256_set1_pd(0.999999999), c = _mm256_set1_pd(1e-10);
  const long n = 4'000'000;
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < n; ++k)
    for (int i = 0; i < 12; ++i) a[i] = _mm256_fmadd_pd(a[i], m, c);
  const double t = seconds_since(t0);
  __m256d s = a[0];
  for (int i = 1; i < 12; ++i) s = _mm256_add_pd(s, a[i]);
  volatile double sink = _mm256_cvtsd_f64(s);
  (void)sink;
  return 4.0 * 12.0 * static_cast<double>(n) / t;
}

__attribute__((target("avx2"))) inline double read_rate_avx2(const double* p, std::size_t n, long reps) {
  __m256d s0 = _mm256_setzero_pd(), s1 = s0, s2 = s0, s3 = s0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long r = 0; r < reps; ++r) {
    std::size_t i = 0;
    for (; i + 16 <= n; i += 16) {
      s0 = _mm256_add_pd(s0, _mm256_loadu_pd(p + i));
      s1 = _mm256_add_pd(s1, _mm256_loadu_pd(p + i + 4));
      s2 = _mm256_add_pd(s2, _mm256_loadu_pd(p + i + 8));
      s3 = _mm256_add_pd(s3, _mm256_loadu_pd(p + i + 12));
    }
  }
  const double t = seconds_since(t0);
  volatile double sink = _mm256_cvtsd_f64(_mm256_add_pd(_mm256_add_pd(s0, s1), _mm256_add_pd(s2, s3)));
  (void)sink;
  return 8.0 * static_cast<double>(n / 16 * 16) * static_cast<double>(reps) / t;
}
#endif

inline double fma_rate_generic() {
  double a[8];
  for (int i = 0; i < 8; ++i) a[i] = 1.0 + 1e-9 * i;
  const long n = 20'000'000;
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < n; ++k)
    for (int i = 0; i < 8; ++i) a[i] = a[i] * 0.999999999 + 1e-10;
  const double t = seconds_since(t0);
  volatile double sink = a[0] + a[7];
  (void)sink;
  return 2.0 * 8.0 * static_cast<double>(n) / t;
}

inline double read_rate_generic(const double* p, std::size_t n, long reps) {
  double s[8] = {};
  const auto t0 = std::chrono::steady_clock::now();
  for (long r = 0; r < reps; ++r)
    for (std::size_t i = 0; i + 8 <= n; i += 8)
      for (int j = 0; j < 8; ++j) s[j] += p[i + static_cast<std::size_t>(j)];
  const double t = seconds_since(t0);
  volatile double sink = s[0] + s[7];
  (void)sink;
  return 8.0 * static_cast<double>(n / 8 * 8) * static_cast<double>(reps) / t;
}

inline bool has_avx2() {
#if defined(__x86_64__)
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

}  // namespace detail

/// Multiply-adds per second: the best of five measurements.
inline double peak_ops() {
  static const double v = [] {
    double best = 0;
    for (int k = 0; k < 5; ++k) {
#if defined(__x86_64__)
      const double r = detail::has_avx2() ? detail::fma_rate_avx2() : detail::fma_rate_generic();
#else
      const double r = detail::fma_rate_generic();
#endif
      best = std::max(best, r);
    }
    return best;
  }();
  return v;
}

/// Bytes per second read from a working set of `footprint` bytes (rounded up to a power of two,
/// at least 16 KiB, at most 1 GiB; each size measured once per process, the best of five).
inline double bandwidth(double footprint) {
  static std::map<std::size_t, double> cache;
  std::size_t size = 16 << 10;
  while (static_cast<double>(size) < footprint && size < (std::size_t{1} << 30)) size <<= 1;
  auto it = cache.find(size);
  if (it != cache.end()) return it->second;
  std::vector<double> buf(size / sizeof(double), 1.0);
  const long reps = std::max<long>(1, static_cast<long>((std::size_t{256} << 20) / size));
  double best = 0;
  for (int k = 0; k < 5; ++k) {
#if defined(__x86_64__)
    const double r = detail::has_avx2() ? detail::read_rate_avx2(buf.data(), buf.size(), reps) : detail::read_rate_generic(buf.data(), buf.size(), reps);
#else
    const double r = detail::read_rate_generic(buf.data(), buf.size(), reps);
#endif
    best = std::max(best, r);
  }
  return cache.emplace(size, best).first->second;
}

/// The floor of one call, in seconds.
inline double floor_seconds(const Work& w) { return std::max(w.bytes / bandwidth(w.footprint), w.ops / peak_ops()); }

}  // namespace alm::bench
