// Fragility from an IDA (study/ida.hpp): the records that reach each limit state at each
// stripe, and the lognormal fit recovering the capacities' distribution it was drawn from.

#include <fmt/format.h>

#include <cmath>
#include <random>

#include "bridgepound/core/error.hpp"
#include "bridgepound/study/ida.hpp"
#include "support.hpp"

namespace {

namespace bp = bridgepound;

const std::string kHeader =
    "case,motion,model,sa_g,scale,peak_abs_displacement_m,max_displacement_m,min_displacement_m,peak_time_s,"
    "closures_left,closures_right,impacts_left,impacts_right,input_J,impact_dissipated_J,deck_impact_loss_J,"
    "equivalent_damper_J,damping_J,balance_error_rel\n";

std::string row(int i, const std::string& model, double sa, double max_x, double min_x, int closures, int impacts) {
  return fmt::format("{},r{},{},{},1,{},{},{},1,{},0,{},0,1,0,0,0,1,0\n", i, i, model, sa,
                     std::max(max_x, -min_x), max_x, min_x, closures, impacts);
}

TEST(Ida, EachLimitStateCountsTheRecordsThatReachIt) {
  // Two stripes; the left seat is checked against max x, the right against -min x.
  std::string csv = kHeader;
  csv += row(0, "gap-spring", 0.2, 0.05, -0.01, 0, 0);       // nothing
  csv += row(1, "gap-spring", 0.2, 0.05, -0.09, 2, 0);       // contact, right unseated (0.09 > 0.08)
  csv += row(2, "gap-spring", 0.4, 0.11, -0.01, 1, 0);       // contact, left unseated (0.11 > 0.10)
  csv += row(3, "gap-spring", 0.4, 0.09, -0.07, 0, 0);       // neither: 0.09 < 0.10, 0.07 < 0.08
  csv += row(4, "classical-impact", 0.2, 0.2, -0.2, 0, 3);   // contact (impacts), both unseated
  csv += row(5, "classical-impact", 0.4, 0.0, 0.0, 0, 0);
  const auto ida = bp::study::ida_fragility(csv, {0.10, 0.08, {}, {}}, "r.csv");
  EXPECT_EQ(ida.measure, "sa_g");
  ASSERT_EQ(ida.curves.size(), 4u);
  const auto& contact = ida.curves[0];
  EXPECT_EQ(contact.limit_state, "contact");
  EXPECT_EQ(contact.model, "gap-spring");
  ASSERT_EQ(contact.stripes.size(), 2u);
  EXPECT_EQ(contact.stripes[0].intensity, 0.2);
  EXPECT_EQ(contact.stripes[0].count, 2);
  EXPECT_EQ(contact.stripes[0].failures, 1);
  EXPECT_EQ(contact.stripes[1].failures, 1);
  const auto& unseat = ida.curves[1];
  EXPECT_EQ(unseat.limit_state, "unseating");
  EXPECT_EQ(unseat.stripes[0].failures, 1);
  EXPECT_EQ(unseat.stripes[1].failures, 1);
  EXPECT_EQ(ida.curves[2].model, "classical-impact");
  EXPECT_EQ(ida.curves[2].stripes[0].failures, 1);
  EXPECT_EQ(ida.curves[3].stripes[0].failures, 1);
  EXPECT_EQ(ida.curves[3].stripes[1].failures, 0);
  EXPECT_FALSE(ida.curves[3].fit) << "failures that fall with intensity have no fit";
  EXPECT_FALSE(ida.curves[3].no_fit.empty());
  // No seat widths: no unseating curve.
  EXPECT_EQ(bp::study::ida_fragility(csv, {}, "r.csv").curves.size(), 2u);
  // Not an IDA: no intensity column, or a varied key.
  EXPECT_THROW(bp::study::ida_fragility(bptest::replace_once(csv, "sa_g,", "x,"), {}, "r.csv"), bp::InputError);
  EXPECT_THROW(bp::study::ida_fragility(bptest::replace_once(csv, "scale,", "abutments.gap,"), {}, "r.csv"),
               bp::InputError);
}

TEST(Ida, ABackfillReachesItsCapacityWhereTheDeckPushesItThere) {
  // Right fill at max x >= 0.05 (g + P / k), left at -min x >= 0.04; model 2's not fitted.
  std::string csv = kHeader;
  csv += row(0, "gap-spring", 0.2, 0.049, -0.01, 1, 0);
  csv += row(1, "gap-spring", 0.2, 0.05, -0.01, 1, 0);       // the right fill, exactly at its capacity
  csv += row(2, "gap-spring", 0.4, 0.01, -0.041, 1, 0);      // the left fill
  csv += row(3, "gap-spring", 0.4, 0.01, -0.039, 1, 0);
  csv += row(4, "classical-impact", 0.2, 0.2, -0.2, 0, 3);
  csv += row(5, "classical-impact", 0.4, 0.2, -0.2, 0, 3);
  bp::study::LimitThresholds s;
  s.right_fill_m = 0.05, s.left_fill_m = 0.04;
  const auto ida = bp::study::ida_fragility(csv, s, "r.csv");
  ASSERT_EQ(ida.curves.size(), 4u) << "contact and backfill, two models";
  EXPECT_EQ(ida.curves[1].limit_state, "backfill");
  EXPECT_EQ(ida.curves[1].stripes[0].failures, 1);
  EXPECT_EQ(ida.curves[1].stripes[1].failures, 1);
  EXPECT_EQ(ida.curves[3].model, "classical-impact");
  EXPECT_FALSE(ida.curves[3].fit);
  EXPECT_NE(ida.curves[3].no_fit.find("abutment mass"), std::string::npos);
}

TEST(Ida, TheFitRecoversTheCapacitiesItWasDrawnFrom) {
  // 400 records, each unseating above its own capacity C ~ lognormal(theta = 0.6 g,
  // beta = 0.4) (a fixed seed), analysed at 12 stripes: the fit over the stripes finds theta
  // and beta within three of its standard errors.
  constexpr double theta = 0.6, beta = 0.4, seat = 0.1;
  std::mt19937_64 rng(2015);
  std::normal_distribution<double> z;
  std::vector<double> capacity(400);
  for (auto& c : capacity) c = theta * std::exp(beta * z(rng));
  std::string csv = kHeader;
  int i = 0;
  for (std::size_t r = 0; r < capacity.size(); ++r)
    for (int s = 1; s <= 12; ++s) {
      const double sa = 0.1 * s;
      csv += row(i++, "gap-spring", sa, seat * sa / capacity[r], -0.001, 1, 0);
    }
  const auto ida = bp::study::ida_fragility(csv, {seat, seat, {}, {}}, "drawn");
  ASSERT_EQ(ida.curves.size(), 2u);
  const auto& fit = ida.curves[1].fit;
  ASSERT_TRUE(fit);
  EXPECT_NEAR(std::log(fit->theta / theta), 0.0, 3.0 * fit->se_ln_theta);
  EXPECT_NEAR(fit->beta, beta, 3.0 * fit->se_beta);
  BP_MEASURED("IDA of 400 drawn capacities: theta %.4f (drawn 0.6, se of ln %.3f), beta %.4f (drawn 0.4, se %.3f)",
              fit->theta, fit->se_ln_theta, fit->beta, fit->se_beta);
}

}  // namespace
