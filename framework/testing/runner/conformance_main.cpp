// kestrel-conformance: the conformance suite (kestrel/testing/conformance.hpp)
// as GoogleTest tests, one per contract point, named <plugin>.<point>:
//   kestrel-conformance --plugin NAME [--slot SLOT] [--path DIR]... [--param KEY=YAML]...
//                       [--world FILE] [--real-lidar DIR] [--quick] [gtest flags]
// CMake's kestrel_add_conformance_test(PLUGIN SLOT) runs it in CTest.
#include <gtest/gtest.h>

#include <iostream>
#include <memory>

#include "kestrel/testing/conformance.hpp"
#include "kestrel/testing/conformance_args.hpp"

namespace {

using kestrel::testing::ConformanceCase;
using kestrel::testing::ConformanceSubject;

class ContractPoint : public ::testing::Test {
 public:
  ContractPoint(ConformanceCase c, ConformanceSubject* s) : case_(std::move(c)), subject_(s) {}
  void TestBody() override {
    const auto r = kestrel::testing::run_case(case_, *subject_);
    switch (r.verdict) {
      case kestrel::testing::Verdict::Skip: GTEST_SKIP() << r.point << ": " << r.message; break;
      case kestrel::testing::Verdict::Fail:
        ADD_FAILURE() << "contract point " << r.point << " broken (" << case_.contract << "): " << r.message;
        break;
      case kestrel::testing::Verdict::Pass:
        if (!r.message.empty()) std::cout << "  " << r.point << ": " << r.message << "\n";
        break;
    }
  }

 private:
  ConformanceCase case_;
  ConformanceSubject* subject_;
};

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  std::unique_ptr<ConformanceSubject> subject;
  bool quick = false;
  try {
    std::vector<std::string> args(argv + 1, argv + argc);
    const kestrel::testing::ConformanceTarget target = kestrel::testing::parse_conformance_args(args, &quick);
    if (!args.empty()) throw std::invalid_argument("unexpected argument '" + args.front() + "'");
    subject = std::make_unique<ConformanceSubject>(target);
  } catch (const std::exception& e) {
    std::cerr << "kestrel-conformance: " << e.what() << "\n"
              << "usage: kestrel-conformance --plugin NAME [--slot SLOT] [--path DIR]... [--param KEY=YAML]... "
                 "[--world FILE] [--real-lidar DIR] [--quick]\n";
    return 2;
  }
  for (const ConformanceCase& c : kestrel::testing::conformance_cases(subject->slot())) {
    if (quick && !c.quick) continue;
    ConformanceSubject* s = subject.get();
    ::testing::RegisterTest(subject->info().name.c_str(), c.point.c_str(), nullptr, nullptr, __FILE__, __LINE__,
                            [c, s]() -> ::testing::Test* { return new ContractPoint(c, s); });
  }
  return RUN_ALL_TESTS();
}
