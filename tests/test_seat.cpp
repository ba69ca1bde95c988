// The unseating check at each abutment seat (abutments.seat_width: given, or the AASHTO /
// Caltrans minimum N = (305 + 2.5 L + 10 H)(1 + 0.000125 S^2) mm).

#include <cmath>
#include <string>

#include "bridgepound/core/error.hpp"
#include "bridgepound/io/bridge_file.hpp"
#include "bridgepound/run/response.hpp"
#include "bridgepound/run/run.hpp"
#include "support.hpp"

namespace {

using namespace bptest;
namespace bp = bridgepound;

std::string bridge_text(const std::string& deck, const std::string& pier, const std::string& abutments) {
  return "[deck]\nmass = 8e5\n" + deck + "[pier]\nstiffness = 4.93e7\n" + pier +
         "[abutments]\ngap = 0.025\nstiffness = 1.5e8\n" + abutments;
}

TEST(Seat, TheAashtoMinimumFromTheDecksLengthThePiersHeightAndTheSkew) {
  // L = 40 m, H = 7 m, S = 30 deg: (305 + 100 + 70)(1 + 0.000125 x 900) = 528.4375 mm.
  const auto b = bp::io::parse_bridge(bridge_text("length = 40\n", "height = 7\n",
                                                  "seat_width = \"aashto-minimum\"\n[abutments.left]\nskew = 30\n"),
                                      "b.toml");
  EXPECT_NEAR(*b.left.seat_width_m, 0.5284375, 1e-15);
  EXPECT_NEAR(*b.right.seat_width_m, 0.475, 1e-15);
  EXPECT_TRUE(b.warnings.empty());
}

TEST(Seat, ItsKeysAreChecked) {
  auto error_of = [](const std::string& deck, const std::string& pier, const std::string& ab) -> std::string {
    try {
      bp::io::parse_bridge(bridge_text(deck, pier, ab), "b.toml");
    } catch (const bp::InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("", "height = 7\n", "seat_width = \"aashto-minimum\"\n").find("deck.length and pier.height"),
            std::string::npos);
  EXPECT_NE(error_of("", "", "seat_width = -0.3\n").find("abutments.seat_width"), std::string::npos);
  EXPECT_NE(error_of("", "", "seat_width = \"wide\"\n").find("abutments.seat_width"), std::string::npos);
  EXPECT_NE(error_of("", "", "skew = 20\n").find("abutments.skew"), std::string::npos);  // nothing reads it
  // deck.length and pier.height that nothing reads: a warning each.
  const auto b = bp::io::parse_bridge(bridge_text("length = 40\n", "height = 7\n", "seat_width = \"24 in\"\n"), "b.toml");
  ASSERT_EQ(b.warnings.size(), 2u);
  EXPECT_NE(b.warnings[0].find("b.toml:3: deck.length has no effect"), std::string::npos) << b.warnings[0];
  EXPECT_NEAR(*b.right.seat_width_m, 0.6096, 1e-15);
}

TEST(Seat, TheMarginIsTheSeatLessTheDecksLargestDisplacementAwayFromIt) {
  auto b = example_bridge();
  b.right.seat_width_m = 0.04;
  b.left.seat_width_m = 1.0;
  const auto a = bp::run::analyze(b, bp::model::ModelKind::kGapSpring, synthetic_10s(), false);
  const auto p = bp::run::response(a);
  ASSERT_TRUE(p.right.seat && p.left.seat);
  EXPECT_EQ(p.right.seat->displacement_m, -a.result.deck_min_x_m);
  EXPECT_EQ(p.left.seat->displacement_m, a.result.deck_max_x_m);
  EXPECT_EQ(p.right.seat->margin_m, 0.04 + a.result.deck_min_x_m);
  EXPECT_EQ(p.right.seat->unseated, -a.result.deck_min_x_m > 0.04);
  EXPECT_FALSE(p.left.seat->unseated);
  EXPECT_TRUE(p.right.seat->unseated);  // (the synthetic record moves the deck 4 cm and more)
}

}  // namespace

namespace {

TEST(Seat, AHingesAashtoMinimumFromBothFramesLengthsAndTheirPiersMeanHeight) {
  // examples/two-frame-bridge.toml: frames of 240 and 160 ft on bents of 24 and 18 ft, so
  // L = 400 ft = 121.92 m and H = 21 ft = 6.4008 m; at a skew of 20 degrees.
  const std::string text = bptest::slurp(std::string(BRIDGEPOUND_SOURCE_DIR) + "/examples/two-frame-bridge.toml");
  const std::string at = "seat_width = \"24 in\"";
  const auto b = bridgepound::io::parse_bridge(bptest::replace_once(text, at, "seat_width = \"aashto-minimum\"\nskew = 20"),
                                               "f.toml");
  const auto& h = b.hinges.at(0);
  ASSERT_TRUE(h.seat_width_m);
  EXPECT_TRUE(h.seat_width_minimum);
  EXPECT_NEAR(*h.seat_width_m, (305.0 + 2.5 * 121.92 + 10.0 * 6.4008) * 1.05 * 1e-3, 1e-15);
  // A skew without the minimum, and the minimum without a frame's length, are errors.
  auto error = [&](const std::string& t) {
    try {
      bridgepound::io::parse_bridge(t, "f.toml");
    } catch (const bridgepound::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(bptest::replace_once(text, at, at + "\nskew = 20")).find("key 'hinges[1].skew'"), std::string::npos);
  EXPECT_NE(error(bptest::replace_once(bptest::replace_once(text, at, "seat_width = \"aashto-minimum\""),
                                       "length = \"160 ft\"", ""))
                .find("frames[1] and frames[2]'s length and pier.height too"),
            std::string::npos);
}

}  // namespace
