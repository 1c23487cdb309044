// What a run spread over processes or threads rests on: exact sums, whose
// result depends on the terms alone, the partition of space, and the
// loop's choice of its threads.
#include <gtest/gtest.h>
#ifdef _OPENMP
#include <omp.h>
#endif

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "demix/core/exact_sum.hpp"
#include "demix/core/thread_tuner.hpp"
#include "demix/model/deterministic_sum.hpp"
#include "demix/parallel/partition.hpp"

using namespace demix;

TEST(ExactSum, AddsWithoutRounding) {
  ExactSum s;
  s.add(1e16);
  s.add(1.0);
  s.add(-1e16);
  EXPECT_EQ(s.value(), 1.0);  // a double sum gives 0
  ExactSum tiny;
  tiny.add(std::numeric_limits<double>::denorm_min());
  tiny.add(std::numeric_limits<double>::max());
  tiny.add(-std::numeric_limits<double>::max());
  EXPECT_EQ(tiny.value(), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(ExactSum().value(), 0.0);
  EXPECT_EQ(ExactSum(-2.5).value(), -2.5);
}

TEST(ExactSum, TheSameInAnyOrderAndGrouping) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mantissa(-1, 1);
  std::uniform_int_distribution<int> exponent(-40, 40);
  std::vector<double> x(20000);
  for (double& v : x) v = std::ldexp(mantissa(rng), exponent(rng));
  ExactSum forward;
  for (double v : x) forward.add(v);
  std::shuffle(x.begin(), x.end(), rng);
  ExactSum parts[3];  // three processes' parts, merged
  for (std::size_t k = 0; k < x.size(); ++k) parts[k % 3].add(x[k]);
  ExactSum merged;
  for (const ExactSum& p : parts) merged.add(p);
  EXPECT_EQ(forward.value(), merged.value());
  EXPECT_EQ(forward.value(), exactSum(x.size(), [&](std::size_t k) { return x[k]; }).value());
  // Within an ulp of the sum in long double's 64 bits, here well above the cancellation.
  long double reference = 0;
  std::sort(x.begin(), x.end(), [](double a, double b) { return std::abs(a) < std::abs(b); });
  for (double v : x) reference += v;
  EXPECT_NEAR(merged.value(), double(reference), 4 * std::abs(double(reference)) * 1e-16);
}

TEST(ExactSum, KeepsInfinityAndNaN) {
  ExactSum s;
  s.add(1.0);
  s.add(std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.value(), std::numeric_limits<double>::infinity());
  s.add(std::nan(""));
  EXPECT_TRUE(std::isnan(s.value()));
}

TEST(Partition, BalancesTheWeightsAndSplitsTheLongestSide) {
  std::vector<Vec3> x;
  std::vector<double> w;
  for (int i = 0; i < 1000; ++i) {
    x.emplace_back(0.001 * i, 0.0005 * (i % 7), 0.0);  // a bar along x
    w.push_back(i < 500 ? 1.0 : 3.0);                   // its right half three times the work
  }
  const std::vector<int> part = bisectCoordinates(x, w, 4);
  std::vector<double> load(4, 0.0);
  for (int i = 0; i < 1000; ++i) load[part[i]] += w[i];
  // A cut lands within half a point's weight (1.5) of its target; a part is
  // cut twice, the second target off by half the first's miss: 2.25 at most.
  for (double l : load) EXPECT_NEAR(l, 500.0, 3.0);
  for (int i = 1; i < 1000; ++i) EXPECT_GE(part[i], part[i - 1]);  // cut across x only
  EXPECT_EQ(part, bisectCoordinates(x, w, 4));
  const std::vector<int> three = bisectCoordinates(x, w, 3);
  for (int p = 0; p < 3; ++p) EXPECT_NE(std::count(three.begin(), three.end(), p), 0);
  EXPECT_THROW(bisectCoordinates(x, w, 0), std::invalid_argument);
}

TEST(ExactSum, NegatesExactly) {
  ExactSum a, b;
  a.add(1e300), a.add(3.0), a.add(-1e-300);
  b.add(1e300), b.add(3.0), b.add(-1e-300);
  a += b.negate();
  EXPECT_EQ(a.value(), 0.0);
}

#ifdef _OPENMP
// Steps that take what the threads in use say: the tuner keeps the faster.
static int tunedTo(double onOne, double onTwo, long steps) {
  omp_set_num_threads(2);
  ThreadTuner t(true);
  for (long k = 0; k < steps; ++k) t.stepTook(omp_get_max_threads() == 1 ? onOne : onTwo);
  return omp_get_max_threads();
}

TEST(ThreadTuner, KeepsTheFasterAndTriesAgain) {
  const long trial = 2 * ThreadTuner::kWindow;
  EXPECT_EQ(tunedTo(1e-3, 3e-3, trial + 10), 1);  // a busy machine: one thread
  EXPECT_EQ(tunedTo(1e-3, 0.55e-3, trial + 10), 2);  // a quiet one: both
  // After the kept windows, it tries both again: all the threads first;
  // confirmed, it keeps the choice twice as long.
  const long keep = ThreadTuner::kKeepWindows * ThreadTuner::kWindow;
  EXPECT_EQ(tunedTo(1e-3, 3e-3, trial + keep + 10), 2);
  EXPECT_EQ(tunedTo(1e-3, 3e-3, 2 * trial + keep + 10), 1);
  EXPECT_EQ(tunedTo(1e-3, 3e-3, 2 * trial + 2 * keep + 10), 1);
  EXPECT_EQ(tunedTo(1e-3, 3e-3, 2 * trial + 3 * keep + 10), 2);
  {
    omp_set_num_threads(2);
    ThreadTuner off(false);
    for (int k = 0; k < 1000; ++k) off.stepTook(omp_get_max_threads() == 1 ? 1e-3 : 3e-3);
    EXPECT_EQ(omp_get_max_threads(), 2);  // the user's threads are never changed
    EXPECT_EQ(off.stepsOnOne(), 0);
  }
  omp_set_num_threads(2);
  {
    ThreadTuner t(true);
    for (long k = 0; k < trial + 10; ++k) t.stepTook(omp_get_max_threads() == 1 ? 1e-3 : 3e-3);
  }
  EXPECT_EQ(omp_get_max_threads(), 2);  // back to all of them after the loop
}
#endif
