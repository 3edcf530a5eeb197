// Particle designs over the planning box and draws from the evaluation distribution.
#include "planner/sim/belief.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/peg_fixture.h"

namespace rcap {
namespace {

class BeliefTest : public testing::MujocoTest {
 protected:
  Scenario peg_ = LoadScenario("peg");
  Scenario elastic_ = LoadScenario("elastic");

  // PEG's parameters at fractions (ux, uy) of the offset square and umu of friction's planning
  // interval on the log scale: the point (ux, uy, umu) of PlanningBoxCoordinates' unit cube.
  ModelParams at(double ux, double uy, double umu) const {
    const ScenarioConfig& c = peg_.config();
    ModelParams p = peg_.NominalParams();
    p.offset_x_m = c.grasp_offset.x_min_m + ux * (c.grasp_offset.x_max_m - c.grasp_offset.x_min_m);
    p.offset_y_m = c.grasp_offset.y_min_m + uy * (c.grasp_offset.y_max_m - c.grasp_offset.y_min_m);
    p.friction = c.friction.plan_min * std::pow(c.friction.plan_max / c.friction.plan_min, umu);
    return p;
  }
};

// Lattice index of v in [lo, hi] with n levels (log2 axis if `log`), or -1 if v is off the lattice.
int LatticeIndex(double v, double lo, double hi, bool log, int n) {
  const double u = log ? (std::log2(v) - std::log2(lo)) / (std::log2(hi) - std::log2(lo)) : (v - lo) / (hi - lo);
  const double k = u * (n - 1);
  return std::abs(k - std::round(k)) < 1e-9 ? static_cast<int>(std::round(k)) : -1;
}

// A Latin hypercube on the lattice: every varied dimension takes each of the n levels exactly once,
// both ends of every interval included exactly (MB-EST on ELASTIC: 5 dimensions).
TEST_F(BeliefTest, LatinHypercubeCoversEveryLevelOfEveryDimensionAndBothEnds) {
  const ScenarioConfig& c = elastic_.config();
  for (int n : {2, 5, 10, 17}) {
    const std::vector<ModelParams> d =
        DesignPlanningParams(elastic_, n, 7, Uncertainty::kOffsetAndModel, DrawScale::kLogUniform, 4, Design::kLatinHypercube);
    ASSERT_EQ(static_cast<int>(d.size()), n);
    struct Dim {
      double lo, hi;
      bool log;
      double (*get)(const ModelParams&);
    };
    const Dim dims[] = {
        {c.grasp_offset.x_min_m, c.grasp_offset.x_max_m, false, [](const ModelParams& p) { return p.offset_x_m; }},
        {c.grasp_offset.y_min_m, c.grasp_offset.y_max_m, false, [](const ModelParams& p) { return p.offset_y_m; }},
        {c.friction.plan_min, c.friction.plan_max, true, [](const ModelParams& p) { return p.friction; }},
        {c.stiffness_Nm_per_rad->plan_min, c.stiffness_Nm_per_rad->plan_max, true,
         [](const ModelParams& p) { return p.stiffness_Nm_per_rad; }},
        {c.damping_Nms_per_rad->plan_min, c.damping_Nms_per_rad->plan_max, true,
         [](const ModelParams& p) { return p.damping_Nms_per_rad; }},
    };
    for (const Dim& dim : dims) {
      std::set<int> levels;
      double lo = INFINITY, hi = -INFINITY;
      for (const ModelParams& p : d) {
        const int k = LatticeIndex(dim.get(p), dim.lo, dim.hi, dim.log, n);
        EXPECT_GE(k, 0) << dim.get(p) << " is off the lattice";
        levels.insert(k);
        lo = std::min(lo, dim.get(p));
        hi = std::max(hi, dim.get(p));
      }
      EXPECT_EQ(static_cast<int>(levels.size()), n) << "each level once";
      EXPECT_EQ(lo, dim.lo) << "the interval's lower end exactly";
      EXPECT_EQ(hi, dim.hi) << "the interval's upper end exactly";
    }
  }
  // One particle: the middle of the box (offset 0, the geometric middle of each log interval).
  const ModelParams one =
      DesignPlanningParams(peg_, 1, 7, Uncertainty::kOffsetAndModel, DrawScale::kLogUniform, 0, Design::kLatinHypercube)[0];
  EXPECT_NEAR(one.offset_x_m, 0.0, 1e-15);
  EXPECT_NEAR(one.friction, std::sqrt(peg_.config().friction.plan_min * peg_.config().friction.plan_max), 1e-12);
}

// The design is the most spread-out of its candidates: its closest pair is farther apart than that
// of independent random draws, typically; and it is a pure function of (seed, stream).
TEST_F(BeliefTest, DesignIsDeterministicAndSpreadOut) {
  auto closest = [&](const std::vector<ModelParams>& d) {
    const ScenarioConfig& c = peg_.config();
    double best = INFINITY;
    for (std::size_t a = 0; a < d.size(); ++a) {
      for (std::size_t b = a + 1; b < d.size(); ++b) {
        const double dx = (d[a].offset_x_m - d[b].offset_x_m) / (c.grasp_offset.x_max_m - c.grasp_offset.x_min_m);
        const double dy = (d[a].offset_y_m - d[b].offset_y_m) / (c.grasp_offset.y_max_m - c.grasp_offset.y_min_m);
        const double dm = std::log2(d[a].friction / d[b].friction) / std::log2(c.friction.plan_max / c.friction.plan_min);
        best = std::min(best, dx * dx + dy * dy + dm * dm);
      }
    }
    return best;
  };
  double design_sum = 0, random_sum = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto a = DesignPlanningParams(peg_, 10, seed, Uncertainty::kOffsetAndModel, DrawScale::kLogUniform, 2,
                                        Design::kLatinHypercube);
    const auto b = DesignPlanningParams(peg_, 10, seed, Uncertainty::kOffsetAndModel, DrawScale::kLogUniform, 2,
                                        Design::kLatinHypercube);
    for (int i = 0; i < 10; ++i) {
      EXPECT_EQ(a[i].offset_x_m, b[i].offset_x_m);
      EXPECT_EQ(a[i].friction, b[i].friction);
    }
    design_sum += closest(a);
    random_sum += closest(DrawPlanningParams(peg_, 10, seed, Uncertainty::kOffsetAndModel, DrawScale::kLogUniform, 2));
  }
  EXPECT_GT(design_sum, 3 * random_sum) << "maximin designs spread out far more than random draws";
  const auto other = DesignPlanningParams(peg_, 10, 1, Uncertainty::kOffsetAndModel, DrawScale::kLogUniform, 3,
                                          Design::kLatinHypercube);
  const auto first = DesignPlanningParams(peg_, 10, 1, Uncertainty::kOffsetAndModel, DrawScale::kLogUniform, 2,
                                          Design::kLatinHypercube);
  int same = 0;
  for (int i = 0; i < 10; ++i) same += other[i].offset_x_m == first[i].offset_x_m && other[i].friction == first[i].friction;
  EXPECT_LT(same, 10) << "another stream (trajectory) gets another design";
}

// B-EST's design varies the offset only; model parameters stay nominal. Random designs are the draws.
TEST_F(BeliefTest, DesignFollowsTheMethodsUncertainty) {
  const auto best = DesignPlanningParams(peg_, 6, 3, Uncertainty::kGraspOffset, DrawScale::kLogUniform, 0,
                                         Design::kLatinHypercube);
  for (const ModelParams& p : best) EXPECT_EQ(p.friction, peg_.config().friction.nominal);
  EXPECT_EQ(std::set<double>({best[0].offset_x_m, best[1].offset_x_m, best[2].offset_x_m, best[3].offset_x_m,
                              best[4].offset_x_m, best[5].offset_x_m})
                .size(),
            6u);
  const auto random = DesignPlanningParams(peg_, 6, 3, Uncertainty::kOffsetAndModel, DrawScale::kUniform, 0, Design::kRandom);
  const auto draws = DrawPlanningParams(peg_, 6, 3, Uncertainty::kOffsetAndModel, DrawScale::kUniform, 0);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(random[i].friction, draws[i].friction);
  EXPECT_EQ(ParseDesign("lhs"), Design::kLatinHypercube);
  EXPECT_THROW(ParseDesign("sobol"), std::invalid_argument);
  EXPECT_EQ(ParseDrawScale(DrawScaleName(DrawScale::kLogUniform)), DrawScale::kLogUniform);
}

// The mixed scale is the even mixture of the uniform and the log2-uniform distributions on the
// interval: on PEG's planning interval [1/16, 4] a fifth of its mass lies below mu = 0.25 (uniform:
// 4.8 %, log-uniform: 33.3 %) and a third above mu = 2 (50.8 %, 16.7 %). Reference values by hand:
// P(mu < 0.25) = (0.1875 / 3.9375 + 2 / 6) / 2 and P(mu > 2) = (2 / 3.9375 + 1 / 6) / 2.
TEST_F(BeliefTest, TheMixedScaleIsHalfUniformHalfLogUniform) {
  const double lo = peg_.config().friction.plan_min, hi = peg_.config().friction.plan_max;
  ASSERT_EQ(lo, 0.0625);
  ASSERT_EQ(hi, 4.0);
  const double below = (0.1875 / 3.9375 + 2.0 / 6.0) / 2.0, above = (2.0 / 3.9375 + 1.0 / 6.0) / 2.0;
  EXPECT_NEAR(DrawQuantile(DrawScale::kMixed, lo, hi, below), 0.25, 1e-12);
  EXPECT_NEAR(DrawQuantile(DrawScale::kMixed, lo, hi, 1.0 - above), 2.0, 1e-12);
  // Between the two scales' quantiles, increasing, the ends exact; the other scales as their formulas.
  double last = lo;
  for (int k = 1; k < 100; ++k) {
    const double u = k / 100.0, x = DrawQuantile(DrawScale::kMixed, lo, hi, u);
    EXPECT_GT(x, last) << u;
    EXPECT_GT(x, DrawQuantile(DrawScale::kLogUniform, lo, hi, u)) << u;
    EXPECT_LT(x, DrawQuantile(DrawScale::kUniform, lo, hi, u)) << u;
    last = x;
  }
  EXPECT_EQ(DrawQuantile(DrawScale::kMixed, lo, hi, 0.0), lo);
  EXPECT_EQ(DrawQuantile(DrawScale::kMixed, lo, hi, 1.0), hi);
  EXPECT_EQ(DrawQuantile(DrawScale::kLogUniform, lo, hi, 0.5), 0.5);
  EXPECT_EQ(DrawQuantile(DrawScale::kUniform, -0.002, 0.002, 0.25), -0.001);  // offsets: any sign
  EXPECT_THROW(DrawQuantile(DrawScale::kMixed, 0.0, hi, 0.5), std::invalid_argument);
  EXPECT_THROW(DrawQuantile(DrawScale::kLogUniform, -1.0, hi, 0.0), std::invalid_argument);  // even at an end
  EXPECT_THROW(DrawQuantile(DrawScale::kUniform, lo, hi, 1.5), std::invalid_argument);
  // Random draws: the mixture's masses, and the offsets drawn as on the other scales (their own slots).
  const int n = 20000;
  const auto mixed = DrawPlanningParams(peg_, n, 11, Uncertainty::kOffsetAndModel, DrawScale::kMixed, 0);
  const auto uniform = DrawPlanningParams(peg_, n, 11, Uncertainty::kOffsetAndModel, DrawScale::kUniform, 0);
  int low = 0, high = 0;
  for (int i = 0; i < n; ++i) {
    low += mixed[i].friction < 0.25;
    high += mixed[i].friction > 2.0;
    ASSERT_GE(mixed[i].friction, lo);
    ASSERT_LE(mixed[i].friction, hi);
    ASSERT_EQ(mixed[i].offset_x_m, uniform[i].offset_x_m);
  }
  EXPECT_NEAR(static_cast<double>(low) / n, below, 0.01);
  EXPECT_NEAR(static_cast<double>(high) / n, above, 0.01);
  // A design on the mixed scale takes each of the mixture's lattice quantiles once, both ends included.
  const int m = 9;
  const auto design = DesignPlanningParams(peg_, m, 7, Uncertainty::kOffsetAndModel, DrawScale::kMixed, 0,
                                           Design::kLatinHypercube);
  std::vector<double> got, want;
  for (int i = 0; i < m; ++i) {
    got.push_back(design[i].friction);
    want.push_back(DrawQuantile(DrawScale::kMixed, lo, hi, static_cast<double>(i) / (m - 1)));
  }
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, want);
  EXPECT_EQ(ParseDrawScale("mixed"), DrawScale::kMixed);
  EXPECT_STREQ(DrawScaleName(DrawScale::kMixed), "mixed");
  try {
    ParseDrawScale("sobol");
    ADD_FAILURE() << "an unknown scale must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("uniform, log-uniform or mixed"), std::string::npos) << e.what();
  }
}

}  // namespace
// The planning box's unit-cube coordinates: offsets linear, friction log2 (PEG's [1/16, 4]: the
// nominal mu = 0.5 sits in the middle of the axis, three octaves from either end); ELASTIC's
// stiffness and damping add two; B-EST has the offsets only.
TEST_F(BeliefTest, PlanningBoxCoordinatesAreLinearInTheOffsetAndLogInFriction) {
  const ScenarioConfig& c = peg_.config();
  ModelParams p = peg_.NominalParams();
  p.offset_x_m = c.grasp_offset.x_min_m;
  p.offset_y_m = 0.75 * c.grasp_offset.y_max_m + 0.25 * c.grasp_offset.y_min_m;
  p.friction = 0.5;
  const std::vector<double> x = PlanningBoxCoordinates(peg_, Uncertainty::kOffsetAndModel, p);
  ASSERT_EQ(x.size(), 3u);
  EXPECT_DOUBLE_EQ(x[0], 0.0);
  EXPECT_DOUBLE_EQ(x[1], 0.75);
  EXPECT_NEAR(x[2], std::log2(0.5 / c.friction.plan_min) / std::log2(c.friction.plan_max / c.friction.plan_min), 1e-12);
  EXPECT_NEAR(x[2], 0.5, 1e-12);  // [1/16, 4]: six octaves, 0.5 the third's end
  EXPECT_EQ(PlanningBoxCoordinates(peg_, Uncertainty::kGraspOffset, p).size(), 2u);
  EXPECT_TRUE(PlanningBoxCoordinates(peg_, Uncertainty::kNominal, p).empty());
  EXPECT_EQ(PlanningBoxCoordinates(elastic_, Uncertainty::kOffsetAndModel, elastic_.NominalParams()).size(), 5u);
}

// Farthest-first: from a belief at the box's centre, the far corner leads; its neighbour (0.08, 0, 0)
// is the next farthest from the belief but close to the corner, so the opposite corner comes next,
// then the point beside it, the neighbour, and the point near the centre last; equal distances keep
// input order.
TEST_F(BeliefTest, FarthestFirstTakesTheCandidateFarthestFromTheBeliefAndThoseBefore) {
  const std::vector<ModelParams> belief = {at(0.5, 0.5, 0.5)};
  const std::vector<ModelParams> candidates = {at(0.55, 0.5, 0.5), at(0.0, 0.0, 0.0), at(1.0, 1.0, 0.9),
                                               at(0.9, 0.9, 1.0), at(0.08, 0.0, 0.0)};
  // Squared distances to the centre: 0.0025, 0.75, 0.66, 0.57, 0.68. After (0,0,0): (0.08,0,0) is
  // 0.0064 from it, (1,1,0.9) still 0.66 away; after (1,1,0.9): (0.9,0.9,1.0) is 0.03 from it.
  EXPECT_EQ(FarthestFirst(peg_, Uncertainty::kOffsetAndModel, belief, candidates), (std::vector<int>{1, 2, 3, 4, 0}));
  // Without friction (B-EST), (1,1) is as far as (0,0): input order breaks the tie.
  EXPECT_EQ(FarthestFirst(peg_, Uncertainty::kGraspOffset, belief, candidates), (std::vector<int>{1, 2, 3, 4, 0}));
  // A candidate already in the belief goes last.
  const std::vector<ModelParams> with_corner = {at(0.5, 0.5, 0.5), at(0.0, 0.0, 0.0)};
  EXPECT_EQ(FarthestFirst(peg_, Uncertainty::kOffsetAndModel, with_corner, candidates).back(), 1);
  EXPECT_EQ(FarthestFirst(peg_, Uncertainty::kOffsetAndModel, {}, candidates).front(), 0) << "no belief: input order leads";
  EXPECT_EQ(ParseCounterexamplePick(CounterexamplePickName(CounterexamplePick::kNovel)), CounterexamplePick::kNovel);
  EXPECT_EQ(ParseCounterexamplePick(CounterexamplePickName(CounterexamplePick::kMixed)), CounterexamplePick::kMixed);
  EXPECT_THROW(ParseCounterexamplePick("farthest"), std::invalid_argument);
}

// Alternating (pick = mixed): the candidates in nearest-first order (0, 1, 2, ...); even positions
// take the first not yet taken, odd ones the farthest from the belief and everything taken so far.
TEST_F(BeliefTest, NearestAndNovelAlternatingTakesTheNearestThenTheFarthestFromAllTakenSoFar) {
  const std::vector<ModelParams> belief = {at(0.5, 0.5, 0.5)};
  // 0 is a corner (nearest the goal, so it leads); 1 sits beside it; 2 is near the opposite corner;
  // 3 is near the centre; 4 beside 2.
  const std::vector<ModelParams> candidates = {at(0.0, 0.0, 0.0), at(0.05, 0.0, 0.0), at(1.0, 1.0, 0.9),
                                               at(0.55, 0.5, 0.5), at(0.9, 1.0, 0.9)};
  // Squared distances. Position 0: candidate 0. Position 1: farthest from {centre, 0}: 2 (0.66; 1 is
  // 0.7025 from the centre but 0.0025 from 0, 4 0.57 from the centre). Position 2: the first left in
  // input order, 1. Position 3: from {centre, 0, 2, 1}: 4 is 0.01 from 2, 3 is 0.0025 from the
  // centre, so 4. Then 3.
  EXPECT_EQ(NearestAndNovelAlternating(peg_, Uncertainty::kOffsetAndModel, belief, candidates),
            (std::vector<int>{0, 2, 1, 4, 3}));
  // When the nearest is near the belief, farthest-first alone would not start with it: 1 (0.7025 from
  // the centre) before 2 (0.66), the near one last; alternating keeps the near one first, then the
  // candidate farthest from it and the centre (1: 0.7025 against 2: 0.6125).
  const std::vector<ModelParams> near_first = {at(0.55, 0.5, 0.5), at(0.05, 0.0, 0.0), at(1.0, 1.0, 0.9)};
  EXPECT_EQ(NearestAndNovelAlternating(peg_, Uncertainty::kOffsetAndModel, belief, near_first), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(FarthestFirst(peg_, Uncertainty::kOffsetAndModel, belief, near_first), (std::vector<int>{1, 2, 0}));
  EXPECT_TRUE(NearestAndNovelAlternating(peg_, Uncertainty::kOffsetAndModel, belief, {}).empty());
}

}  // namespace rcap
