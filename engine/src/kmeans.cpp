// SPDX-License-Identifier: GPL-3.0-or-later
#include <mrf/kmeans.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <numeric>
#include <optional>
#include <set>
#include <utility>
#include <string>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <mrf/detail/parallel.hpp>
#include <mrf/error.hpp>
#include <mrf/random.hpp>

namespace mrf {
namespace {

// A cluster index during the iterations (C <= max_labels = 255 clusters;
// 255 marks a value not assigned yet): a byte, for less memory traffic
// in the passes over all values.
using Cluster = std::uint8_t;

// One Lloyd step on scalar observations: assignment and per-cluster sums in
// one pass, with the comparisons and summation order of the generic path,
// the sums and counts continuing from sum[0..C) and count[0..C).
// The sums live in registers for small C: accumulating into sum[best] in
// memory chains every point through a store-to-load forward. Adding 0.0 to
// the other clusters' sums leaves them unchanged.
template <int K>
bool lloyd_step_fixed(const double* y, Eigen::Index n, const double* centre, Cluster* assign, double* sum,
                      std::size_t* count) {
  std::array<double, K> cen{}, acc{};
  std::array<std::size_t, K> cnt{};
  for (int c = 0; c < K; ++c) cen[c] = centre[c], acc[c] = sum[c], cnt[c] = count[c];
  bool changed = false;
  for (Eigen::Index i = 0; i < n; ++i) {
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (int c = 0; c < K; ++c) {  // selects, not branches: the winner is unpredictable
      const double r = y[i] - cen[c];
      const double dd = r * r;
      const bool closer = dd < best_d;
      best_d = closer ? dd : best_d;
      best = closer ? c : best;
    }
    changed |= assign[i] != best;
    assign[i] = static_cast<Cluster>(best);
    for (int c = 0; c < K; ++c) {
      acc[c] += best == c ? y[i] : 0.0;
      cnt[c] += best == c;
    }
  }
  for (int c = 0; c < K; ++c) sum[c] = acc[c], count[c] = cnt[c];
  return changed;
}

#if defined(__SSE2__)
// lloyd_step_fixed on two chunks at once, one per SSE2 lane, for their first
// m values: the same comparisons and, per chunk, the same additions in the
// same order (a masked-out value adds +0.0), so the same sums and counts, but
// without branches, which the compiler makes of the scalar selects and which
// mispredict about once a value.
template <int K>
bool lloyd_pair_fixed(const double* y0, const double* y1, std::size_t m, const double* centre, Cluster* a0, Cluster* a1,
                      double* sum0, double* sum1, std::size_t* count0, std::size_t* count1) {
  __m128d cen[K], acc[K];
  __m128i cnt[K], index[K];
  for (int c = 0; c < K; ++c) {
    cen[c] = _mm_set1_pd(centre[c]);
    acc[c] = _mm_set_pd(sum1[c], sum0[c]);
    cnt[c] = _mm_set_epi64x(static_cast<long long>(count1[c]), static_cast<long long>(count0[c]));
    index[c] = _mm_set1_epi64x(c);
  }
  const __m128d infinity = _mm_set1_pd(std::numeric_limits<double>::infinity());
  int changed = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const __m128d v = _mm_set_pd(y1[i], y0[i]);
    __m128d best_d = infinity, closer[K];
    for (int c = 0; c < K; ++c) {
      const __m128d r = _mm_sub_pd(v, cen[c]);
      const __m128d dd = _mm_mul_pd(r, r);
      closer[c] = _mm_cmplt_pd(dd, best_d);
      best_d = _mm_min_pd(dd, best_d);  // dd < best_d ? dd : best_d
    }
    closer[0] = _mm_castsi128_pd(_mm_set1_epi32(-1));  // cluster 0 wins when no other is closer
    // c wins where it was closer than all before it and no later one was.
    __m128d later = _mm_setzero_pd();
    __m128i best = _mm_setzero_si128();
    for (int c = K - 1; c >= 0; --c) {
      const __m128d wins = _mm_andnot_pd(later, closer[c]);
      later = _mm_or_pd(later, closer[c]);
      const __m128i w = _mm_castpd_si128(wins);
      best = _mm_or_si128(best, _mm_and_si128(w, index[c]));
      acc[c] = _mm_add_pd(acc[c], _mm_and_pd(wins, v));
      cnt[c] = _mm_sub_epi64(cnt[c], w);
    }
    const int b0 = _mm_cvtsi128_si32(best), b1 = _mm_cvtsi128_si32(_mm_srli_si128(best, 8));
    changed |= (a0[i] != b0) | (a1[i] != b1);
    a0[i] = static_cast<Cluster>(b0);
    a1[i] = static_cast<Cluster>(b1);
  }
  for (int c = 0; c < K; ++c) {
    _mm_storel_pd(&sum0[c], acc[c]);
    _mm_storeh_pd(&sum1[c], acc[c]);
    alignas(16) long long n[2];
    _mm_store_si128(reinterpret_cast<__m128i*>(n), cnt[c]);
    count0[c] = static_cast<std::size_t>(n[0]);
    count1[c] = static_cast<std::size_t>(n[1]);
  }
  return changed != 0;
}
#endif

bool lloyd_step_chunk(const double* y, Eigen::Index n, int C, const double* centre, Cluster* assign, double* sum,
                      std::size_t* count) {
  switch (C) {
    case 1: return lloyd_step_fixed<1>(y, n, centre, assign, sum, count);
    case 2: return lloyd_step_fixed<2>(y, n, centre, assign, sum, count);
    case 3: return lloyd_step_fixed<3>(y, n, centre, assign, sum, count);
    case 4: return lloyd_step_fixed<4>(y, n, centre, assign, sum, count);
    case 5: return lloyd_step_fixed<5>(y, n, centre, assign, sum, count);
    case 6: return lloyd_step_fixed<6>(y, n, centre, assign, sum, count);
    case 7: return lloyd_step_fixed<7>(y, n, centre, assign, sum, count);
    case 8: return lloyd_step_fixed<8>(y, n, centre, assign, sum, count);
    default: break;
  }
  bool changed = false;
  for (Eigen::Index i = 0; i < n; ++i) {
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (int c = 0; c < C; ++c) {
      const double r = y[i] - centre[c];
      const double dd = r * r;
      if (dd < best_d) best_d = dd, best = c;
    }
    changed |= assign[i] != best;
    assign[i] = static_cast<Cluster>(best);
    sum[best] += y[i];
    ++count[best];
  }
  return changed;
}

// One Lloyd step over the m0 values y[0, m0) of one chunk (sum0, count0: its
// partial sums, zero on entry) and, where y1 is not null, at once over the
// m1 <= m0 values y1[0, m1) of the next chunk (sum1, count1).
bool lloyd_step_chunks(const double* y, std::size_t m0, const double* y1, std::size_t m1, int C,
                       const double* centre, Cluster* a0, Cluster* a1, double* sum0, std::size_t* count0, double* sum1,
                       std::size_t* count1) {
#if defined(__SSE2__)
  if (C <= 8) {
    const auto pair = [&](const double* p, const double* q, std::size_t m, Cluster* ap, Cluster* aq, double* sp, double* sq,
                          std::size_t* cp, std::size_t* cq) {
      switch (C) {
        case 1: return lloyd_pair_fixed<1>(p, q, m, centre, ap, aq, sp, sq, cp, cq);
        case 2: return lloyd_pair_fixed<2>(p, q, m, centre, ap, aq, sp, sq, cp, cq);
        case 3: return lloyd_pair_fixed<3>(p, q, m, centre, ap, aq, sp, sq, cp, cq);
        case 4: return lloyd_pair_fixed<4>(p, q, m, centre, ap, aq, sp, sq, cp, cq);
        case 5: return lloyd_pair_fixed<5>(p, q, m, centre, ap, aq, sp, sq, cp, cq);
        case 6: return lloyd_pair_fixed<6>(p, q, m, centre, ap, aq, sp, sq, cp, cq);
        case 7: return lloyd_pair_fixed<7>(p, q, m, centre, ap, aq, sp, sq, cp, cq);
        default: return lloyd_pair_fixed<8>(p, q, m, centre, ap, aq, sp, sq, cp, cq);
      }
    };
    // Values of the first chunk without a partner run in both lanes, the
    // second lane's sums discarded (its assignments are the same values).
    std::array<double, 8> spare_sum{};
    std::array<std::size_t, 8> spare_count{};
    const std::size_t m = y1 ? m1 : 0;
    bool changed = m > 0 && pair(y, y1, m, a0, a1, sum0, sum1, count0, count1);
    if (m0 > m)
      changed |= pair(y + m, y + m, m0 - m, a0 + m, a0 + m, sum0, spare_sum.data(), count0, spare_count.data());
    return changed;
  }
#endif
  bool changed = lloyd_step_chunk(y, static_cast<Eigen::Index>(m0), C, centre, a0, sum0, count0);
  if (y1) changed |= lloyd_step_chunk(y1, static_cast<Eigen::Index>(m1), C, centre, a1, sum1, count1);
  return changed;
}

// One Lloyd step over all n values, in fixed chunks of sites whose sums are
// added in chunk order: the same centres for any number of threads (the
// passes run only above 2^17 values, see kmeans). A task takes two
// consecutive chunks.
bool lloyd_step_1d(const double* y, Eigen::Index n, int C, const double* centre, Cluster* assign, double* sum,
                   std::size_t* count, int threads) {
  constexpr std::size_t chunk = std::size_t{1} << 16;
  const std::size_t values = static_cast<std::size_t>(n), chunks = detail::chunk_count(values, chunk);
  const std::size_t K = static_cast<std::size_t>(C);
  std::vector<double> sums(chunks * K, 0.0);
  std::vector<std::size_t> counts(chunks * K, 0);
  const std::size_t tasks = detail::chunk_count(values, 2 * chunk);
  std::vector<char> changed(tasks, 0);
  detail::for_chunks(values, 2 * chunk, detail::worker_count(threads, tasks),
                     [&](std::size_t begin, std::size_t end, std::size_t task, std::size_t) {
                       const std::size_t mid = std::min(end, begin + chunk), c0 = 2 * task;
                       const bool second = mid < end;
                       changed[task] = lloyd_step_chunks(
                           y + begin, mid - begin, second ? y + mid : nullptr, end - mid, C, centre, assign + begin,
                           assign + mid, &sums[c0 * K], &counts[c0 * K], second ? &sums[(c0 + 1) * K] : nullptr,
                           second ? &counts[(c0 + 1) * K] : nullptr);
                     });
  for (std::size_t c = 0; c < chunks; ++c)
    for (std::size_t l = 0; l < K; ++l) sum[l] += sums[c * K + l], count[l] += counts[c * K + l];
  return std::find(changed.begin(), changed.end(), 1) != changed.end();
}

using ValueRow = std::pair<double, std::uint32_t>;

struct FromPairs {
  const ValueRow* pairs;
  ValueRow operator()(std::size_t i) const { return pairs[i]; }
};

// Sorts m (value, row) pairs by value, ties by row, into out[0..m): a
// counting sort into about m/2 equal-width buckets (at most 2^16, so the
// counters stay in L2), then each bucket by insertion sort when it holds a
// few values, by the same procedure when it holds many (a heavy tail crowds
// the low buckets), and by std::sort when a pass fails to split it, which
// bounds the cost by that of one std::sort. The input is read through
// at(i), in increasing row order for equal values (the scatter is stable).
template <class At>
void bucket_sort(At at, std::size_t m, ValueRow* out, int depth) {
  if (m == 0) return;
  double lo = at(0).first, hi = lo;
  for (std::size_t i = 1; i < m; ++i) lo = std::min(lo, at(i).first), hi = std::max(hi, at(i).first);
  if (!(hi > lo) || !std::isfinite(hi - lo) || depth > 8) {
    for (std::size_t i = 0; i < m; ++i) out[i] = at(i);
    if (hi > lo) std::sort(out, out + m);  // all equal: already in row order
    return;
  }
  const std::size_t buckets = std::clamp<std::size_t>(m / 2, 2, std::size_t{1} << 16);
  const double scale = static_cast<double>(buckets) / (hi - lo);
  const auto bucket_of = [&](double value) -> std::size_t {
    const double b = (value - lo) * scale;  // in [0, buckets]
    return b < static_cast<double>(buckets) ? static_cast<std::size_t>(b) : buckets - 1;
  };
  std::vector<std::uint32_t> start(buckets + 1, 0);
  for (std::size_t i = 0; i < m; ++i) ++start[bucket_of(at(i).first) + 1];
  for (std::size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
  {
    std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < m; ++i) {
      const ValueRow p = at(i);
      out[next[bucket_of(p.first)]++] = p;
    }
  }
  for (std::size_t b = 0; b < buckets; ++b) {
    ValueRow* first = out + start[b];
    const std::size_t size = start[b + 1] - start[b];
    if (size <= 48) {
      for (std::size_t i = 1; i < size; ++i)
        for (std::size_t j = i; j > 0 && first[j] < first[j - 1]; --j) std::swap(first[j], first[j - 1]);
    } else {
      const std::vector<ValueRow> copy(first, first + size);
      bucket_sort(FromPairs{copy.data()}, size, first, depth + 1);
    }
  }
}

// The values y[0..n) with their rows in increasing order of value, ties by
// row: the order one std::sort of (value, row) pairs gives, in near-linear
// time (bucket_sort).
std::vector<ValueRow> sort_values(const double* y, std::size_t n) {
  std::vector<ValueRow> out(n);
  bucket_sort([&](std::size_t i) { return ValueRow{y[i], static_cast<std::uint32_t>(i)}; }, n, out.data(), 0);
  return out;
}

// The values of a scalar field in increasing order with their prefix sums:
// what the sorted iterations read, computed once for every restart.
struct SortedValues {
  std::vector<ValueRow> v;  // (value, row)
  std::vector<double> prefix;

  SortedValues(const double* y, std::size_t n) : v(sort_values(y, n)), prefix(n + 1, 0.0) {
    for (std::size_t k = 0; k < n; ++k) prefix[k + 1] = prefix[k] + v[k].first;
  }
};

// Lloyd's iterations on scalar observations, on the sorted values: with the
// centres in increasing order the clusters are intervals of the sorted
// values, split where a value becomes closer to the next centre, so an
// iteration costs C binary searches and prefix-sum differences instead of a
// pass over all n values. centre: C values, updated in place; returns the
// iterations made and fills assign (n cluster indices into centre).
int lloyd_1d(const SortedValues& sorted, std::size_t n, int C, double* centre, int max_iterations,
             std::vector<Cluster>& assign) {
  const std::vector<ValueRow>& v = sorted.v;
  const std::vector<double>& prefix = sorted.prefix;
  const std::size_t K = static_cast<std::size_t>(C);
  std::vector<int> by_centre(K), last_order(K, -1);  // cluster indices by increasing centre
  std::vector<std::size_t> begin(K + 1), last(K + 1, n + 1);  // range of by_centre[j] in v
  int iterations = 0;
  for (int it = 0; it < max_iterations; ++it) {
    std::iota(by_centre.begin(), by_centre.end(), 0);
    std::sort(by_centre.begin(), by_centre.end(), [&](int a, int b) {
      return centre[a] < centre[b] || (centre[a] == centre[b] && a < b);
    });
    // A value goes to the nearer centre; at equal distance to the lower
    // cluster index (the rule of a scan over clusters in index order).
    begin[0] = 0;
    begin[K] = n;
    for (std::size_t j = 1; j < K; ++j) {
      const int a = by_centre[j - 1], b = by_centre[j];
      const auto first = v.begin() + static_cast<std::ptrdiff_t>(begin[j - 1]);
      begin[j] = static_cast<std::size_t>(std::partition_point(first, v.end(), [&](const ValueRow& p) {
                                            const double value = p.first;
                                            const double ra = value - centre[a], rb = value - centre[b];
                                            return ra * ra < rb * rb || (ra * ra == rb * rb && a < b);
                                          }) - v.begin());
    }
    iterations = it + 1;
    bool changed = begin != last || by_centre != last_order;
    last = begin;
    last_order = by_centre;
    for (std::size_t j = 0; j < K; ++j) {
      const int c = by_centre[j];
      const std::size_t count = begin[j + 1] - begin[j];
      if (count > 0) {
        centre[c] = (prefix[begin[j + 1]] - prefix[begin[j]]) / static_cast<double>(count);
        continue;
      }
      // Empty cluster: restart it at the value farthest from its centre (an
      // end of some cluster's interval).
      double far = v[0].first, far_d = -1.0;
      for (std::size_t i = 0; i < K; ++i) {
        if (begin[i + 1] == begin[i]) continue;
        for (const double end_value : {v[begin[i]].first, v[begin[i + 1] - 1].first}) {
          const double r = end_value - centre[by_centre[i]];
          if (r * r > far_d) far_d = r * r, far = end_value;
        }
      }
      centre[c] = far;
      changed = true;
    }
    if (!changed) break;
  }
  assign.assign(n, 0);
  for (std::size_t j = 0; j < K; ++j)
    for (std::size_t k = begin[j]; k < begin[j + 1]; ++k) assign[v[k].second] = static_cast<Cluster>(by_centre[j]);
  return iterations;
}

// The sorted values of a scalar field, made by the first restart that needs
// them and kept for the others (restarts may run on several threads).
class SharedSort {
 public:
  const SortedValues& get(const double* y, std::size_t n) {
    std::call_once(once_, [&] { sorted_.emplace(y, n); });
    return *sorted_;
  }

 private:
  std::once_flag once_;
  std::optional<SortedValues> sorted_;
};

// One k-means++ seeding from `seed` and Lloyd's iterations from it. sorted:
// the sorted values of a scalar field, made on first use and kept for the
// other restarts.
struct Run {
  std::vector<Cluster> assign;  // n cluster indices
  Eigen::MatrixXd centres;         // C by d
  int iterations = 0;
};

Run kmeans_run(const Eigen::MatrixXd& y, int C, const KMeansOptions& options, std::uint64_t seed,
               SharedSort& sorted) {
  const Eigen::Index n = y.rows(), d = y.cols();
  SplitMix64 rng(seed);
  Eigen::MatrixXd centres(C, d);
  // k-means++: each next centre drawn with probability ∝ squared distance.
  std::vector<double> dist2(static_cast<std::size_t>(n), std::numeric_limits<double>::infinity());
  Eigen::Index first = static_cast<Eigen::Index>(rng.uniform() * static_cast<double>(n));
  centres.row(0) = y.row(std::min(first, n - 1));
  // d = 1 (the usual scalar attribute) runs on plain arrays: Eigen's 1-element
  // row expressions cost several times more, and the arithmetic is the same.
  const double* y1 = d == 1 ? y.data() : nullptr;
  for (int c = 1; c < C; ++c) {
    double sum = 0.0;
    if (y1) {
      const double prev = centres(c - 1, 0);
      for (Eigen::Index i = 0; i < n; ++i) {
        const double r = y1[i] - prev;
        dist2[i] = std::min(dist2[i], r * r);
        sum += dist2[i];
      }
    } else {
      for (Eigen::Index i = 0; i < n; ++i) {
        dist2[i] = std::min(dist2[i], (y.row(i) - centres.row(c - 1)).squaredNorm());
        sum += dist2[i];
      }
    }
    double target = rng.uniform() * sum;
    Eigen::Index pick = -1;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (dist2[i] <= 0.0) continue;
      pick = i;  // last positive-distance row guards against rounding at the end
      if ((target -= dist2[i]) < 0.0) break;
    }
    centres.row(c) = y.row(pick);
  }

  Run result;
  std::vector<Cluster>& assign = result.assign;
  assign.assign(static_cast<std::size_t>(n), Cluster{255});
  if (y1) {
    // Sorted iterations from the start while the bucket sort's 24 n bytes of
    // work arrays stay in cache (n <= 2^17): measured on one core, values in
    // mesh order, it then costs about two passes over all values (a pass
    // mispredicts the nearest centre), and fields need ten or more
    // iterations. Above, page faults and cache misses make the sort cost
    // about 9 log2(n) / C passes: passes run first, and a run still going
    // then switches, so it costs at most about twice the cheaper of the two
    // (ski rental).
    const int switch_at = n <= (Eigen::Index{1} << 17)
                              ? 0
                              : static_cast<int>(9.0 * std::log2(static_cast<double>(n) + 2.0) / C) + 1;
    std::vector<double> centre(static_cast<std::size_t>(C));
    for (int c = 0; c < C; ++c) centre[c] = centres(c, 0);
    bool changed = true;
    for (int it = 0; changed && it < std::min(switch_at, options.max_iterations); ++it) {
      std::vector<double> sum(static_cast<std::size_t>(C), 0.0);
      std::vector<std::size_t> count(static_cast<std::size_t>(C), 0);
      changed = lloyd_step_1d(y1, n, C, centre.data(), assign.data(), sum.data(), count.data(), options.threads);
      result.iterations = it + 1;
      for (int c = 0; c < C; ++c) {
        if (count[c] > 0) {
          centre[c] = sum[c] / static_cast<double>(count[c]);
          continue;
        }
        Eigen::Index far = 0;  // empty cluster: restart at the value farthest from its centre
        double far_d = -1.0;
        for (Eigen::Index i = 0; i < n; ++i) {
          const double r = y1[i] - centre[assign[i]];
          if (r * r > far_d) far_d = r * r, far = i;
        }
        centre[c] = y1[far];
        changed = true;
      }
    }
    if (changed && result.iterations < options.max_iterations) {
      result.iterations += lloyd_1d(sorted.get(y1, static_cast<std::size_t>(n)), static_cast<std::size_t>(n), C, centre.data(),
                                    options.max_iterations - result.iterations, assign);
    }
    for (int c = 0; c < C; ++c) centres(c, 0) = centre[c];
  }
  for (int it = 0; !y1 && it < options.max_iterations; ++it) {
    bool changed = false;
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(C, d);
    std::vector<std::size_t> counts(static_cast<std::size_t>(C), 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      int best = 0;
      double best_d = std::numeric_limits<double>::infinity();
      for (int c = 0; c < C; ++c) {
        const double dd = (y.row(i) - centres.row(c)).squaredNorm();
        if (dd < best_d) best_d = dd, best = c;
      }
      if (assign[i] != best) assign[i] = static_cast<Cluster>(best), changed = true;
    }
    for (Eigen::Index i = 0; i < n; ++i) sums.row(assign[i]) += y.row(i), ++counts[assign[i]];
    result.iterations = it + 1;
    for (int c = 0; c < C; ++c) {
      if (counts[c] > 0) {
        centres.row(c) = sums.row(c) / static_cast<double>(counts[c]);
        continue;
      }
      // Empty cluster: restart it at the row farthest from its centre.
      Eigen::Index far = 0;
      double far_d = -1.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        const double dd = (y.row(i) - centres.row(assign[i])).squaredNorm();
        if (dd > far_d) far_d = dd, far = i;
      }
      centres.row(c) = y.row(far);
      changed = true;
    }
    if (!changed) break;
  }

  result.centres = std::move(centres);
  return result;
}

// Lloyd's loop can stop (at max_iterations) just after restarting an empty
// cluster, before any value moved to it. Each empty cluster then takes the
// value farthest from its centre among clusters of two or more values, which
// exists while fewer clusters than distinct rows are non-empty.
void fill_empty_clusters(const Eigen::MatrixXd& y, int C, Run& run) {
  const Eigen::Index n = y.rows();
  std::vector<std::size_t> count(static_cast<std::size_t>(C), 0);
  for (Eigen::Index i = 0; i < n; ++i) ++count[run.assign[i]];
  for (int c = 0; c < C; ++c) {
    if (count[c] > 0) continue;
    Eigen::Index far = -1;
    double far_d = -1.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (count[run.assign[i]] < 2) continue;
      const double dd = (y.row(i) - run.centres.row(run.assign[i])).squaredNorm();
      if (dd > far_d) far_d = dd, far = i;
    }
    if (far < 0) break;  // fewer distinct rows than C: excluded by kmeans
    --count[run.assign[far]];
    run.assign[far] = static_cast<Cluster>(c);
    count[c] = 1;
    run.centres.row(c) = y.row(far);
  }
}

// Σ_i |y_i − m_{a_i}|², m_c the mean of cluster c's rows: the within-cluster
// sum of squares that ranks the restarts. Column by column in row order, so
// that a zero column adds exactly nothing.
double within_sum_of_squares(const Eigen::MatrixXd& y, int C, const std::vector<Cluster>& assign) {
  const Eigen::Index n = y.rows();
  std::vector<std::size_t> count(static_cast<std::size_t>(C), 0);
  for (Eigen::Index i = 0; i < n; ++i) ++count[assign[i]];
  double total = 0.0;
  std::vector<double> mean(static_cast<std::size_t>(C));
  for (Eigen::Index j = 0; j < y.cols(); ++j) {
    const double* col = y.col(j).data();
    std::fill(mean.begin(), mean.end(), 0.0);
    for (Eigen::Index i = 0; i < n; ++i) mean[assign[i]] += col[i];
    for (int c = 0; c < C; ++c) mean[c] = count[c] > 0 ? mean[c] / static_cast<double>(count[c]) : 0.0;
    double sum = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double r = col[i] - mean[assign[i]];
      sum += r * r;
    }
    total += sum;
  }
  return total;
}

}  // namespace

std::size_t count_distinct_rows(const Eigen::MatrixXd& y, std::size_t enough) {
  std::set<std::vector<double>> seen;
  std::vector<double> row(static_cast<std::size_t>(y.cols()));
  for (Eigen::Index i = 0; i < y.rows() && seen.size() < enough; ++i) {
    for (Eigen::Index j = 0; j < y.cols(); ++j) row[j] = y(i, j);
    seen.insert(row);
  }
  return seen.size();
}

KMeansResult kmeans(const Eigen::MatrixXd& y, int C, const KMeansOptions& options) {
  const Eigen::Index n = y.rows(), d = y.cols();
  if (C < 1 || C > max_labels)
    throw Error("number of labels must be in [1, " + std::to_string(max_labels) + "], got " + std::to_string(C));
  if (n < C) throw Error("number of labels " + std::to_string(C) + " exceeds the " + std::to_string(n) + " sites");
  if (d < 1) throw Error("observations have no columns");
  if (!y.allFinite()) throw Error("observations contain NaN or infinite values");
  const std::size_t distinct = count_distinct_rows(y, static_cast<std::size_t>(C));
  if (distinct < static_cast<std::size_t>(C))
    throw Error("number of labels " + std::to_string(C) + " exceeds the " + std::to_string(distinct) +
                " distinct attribute values");
  if (options.restarts < 1) throw Error("k-means restarts must be >= 1, got " + std::to_string(options.restarts));

  // Restart r seeds from `seed` for r = 0 (so one restart is the plain
  // k-means++ run), from mix64(seed + r) after; the lowest within-cluster sum
  // of squares wins, ties to the earlier restart.
  // The restarts run on up to `threads` threads, each with its share of the
  // threads for its passes; each thread keeps its best run, and the best of
  // those is the same whatever ran where.
  SharedSort sorted;
  const std::size_t restarts = static_cast<std::size_t>(options.restarts);
  const std::size_t threads = detail::worker_count(options.threads, std::numeric_limits<std::size_t>::max());
  const std::size_t workers = std::min(threads, restarts);
  KMeansOptions per_run = options;
  per_run.threads = static_cast<int>(std::max<std::size_t>(1, threads / workers));
  struct Kept {
    Run run;
    double sum_of_squares = 0.0;
    std::size_t restart = 0;
    bool any = false;
    bool before(double wss, std::size_t r) const {
      return any && (sum_of_squares < wss || (sum_of_squares == wss && restart < r));
    }
  };
  std::vector<Kept> kept(workers);
  detail::run_tasks(workers, restarts, [&](std::size_t restart, std::size_t worker) {
    const std::uint64_t seed = restart == 0 ? options.seed : mix64(options.seed + static_cast<std::uint64_t>(restart));
    Run run = kmeans_run(y, C, per_run, seed, sorted);
    fill_empty_clusters(y, C, run);
    const double wss = within_sum_of_squares(y, C, run.assign);
    Kept& k = kept[worker];
    if (!k.before(wss, restart)) k = Kept{std::move(run), wss, restart, true};
  });
  std::size_t winner = 0;
  for (std::size_t w = 1; w < workers; ++w)
    if (kept[w].any && !kept[winner].before(kept[w].sum_of_squares, kept[w].restart)) winner = w;
  KMeansResult result;
  result.restarts = options.restarts;
  result.restart = static_cast<int>(kept[winner].restart);
  result.sum_of_squares = kept[winner].sum_of_squares;
  const Run best = std::move(kept[winner].run);
  const Eigen::MatrixXd& centres = best.centres;
  const std::vector<Cluster>& assign = best.assign;
  result.iterations = best.iterations;
  result.labels.assign(static_cast<std::size_t>(n), 0);

  // Renumber by increasing centre, lexicographically over components.
  std::vector<int> order(static_cast<std::size_t>(C));
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    for (Eigen::Index j = 0; j < d; ++j)
      if (centres(a, j) != centres(b, j)) return centres(a, j) < centres(b, j);
    return a < b;
  });
  std::vector<Label> rank(static_cast<std::size_t>(C));
  result.centres.resize(C, d);
  for (int r = 0; r < C; ++r) rank[order[r]] = static_cast<Label>(r), result.centres.row(r) = centres.row(order[r]);
  for (Eigen::Index i = 0; i < n; ++i) result.labels[i] = rank[assign[i]];
  return result;
}

}  // namespace mrf
