// A communicator of one process (a build without MPI, self(), or world() in a process that no
// mpirun started): rank 0 of 1, every collective the identity. Built twice: against the library
// and against the single-process implementation alone, so a build with MPI tests both.
#include <gtest/gtest.h>

#include "vqgrasp/support/communicator.hpp"

namespace vqgrasp {
namespace {

TEST(Communicator, OneProcessIsRankZeroOfOneAndEveryCollectiveLeavesValuesAlone) {
  for (const Communicator* c : {&Communicator::self(), &Communicator::world()}) {
    EXPECT_EQ(c->rank(), 0);
    EXPECT_EQ(c->size(), 1);
    EXPECT_TRUE(c->is_root());
    float floats[2] = {1.5f, -2.0f};
    c->sum(floats, 2);
    EXPECT_EQ(floats[0], 1.5f);
    EXPECT_EQ(floats[1], -2.0f);
    double doubles[1] = {0.25};
    c->sum(doubles, 1);
    EXPECT_EQ(doubles[0], 0.25);
    EXPECT_EQ(c->gather_all({1.0f, 2.0f, 3.0f}), (std::vector<float>{1.0f, 2.0f, 3.0f}));
    std::vector<double> values{4.0, 5.0};
    c->broadcast(values);
    EXPECT_EQ(values, (std::vector<double>{4.0, 5.0}));
    EXPECT_EQ(c->gather_to_root("cell"), std::vector<std::string>{"cell"});
    c->barrier();
  }
}

TEST(Communicator, AbortEndsTheProcessWithTheExitCode) {
  EXPECT_EXIT(Communicator::self().abort(3), ::testing::ExitedWithCode(3), "");
}

}  // namespace
}  // namespace vqgrasp
