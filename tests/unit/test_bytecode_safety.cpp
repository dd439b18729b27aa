// Bytecode safety: every compiled conformance program passes the verifier, and mutants of
// them (instructions dropped, replaced by NOPs, by other opcodes of the same width, operands
// changed) are either rejected by the verifier or linked and run without crashing the VM
// (a crash kills this test). Runs are bounded by VMOptions::maxTicks and a small stack.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <sys/resource.h>
#include <string>
#include <vector>

#include "api/engine.h"
#include "bytecode/tgb.h"
#include "stdlib/stdlib.h"
#include "bytecode/verifier.h"
#include "runtime/registry.h"
#include "vm/vm.h"

namespace fs = std::filesystem;
using namespace tg;

namespace {

std::vector<std::string> conformancePrograms() {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(TG_SOURCE_DIR) / "tests" / "conformance"))
    if (e.is_regular_file() && e.path().extension() == ".tg") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Mutants must not touch the file system or the process: skip programs using such natives.
bool touchesOutside(const Program& p) {
  for (const std::string& k : p.natives)
    if (k.rfind("os::", 0) == 0 || k.find("file") != std::string::npos || k.find("save") != std::string::npos ||
        k.find("load") != std::string::npos || k.find("write") != std::string::npos)
      return true;
  return false;
}

std::vector<size_t> instructionStarts(const FunctionProto& f) {
  std::vector<size_t> starts;
  for (size_t pc = 0; pc < f.code.size(); pc += 1 + static_cast<size_t>(opOperandCount(static_cast<Op>(f.code[pc]))))
    starts.push_back(pc);
  return starts;
}

struct Tally {
  int mutants = 0, rejected = 0, linkFailed = 0, ran = 0;
};

// Verify, then link and run (script, main, tests) with a budget; must not crash.
void verifyThenRun(const Program& p, Tally& t) {
  ++t.mutants;
  try {
    verifyProgram(p);
  } catch (const VerifyError&) {
    ++t.rejected;
    return;
  }
  std::shared_ptr<const LinkedProgram> lp;
  try {
    lp = linkProgram(p, standardRegistry());
  } catch (const std::exception&) {
    ++t.linkFailed;
    return;
  }
  ++t.ran;
  VMOptions vo;
  vo.threads = 1;
  vo.maxFrames = 200;
  vo.stackSlots = 1 << 14;
  vo.maxTicks = 1 << 12;
  vo.out = [](std::string_view) {};
  VM vm(lp, vo);
  auto runOne = [&](int fn, bool args) {
    std::vector<Value> a;
    if (args) a.push_back(makeCollection().value());
    try {
      vm.start(fn, std::move(a));
    } catch (const ThrownError&) {
      return;
    }
    for (int i = 0; i < 16 && vm.resume(1 << 12) == RunState::Suspended; ++i) {
    }
  };
  runOne(p.scriptFunction, false);
  if (p.mainFunction >= 0) runOne(p.mainFunction, p.mainTakesArgs);
}

}  // namespace

TEST(BytecodeSafety, CompiledConformanceProgramsVerifyAndMutantsNeverCrash) {
  // A mutant may build ever larger values (s = s + s): cap this process's address space
  // (each gtest case runs in its own process under ctest) so that ends in "out of memory".
  rlimit lim{};
  ASSERT_EQ(getrlimit(RLIMIT_AS, &lim), 0);
  const rlim_t cap = rlim_t(3) << 30;
  if (lim.rlim_cur == RLIM_INFINITY || lim.rlim_cur > cap) {
    lim.rlim_cur = cap;
    ASSERT_EQ(setrlimit(RLIMIT_AS, &lim), 0);
  }
  std::mt19937 rng(12345);
  Tally t;
  int programs = 0;
  std::vector<std::vector<Op>> bySize(4);  // opcodes by operand count, for same-width swaps
  for (int i = 0; i < static_cast<int>(Op::COUNT_); ++i)
    if (opOperandCount(static_cast<Op>(i)) < 4) bySize[static_cast<size_t>(opOperandCount(static_cast<Op>(i)))].push_back(static_cast<Op>(i));
  const std::vector<std::string> paths = conformancePrograms();
  for (size_t pi = 0; pi < paths.size(); pi += 2) {  // every other program: the 60 s test limit
    const std::string& path = paths[pi];
    BuildOptions bo;
    BuildResult r = buildFile(path, bo);
    if (!r.ok()) continue;  // check-mode tests with compile errors
    // the engine verified it (it reports an internal error otherwise): check directly too
    ASSERT_NO_THROW(verifyProgram(r.program)) << path;
    if (touchesOutside(r.program)) continue;
    ++programs;
    const Program& base = r.program;
    for (int m = 0; m < 6; ++m) {
      Program p = base;
      FunctionProto& f = p.functions[rng() % p.functions.size()];
      const std::vector<size_t> starts = instructionStarts(f);
      if (starts.empty()) continue;
      const size_t pc = starts[rng() % starts.size()];
      const int width = 1 + opOperandCount(static_cast<Op>(f.code[pc]));
      switch (m % 4) {
        case 0:  // replace by NOPs of the same width (STORE_GLOBAL -> NOP NOP)
          for (int k = 0; k < width; ++k) f.code[pc + static_cast<size_t>(k)] = static_cast<int32_t>(Op::NOP);
          break;
        case 1:  // drop the instruction (later jump targets now point elsewhere)
          f.code.erase(f.code.begin() + static_cast<std::ptrdiff_t>(pc), f.code.begin() + static_cast<std::ptrdiff_t>(pc) + width);
          f.locs.clear();
          break;
        case 2: {  // another opcode with the same operand count
          const auto& same = bySize[static_cast<size_t>(width - 1)];
          f.code[pc] = static_cast<int32_t>(same[rng() % same.size()]);
          break;
        }
        case 3:  // change an operand (or the opcode of an operand-less instruction)
          if (width > 1) {
            const int32_t tweaks[] = {0, 1, -1, 2, 65535};
            f.code[pc + 1 + rng() % static_cast<size_t>(width - 1)] += tweaks[rng() % 5];
          } else {
            f.code[pc] = static_cast<int32_t>(bySize[0][rng() % bySize[0].size()]);
          }
          break;
      }
      verifyThenRun(p, t);
    }
  }
  // the corpus is there and the mutants reach both the verifier's rejections and the VM
  EXPECT_GT(programs, 100);  // of ~470
  EXPECT_GT(t.rejected, t.mutants / 10);
  EXPECT_GT(t.ran, t.mutants / 10);
  std::printf("programs %d, mutants %d: rejected %d, link failed %d, ran %d\n", programs, t.mutants,
              t.rejected, t.linkFailed, t.ran);
}

// The bug report: a compiled top-level loop with one STORE_GLOBAL replaced by two NOPs
// used to pass the verifier and die with SIGSEGV in the VM.
TEST(BytecodeSafety, StoreGlobalReplacedByNopsIsRejected) {
  BuildOptions bo;
  // `total` is read by a function, so it stays a global (top-level variables no function
  // names become script locals), and `* 3` keeps the store from fusing into ADD_TO_GLOBAL_I.
  BuildResult r = buildSource("loop.tg",
                              "int total = 0;\nfunc get() -> int { return total; }\n"
                              "for i from 0 to 1000 {\n  total = total * 3 + i;\n}\nprint(get());\n",
                              bo);
  ASSERT_TRUE(r.ok()) << r.formatDiagnostics(true);
  Program p = r.program;
  FunctionProto& f = p.functions[static_cast<size_t>(p.scriptFunction)];
  int replaced = 0;
  for (size_t pc : instructionStarts(f)) {
    if (static_cast<Op>(f.code[pc]) != Op::STORE_GLOBAL) continue;
    Program q = p;
    q.functions[static_cast<size_t>(p.scriptFunction)].code[pc] = static_cast<int32_t>(Op::NOP);
    q.functions[static_cast<size_t>(p.scriptFunction)].code[pc + 1] = static_cast<int32_t>(Op::NOP);
    try {
      (void)decodeProgram(encodeProgram(q));
      ADD_FAILURE() << "accepted with the STORE_GLOBAL at pc " << pc << " replaced";
    } catch (const VerifyError& e) {
      EXPECT_NE(std::string(e.what()).find("function <script> pc "), std::string::npos) << e.what();
      // the value left behind breaks the loop's depth, or first overflows the exact maxStack
      const std::string w = e.what();
      EXPECT_TRUE(w.find("stack depth") != std::string::npos || w.find("stack overflow") != std::string::npos) << w;
    }
    ++replaced;
  }
  EXPECT_GT(replaced, 0);
}
