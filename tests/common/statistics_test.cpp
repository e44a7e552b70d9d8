#include "omnipitch/common/statistics.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <vector>

using namespace omnipitch;

TEST_CASE("quantiles interpolate between order statistics (type 7)") {
  CHECK(quantile({3, 1, 2}, 0.5) == Approx(2.0));
  CHECK(quantile({1, 2, 3, 4}, 0.5) == Approx(2.5));
  // Type 7: k = 0.95 * (n - 1) = 18.05 over 1..20 -> 19 + 0.05.
  std::vector<double> v;
  for (int i = 1; i <= 20; ++i) v.push_back(i);
  CHECK(quantile(v, 0.95) == Approx(19.05));
  CHECK(quantile(v, 0.0) == 1.0);
  CHECK(quantile(v, 1.0) == 20.0);
  CHECK(quantile({7}, 0.3) == 7.0);
  CHECK_THROWS_WITH(quantile({}, 0.5), Catch::Contains("empty"));
  CHECK_THROWS_WITH(quantile({1}, 1.5), Catch::Contains("[0, 1]"));
  CHECK(medianOrZero({}) == 0.0);
  CHECK(quantileOfSorted({1, 2, 3, 4}, 0.5) == Approx(2.5));
}

TEST_CASE("quantile selects what sorting the whole list gives, ties and all") {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> grey(0, 40);  // few distinct values: many ties
  for (const std::size_t n : {2u, 3u, 10u, 1001u, 4096u}) {
    std::vector<double> v(n);
    for (double& x : v) x = 0.5 * grey(rng);
    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    for (const double q : {0.0, 0.1, 0.5, 0.9, 0.95, 1.0}) {
      INFO("n " << n << ", q " << q);
      CHECK(quantile(v, q) == quantileOfSorted(sorted, q));
    }
  }
}
