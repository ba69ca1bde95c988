// Tests of the ground-motion readers, the built-in records, prepare and Excitation.

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "bridgepound/core/error.hpp"
#include "bridgepound/motion/ground_motion.hpp"

namespace bm = bridgepound::motion;
using bridgepound::InputError;

namespace {

constexpr double kG = 9.80665;

/// Runs `f`, expects an InputError, and returns it (a default one if none was thrown).
InputError expect_input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got another exception: " << e.what();
    return InputError({});
  }
  ADD_FAILURE() << "expected InputError, nothing was thrown";
  return InputError({});
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

/// 64-bit FNV-1a over the samples' IEEE-754 bits, bytes taken low to high (so the hash does
/// not depend on the machine's byte order).
std::uint64_t fnv1a(const std::vector<double>& values) {
  std::uint64_t h = 14695981039346656037ull;
  for (const double v : values) {
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (int b = 0; b < 8; ++b) {
      h ^= (bits >> (8 * b)) & 0xFFu;
      h *= 1099511628211ull;
    }
  }
  return h;
}

/// A small AT2 text with the given line 4 and values (5 per line).
std::string at2_text(const std::string& line4, const std::string& units_line,
                     const std::vector<std::string>& values, const std::string& eol = "\n") {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on "literal" + string.
  std::string s;
  s.append("PEER NGA STRONG MOTION DATABASE RECORD").append(eol);
  s.append("Test Event, 1/1/2000, Test Station, 90").append(eol).append(units_line).append(eol).append(line4);
  for (std::size_t i = 0; i < values.size(); ++i) s.append(i % 5 == 0 ? eol : std::string("  ")).append(values[i]);
  s.append(eol);
  return s;
}

const std::vector<std::string> kSeven = {".1000000E+00", "-.2556093E-02", "0.00630",
                                         "-.6403182E-02", "1e-3", "+.5", "-0.25"};

void expect_seven(const bm::GroundMotion& m, double factor) {
  ASSERT_EQ(m.points(), 7u);
  const double expected[] = {0.1, -0.2556093e-2, 0.0063, -0.6403182e-2, 1e-3, 0.5, -0.25};
  for (std::size_t i = 0; i < 7; ++i) EXPECT_DOUBLE_EQ(m.accel_m_s2[i], expected[i] * factor);
}

// ---- the real records in the shared folder ----------------------------------------------

struct RecordRow {
  const char* file;
  double dt_s;
  std::size_t npts;
  double pga_g;       // 4 decimals, as the README gives it
  double pga_time_s;  // 2 decimals
  double duration_s;  // 2 decimals
};

// From /work/shared/data/ground-motions/README.md, table "Files".
const RecordRow kRecords[] = {
    {"elcentro-1940-ns-peer-i-elc180.at2", 0.01, 4000, 0.3129, 2.15, 39.99},
    {"elcentro-1940-ns-ngawest2-rsn6.at2", 0.01, 5372, 0.2808, 2.18, 53.71},
    {"elcentro-1940-ns-1559pts-dt002.at2", 0.02, 1559, 0.3188, 2.02, 31.16},
    {"whittier-1987-bell-gardens-jaboneria-207.at2", 0.005, 6852, 0.2294, 4.77, 34.26},
    {"whittier-1987-bell-gardens-jaboneria-297.at2", 0.005, 6853, 0.2221, 4.93, 34.26},
    {"northridge-1994-rinaldi-228.at2", 0.01, 1991, 0.8741, 2.56, 19.90},
    {"northridge-1994-sylmar-converter-142.at2", 0.005, 8773, 0.9234, 7.00, 43.86},
    {"kobe-1995-kjma-000.at2", 0.02, 7500, 0.8342, 8.52, 149.98},
    {"lomaprieta-1989-corralitos-000.at2", 0.005, 7995, 0.6447, 2.62, 39.97},
    {"sanfernando-1971-pacoima-dam-164.at2", 0.01, 4172, 1.2190, 7.75, 41.71},
    {"chichi-1999-tcu052-n.at2", 0.005, 18000, 0.4190, 34.01, 90.00},
};

std::filesystem::path shared_motions() { return BRIDGEPOUND_SHARED_MOTIONS; }

class RealRecord : public ::testing::TestWithParam<RecordRow> {};

TEST_P(RealRecord, MatchesTheReadmeTable) {
  const RecordRow& row = GetParam();
  const std::filesystem::path path = shared_motions() / row.file;
  if (!std::filesystem::exists(path)) {
    GTEST_SKIP() << "shared ground motions not found at " << shared_motions();
  }
  bm::MotionRequest request;
  request.source = path.string();
  const bm::GroundMotion m = bm::read_motion(request);
  EXPECT_EQ(m.source, path.string());
  EXPECT_FALSE(m.description.empty());
  EXPECT_DOUBLE_EQ(m.dt_s, row.dt_s);
  EXPECT_EQ(m.points(), row.npts);
  EXPECT_NEAR(m.pga_m_s2() / kG, row.pga_g, 0.5e-4 + 1e-12);
  EXPECT_NEAR(m.pga_time_s(), row.pga_time_s, 0.5e-2 + 1e-9);
  EXPECT_NEAR(m.duration_s(), row.duration_s, 0.5e-2 + 1e-9);
}

INSTANTIATE_TEST_SUITE_P(SharedFolder, RealRecord, ::testing::ValuesIn(kRecords),
                         [](const ::testing::TestParamInfo<RecordRow>& info) {
                           std::string name = info.param.file;
                           name = name.substr(0, name.find('.'));
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

TEST(RealRecords, ElCentroFirstTenSeconds) {
  const std::filesystem::path path = shared_motions() / "elcentro-1940-ns-peer-i-elc180.at2";
  if (!std::filesystem::exists(path)) {
    GTEST_SKIP() << "shared ground motions not found at " << shared_motions();
  }
  const bm::GroundMotion m = bm::read_motion({path.string(), bm::Format::kAt2});
  EXPECT_EQ(m.description, "IMPERIAL VALLEY 5/19/40 0439, EL CENTRO ARRAY #9, 180 (USGS STATION 117)");
  EXPECT_DOUBLE_EQ(m.accel_m_s2[0], -.6403182E-02 * kG);
  const bm::GroundMotion ten = bm::prepare(m, 1.0, 10.0);
  EXPECT_EQ(ten.points(), 1001u);
  EXPECT_DOUBLE_EQ(ten.pga_m_s2(), m.pga_m_s2());
}

// ---- AT2 from memory --------------------------------------------------------------------

TEST(At2, OldPeerHeader) {
  const auto m = bm::parse_at2(at2_text("NPTS=  7, DT= .01000 SEC", "ACCELERATION TIME HISTORY "
                                        "IN UNITS OF G. FILTER POINTS: HP=0.2 Hz LP=15.0 Hz",
                                        kSeven),
                               "old.at2");
  EXPECT_DOUBLE_EQ(m.dt_s, 0.01);
  expect_seven(m, kG);
  EXPECT_EQ(m.description, "Test Event, 1/1/2000, Test Station, 90");
}

TEST(At2, NgaHeaderWithFilterText) {
  const auto m = bm::parse_at2(
      at2_text("NPTS=      7, DT=   .0050 SEC,   0 POLE @    30.00000 HZ,  -5 POLE @      .05000",
               "ACCELERATION TIME SERIES IN UNITS OF G", kSeven),
      "nga.at2");
  EXPECT_DOUBLE_EQ(m.dt_s, 0.005);
  expect_seven(m, kG);
}

TEST(At2, SpacedHeaderOfTheKobeFile) {
  const auto m = bm::parse_at2(
      at2_text("NPTS =   7 , DT =   .020 SEC ,          ", "ACCELERATION TIME SERIES IN UNITS OF G",
               kSeven),
      "kobe.at2");
  EXPECT_DOUBLE_EQ(m.dt_s, 0.02);
  expect_seven(m, kG);
}

TEST(At2, NumbersFirstHeader) {
  const auto m = bm::parse_at2(
      at2_text("   7    0.0100    NPTS, DT", "ACCELERATION TIME SERIES IN UNITS OF G", kSeven),
      "west2.at2");
  EXPECT_DOUBLE_EQ(m.dt_s, 0.01);
  expect_seven(m, kG);
}

TEST(At2, CrlfLineEndings) {
  const auto m = bm::parse_at2(
      at2_text("NPTS=  7, DT= .01000 SEC", "UNITS OF G", kSeven, "\r\n"), "crlf.at2");
  EXPECT_DOUBLE_EQ(m.dt_s, 0.01);
  expect_seven(m, kG);
  EXPECT_EQ(m.description, "Test Event, 1/1/2000, Test Station, 90");
}

TEST(At2, NoFinalNewline) {
  std::string text = at2_text("NPTS=  7, DT= .01000 SEC", "UNITS OF G", kSeven);
  text.pop_back();
  expect_seven(bm::parse_at2(text, "nonl.at2"), kG);
}

TEST(At2, HandWrittenHeader) {
  const std::string text =
      "Data for El Centro 1940 North South Component (Peknold Version)\n"
      "7 points at equal spacing of 0.02 sec Points are listed in the format of 8F10.5\n"
      "The units are (g)\n"
      "NPTS=  7, DT= .02000 SEC\n"
      "   0.10000  -0.00256   0.00630  -0.00640   0.00100   0.50000  -0.25000";
  const auto m = bm::parse_at2(text, "hand.at2");
  EXPECT_EQ(m.points(), 7u);
  EXPECT_DOUBLE_EQ(m.dt_s, 0.02);
  EXPECT_DOUBLE_EQ(m.accel_m_s2[5], 0.5 * kG);
  EXPECT_EQ(m.description, "Data for El Centro 1940 North South Component (Peknold Version)");
}

TEST(At2, UnitsFromTheHeader) {
  const auto cm = bm::parse_at2(
      at2_text("NPTS=  7, DT= .01 SEC", "ACCELERATION IN UNITS OF CM/S/S", kSeven), "cm.at2");
  expect_seven(cm, 0.01);
  const auto cm2 =
      bm::parse_at2(at2_text("NPTS=  7, DT= .01 SEC", "UNITS: cm/sec/sec", kSeven), "cm.at2");
  expect_seven(cm2, 0.01);
  const auto gal = bm::parse_at2(at2_text("NPTS=  7, DT= .01 SEC", "UNITS GAL", kSeven), "gal.at2");
  expect_seven(gal, 0.01);
  const auto si = bm::parse_at2(at2_text("NPTS=  7, DT= .01 SEC", "UNITS OF M/S^2", kSeven), "m.at2");
  expect_seven(si, 1.0);
  const auto si2 = bm::parse_at2(at2_text("NPTS=  7, DT= .01 SEC", "UNITS M/S2", kSeven), "m.at2");
  expect_seven(si2, 1.0);
  // No units named: g.
  const auto none = bm::parse_at2(at2_text("NPTS=  7, DT= .01 SEC", "ACCELERATION", kSeven), "n.at2");
  expect_seven(none, kG);
}

TEST(At2Errors, UnknownUnits) {
  const auto e = expect_input_error([] {
    bm::parse_at2(at2_text("NPTS=  7, DT= .01 SEC", "ACCELERATION IN UNITS OF KM/H/S", kSeven),
                  "units.at2");
  });
  EXPECT_EQ(e.info().file, "units.at2");
  EXPECT_EQ(e.info().line, 3);
  EXPECT_EQ(e.info().value, "KM/H/S");
  EXPECT_TRUE(contains(e.what(), "units.at2:3:")) << e.what();
}

TEST(At2Errors, FewerValuesThanNpts) {
  const std::string text = at2_text("NPTS=  8, DT= .01 SEC", "UNITS OF G", kSeven);  // 6 lines
  const auto e = expect_input_error([&] { bm::parse_at2(text, "short.at2"); });
  EXPECT_EQ(e.info().line, 6);
  EXPECT_TRUE(contains(e.what(), "short.at2:6:")) << e.what();
  EXPECT_TRUE(contains(e.what(), "NPTS = 8")) << e.what();
  EXPECT_TRUE(contains(e.what(), "found only 7")) << e.what();
}

TEST(At2Errors, MoreValuesThanNpts) {
  const std::string text = at2_text("NPTS=  5, DT= .01 SEC", "UNITS OF G", kSeven);
  const auto e = expect_input_error([&] { bm::parse_at2(text, "long.at2"); });
  EXPECT_EQ(e.info().line, 6);  // the 6th value starts line 6
  EXPECT_EQ(e.info().value, "+.5");
  EXPECT_TRUE(contains(e.what(), "long.at2:6:")) << e.what();
}

TEST(At2Errors, NonNumericTokenOnLine7) {
  std::vector<std::string> values(15, "0.001");
  values[11] = "0.0O2";  // letter O: third line of values, line 7
  const auto e = expect_input_error(
      [&] { bm::parse_at2(at2_text("NPTS= 15, DT= .01 SEC", "UNITS OF G", values), "bad.at2"); });
  EXPECT_EQ(e.info().line, 7);
  EXPECT_EQ(e.info().value, "0.0O2");
  EXPECT_TRUE(contains(e.what(), "bad.at2:7:")) << e.what();
  EXPECT_TRUE(contains(e.what(), "0.0O2")) << e.what();
}

TEST(At2Errors, NonFiniteValue) {
  std::vector<std::string> values(7, "0.001");
  values[6] = "nan";
  const auto e = expect_input_error(
      [&] { bm::parse_at2(at2_text("NPTS= 7, DT= .01 SEC", "UNITS OF G", values), "nan.at2"); });
  EXPECT_EQ(e.info().line, 6);
  values[6] = "1e999";
  const auto e2 = expect_input_error(
      [&] { bm::parse_at2(at2_text("NPTS= 7, DT= .01 SEC", "UNITS OF G", values), "inf.at2"); });
  EXPECT_EQ(e2.info().line, 6);
  EXPECT_TRUE(contains(e2.what(), "inf.at2:6:")) << e2.what();
}

TEST(At2Errors, ZeroAndNegativeDt) {
  for (const char* line4 : {"NPTS=  7, DT= .000 SEC", "NPTS=  7, DT= -.01 SEC",
                            "   7    0.0    NPTS, DT", "NPTS=  7, DT= nan SEC"}) {
    const auto e = expect_input_error(
        [&] { bm::parse_at2(at2_text(line4, "UNITS OF G", kSeven), "dt.at2"); });
    EXPECT_EQ(e.info().line, 4) << line4;
    EXPECT_TRUE(contains(e.what(), "dt.at2:4:")) << e.what();
    EXPECT_TRUE(contains(e.what(), "DT")) << e.what();
  }
}

TEST(At2Errors, BadOrMissingNpts) {
  for (const char* line4 : {"DT= .01 SEC", "NPTS= 0, DT= .01 SEC", "NPTS= -7, DT= .01 SEC",
                            "NPTS= 7.5, DT= .01 SEC", "NPTS= 7", "7 NPTS, DT"}) {
    const auto e = expect_input_error(
        [&] { bm::parse_at2(at2_text(line4, "UNITS OF G", kSeven), "npts.at2"); });
    EXPECT_EQ(e.info().line, 4) << line4;
  }
}

TEST(At2Errors, TooFewLines) {
  const auto e = expect_input_error([] { bm::parse_at2("PEER\nevent\nUNITS OF G\n", "x.at2"); });
  EXPECT_EQ(e.info().file, "x.at2");
  EXPECT_EQ(e.info().line, 3);
}

// ---- two-column and single-column ---------------------------------------------------------

TEST(TwoColumn, UniformWithHeaderCommentsAndCommas) {
  const std::string text =
      "time_s, accel_g\n"
      "# a comment\n"
      "0.00, 0.0\n"
      "\n"
      "0.01, 0.5\r\n"
      "% another comment\n"
      "0.02  -0.25\n"
      "0.03\t+1e-2";
  const auto m = bm::parse_two_column(text, "two.txt", bm::AccelUnits::kG);
  EXPECT_DOUBLE_EQ(m.dt_s, 0.01);
  ASSERT_EQ(m.points(), 4u);
  EXPECT_DOUBLE_EQ(m.accel_m_s2[1], 0.5 * kG);
  EXPECT_DOUBLE_EQ(m.accel_m_s2[2], -0.25 * kG);
  EXPECT_DOUBLE_EQ(m.accel_m_s2[3], 0.01 * kG);
  const auto si = bm::parse_two_column(text, "two.txt", bm::AccelUnits::kMetersPerSecond2);
  EXPECT_DOUBLE_EQ(si.accel_m_s2[1], 0.5);
}

TEST(TwoColumn, StartTimeIsRebased) {
  const auto m = bm::parse_two_column("5.0 1\n5.5 2\n6.0 3\n", "late.txt",
                                      bm::AccelUnits::kMetersPerSecond2);
  EXPECT_DOUBLE_EQ(m.dt_s, 0.5);
  EXPECT_EQ(m.points(), 3u);
  EXPECT_DOUBLE_EQ(m.duration_s(), 1.0);
  EXPECT_TRUE(contains(m.description, "re-based")) << m.description;
}

TEST(TwoColumn, NonUniformTimeStepNamesTheLine) {
  const auto e = expect_input_error([] {
    bm::parse_two_column("0.00 0\n0.01 0\n0.02 0\n# gap\n0.035 0\n", "nu.txt", bm::AccelUnits::kG);
  });
  EXPECT_EQ(e.info().line, 5);
  EXPECT_TRUE(contains(e.what(), "nu.txt:5:")) << e.what();
  EXPECT_TRUE(contains(e.what(), "non-uniform")) << e.what();
}

TEST(TwoColumn, DecreasingTimes) {
  const auto e = expect_input_error(
      [] { bm::parse_two_column("0 0\n1 0\n2 0\n1.5 0\n", "dec.txt", bm::AccelUnits::kG); });
  EXPECT_EQ(e.info().line, 4);
  EXPECT_TRUE(contains(e.what(), "decreasing")) << e.what();
  const auto e2 = expect_input_error(
      [] { bm::parse_two_column("1 0\n0 0\n", "dec2.txt", bm::AccelUnits::kG); });
  EXPECT_EQ(e2.info().line, 2);
  const auto e3 = expect_input_error(
      [] { bm::parse_two_column("0 0\n0 0\n", "rep.txt", bm::AccelUnits::kG); });
  EXPECT_EQ(e3.info().line, 2);
}

TEST(TwoColumn, WrongNumberOfColumnsOrTokens) {
  const auto e = expect_input_error(
      [] { bm::parse_two_column("0 0\n0.01 0 7\n", "three.txt", bm::AccelUnits::kG); });
  EXPECT_EQ(e.info().line, 2);
  const auto e2 = expect_input_error(
      [] { bm::parse_two_column("0 0\n0.01 x\n", "tok.txt", bm::AccelUnits::kG); });
  EXPECT_EQ(e2.info().line, 2);
  EXPECT_EQ(e2.info().value, "x");
  // A header is skipped only on line 1.
  const auto e3 = expect_input_error(
      [] { bm::parse_two_column("# comment\ntime accel\n0 0\n0.01 0\n", "hdr.txt", bm::AccelUnits::kG); });
  EXPECT_EQ(e3.info().line, 2);
  const auto e4 = expect_input_error(
      [] { bm::parse_two_column("0 0\n", "one.txt", bm::AccelUnits::kG); });
  EXPECT_EQ(e4.info().file, "one.txt");
}

TEST(SingleColumn, SeveralValuesPerLine) {
  const auto m = bm::parse_single_column("# accelerations in g\n0.0\n0.1 0.2\n\n-0.3 +0.4 .5",
                                         "one.txt", bm::AccelUnits::kG, 0.02);
  EXPECT_DOUBLE_EQ(m.dt_s, 0.02);
  ASSERT_EQ(m.points(), 6u);
  EXPECT_DOUBLE_EQ(m.accel_m_s2[3], -0.3 * kG);
  EXPECT_DOUBLE_EQ(m.accel_m_s2[5], 0.5 * kG);
  EXPECT_DOUBLE_EQ(m.duration_s(), 0.1);
}

TEST(SingleColumn, MissingDtAndBadTokens) {
  for (const double dt : {0.0, -0.01, std::nan("")}) {
    const auto e = expect_input_error(
        [&] { bm::parse_single_column("0\n1\n", "nodt.txt", bm::AccelUnits::kG, dt); });
    EXPECT_EQ(e.info().key, "motion.dt");
    EXPECT_EQ(e.info().file, "nodt.txt");
    EXPECT_TRUE(contains(e.what(), "not analysis.dt or --dt, the analysis step")) << e.what();
  }
  const auto e = expect_input_error(
      [] { bm::parse_single_column("0\n1\n2 abc\n", "tok.txt", bm::AccelUnits::kG, 0.01); });
  EXPECT_EQ(e.info().line, 3);
  EXPECT_EQ(e.info().value, "abc");
  expect_input_error([] { bm::parse_single_column("# nothing\n", "empty.txt", bm::AccelUnits::kG, 0.01); });
}

// ---- read_motion on files -----------------------------------------------------------------

class MotionFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("bridgepound_test_motion_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::filesystem::path dir_;
};

TEST_F(MotionFiles, AutoDetectsEachFormat) {
  const std::string at2 =
      write("a.at2", at2_text("NPTS=  7, DT= .01000 SEC", "UNITS OF G", kSeven));
  const auto m1 = bm::read_motion({at2});
  EXPECT_EQ(m1.source, at2);
  expect_seven(m1, kG);

  const std::string west2 =
      write("b.at2", at2_text("7    0.0100    NPTS, DT", "UNITS OF G", kSeven));
  expect_seven(bm::read_motion({west2}), kG);

  const std::string two = write("two.txt", "t,a\n0,0\n0.01,1\n0.02,2\n");
  const auto m2 = bm::read_motion({two, bm::Format::kAuto, bm::AccelUnits::kMetersPerSecond2});
  EXPECT_EQ(m2.points(), 3u);
  EXPECT_DOUBLE_EQ(m2.dt_s, 0.01);
  EXPECT_DOUBLE_EQ(m2.accel_m_s2[2], 2.0);

  const std::string one = write("one.txt", "0\n0.1\n0.2 0.3 0.4\n");
  const auto m3 = bm::read_motion({one, bm::Format::kAuto, bm::AccelUnits::kG, 0.005});
  EXPECT_EQ(m3.points(), 5u);
  EXPECT_DOUBLE_EQ(m3.dt_s, 0.005);
  EXPECT_DOUBLE_EQ(m3.accel_m_s2[4], 0.4 * kG);

  const auto e = expect_input_error([&] { bm::read_motion({one}); });
  EXPECT_EQ(e.info().key, "motion.dt");
  EXPECT_EQ(e.info().file, one);
}

TEST_F(MotionFiles, ExplicitFormatAndDefaultUnits) {
  // An AT2 header that names no units takes the request's units.
  const std::string at2 = write("c.at2", at2_text("NPTS=  7, DT= .01 SEC", "ACCELERATION", kSeven));
  expect_seven(bm::read_motion({at2, bm::Format::kAt2, bm::AccelUnits::kMetersPerSecond2}), 1.0);
  // A two-value-per-line file read as single-column on request.
  const std::string pairs = write("pairs.txt", "0 1\n2 3\n");
  EXPECT_EQ(bm::read_motion({pairs, bm::Format::kSingleColumn, bm::AccelUnits::kG, 0.01}).points(),
            4u);
}

TEST_F(MotionFiles, UnreadableFile) {
  const std::string missing = (dir_ / "no-such-file.at2").string();
  const auto e = expect_input_error([&] { bm::read_motion({missing}); });
  EXPECT_EQ(e.info().file, missing);
  EXPECT_TRUE(contains(e.what(), "cannot be read: no such file: " + missing)) << e.what();
  const auto e2 = expect_input_error([&] { bm::read_motion({dir_.string()}); });
  EXPECT_EQ(e2.info().file, dir_.string());
  EXPECT_TRUE(contains(e2.what(), "is a folder")) << e2.what();
  expect_input_error([] { bm::read_motion({""}); });
}

TEST(ReadMotion, BuiltinDispatch) {
  const auto m = bm::read_motion({"builtin:quiet?duration=2&dt=0.5"});
  EXPECT_EQ(m.source, "builtin:quiet?duration=2&dt=0.5");
  EXPECT_EQ(m.points(), 5u);
}

// ---- built-ins ----------------------------------------------------------------------------

TEST(Synthetic, ShapeAndPga) {
  const auto m = bm::builtin_motion("synthetic");
  EXPECT_EQ(m.source, "builtin:synthetic");
  EXPECT_EQ(m.points(), 2001u);
  EXPECT_EQ(m.dt_s, 0.01);
  EXPECT_DOUBLE_EQ(m.duration_s(), 20.0);
  EXPECT_EQ(m.pga_m_s2(), 0.32 * 9.80665);
  EXPECT_EQ(m.accel_m_s2[0], 0.0);
  EXPECT_FALSE(std::signbit(m.accel_m_s2[0]));
  EXPECT_GT(m.pga_time_s(), 0.0);
  EXPECT_TRUE(contains(m.description, "Kanai-Tajimi")) << m.description;
  for (const double a : m.accel_m_s2) ASSERT_TRUE(std::isfinite(a));
}

TEST(Synthetic, Deterministic) {
  const auto a = bm::builtin_motion("synthetic");
  const auto b = bm::read_motion({"builtin:synthetic"});
  EXPECT_EQ(a.accel_m_s2, b.accel_m_s2);
}

// Pins the record to the last bit: the same constant must hold with g++ and clang++ on any
// machine. If the generator is changed on purpose, update the constant (and say so).
TEST(Synthetic, Checksum) {
  EXPECT_EQ(fnv1a(bm::builtin_motion("synthetic").accel_m_s2), 0xcbb677c36170ecd4ull);
}

TEST(Synthetic, NotTrivial) {
  const auto m = bm::builtin_motion("synthetic");
  double sum2 = 0.0;
  for (const double a : m.accel_m_s2) sum2 += a * a;
  const double rms = std::sqrt(sum2 / static_cast<double>(m.points()));
  EXPECT_GT(rms, 0.05 * m.pga_m_s2());
  EXPECT_LT(rms, 0.5 * m.pga_m_s2());
  // Shaking is strongest inside the envelope's strong phase and has decayed by the end.
  double early = 0.0;
  double late = 0.0;
  for (std::size_t i = 0; i < m.points(); ++i) {
    const double t = static_cast<double>(i) * m.dt_s;
    if (t >= 2.0 && t <= 7.0) early = std::max(early, std::fabs(m.accel_m_s2[i]));
    if (t >= 18.0) late = std::max(late, std::fabs(m.accel_m_s2[i]));
  }
  EXPECT_GT(early, 4.0 * late);
}

TEST(Sine, ValuesAtSamples) {
  const auto m = bm::builtin_motion("sine?amplitude=3&frequency=1.5&duration=10&dt=0.005");
  EXPECT_EQ(m.points(), 2001u);
  EXPECT_DOUBLE_EQ(m.dt_s, 0.005);
  const double pi = 3.14159265358979323846;
  for (const std::size_t i : {0u, 1u, 17u, 333u, 1000u, 2000u}) {
    const double t = static_cast<double>(i) * 0.005;
    EXPECT_NEAR(m.accel_m_s2[i], 3.0 * std::sin(2.0 * pi * 1.5 * t), 1e-12) << i;
  }
  EXPECT_TRUE(contains(m.description, "sine amplitude 3 m/s2, 1.5 Hz")) << m.description;
}

TEST(Sine, DefaultsAndPhase) {
  const auto m = bm::builtin_motion("sine");
  EXPECT_EQ(m.points(), 2001u);
  EXPECT_DOUBLE_EQ(m.dt_s, 0.005);
  EXPECT_NEAR(m.accel_m_s2[50], 1.0, 1e-12);  // t = 0.25 s at 1 Hz
  const auto c = bm::builtin_motion("sine?phase=1.5707963267948966&amplitude=2");
  EXPECT_NEAR(c.accel_m_s2[0], 2.0, 1e-12);
}

TEST(Quiet, Zeros) {
  const auto m = bm::builtin_motion("quiet?duration=5&dt=0.01");
  EXPECT_EQ(m.points(), 501u);
  EXPECT_DOUBLE_EQ(m.dt_s, 0.01);
  for (const double a : m.accel_m_s2) ASSERT_EQ(a, 0.0);
  EXPECT_EQ(bm::builtin_motion("quiet").points(), 1001u);
}

TEST(Builtin, ErrorsNameTheWholeSource) {
  for (const std::string spec :
       {"elcentro", "sine?amplitude=3&freq=1", "sine?amplitude=abc", "sine?duration=0",
        "sine?dt=-0.01", "sine?amplitude=inf", "sine?amplitude=nan", "quiet?duration=1e999",
        "quiet?dt", "quiet?dt=0.01&dt=0.02", "quiet?amplitude=1", "synthetic?seed=-3", "synthetic?seed=1.5", "synthetic?pga=3",
        "sine?frequency=-1", "sine?amplitude=", "quiet?duration=5&"}) {
    const auto e = expect_input_error([&] { bm::builtin_motion(spec); });
    EXPECT_EQ(e.info().key, "motion.source") << spec;
    EXPECT_EQ(e.info().value, std::string("builtin:").append(spec));
    EXPECT_TRUE(contains(e.info().expected, "builtin:quiet?duration=D&dt=H")) << e.what();
  }
  const auto e = expect_input_error([] { bm::read_motion({"builtin:sine?freq=2"}); });
  EXPECT_EQ(e.info().value, "builtin:sine?freq=2");
}

TEST(Builtin, List) {
  const auto list = bm::builtin_list();
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].name, "synthetic");
  EXPECT_EQ(list[1].name, "sine");
  EXPECT_EQ(list[2].name, "quiet");
  for (const auto& b : list) EXPECT_FALSE(b.description.empty());
}

// ---- prepare ------------------------------------------------------------------------------

TEST(Prepare, ScaleAndWholeRecord) {
  const auto m = bm::builtin_motion("sine?amplitude=2&duration=1&dt=0.1");
  const auto p = bm::prepare(m, -1.5, 0.0);
  ASSERT_EQ(p.points(), m.points());
  for (std::size_t i = 0; i < m.points(); ++i) EXPECT_EQ(p.accel_m_s2[i], -1.5 * m.accel_m_s2[i]);
  EXPECT_EQ(p.dt_s, m.dt_s);
  EXPECT_EQ(p.source, m.source);
}

TEST(Prepare, TruncationKeepsTheFirstSampleAtOrAfterTheDuration) {
  const auto m = bm::builtin_motion("synthetic");
  EXPECT_EQ(bm::prepare(m, 1.0, 10.0).points(), 1001u);
  EXPECT_EQ(bm::prepare(m, 1.0, 10.005).points(), 1002u);
  EXPECT_EQ(bm::prepare(m, 1.0, 9.9999999999).points(), 1001u);
  EXPECT_EQ(bm::prepare(m, 1.0, 20.0).points(), 2001u);
  EXPECT_EQ(bm::prepare(m, 1.0, 20.0 + 1e-10).points(), 2001u);
  EXPECT_EQ(bm::prepare(m, 1.0, 0.001).points(), 2u);
  const auto q = bm::prepare(bm::builtin_motion("quiet?duration=30&dt=0.01"), 2.0, 10.0);
  EXPECT_EQ(q.points(), 1001u);
  EXPECT_DOUBLE_EQ(q.duration_s(), 10.0);
}

TEST(Prepare, Errors) {
  const auto m = bm::builtin_motion("synthetic");
  const auto e = expect_input_error([&] { bm::prepare(m, 1.0, 25.0); });
  EXPECT_EQ(e.info().key, "motion.duration");
  EXPECT_TRUE(contains(e.what(), "25")) << e.what();
  EXPECT_TRUE(contains(e.what(), "20 s")) << e.what();
  EXPECT_EQ(expect_input_error([&] { bm::prepare(m, 1.0, -1.0); }).info().key, "motion.duration");
  EXPECT_EQ(expect_input_error([&] { bm::prepare(m, 1.0, INFINITY); }).info().key,
            "motion.duration");
  EXPECT_EQ(expect_input_error([&] { bm::prepare(m, NAN, 0.0); }).info().key, "motion.scale");
  EXPECT_EQ(expect_input_error([&] { bm::prepare(m, INFINITY, 0.0); }).info().key, "motion.scale");
}

// ---- Excitation ---------------------------------------------------------------------------

TEST(Excitation, LinearBetweenSamples) {
  bm::GroundMotion m;
  m.dt_s = 0.5;
  m.accel_m_s2 = {1.0, 3.0, -2.0};
  const bm::Excitation a(m);
  EXPECT_DOUBLE_EQ(a(0.0), 1.0);
  EXPECT_DOUBLE_EQ(a(0.25), 2.0);   // mid-point: the mean
  EXPECT_DOUBLE_EQ(a(0.75), 0.5);
  EXPECT_DOUBLE_EQ(a(0.5), 3.0);
  EXPECT_DOUBLE_EQ(a(0.6), 3.0 + 0.2 * (-5.0));
  EXPECT_DOUBLE_EQ(a(-1.0), 1.0);   // clamped
  EXPECT_DOUBLE_EQ(a(1.0), -2.0);
  EXPECT_DOUBLE_EQ(a(5.0), -2.0);
  EXPECT_EQ(a.dt_s(), 0.5);
}

TEST(Excitation, MidpointsOfTheSyntheticRecord) {
  const auto m = bm::builtin_motion("synthetic");
  const bm::Excitation a(m);
  for (const std::size_t i : {0u, 100u, 555u, 1999u}) {
    const double mid = (static_cast<double>(i) + 0.5) * m.dt_s;
    EXPECT_NEAR(a(mid), 0.5 * (m.accel_m_s2[i] + m.accel_m_s2[i + 1]), 1e-12);
  }
}

// The record on a step grid (what the integrator's kernels read) is the call's value at
// each grid time to the last bit: four at a time where the CPU has AVX2, with the groups
// at t <= 0 and past the record's end, and every stride and start, the scalar way.
TEST(Excitation, SampleIsTheCallToTheLastBit) {
  const auto m = bm::builtin_motion("synthetic");
  const bm::Excitation a(m);
  const long past_end = static_cast<long>(m.points()) * 5;  // steps of dt/4 well past the end
  for (const double h : {m.dt_s, m.dt_s / 4.0, m.dt_s / 7.0, 0.3 * m.dt_s, 2.5 * m.dt_s})
    for (const long stride : {1L, 3L, 14L})
      for (const long first : {0L, 1L, 5L, 777L}) {
        const long count = std::max(1L, std::min(3001L, (past_end - first) / stride));
        std::vector<double> out(static_cast<std::size_t>(count), -1.0);
        a.sample(h, first, stride, count, out.data());
        long wrong = 0;
        for (long j = 0; j < count; ++j)
          if (std::bit_cast<std::uint64_t>(out[j]) !=
              std::bit_cast<std::uint64_t>(a(static_cast<double>(first + j * stride) * h)))
            ++wrong;
        EXPECT_EQ(wrong, 0) << "h " << h << ", stride " << stride << ", first " << first;
      }
  // A count that is no multiple of four, and none at all.
  std::vector<double> three(3);
  a.sample(m.dt_s, 10, 1, 3, three.data());
  for (int j = 0; j < 3; ++j) EXPECT_EQ(three[j], m.accel_m_s2[10 + j]);
  a.sample(m.dt_s, 0, 1, 0, nullptr);
}

// ---- Fuzzing findings (fuzz/README.md) ---------------------------------------------------

// Finding M1: a value finite in g overflowed to inf when converted to m/s2.
TEST(FuzzRegression, AnAccelerationThatOverflowsInSiIsRefused) {
  const std::string big = "1.7976931348623157e308";
  const auto single = expect_input_error(
      [&] { bm::parse_single_column("0.1\n" + big + "\n", "big.txt", bm::AccelUnits::kG, 0.01); });
  EXPECT_EQ(single.info().line, 2);
  EXPECT_EQ(single.info().value, big);
  EXPECT_TRUE(contains(single.what(), "overflows")) << single.what();
  const auto two = expect_input_error(
      [&] { bm::parse_two_column("0 0\n0.01 " + big + "\n", "big.csv", bm::AccelUnits::kG); });
  EXPECT_EQ(two.info().line, 2);
  const auto at2 = expect_input_error([&] {
    bm::parse_at2("title\nevent\nUNITS OF G\nNPTS= 2, DT= 0.01 SEC\n0.1 " + big + "\n", "big.at2");
  });
  EXPECT_EQ(at2.info().line, 5);
  // The same value in m/s2 is representable, and accepted.
  EXPECT_EQ(bm::parse_single_column("0.1\n" + big + "\n", "big.txt", bm::AccelUnits::kMetersPerSecond2, 0.01)
                .points(),
            2u);
}

// Finding M2: a two-column record whose two first times are 3.4e308 apart had dt = inf.
TEST(FuzzRegression, ATwoColumnStepThatOverflowsIsRefused) {
  const auto e = expect_input_error(
      [] { bm::parse_two_column("-1.7e308 0\n1.7e308 0\n", "wide.csv", bm::AccelUnits::kG); });
  EXPECT_EQ(e.info().line, 2);
  EXPECT_TRUE(contains(e.what(), "time step")) << e.what();
}

// Finding M3: subnormal time steps were accepted, and 1 / dt (the excitation's) is inf.
TEST(FuzzRegression, ASubnormalTimeStepIsRefused) {
  const auto at2 = expect_input_error(
      [] { bm::parse_at2("\n\n\nNPTS=2, DT=1e-320\n1 2\n", "tiny.at2"); });
  EXPECT_EQ(at2.info().line, 4);
  EXPECT_EQ(at2.info().value, "1E-320");
  expect_input_error([] { bm::parse_two_column("0 0\n1e-320 0\n", "tiny.csv", bm::AccelUnits::kG); });
  EXPECT_EQ(expect_input_error([] { bm::parse_single_column("1\n2\n", "t.txt", bm::AccelUnits::kG, 1e-320); })
                .info()
                .key,
            "motion.dt");
  expect_input_error([] { bm::builtin_motion("quiet?duration=1e-310&dt=1e-310"); });
  // A record's sample interval is 1e-6 to 10 s.
  expect_input_error([] { bm::parse_single_column("1\n2\n", "t.txt", bm::AccelUnits::kG, 9e-7); });
  EXPECT_EQ(bm::parse_single_column("1\n2\n", "t.txt", bm::AccelUnits::kG, 1e-6).points(), 2u);
  EXPECT_EQ(bm::parse_single_column("1\n2\n", "t.txt", bm::AccelUnits::kG, 10.0).points(), 2u);
}

// Finding M4: builtin:sine with a huge frequency gave NaN samples (sin of an infinite
// argument).
TEST(FuzzRegression, ASineWhoseArgumentOverflowsIsRefused) {
  const auto e = expect_input_error([] { bm::builtin_motion("sine?frequency=1e308&duration=1"); });
  EXPECT_EQ(e.info().key, "motion.source");
  EXPECT_TRUE(contains(e.what(), "2 pi F t + P is finite")) << e.what();
  // A large but representable argument is fine: sin is finite there.
  const auto m = bm::builtin_motion("sine?frequency=1e290&duration=1&dt=0.01");
  for (const double a : m.accel_m_s2) EXPECT_TRUE(std::isfinite(a));
}

// Finding M5: a record (or its scale) with samples near the largest double: finite samples,
// but the excitation between two of them, a_i + f (a_i+1 - a_i), overflowed to inf.
TEST(FuzzRegression, PrepareRefusesSamplesTheExcitationCannotInterpolate) {
  const auto sine = bm::builtin_motion("sine?amplitude=1.7976931348623157e308&dt=0.8");
  const auto e = expect_input_error([&] { bm::prepare(sine, 1.0, 0.0); });
  EXPECT_EQ(e.info().key, "motion.source");
  const auto ok = bm::builtin_motion("sine?amplitude=1e300&dt=0.8");
  const auto p = bm::prepare(ok, 1.0, 0.0);
  const bm::Excitation a(p);
  for (int i = 0; i <= 100; ++i) EXPECT_TRUE(std::isfinite(a(0.1 * i)));
  const auto scaled = expect_input_error([&] { bm::prepare(ok, 1e10, 0.0); });
  EXPECT_EQ(scaled.info().key, "motion.scale");
  EXPECT_EQ(scaled.info().value, "1e+10");
  EXPECT_TRUE(contains(scaled.what(), "before scaling")) << scaled.what();
}

// Finding M6: a record's duration, (points - 1) dt, overflowed to inf (dt = 1.8e308 s).
TEST(FuzzRegression, ARecordWhoseDurationOverflowsIsRefused) {
  const auto e = expect_input_error(
      [] { bm::parse_at2("\n\n\nNPTS=5, DT=1.7976931348623157e308\n1 2 3 4 5\n", "long.at2"); });
  EXPECT_EQ(e.info().line, 4);
  EXPECT_TRUE(contains(e.what(), "DT as the record's sample interval")) << e.what() << ": blamed on DT, not the duration";
  expect_input_error([] { bm::parse_two_column("-1e308 0\n0 0\n1e308 0\n", "long.csv", bm::AccelUnits::kG); });
  expect_input_error([] { bm::parse_single_column("1 2 3\n", "long.txt", bm::AccelUnits::kG, 1e308); });
  expect_input_error([] { bm::builtin_motion("quiet?duration=1.7976931348623157e308&dt=7e307"); });
}

}  // namespace

namespace {

/// The values of kSeven as the file's unit reads them, in m/s2: value for value what
/// accel_to_si gives (so gal divided by 100, to the bit).
std::vector<double> seven_in(bm::AccelUnits u) {
  std::vector<double> out;
  for (const auto& t : kSeven) out.push_back(bm::accel_to_si(std::stod(t), u));
  return out;
}

}  // namespace

TEST(At2, UnitsNamedWithoutTheWordUnits) {
  using U = bm::AccelUnits;
  const std::pair<const char*, U> cases[] = {
      {"ACCELERATION IN GAL", U::kCentimetersPerSecond2}, {"ACCELERATION (CM/S/S)", U::kCentimetersPerSecond2},
      {"ACCEL. CM/S2, FILTERED", U::kCentimetersPerSecond2}, {"ACCELERATION IN IN/S/S", U::kInchesPerSecond2},
      {"ACCELERATION TIME SERIES (FT/SEC/SEC)", U::kFeetPerSecond2}, {"ACCELERATION IN UNITS OF IN/S^2", U::kInchesPerSecond2},
      {"The units are (g)", U::kG}};
  for (const auto& [line, units] : cases) {
    const auto m = bm::parse_at2(at2_text("NPTS=  7, DT= .01 SEC", line, kSeven), "u.at2");
    EXPECT_EQ(m.accel_m_s2, seven_in(units)) << line;
  }
  // Two units named: which one is meant cannot be told.
  EXPECT_THROW(bm::parse_at2(at2_text("NPTS=  7, DT= .01 SEC", "ACCELERATION IN GAL (M/S/S)", kSeven), "two.at2"),
               InputError);
}

TEST(Motion, AGalRecordIsTheSameRecordInMetresPerSecondSquaredOver100ToTheBit) {
  std::string gal, si;
  for (std::size_t i = 0; i < kSeven.size(); ++i) {
    const double v = std::stod(kSeven[i]);
    gal += fmt::format("{} {}\n", 0.01 * static_cast<double>(i), v);
    si += fmt::format("{} {}\n", 0.01 * static_cast<double>(i), v / 100.0);  // shortest round trip
  }
  const auto a = bm::parse_two_column(gal, "gal.txt", bm::AccelUnits::kCentimetersPerSecond2);
  const auto b = bm::parse_two_column(si, "si.txt", bm::AccelUnits::kMetersPerSecond2);
  EXPECT_EQ(a.accel_m_s2, b.accel_m_s2);
  // Each unit by its name, as motion.units takes it.
  for (const char* name : {"g", "m/s2", "m/s^2", "cm/s2", "gal", "in/s2", "in/s/s", "ft/s2", "ft/s^2"})
    EXPECT_TRUE(bm::parse_accel_units(name).has_value()) << name;
  for (const char* name : {"G", "mm/s2", "in/s", "kips", ""}) EXPECT_FALSE(bm::parse_accel_units(name).has_value()) << name;
  EXPECT_EQ(bm::accel_to_si(1.0, bm::AccelUnits::kInchesPerSecond2), 0.0254);
  EXPECT_EQ(bm::accel_to_si(1.0, bm::AccelUnits::kFeetPerSecond2), 0.3048);
}

TEST(At2, ADtInMillisecondsIsHonouredAndAnotherUnitRefused) {
  const auto ms = bm::parse_at2(at2_text("NPTS=  7, DT= 10 MSEC", "UNITS OF G", kSeven), "ms.at2");
  EXPECT_EQ(ms.dt_s, 0.01);
  const auto sec = bm::parse_at2(at2_text("NPTS=  7, DT= .01 SECONDS", "UNITS OF G", kSeven), "s.at2");
  EXPECT_EQ(sec.dt_s, 0.01);
  const auto e = expect_input_error(
      [] { bm::parse_at2(at2_text("NPTS=  7, DT= 0.5 MIN", "UNITS OF G", kSeven), "min.at2"); });
  EXPECT_EQ(e.info().line, 4);
  EXPECT_EQ(e.info().value, "MIN");
  EXPECT_NE(e.info().expected.find("MSEC"), std::string::npos);
}

TEST(Motion, PaddingAppendsZerosForFreeVibrationAfterTheRecord) {
  const auto r = bm::parse_two_column("0 0.1\n0.01 0.2\n0.02 -0.1\n", "r.txt", bm::AccelUnits::kMetersPerSecond2);
  // Past the record's end without padding: refused, and the message says how.
  const auto e = expect_input_error([&] { (void)bm::prepare(r, 1.0, 1.0); });
  EXPECT_EQ(e.info().key, "motion.duration");
  EXPECT_NE(e.info().expected.find("motion.pad"), std::string::npos) << e.what();
  const auto p = bm::prepare(r, 2.0, 1.0, 0.985);
  EXPECT_EQ(p.analysis_end_s(), 1.0);
  ASSERT_EQ(p.points(), 101u);  // 0.02 s of record, 0.985 s of padding: ceil(98.5) more samples
  EXPECT_EQ(p.accel_m_s2[1], 0.4) << "scaled";
  for (std::size_t i = 3; i < p.points(); ++i) EXPECT_EQ(p.accel_m_s2[i], 0.0) << i;
  EXPECT_EQ(bm::prepare(r, 1.0, 0.0, 0.5).points(), 53u) << "the whole padded record";
  const auto neg = expect_input_error([&] { (void)bm::prepare(r, 1.0, 0.0, -1.0); });
  EXPECT_EQ(neg.info().key, "motion.pad");
}

TEST(Builtin, ASeedGivesAnotherRecordOfTheSameKind) {
  const auto a = bm::builtin_motion("synthetic"), b = bm::builtin_motion("synthetic?seed=7");
  const auto same = bm::builtin_motion("synthetic?seed=19400519");
  EXPECT_EQ(same.accel_m_s2, a.accel_m_s2) << "the default seed";
  ASSERT_EQ(b.points(), a.points());
  EXPECT_NE(b.accel_m_s2, a.accel_m_s2);
  EXPECT_EQ(b.pga_m_s2(), a.pga_m_s2()) << "scaled to the same PGA";
  EXPECT_EQ(bm::builtin_motion("synthetic?seed=7").accel_m_s2, b.accel_m_s2) << "deterministic";
  EXPECT_NE(b.description.find("seed 7"), std::string::npos);
}
