#include "sonar/policy/dar_scorer.hpp"

#include <limits>

#include <gtest/gtest.h>

#include "sonar/policy/target_locker.hpp"
#include "test_util.hpp"

namespace sonar::policy {
namespace {

using mapping::FusionMaps;

/// A 10 m x 10 m map (5 cm cells) with two frontier candidates: cell A near the TPM's
/// predicted target, cell B in a high-value region far from it.
struct TwoFrontiers {
  core::GridGeometry g{Eigen::Vector2d(-5.0, -5.0), 0.05, 200, 200};
  core::CellIndex a = g.index(Eigen::Vector2d(3.0, 3.0));
  core::CellIndex b = g.index(Eigen::Vector2d(-3.0, -3.0));
  std::vector<Eigen::Vector2d> predicted{Eigen::Vector2d(3.2, 3.0)};
  FusionMaps::FloatLayer value = FusionMaps::FloatLayer::Zero(200, 200);
  core::CellIndex lo{0, 0}, hi{199, 199};
  TwoFrontiers() {
    value(a.row, a.col) = 0.1f;
    value(b.row, b.col) = 1.0f;
  }
  core::CellIndex choose(double sci, const Components& c = {}) const {
    const DarScorer dar;
    const auto scores = dar.score(g, {a, b}, predicted, value, lo, hi, darWeights(sci, c));
    return scores[DarScorer::best(scores)].cell;
  }
};

TEST(Dar, LowSciFollowsThePredictionHighSciTheValueMap) {
  const TwoFrontiers w;
  EXPECT_EQ(w.choose(0.05), w.a);  // sparse: w_pred = 0.95
  EXPECT_EQ(w.choose(0.95), w.b);  // dense: w_vlm = 0.95
  // The switch-over lies between: the arg max moves once as SCI grows.
  int switches = 0;
  core::CellIndex last = w.choose(0.0);
  for (double sci = 0.0; sci <= 1.0 + 1e-9; sci += 0.01) {
    const auto c = w.choose(sci);
    switches += c != last;
    last = c;
  }
  EXPECT_EQ(switches, 1);
}

TEST(Dar, ScoreIsThePaperFormula) {
  const TwoFrontiers w;
  DarConfig config;
  config.epsilon = 0.5;
  const DarScorer dar(config);
  const DarWeights weights{0.7, 0.3};
  const auto s = dar.score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights);
  ASSERT_EQ(s.size(), 2u);
  // D normalised by the farthest map corner from the predicted point.
  const double d_max = (w.g.position({0, 0}) - w.predicted[0]).norm();
  for (const auto& f : s) {
    const double d = (w.g.position(f.cell) - w.predicted[0]).norm() / d_max;
    EXPECT_NEAR(f.d_norm, d, 1e-9);
    EXPECT_NEAR(f.dar, 0.7 / (d + 0.5) + 0.3 * w.value(f.cell.row, f.cell.col), 1e-6);
  }
}

TEST(Dar, TravelCostIsChargedPerMetreOfPath) {
  const TwoFrontiers w;
  const DarWeights weights{0.05, 0.95};  // dense: the value map picks B
  const std::vector<float> path{12.0f, 3.0f};
  DarConfig paper_config;
  paper_config.travel_cost_per_m = 0.0;  // the paper's DAR
  const auto paper = DarScorer(paper_config)
                         .score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights, path);
  EXPECT_EQ(paper[DarScorer::best(paper)].cell, w.b);
  // The default charges 0.2 per metre (chosen on train houses, docs/results.md stop 36).
  const auto by_default =
      DarScorer().score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights, path);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(by_default[i].dar, paper[i].dar - 0.2 * path[i], 1e-6);
  DarConfig config;
  config.travel_cost_per_m = 0.05;
  const auto charged =
      DarScorer(config).score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights, path);
  for (int i = 0; i < 2; ++i) {
    EXPECT_FLOAT_EQ(charged[i].path_m, path[i]);
    EXPECT_NEAR(charged[i].dar, paper[i].dar - 0.05 * path[i], 1e-9);
  }
  // B 27 m farther by path costs it 1.35, more than its lead in DAR (about 0.8): A wins.
  const std::vector<float> far_b{3.0f, 30.0f};
  const auto s =
      DarScorer(config).score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights, far_b);
  EXPECT_EQ(s[DarScorer::best(s)].cell, w.a);
  EXPECT_THROW(
      DarScorer(config).score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights, {1.0f}),
      std::invalid_argument);
}

TEST(Dar, GivenPathDistancesReplaceTheStraightLine) {
  const TwoFrontiers w;
  const DarWeights weights{0.95, 0.05};  // sparse: the prediction picks A (0.2 m away) ...
  const DarScorer dar;
  const auto straight = dar.score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights);
  EXPECT_EQ(straight[DarScorer::best(straight)].cell, w.a);
  // ... unless a wall puts it 9 m away by path, and B 4 m.
  const PredictedDistances along{{9.0f, 4.0f}, 10.0};
  const auto s = dar.score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights, {}, &along);
  EXPECT_EQ(s[DarScorer::best(s)].cell, w.b);
  EXPECT_NEAR(s[0].d_norm, 0.9, 1e-9);
  EXPECT_NEAR(s[1].d_norm, 0.4, 1e-9);
  EXPECT_NEAR(s[1].dar, 0.95 / (0.4 + 0.5) + 0.05 * 1.0, 1e-6);
  // Not connected to the prediction: the farthest, D = 1.
  const PredictedDistances cut{{std::numeric_limits<float>::infinity(), 4.0f}, 10.0};
  EXPECT_DOUBLE_EQ(
      dar.score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights, {}, &cut)[0].d_norm,
      1.0);
  const PredictedDistances one{{1.0f}, 10.0};
  EXPECT_THROW(dar.score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights, {}, &one),
               std::invalid_argument);
}

TEST(Dar, TheValueCanBeScaledByTheCandidatesBest) {
  TwoFrontiers w;
  w.value(w.a.row, w.a.col) = 0.05f;  // the map's best cell (1.0) is elsewhere
  w.value(w.b.row, w.b.col) = 0.2f;
  w.value(0, 0) = 1.0f;
  const DarWeights weights{0.3, 0.7};
  const auto map_scaled =
      DarScorer().score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights);
  EXPECT_EQ(map_scaled[DarScorer::best(map_scaled)].cell, w.a);  // B's lead in V is too small
  DarConfig config;
  config.value_over_candidates = true;
  const auto s =
      DarScorer(config).score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights);
  EXPECT_NEAR(s[0].value, 0.25, 1e-6);
  EXPECT_NEAR(s[1].value, 1.0, 1e-6);
  EXPECT_EQ(s[DarScorer::best(s)].cell, w.b);
  // No value anywhere among the candidates: the term is 0, not a division by zero.
  w.value(w.a.row, w.a.col) = w.value(w.b.row, w.b.col) = 0.0f;
  for (const auto& f :
       DarScorer(config).score(w.g, {w.a, w.b}, w.predicted, w.value, w.lo, w.hi, weights))
    EXPECT_EQ(f.value, 0.0);
}

TEST(Dar, WeightsFollowSciAndTheSwitches) {
  const DarWeights w = darWeights(0.25, {});
  EXPECT_DOUBLE_EQ(w.w_pred, 0.75);
  EXPECT_DOUBLE_EQ(w.w_vlm, 0.25);
  Components no_tpm;
  no_tpm.tpm = false;
  EXPECT_DOUBLE_EQ(darWeights(0.25, no_tpm).w_vlm, 1.0);
  EXPECT_DOUBLE_EQ(darWeights(0.25, no_tpm).w_pred, 0.0);
  Components no_vm;
  no_vm.vm = false;
  EXPECT_DOUBLE_EQ(darWeights(0.9, no_vm).w_pred, 1.0);
  EXPECT_DOUBLE_EQ(darWeights(0.9, no_vm).w_vlm, 0.0);
  // Without TPM the value map decides even at low SCI; without VM the prediction at high SCI.
  const TwoFrontiers t;
  EXPECT_EQ(t.choose(0.05, no_tpm), t.b);
  EXPECT_EQ(t.choose(0.95, no_vm), t.a);
  // STL / MOL do not touch the weights.
  Components no_stl, no_mol;
  no_stl.stl = false;
  no_mol.mol = false;
  EXPECT_DOUBLE_EQ(darWeights(0.4, no_stl).w_pred, 0.6);
  EXPECT_DOUBLE_EQ(darWeights(0.4, no_mol).w_vlm, 0.4);
}

TEST(Dar, ComponentListParsing) {
  const Components c = componentsWithout({"MOL", "VM"}, "--disable");
  EXPECT_TRUE(c.stl);
  EXPECT_FALSE(c.mol);
  EXPECT_TRUE(c.tpm);
  EXPECT_FALSE(c.vm);
  EXPECT_EQ(disabledNames(c), (std::vector<std::string>{"MOL", "VM"}));
  EXPECT_TRUE(c.floors);
  const Components one_floor = componentsWithout({"FLOORS"}, "--disable");
  EXPECT_FALSE(one_floor.floors);
  EXPECT_TRUE(one_floor.stl && one_floor.mol && one_floor.tpm && one_floor.vm);
  EXPECT_EQ(disabledNames(one_floor), (std::vector<std::string>{"FLOORS"}));
  EXPECT_NE(test::errorOf([] { componentsWithout({"XYZ"}, "--disable"); }).find("XYZ"),
            std::string::npos);
  EXPECT_NE(test::errorOf([] { componentsWithout({"STL", "MOL"}, "--disable"); }), "(no error)");
  EXPECT_NE(test::errorOf([] { componentsWithout({"TPM", "VM"}, "--disable"); }), "(no error)");
}

/// Maps where the single-target and multi-object layers disagree about where the target is:
/// region T has only SMap_target (the multi map says "chair" there), region M only the multi map
/// with the target label, region O both.
struct LockWorld {
  static constexpr int kTarget = 10;  // toilet
  static constexpr int kOther = 0;    // chair
  FusionMaps m;
  core::CellIndex t{20, 20}, mm{60, 60}, o{100, 100};
  LockWorld() {
    m.geometry = core::GridGeometry(Eigen::Vector2d::Zero(), 0.05, 128, 128);
    m.target_semantic = FusionMaps::ByteLayer::Zero(128, 128);
    m.target_confidence = FusionMaps::FloatLayer::Zero(128, 128);
    m.multi_label = FusionMaps::LabelLayer::Constant(128, 128, mapping::kNoLabel);
    m.multi_confidence = FusionMaps::FloatLayer::Zero(128, 128);
  }
  void target(const core::CellIndex& c, float conf) {
    m.target_semantic(c.row, c.col) = 1;
    m.target_confidence(c.row, c.col) = conf;
  }
  void multi(const core::CellIndex& c, int label, float conf) {
    m.multi_label(c.row, c.col) = static_cast<std::int16_t>(label);
    m.multi_confidence(c.row, c.col) = conf;
  }
  /// Both maps hold the target here.
  void fused(const core::CellIndex& c, float target_conf, float multi_conf) {
    target(c, target_conf);
    multi(c, kTarget, multi_conf);
  }
  std::optional<TargetLock> lock(const Components& c, const TargetLockerConfig& config = {}) const {
    return TargetLocker(config, c).find(m, kTarget, {0, 0}, {127, 127}, {});
  }
};

TEST(TargetLocker, EachLocalizationSwitchUsesExactlyItsMap) {
  LockWorld w;
  w.target(w.t, 0.95f);
  w.multi(w.t, LockWorld::kOther, 0.99f);    // only the single-target map has the target here
  w.multi(w.mm, LockWorld::kTarget, 0.98f);  // only the multi-object map has it here
  w.fused(w.o, 0.75f, 0.72f);                // both, with lower confidences
  Components full, no_stl, no_mol;
  no_stl.stl = false;
  no_mol.mol = false;
  const auto f = w.lock(full);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->peak, w.o);  // CMap_fusion exists only where both maps agree
  EXPECT_NEAR(f->confidence, 0.5 * (0.75 + 0.72), 1e-6);
  const auto s = w.lock(no_mol);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->peak, w.t);  // single-target map only
  const auto mo = w.lock(no_stl);
  ASSERT_TRUE(mo);
  EXPECT_EQ(mo->peak, w.mm);  // multi-object map only
}

TEST(TargetLocker, NoLockBelowTheThresholdOrInRejectedCells) {
  LockWorld w;
  w.fused(w.o, 0.69f, 0.69f);
  EXPECT_FALSE(w.lock({}));  // CMap_target must exceed 0.7
  w.target(w.o, 0.71f);
  EXPECT_TRUE(w.lock({}));
  std::vector<std::uint8_t> rejected(128 * 128, 0);
  rejected[w.o.row * 128 + w.o.col] = 1;
  EXPECT_FALSE(TargetLocker({}, {}).find(w.m, LockWorld::kTarget, {0, 0}, {127, 127}, rejected));
}

TEST(TargetLocker, TheMultiObjectMapVetoesATriggerInsteadOfSendingTheLockElsewhere) {
  LockWorld w;
  // A confident single-target trigger on what the multi-object map holds to be a chair, and a
  // weak fused cell 4 m away that meets no lock condition.
  w.target(w.t, 0.95f);
  w.multi(w.t, LockWorld::kOther, 0.99f);
  w.fused(w.o, 0.4f, 0.4f);
  EXPECT_FALSE(w.lock({}));  // no CMap_fusion near the trigger: no lock
  TargetLockerConfig anywhere;
  anywhere.trigger_radius_m = -1.0;
  const auto far = w.lock({}, anywhere);
  ASSERT_TRUE(far);
  EXPECT_EQ(far->peak, w.o);  // the whole-map reading sends the agent to the weak cell
  // A fused cell 0.4 m from the trigger, itself below the threshold, is the trigger's peak.
  const core::CellIndex beside{w.t.row, w.t.col + 8};
  w.fused(beside, 0.5f, 0.6f);
  const auto near = w.lock({});
  ASSERT_TRUE(near);
  EXPECT_EQ(near->peak, beside);
  EXPECT_NEAR(near->confidence, 0.55, 1e-6);
}

TEST(TargetLocker, TheBestEvidenceNeedsNoTriggerButRespectsItsFloorAndRejections) {
  LockWorld w;
  w.fused(w.o, 0.45f, 0.55f);
  w.fused(w.mm, 0.3f, 0.3f);
  const TargetLocker locker({}, {});
  EXPECT_FALSE(locker.find(w.m, LockWorld::kTarget, {0, 0}, {127, 127}, {}));
  const auto best = locker.findBest(w.m, LockWorld::kTarget, {0, 0}, {127, 127}, {}, 0.0);
  ASSERT_TRUE(best);
  EXPECT_EQ(best->peak, w.o);
  EXPECT_NEAR(best->confidence, 0.5, 1e-6);
  EXPECT_FALSE(locker.findBest(w.m, LockWorld::kTarget, {0, 0}, {127, 127}, {}, 0.6));
  std::vector<std::uint8_t> rejected(128 * 128, 0);
  rejected[w.o.row * 128 + w.o.col] = 1;
  const auto next = locker.findBest(w.m, LockWorld::kTarget, {0, 0}, {127, 127}, rejected, 0.0);
  ASSERT_TRUE(next);
  EXPECT_EQ(next->peak, w.mm);
}

TEST(TargetLocker, CentreIsTheWeightedMeanOfTheNeighbourhood) {
  LockWorld w;
  // A 3-cell bar; the peak at the left end, the others within 0.3 m; one far cell ignored.
  w.fused({50, 50}, 0.9f, 0.9f);
  w.fused({50, 52}, 0.8f, 0.8f);
  w.fused({50, 54}, 0.8f, 0.8f);
  w.fused({90, 90}, 0.75f, 0.75f);
  const auto l = w.lock({});
  ASSERT_TRUE(l);
  EXPECT_EQ(l->peak, (core::CellIndex{50, 50}));
  const auto& g = w.m.geometry;
  const Eigen::Vector2d expected =
      (0.9 * g.position({50, 50}) + 0.8 * g.position({50, 52}) + 0.8 * g.position({50, 54})) / 2.5;
  EXPECT_LT((l->centre_m - expected).norm(), 1e-6);
  EXPECT_EQ(l->cells_m.size(), 3u);
}

}  // namespace
}  // namespace sonar::policy
