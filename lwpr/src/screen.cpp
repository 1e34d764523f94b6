// The screening pass of Geometry::candidates, in its own translation unit so that GCC can
// compile it twice, for x86-64's baseline and for AVX2, and pick one when the library is loaded
// (target_clones). AVX2 without FMA: the same operations in the same order on each field, four
// fields at a time instead of two, so the result is the same bit for bit on every machine.
#include "geometry.hpp"

#include <algorithm>
#include <numeric>

namespace alm::lwpr::detail {

std::atomic<bool> Screening::enabled{true};
std::atomic<long> Screening::chosen{0};

// target_clones needs ifunc: GCC on x86-64 with glibc (not clang, not musl).
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__GLIBC__)
#define ALM_SCREEN_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ALM_SCREEN_CLONES
#endif

ALM_SCREEN_CLONES
std::size_t screen_pass(const ScreenRows& rows, std::size_t count, double lim, std::uint32_t base, double* partial, std::uint32_t* out) {
  const int m = rows.m;
  {
    const double xi = rows.x[0];
    const double* __restrict c = rows.c[0];
    const double* __restrict d = rows.d[0];
    for (std::size_t k = 0; k < count; ++k) {
      const double dx = xi - c[k];
      partial[k] = dx * (d[k] * dx);
    }
  }
  for (int s = 1; s < m; ++s) {
    const double xi = rows.x[s];
    const double* __restrict c = rows.c[s];
    const double* __restrict d = rows.d[s];
    for (std::size_t k = 0; k < count; ++k) {
      const double dx = xi - c[k];
      partial[k] += dx * (d[k] * dx);
    }
  }
  // Nearly every field is ruled out: blocks of 16 are tested at once (vectorised), and only a
  // block with a survivor is looked into.
  constexpr std::size_t kBlock = 16;
  std::size_t n_out = 0, k = 0;
  for (; k + kBlock <= count; k += kBlock) {
    int any = 0;
    for (std::size_t j = 0; j < kBlock; ++j) any |= partial[k + j] <= lim ? 1 : 0;
    if (!any) continue;
    for (std::size_t j = k; j < k + kBlock; ++j)
      if (partial[j] <= lim) out[n_out++] = base + static_cast<std::uint32_t>(j);
  }
  for (; k < count; ++k)
    if (partial[k] <= lim) out[n_out++] = base + static_cast<std::uint32_t>(k);
  return n_out;
}

void Geometry::choose_screen(std::size_t K, double q_cut) {
  const auto N = static_cast<std::size_t>(n_);
  const auto Kd = static_cast<double>(K);
  std::vector<double> score(N);
  for (std::size_t i = 0; i < N; ++i) {
    const double* c = centres_.data() + row(static_cast<int>(i));
    const double* d = metrics_.data() + row(static_cast<int>(i));
    double mc = 0.0, md = 0.0;
    for (std::size_t k = 0; k < K; ++k) mc += c[k], md += d[k];
    mc /= Kd, md /= Kd;
    double vc = 0.0;
    for (std::size_t k = 0; k < K; ++k) vc += (c[k] - mc) * (c[k] - mc);
    score[i] = md * vc / Kd;
  }
  std::vector<int> order(N);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return score[static_cast<std::size_t>(a)] > score[static_cast<std::size_t>(b)]; });
  const std::size_t max_m = std::min<std::size_t>(8, N);

  // survivors[m - 1]: fields whose partial sum over the first m ranked coordinates stays within
  // the cutoff, summed over the probes.
  constexpr std::size_t kProbes = 8;
  std::vector<double> survivors(max_m, 0.0), partial(K);
  for (std::size_t p = 0; p < kProbes; ++p) {
    const std::size_t probe = (2 * p + 1) * K / (2 * kProbes);
    std::fill(partial.begin(), partial.end(), 0.0);
    for (std::size_t s = 0; s < max_m; ++s) {
      const int i = order[s];
      const double xi = centres_[row(i) + probe];
      const double* c = centres_.data() + row(i);
      const double* d = metrics_.data() + row(i);
      std::size_t alive = 0;
      for (std::size_t k = 0; k < K; ++k) {
        const double dx = xi - c[k];
        partial[k] += dx * (d[k] * dx);
        alive += partial[k] <= q_cut ? 1 : 0;
      }
      survivors[s] += static_cast<double>(alive) / kProbes;
    }
  }
  std::size_t best_m = 0;
  double best = Kd * static_cast<double>(N);  // the plain pass
  for (std::size_t m = 1; m <= max_m; ++m) {
    const double cost = Kd * static_cast<double>(m + 1) + 2.0 * static_cast<double>(N) * survivors[m - 1];
    if (cost < best) best = cost, best_m = m;
  }
  if (best_m > 0) Screening::chosen.fetch_add(1, std::memory_order_relaxed);
  order.resize(best_m);
  std::sort(order.begin(), order.end());
  screen_ = std::move(order);
}

}  // namespace alm::lwpr::detail
