// The batched kernel against the scalar reference lane by lane, compiled without FMA
// contraction (tests/CMakeLists.txt): both evaluate the one templated law of contact_law.hpp,
// so every lane's state, force, torques and energy are the scalar kernel's to the bit.
#include <gtest/gtest.h>

#include "pair_batch_check.hpp"

TEST(PairBatch, LanesAreTheScalarLawToTheBit) { batch_test::check_pair_batch(0.0); }
