#include "planner/base/shard.h"

#include <gtest/gtest.h>

#include <vector>

namespace rcap {
namespace {

// Every index of every total belongs to exactly one shard, the shards are contiguous and in order,
// and their sizes differ by at most one, for any shard count (more shards than items too).
TEST(ShardTest, RangesCoverEveryIndexExactlyOnce) {
  for (std::int64_t total : {0, 1, 2, 5, 7, 10, 97, 1000, 4001}) {
    for (std::int64_t n : {1, 2, 3, 4, 7, 8, 13, 50, 1200}) {
      std::vector<int> owners(static_cast<std::size_t>(total), 0);
      std::int64_t next = 0, smallest = total, largest = 0;
      for (std::int64_t i = 1; i <= n; ++i) {
        const auto [begin, end] = ShardRange(total, Shard{i, n});
        ASSERT_EQ(begin, next) << "shard " << i << "/" << n << " of " << total << " is not contiguous";
        ASSERT_LE(begin, end);
        for (std::int64_t k = begin; k < end; ++k) ++owners[static_cast<std::size_t>(k)];
        smallest = std::min(smallest, end - begin);
        largest = std::max(largest, end - begin);
        next = end;
      }
      EXPECT_EQ(next, total) << n << " shards of " << total;
      for (std::size_t k = 0; k < owners.size(); ++k) ASSERT_EQ(owners[k], 1) << "index " << k;
      EXPECT_LE(largest - smallest, 1) << n << " shards of " << total;
    }
  }
  // Large totals do not overflow: a billion executions in a million shards.
  const auto [b, e] = ShardRange(1000000000LL, Shard{1000000, 1000000});
  EXPECT_EQ(e, 1000000000LL);
  EXPECT_EQ(e - b, 1000);
}

TEST(ShardTest, ParsesIOfNAndRefusesTheRest) {
  EXPECT_EQ(ParseShard("1/1"), (Shard{1, 1}));
  EXPECT_EQ(ParseShard("3/8"), (Shard{3, 8}));
  EXPECT_TRUE(ParseShard("1/1").whole());
  EXPECT_EQ(ParseShard("3/8").Name(), "3/8");
  for (const char* bad : {"", "3", "0/4", "5/4", "a/4", "1/b", "-1/4", "1/0", "1/4/2", " 1/4", "1/2000000"}) {
    EXPECT_THROW(ParseShard(bad), std::invalid_argument) << "'" << bad << "'";
  }
  try {
    ParseShard("0/4");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("numbered from 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rcap
