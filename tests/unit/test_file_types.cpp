// Unit tests: the ifile/ofile built-in types and utils/os readText/writeText, called
// directly through standardRegistry() (no VM).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "stdlib/stdlib.h"
#include "object/errors.h"
#include "object/format.h"
#include "runtime/registry.h"
#include "test_context.h"
#include "object/objects.h"

using namespace tg;

namespace {

namespace fs = std::filesystem;

using testsupport::TestContext;

Value S(const std::string& s) { return makeString(s); }
Value I(int64_t i) { return Value::integer(i); }
Value ints(std::vector<int64_t> v) {
  auto a = makeArray(DType::Int, {static_cast<int64_t>(v.size())});
  a->i = std::move(v);
  return a.value();
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class FileTypes : public ::testing::Test {
 protected:
  TestContext ctx;
  fs::path dir;

  void SetUp() override {
    dir = fs::temp_directory_path() / ("tg_file_types_test_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string path(const char* name) const { return (dir / name).string(); }

  Value call(const std::string& key, std::vector<Value> args) {
    return testsupport::callKey(standardRegistry(), ctx, key, std::move(args));
  }
  std::string errorOf(const std::string& key, std::vector<Value> args) {
    return testsupport::errorOfKey(standardRegistry(), ctx, key, std::move(args));
  }

  Value openIn(const std::string& p) { return call("ifile.init(string) -> ifile", {S(p)}); }
  Value openOut(const std::string& p, const char* mode = nullptr) {
    if (!mode) return call("ofile.init(string) -> ofile", {S(p)});
    return call("ofile.init(string, string) -> ofile", {S(p), S(mode)});
  }
  void close(const Value& f, const char* type) { call(std::string(type) + ".close() -> none", {f}); }
};

}  // namespace

TEST_F(FileTypes, RegisteredWithWellFormedSignatures) {
  const Registry& r = standardRegistry();
  for (const char* key :
       {"ifile.init(string) -> ifile", "ifile.init(string, string) -> ifile", "ifile.readLine() -> string",
        "ifile.eof() -> bool", "ifile.readAll() -> string", "ifile.lines() -> collection",
        "ifile.readBytes(int) -> array<int,1>", "ifile.size() -> int", "ifile.close() -> none",
        "ifile.isOpen() -> bool",
        "ofile.init(string) -> ofile", "ofile.init(string, string) -> ofile", "ofile.write(any...) -> none",
        "ofile.writeLine(any...) -> none", "ofile.writeBytes(array<int,1>) -> none", "ofile.flush() -> none",
        "ofile.close() -> none", "ofile.isOpen() -> bool", "utils/os::readText(string) -> string",
        "utils/os::writeText(string, string) -> none"}) {
    EXPECT_GE(r.indexOfKey(key), 0) << key;
  }
}

TEST_F(FileTypes, TextRoundTripAndDescribe) {
  const std::string p = path("t.txt");
  Value o = openOut(p);
  EXPECT_EQ(runtimeTypeName(o), "ofile");
  EXPECT_EQ(formatValue(o), "ofile(\"" + p + "\")");
  call("ofile.writeLine(any...) -> none", {o, S("a"), I(1), Value::number(2.0), Value::boolean(true)});
  call("ofile.write(any...) -> none", {o, S("x"), S("y"), I(3)});
  call("ofile.write(any...) -> none", {o});
  call("ofile.writeLine(any...) -> none", {o});
  call("ofile.writeLine(any...) -> none", {o, makeCollection({S("q"), I(1)}).value()});
  call("ofile.flush() -> none", {o});
  EXPECT_EQ(slurp(p), "a 1 2 true\nxy3\n[\"q\", 1]\n");
  EXPECT_TRUE(call("ofile.isOpen() -> bool", {o}).asBool());
  close(o, "ofile");
  EXPECT_FALSE(call("ofile.isOpen() -> bool", {o}).asBool());
  close(o, "ofile");  // twice is harmless

  Value f = openIn(p);
  EXPECT_EQ(runtimeTypeName(f), "ifile");
  EXPECT_EQ(formatValue(f), "ifile(\"" + p + "\")");
  EXPECT_EQ(call("ifile.size() -> int", {f}).asInt(), 24);
  EXPECT_FALSE(call("ifile.eof() -> bool", {f}).asBool());
  EXPECT_EQ(stringOf(call("ifile.readLine() -> string", {f})), "a 1 2 true");
  EXPECT_EQ(stringOf(call("ifile.readAll() -> string", {f})), "xy3\n[\"q\", 1]\n");
  EXPECT_TRUE(call("ifile.eof() -> bool", {f}).asBool());
  EXPECT_EQ(errorOf("ifile.readLine() -> string", {f}), "tgIOError: end of file \"" + p + "\"");
  EXPECT_EQ(stringOf(call("ifile.readAll() -> string", {f})), "");
}

TEST_F(FileTypes, LinesCrLfAndIteration) {
  const std::string p = path("l.txt");
  std::ofstream(p, std::ios::binary) << "one\r\ntwo\n\nlast";
  Value f = openIn(p);
  EXPECT_EQ(formatValue(call("ifile.lines() -> collection", {f})), "[\"one\", \"two\", \"\", \"last\"]");
  EXPECT_EQ(formatValue(call("ifile.lines() -> collection", {f})), "[]");
  close(f, "ifile");

  // binary mode keeps the "\r"
  Value b = call("ifile.init(string, string) -> ifile", {S(p), S("binary")});
  EXPECT_EQ(stringOf(call("ifile.readLine() -> string", {b})), "one\r");

  // iteration: the remaining lines, read once and kept
  Value g = openIn(p);
  EXPECT_EQ(stringOf(call("ifile.readLine() -> string", {g})), "one");
  auto* obj = g.as<NativeObject>();
  ASSERT_EQ(obj->iterLength(), 3);
  EXPECT_EQ(stringOf(obj->iterItem(0)), "two");
  EXPECT_EQ(stringOf(obj->iterItem(1)), "");
  EXPECT_EQ(stringOf(obj->iterItem(2)), "last");
  EXPECT_EQ(obj->iterLength(), 3);
  EXPECT_TRUE(call("ifile.eof() -> bool", {g}).asBool());
  close(g, "ifile");
  EXPECT_EQ(obj->iterLength(), 3);  // still cached after close

  Value h = openIn(p);
  close(h, "ifile");
  try {
    h.as<NativeObject>()->iterLength();
    ADD_FAILURE() << "iterating a closed ifile must fail";
  } catch (const ThrownError& e) {
    EXPECT_EQ(e.error->category, "tgIOError");
    EXPECT_EQ(e.error->message, "file \"" + p + "\" is closed");
  }
}

TEST_F(FileTypes, BinaryAndAppend) {
  const std::string p = path("b.bin");
  Value o = openOut(p, "binary");
  std::vector<int64_t> all;
  for (int k = 0; k < 256; ++k) all.push_back(k);
  call("ofile.writeBytes(array<int,1>) -> none", {o, ints(all)});
  EXPECT_EQ(errorOf("ofile.writeBytes(array<int,1>) -> none", {o, ints({1, 256})}),
            "tgValueError: ofile.writeBytes: byte 256 at index 1 is out of range 0..255");
  EXPECT_EQ(errorOf("ofile.writeBytes(array<int,1>) -> none", {o, ints({-1})}),
            "tgValueError: ofile.writeBytes: byte -1 at index 0 is out of range 0..255");
  auto dbl = makeArray(DType::Double, {1});
  EXPECT_EQ(errorOf("ofile.writeBytes(array<int,1>) -> none", {o, dbl.value()}).rfind("tgTypeError: ", 0), 0u);
  close(o, "ofile");
  EXPECT_EQ(fs::file_size(p), 256u);  // the failed calls wrote nothing

  Value a = openOut(p, "append");
  call("ofile.writeBytes(array<int,1>) -> none", {a, ints({7, 8})});
  close(a, "ofile");

  Value f = call("ifile.init(string, string) -> ifile", {S(p), S("binary")});
  EXPECT_EQ(call("ifile.size() -> int", {f}).asInt(), 258);
  Value first = call("ifile.readBytes(int) -> array<int,1>", {f, I(200)});
  ASSERT_EQ(first.as<ArrayObject>()->size(), 200);
  EXPECT_EQ(first.as<ArrayObject>()->i[0], 0);
  EXPECT_EQ(first.as<ArrayObject>()->i[199], 199);
  Value rest = call("ifile.readBytes(int) -> array<int,1>", {f, I(1000)});
  const ArrayObject& r = *rest.as<ArrayObject>();
  ASSERT_EQ(r.size(), 58);
  EXPECT_EQ(r.i[55], 255);
  EXPECT_EQ(r.i[56], 7);
  EXPECT_EQ(r.i[57], 8);
  EXPECT_EQ(call("ifile.readBytes(int) -> array<int,1>", {f, I(5)}).as<ArrayObject>()->size(), 0);
  EXPECT_EQ(errorOf("ifile.readBytes(int) -> array<int,1>", {f, I(-1)}),
            "tgValueError: ifile.readBytes: byte count must not be negative, got -1");

  // default mode truncates
  Value t = openOut(p);
  close(t, "ofile");
  EXPECT_EQ(fs::file_size(p), 0u);
}

TEST_F(FileTypes, ErrorMessages) {
  const std::string missing = path("missing.txt");
  EXPECT_EQ(errorOf("ifile.init(string) -> ifile", {S(missing)}),
            "tgIOError: cannot open \"" + missing + "\" for reading: No such file or directory");
  EXPECT_EQ(errorOf("ifile.init(string) -> ifile", {S(dir.string())}),
            "tgIOError: cannot open \"" + dir.string() + "\" for reading: Is a directory");
  const std::string nodir = path("nodir/x.txt");
  EXPECT_EQ(errorOf("ofile.init(string) -> ofile", {S(nodir)}),
            "tgIOError: cannot open \"" + nodir + "\" for writing: No such file or directory");
  EXPECT_EQ(errorOf("ofile.init(string, string) -> ofile", {S(nodir), S("append")}),
            "tgIOError: cannot open \"" + nodir + "\" for appending: No such file or directory");
  EXPECT_EQ(errorOf("ofile.init(string, string) -> ofile", {S(path("m.txt")), S("rw")}),
            "tgValueError: ofile: unknown mode \"rw\" (expected \"text\", \"binary\" or \"append\")");
  EXPECT_EQ(errorOf("ifile.init(string, string) -> ifile", {S(path("m.txt")), S("append")}),
            "tgValueError: ifile: unknown mode \"append\" (expected \"text\" or \"binary\")");

  const std::string p = path("c.txt");
  Value o = openOut(p);
  close(o, "ofile");
  const std::string closed = "tgIOError: file \"" + p + "\" is closed";
  EXPECT_EQ(errorOf("ofile.write(any...) -> none", {o, S("x")}), closed);
  EXPECT_EQ(errorOf("ofile.writeLine(any...) -> none", {o}), closed);
  EXPECT_EQ(errorOf("ofile.writeBytes(array<int,1>) -> none", {o, ints({1})}), closed);
  EXPECT_EQ(errorOf("ofile.flush() -> none", {o}), closed);

  Value f = openIn(p);
  close(f, "ifile");
  for (const char* m : {"ifile.readLine() -> string", "ifile.eof() -> bool", "ifile.readAll() -> string",
                        "ifile.lines() -> collection", "ifile.size() -> int"}) {
    EXPECT_EQ(errorOf(m, {f}), closed) << m;
  }
  EXPECT_EQ(errorOf("ifile.readBytes(int) -> array<int,1>", {f, I(1)}), closed);
  EXPECT_FALSE(call("ifile.isOpen() -> bool", {f}).asBool());

  // a receiver of the wrong type
  EXPECT_EQ(errorOf("ifile.readLine() -> string", {o}), "tgTypeError: ifile.readLine: receiver must be ifile, got ofile");

  // a full device: the write error surfaces at flush
  if (fs::exists("/dev/full")) {
    Value full = openOut("/dev/full");
    call("ofile.writeLine(any...) -> none", {full, S("x")});
    EXPECT_EQ(errorOf("ofile.flush() -> none", {full}), "tgIOError: cannot write to \"/dev/full\": No space left on device");
  }
}

TEST_F(FileTypes, DestructorFlushesAndCloses) {
  const std::string p = path("d.txt");
  {
    Value o = openOut(p);
    call("ofile.writeLine(any...) -> none", {o, S("kept")});
    EXPECT_EQ(slurp(p), "");  // still buffered
  }
  EXPECT_EQ(slurp(p), "kept\n");
}

TEST_F(FileTypes, OsReadWriteText) {
  const std::string p = path("os.txt");
  call("utils/os::writeText(string, string) -> none", {S(p), S("a\nb")});
  EXPECT_EQ(slurp(p), "a\nb");
  EXPECT_EQ(stringOf(call("utils/os::readText(string) -> string", {S(p)})), "a\nb");
  call("utils/os::writeText(string, string) -> none", {S(p), S("")});
  EXPECT_EQ(stringOf(call("utils/os::readText(string) -> string", {S(p)})), "");
  const std::string missing = path("none.txt");
  EXPECT_EQ(errorOf("utils/os::readText(string) -> string", {S(missing)}),
            "tgIOError: os::readText: cannot open \"" + missing + "\" for reading: No such file or directory");
  const std::string nodir = path("nodir/x.txt");
  EXPECT_EQ(errorOf("utils/os::writeText(string, string) -> none", {S(nodir), S("x")}),
            "tgIOError: os::writeText: cannot open \"" + nodir + "\" for writing: No such file or directory");
}
