// The sweep's wire format and schedule over MPI ranks (app/mpi/protocol.hpp, schedule.hpp),
// without MPI: what rank 0 hands out and what a failure looks like on the other side.

#include <gtest/gtest.h>

#include <numeric>
#include <string>
#include <vector>

#include "../app/mpi/protocol.hpp"
#include "../app/mpi/schedule.hpp"
#include "bridgepound/core/error.hpp"

namespace {

namespace mpi = bridgepound::cli::mpi;

TEST(MpiSchedule, GuidedChunksHandOutEveryCaseOnceShrinkingToOnePerThread) {
  // Two ranks of 2 and 4 threads asking in turn for 10,000 cases: each chunk is the asking
  // rank's share of half of what is left, never fewer than its threads (nor more than is
  // left); together they hand out every case exactly once, and the last chunks are small.
  std::size_t left = 10000, handed = 0, chunks = 0, first = 0, last = 0;
  const int threads[2] = {2, 4}, total = 6;
  for (int turn = 0; left > 0; ++turn) {
    const int t = threads[turn % 2];
    const std::size_t c = mpi::guided_chunk(left, t, total);
    ASSERT_GE(c, std::min<std::size_t>(left, static_cast<std::size_t>(t)));
    ASSERT_LE(c, left);
    EXPECT_EQ(c, std::min(left, std::max<std::size_t>(t, static_cast<std::size_t>(0.5 * left * t / total))));
    if (chunks == 0) first = c;
    last = c;
    left -= c, handed += c, ++chunks;
  }
  EXPECT_EQ(handed, 10000u);
  EXPECT_EQ(first, 1666u);  // 2/6 of half of 10,000
  EXPECT_LE(last, 4u);
  EXPECT_LT(chunks, 60u);  // a few dozen messages, not one per case
  EXPECT_EQ(mpi::guided_chunk(3, 8, 8), 3u);  // never more than is left
  EXPECT_EQ(mpi::guided_chunk(100, 4, 0), 100u);  // no threads counted: no division by zero
}

TEST(MpiProtocol, BuffersRoundTripAndACutMessageIsAnError) {
  mpi::Writer w;
  w.put<std::uint8_t>(1), w.put<std::uint64_t>(42), w.put(std::string("row,1,2\n")), w.put<double>(-0.5);
  mpi::Reader r{w.bytes};
  EXPECT_EQ(r.get<std::uint8_t>(), 1);
  EXPECT_EQ(r.get<std::uint64_t>(), 42u);
  EXPECT_EQ(r.str(), "row,1,2\n");
  EXPECT_EQ(r.get<double>(), -0.5);
  EXPECT_THROW(r.get<std::uint8_t>(), std::runtime_error);
  const std::string cut = w.bytes.substr(0, 12);
  mpi::Reader c{cut};
  c.get<std::uint8_t>(), c.get<std::uint64_t>();
  EXPECT_THROW(c.str(), std::runtime_error);
}

TEST(MpiProtocol, AFailureArrivesWithItsTypeAndItsExactMessage) {
  using bridgepound::InputError;
  using bridgepound::NumericalError;
  auto round_trip = [](std::exception_ptr e, bool before, std::uint64_t index) {
    mpi::Writer w;
    mpi::put_failure(w, mpi::failure_of(e, before, index));
    mpi::Reader r{w.bytes};
    return mpi::get_failure(r);
  };
  const auto in = round_trip(std::make_exception_ptr(InputError({"b.toml", 12, "deck.mass", "-1", "a mass > 0"})), false, 7);
  EXPECT_EQ(in.kind, mpi::Kind::kInput);
  EXPECT_EQ(in.index, 7u);
  try {
    std::rethrow_exception(in.error);
  } catch (const InputError& e) {
    EXPECT_EQ(e.info().file, "b.toml");
    EXPECT_EQ(e.info().line, 12);
    EXPECT_EQ(e.info().key, "deck.mass");
    EXPECT_EQ(e.info().expected, "a mass > 0");
  }
  const NumericalError original("the deck's state is no longer finite", 3.25);
  const auto num = round_trip(std::make_exception_ptr(original), true, 0);
  EXPECT_EQ(num.kind, mpi::Kind::kNumerical);
  EXPECT_TRUE(num.before_cases);
  try {
    std::rethrow_exception(num.error);
  } catch (const NumericalError& e) {
    EXPECT_STREQ(e.what(), original.what());  // the same text, the time not appended twice
    EXPECT_EQ(e.time_s(), 3.25);
  }
  // The failure a one-process sweep would report: preparation first, then the lowest case.
  mpi::Failure a, b;
  a.before_cases = false, a.index = 3;
  b.before_cases = false, b.index = 9;
  EXPECT_TRUE(a.before(b));
  b.before_cases = true;
  EXPECT_TRUE(b.before(a));
}

}  // namespace
