// Scale recovery (Eq. 1) through the external-prior protocol with the
// stand-in prior (`hippo standin-prior`), which scales the true surface by an
// unknown factor and adds noise and outliers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dreamer_test_util.h"
#include "hippo/dreamer/dreamer.h"

namespace hippo {
namespace {

using test::SceneFrame;

DreamerOptions StandinOptions(const SceneFrame& s, double scale, int seed) {
  DreamerOptions o;
  o.backend = PriorBackend::kExternal;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", scale);
  o.external.command = {HIPPO_CLI_PATH, "standin-prior", "--scene", s.dir.string(), "--im-id", "0",
                        "--obj-id", "1", "--scale", buf, "--seed", std::to_string(seed)};
  o.external.timeout_s = 60;
  return o;
}

std::vector<double> Scales() {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(std::log(0.1), std::log(10.0));
  std::vector<double> s = {0.1, 10.0};
  for (int i = 0; i < 3; ++i) s.push_back(std::exp(u(rng)));
  return s;
}

TEST(ScaleRecovery, SugarBoxStandinScalesWithinTwoPercent) {
  HIPPO_REQUIRE_SHARED("ycb_textured/004_sugar_box");
  const SceneFrame& s = test::SugarLoop16();
  const double gt_side = ComputeObb(s.model.vertices_).MaxSide();
  int k = 0;
  for (const double scale : Scales()) {
    ++k;
    const DreamerResult r = Dream(s.frame, s.mask, StandinOptions(s, scale, k));
    ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
    const double err = r.scale / scale - 1;
    const double side = ComputeObb(r.mesh.vertices_).MaxSide();
    const double side_err = side / gt_side - 1;
    const double cd = test::ChamferX1e3(r.mesh, r.cam_from_obj, s);

    DreamerOptions ablation = StandinOptions(s, scale, k);
    ablation.sor.enabled = false;
    const DreamerResult ra = Dream(s.frame, s.mask, ablation);
    const double err_nosor = ra.ok() ? ra.scale / scale - 1 : std::nan("");
    std::printf("[ measured ] scale %.4f seed %d: s %.5f, error %+.2f %% (no SOR: %+.2f %%), mesh max OBB side "
                "%.1f mm vs GT %.1f mm (%+.2f %%), CD x1e3 %.3f\n",
                scale, k, r.scale, 100 * err, 100 * err_nosor, 1e3 * side, 1e3 * gt_side, 100 * side_err, cd);
    EXPECT_LT(std::abs(err), 0.02) << "scale " << scale;
    EXPECT_LT(std::abs(side_err), 0.02) << "scale " << scale;
    // The ablation, asserted: on this clean render SOR is not what holds the
    // scale (measured: no SOR 0.2-0.5 %, with SOR 0.7-0.95 %); it must not
    // break it either. Where SOR matters is the next test.
    EXPECT_LT(std::abs(err_nosor), 0.02) << "scale " << scale;
  }
}

// Mixed pixels (a real sensor's depth edges land between object and
// background): 3 % of the object's pixels pushed 0.1-0.4 m back, the outliers
// the statistical outlier removal of Eq. 2 is there for.
TEST(ScaleRecovery, SorRemovesMixedPixels) {
  HIPPO_REQUIRE_SHARED("ycb_textured/004_sugar_box");
  const SceneFrame& s = test::SugarLoop16();
  RgbdFrame frame = s.frame;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  int pushed = 0;
  for (size_t i = 0; i < frame.depth.data.size(); ++i)
    if (s.mask.data[i] && frame.depth.data[i] > 0 && u(rng) < 0.03)
      frame.depth.data[i] += float(0.1 + 0.3 * u(rng)), ++pushed;
  const double scale = 2.0;
  DreamerOptions o = StandinOptions(s, scale, 1);
  const DreamerResult with = Dream(frame, s.mask, o);
  o.sor.enabled = false;
  const DreamerResult without = Dream(frame, s.mask, o);
  ASSERT_TRUE(with.ok()) << with.message;
  const double err = std::abs(with.scale / scale - 1);
  const double err_without = without.ok() ? std::abs(without.scale / scale - 1) : 1.0;
  const double cd = test::ChamferX1e3(with.mesh, with.cam_from_obj, s);
  const double cd_without = without.ok() ? test::ChamferX1e3(without.mesh, without.cam_from_obj, s) : 1e9;
  const double side = ComputeObb(with.mesh.vertices_).MaxSide();
  const double side_without = without.ok() ? ComputeObb(without.mesh.vertices_).MaxSide() : 0;
  std::printf("[ measured ] %d mixed pixels: scale error %.2f %% with SOR, %.2f %% without; CD x1e3 %.3f / %.3f; "
              "max OBB side %.1f / %.1f mm\n", pushed, 100 * err, 100 * err_without, cd, cd_without, 1e3 * side,
              1e3 * side_without);
  // Measured: scale error 0.31 % with SOR, 0.64 % without; CD x1e3 0.134 / 0.170.
  // Eq. 1's box is already robust (the scale barely moves); SOR's gain is in
  // the mesh, where the pushed-back points would otherwise stay.
  EXPECT_LT(err, 0.02);
  EXPECT_GT(err_without, err) << "SOR made no difference to the scale";
  EXPECT_GT(cd_without, 1.1 * cd) << "SOR made no difference to the mesh: the ablation tests nothing";
}

// The similarity-fit alternative (Umeyama on pixel pairs, then
// point-to-plane ICP) recovers the scale as well.
TEST(ScaleRecovery, SimilarityFitWithinTwoPercent) {
  HIPPO_REQUIRE_SHARED("ycb_textured/004_sugar_box");
  const test::SceneFrame& s = test::SugarLoop16();
  for (const double scale : {0.3, 4.2}) {
    DreamerOptions o = StandinOptions(s, scale, 3);
    o.scale.method = AlignMethod::kSimilarity;
    const DreamerResult r = Dream(s.frame, s.mask, o);
    ASSERT_EQ(r.status, DreamStatus::kOk) << r.message;
    const double cd = test::ChamferX1e3(r.mesh, r.cam_from_obj, s);
    std::printf("[ measured ] similarity fit, scale %.2f: s %.5f (%+.2f %%), CD x1e3 %.3f\n", scale, r.scale,
                100 * (r.scale / scale - 1), cd);
    EXPECT_LT(std::abs(r.scale / scale - 1), 0.02);
    EXPECT_LT(cd, 2.0);
  }
}

}  // namespace
}  // namespace hippo
