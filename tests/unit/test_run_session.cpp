// RunSession (runProgram in slices) and ReplSession's sliced inputs: the same output and
// exit codes as running whole, Stop between slices, errors with their positions.
#include <gtest/gtest.h>

#include <string>

#include "api/engine.h"
#include "api/repl_session.h"

namespace {

using namespace tg;

Program build(const std::string& src) {
  BuildResult r = buildSource("prog.tg", src, BuildOptions{});
  EXPECT_TRUE(r.ok()) << r.formatDiagnostics(true);
  return r.program;
}

struct Output {
  std::string out, err;
  RunOptions options(std::vector<std::string> args = {"prog.tg"}) {
    RunOptions ro;
    ro.args = std::move(args);
    ro.out = [this](std::string_view s) { out += s; };
    ro.err = [this](std::string_view s) { err += s; };
    return ro;
  }
};

// Steps to the end; returns the slice count.
int runToEnd(RunSession& s, int64_t budget) {
  int slices = 0;
  while (!s.step(budget)) EXPECT_LT(++slices, 1000000);
  return slices + 1;
}

TEST(RunSession, SameOutputAndExitCodeAsRunProgram) {
  const std::string src =
      "print(\"top\");\n"
      "func main(collection args) -> int {\n"
      "  int s = 0;\n"
      "  for i from 0 to 200000 { s = s + i % 3; }\n"
      "  print(args, s);\n"
      "  return 4;\n"
      "}\n";
  Program p = build(src);
  Output whole, sliced;
  const int code = runProgram(p, whole.options({"prog.tg", "x"}));
  RunSession session(p, sliced.options({"prog.tg", "x"}));
  const int slices = runToEnd(session, 4096);
  EXPECT_GT(slices, 10);
  EXPECT_EQ(code, 4);
  EXPECT_EQ(session.exitCode(), 4);
  EXPECT_EQ(sliced.out, whole.out);
  EXPECT_EQ(sliced.out, "top\n[\"prog.tg\", \"x\"] 199999\n");
  EXPECT_EQ(session.error(), nullptr);
  // every slice but the last used its budget, except the one where the script ended
  // and main was started
  EXPECT_GE(session.ticks(), int64_t{4096} * (slices - 2));
  EXPECT_LE(session.ticks(), int64_t{4096} * slices);
  EXPECT_TRUE(session.step(4096));  // done stays done
}

TEST(RunSession, OutputArrivesSliceBySlice) {
  Program p = build("print(\"first\");\nint s = 0;\nfor i from 0 to 1000000 { s = s + 1; }\nprint(\"last\");\n");
  Output o;
  RunSession session(p, o.options());
  ASSERT_FALSE(session.step(4096));
  EXPECT_EQ(o.out, "first\n");  // flushed at the end of the slice, not at the end of the run
  runToEnd(session, 1 << 16);
  EXPECT_EQ(o.out, "first\nlast\n");
}

TEST(RunSession, ErrorWithPositionAndCliText) {
  Program p = build("print(1);\ncollection c = [1];\nprint(c[3]);\n");
  Output whole, sliced;
  EXPECT_EQ(runProgram(p, whole.options()), 1);
  RunSession session(p, sliced.options());
  runToEnd(session, 4096);
  EXPECT_EQ(session.exitCode(), 1);
  ASSERT_NE(session.error(), nullptr);
  EXPECT_EQ(session.error()->category, "tgBoundsError");
  EXPECT_EQ(session.error()->file, "prog.tg");
  EXPECT_EQ(session.error()->line, 3);
  EXPECT_GT(session.error()->col, 0);
  EXPECT_EQ(session.error()->text, whole.err);
  EXPECT_EQ(sliced.err, whole.err);
  EXPECT_EQ(sliced.out, "1\n");
}

TEST(RunSession, MainResultOutOfRange) {
  Program p = build("func main() -> int { return 256; }\n");
  Output o;
  RunSession session(p, o.options());
  runToEnd(session, 0);
  EXPECT_EQ(session.exitCode(), 1);
  ASSERT_NE(session.error(), nullptr);
  EXPECT_EQ(session.error()->message, "main returned 256, but an exit code must be in 0..255");
  EXPECT_EQ(o.err, "tgRuntimeError: main returned 256, but an exit code must be in 0..255\n");
}

TEST(RunSession, StopEndsAnEndlessLoopAtTheLoop) {
  Program p = build("int i = 0;\nwhile true {\n  i = i + 1;\n}\n");
  Output o;
  RunSession session(p, o.options());
  for (int k = 0; k < 5; ++k) ASSERT_FALSE(session.step(1 << 16));
  session.requestStop();
  EXPECT_TRUE(session.step(1 << 16));
  EXPECT_EQ(session.exitCode(), 1);
  ASSERT_NE(session.error(), nullptr);
  EXPECT_EQ(session.error()->category, "tgInterrupt");
  EXPECT_EQ(session.error()->message, "interrupted");
  EXPECT_EQ(session.error()->line, 2);  // the loop, not the statement before it
}

TEST(RunSession, HostInterruptFlagAndTryCannotCatchIt) {
  Program p = build("try { while true { } } catch { print(\"caught\"); }\nprint(\"after\");\n");
  Output o;
  std::atomic<bool> flag{false};
  RunOptions ro = o.options();
  ro.interrupt = &flag;
  RunSession session(p, ro);
  ASSERT_FALSE(session.step(4096));
  flag = true;
  EXPECT_TRUE(session.step(4096));
  EXPECT_EQ(session.error()->category, "tgInterrupt");
  EXPECT_EQ(o.out, "");
}

TEST(RunSession, NativeCallbackRecursionIsStackOverflow) {
  Program p = build(
      "import \"parallel\" as par;\n"
      "func deeper(int x) -> int {\n"
      "  collection next = [[x + 1]];\n"
      "  collection r = par::map(\"deeper\", next);\n"
      "  return r[0];\n"
      "}\n"
      "print(deeper(0));\n");
  Output o;
  RunSession session(p, o.options());
  runToEnd(session, 1 << 20);
  ASSERT_NE(session.error(), nullptr);
  EXPECT_EQ(session.error()->category, "tgRuntimeError");
  EXPECT_EQ(session.error()->message.rfind("stack overflow", 0), 0u) << session.error()->message;
  EXPECT_EQ(session.error()->line, 4);
}

TEST(ReplSlices, BeginStepStopAndGoOn) {
  std::string out, err;
  ReplSession repl([&](std::string_view s) { out += s; });
  auto errTo = [&](std::string_view s) { err += s; };
  ASSERT_TRUE(repl.begin("int n = 2;", errTo));
  while (!repl.step(4096)) {
  }
  EXPECT_TRUE(repl.succeeded());
  ASSERT_TRUE(repl.begin("while true { n = n + 1; }", errTo));
  ASSERT_FALSE(repl.step(4096));
  repl.requestStop();
  EXPECT_TRUE(repl.step(4096));
  EXPECT_FALSE(repl.succeeded());
  EXPECT_NE(err.find("tgInterrupt: interrupted"), std::string::npos) << err;
  EXPECT_TRUE(repl.eval("n > 2", errTo));  // the stop is not sticky; n kept its value
  EXPECT_EQ(out, "true\n");
  EXPECT_FALSE(repl.begin("n +", errTo));  // a compile error: nothing to step
  EXPECT_NE(err.find("Syntax error"), std::string::npos);
}

TEST(ReplSlices, Commands) {
  ReplSession repl([](std::string_view) {});
  std::string text;
  ASSERT_TRUE(repl.command(":help", text));
  EXPECT_EQ(text, ReplSession::helpText());
  ASSERT_TRUE(repl.command(":modules", text));
  EXPECT_NE(text.find("module \"geometry/surface_mesh\""), std::string::npos);
  ASSERT_TRUE(repl.command(":types", text));
  EXPECT_EQ(text.rfind("built-in: int double", 0), 0u);
  EXPECT_FALSE(repl.command("1 + 1", text));
  EXPECT_FALSE(repl.command(":q", text));  // the terminal's own
}

}  // namespace
