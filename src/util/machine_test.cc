#include "util/machine.h"

#include <gtest/gtest.h>

#include <sstream>

namespace fwuav {
namespace {

// Two processors of a 2-vCPU virtual machine whose model name is only the brand.
constexpr char kTwoProcessors[] =
    "processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 26\nmodel\t\t: 2\n"
    "model name\t: AMD EPYC\nstepping\t: 1\n\n"
    "processor\t: 1\nvendor_id\t: AuthenticAMD\ncpu family\t: 25\nmodel\t\t: 1\n"
    "model name\t: AMD EPYC\n\n";

TEST(Machine, CpuModelNamesTheFirstProcessorsFamilyAndModel) {
  std::istringstream in(kTwoProcessors);
  EXPECT_EQ(CpuModelFrom(in), "AMD EPYC (family 26, model 2)");
}

TEST(Machine, CpuModelIsTheNameAloneWithoutNumbersAndUnknownWithoutAName) {
  std::istringstream name_only("processor\t: 0\nmodel name\t: Neoverse-V2\n");
  EXPECT_EQ(CpuModelFrom(name_only), "Neoverse-V2");
  std::istringstream nothing("processor\t: 0\nBogoMIPS\t: 50.00\n");
  EXPECT_EQ(CpuModelFrom(nothing), "unknown");
}

TEST(Machine, CpuModelOfThisMachineIsNotEmpty) { EXPECT_FALSE(CpuModel().empty()); }

}  // namespace
}  // namespace fwuav
