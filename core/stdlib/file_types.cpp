// Built-in types `ifile` and `ofile`: text and binary files (C stdio underneath, so the
// reasons in messages are strerror(errno)). Relative paths resolve against the process
// working directory. Failures raise tgIOError with the path quoted:
//   cannot open "x.txt" for reading: No such file or directory
//   file "x.txt" is closed
//   end of file "x.txt"
// Objects close their file when the last reference goes away. A mutex per object keeps
// concurrent use from parfor bodies memory-safe (the interleaving is unspecified).
#include "stdlib/file_types.h"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include "object/format.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

using native::Args;

std::string quoted(const std::string& path) { return "\"" + path + "\""; }

[[noreturn]] void ioFail(const char* what, std::string msg) {
  if (what && *what) msg = std::string(what) + ": " + msg;
  throwError(errc::IO, std::move(msg));
}

std::string reason(int err) { return std::strerror(err != 0 ? err : EIO); }

// fopen with the standard message on failure; a directory is refused for reading too
// (fopen(dir, "r") succeeds on POSIX and fails only at the first read).
std::FILE* openFile(const std::string& path, const char* mode, const char* purpose, const char* what) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), mode);
  if (!f) ioFail(what, "cannot open " + quoted(path) + " for " + purpose + ": " + reason(errno));
  struct stat st;
  if (fstat(fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
    std::fclose(f);
    ioFail(what, "cannot open " + quoted(path) + " for " + purpose + ": " + reason(EISDIR));
  }
  return f;
}

// The rest of the stream as bytes.
std::string readRest(std::FILE* f, const std::string& path, const char* what) {
  std::string out;
  char buf[65536];
  for (;;) {
    const size_t got = std::fread(buf, 1, sizeof buf, f);
    out.append(buf, got);
    if (got < sizeof buf) break;
  }
  if (std::ferror(f)) ioFail(what, "error reading " + quoted(path) + ": " + reason(errno));
  return out;
}

void writeAll(std::FILE* f, const char* data, size_t n, const std::string& path, const char* what) {
  if (n == 0) return;
  errno = 0;
  if (std::fwrite(data, 1, n, f) != n) ioFail(what, "cannot write to " + quoted(path) + ": " + reason(errno));
}

// ---------------------------------------------------------------------------- objects

struct FileObject : NativeObject {
  FileObject(const NativeType& t, std::string p, std::FILE* f, bool bin)
      : NativeObject(t), path(std::move(p)), fp(f), binary(bin) {}
  ~FileObject() override {
    if (fp) std::fclose(fp);
  }
  std::string path;
  std::FILE* fp;
  bool binary;
  mutable std::mutex mu;

  // Caller holds mu.
  std::FILE* open() const {
    if (!fp) throwError(errc::IO, "file " + quoted(path) + " is closed");
    return fp;
  }
};

struct IFileObject : FileObject {
  static const NativeType kType;
  IFileObject(std::string p, std::FILE* f, bool bin) : FileObject(kType, std::move(p), f, bin) {}
  std::string describe() const override { return "ifile(" + quoted(path) + ")"; }

  // `for line : f`: the lines not read yet, read on first use and kept, so a second loop
  // sees the same lines.
  int64_t iterLength() const override {
    std::lock_guard<std::mutex> lock(mu);
    if (!iterLoaded) {
      std::string line;
      while (nextLine(line)) iterLines.push_back(makeString(line));
      iterLoaded = true;
    }
    return static_cast<int64_t>(iterLines.size());
  }
  Value iterItem(int64_t i) const override {
    std::lock_guard<std::mutex> lock(mu);
    return iterLines[static_cast<size_t>(i)];
  }

  // Next line without its "\n" ("\r\n" in text mode); false at end of file. Caller holds mu.
  bool nextLine(std::string& out) const {
    std::FILE* f = open();
    char* buf = nullptr;
    size_t cap = 0;
    errno = 0;
    const ssize_t got = ::getline(&buf, &cap, f);  // POSIX; keeps embedded NULs
    if (got < 0) {
      std::free(buf);
      if (std::ferror(f)) ioFail(nullptr, "error reading " + quoted(path) + ": " + reason(errno));
      out.clear();
      return false;
    }
    out.assign(buf, static_cast<size_t>(got));
    std::free(buf);
    if (!out.empty() && out.back() == '\n') out.pop_back();
    if (!binary && !out.empty() && out.back() == '\r') out.pop_back();
    return true;
  }

  mutable bool iterLoaded = false;
  mutable std::vector<Value> iterLines;
};

struct OFileObject : FileObject {
  static const NativeType kType;
  OFileObject(std::string p, std::FILE* f, bool bin) : FileObject(kType, std::move(p), f, bin) {}
  std::string describe() const override { return "ofile(" + quoted(path) + ")"; }
};

const NativeType IFileObject::kType{"ifile"};
const NativeType OFileObject::kType{"ofile"};

IFileObject& ifileOf(Value* a, int n, const char* what) { return *Args(a, n, what, true).native<IFileObject>(0); }
OFileObject& ofileOf(Value* a, int n, const char* what) { return *Args(a, n, what, true).native<OFileObject>(0); }

// ---------------------------------------------------------------------------- ifile

Value ifileOpen(const std::string& path, const std::string& mode, const Args& g) {
  bool binary = false;
  if (mode == "binary") binary = true;
  else if (mode != "text") g.fail(errc::Value, "unknown mode \"" + mode + "\" (expected \"text\" or \"binary\")");
  std::FILE* f = openFile(path, "rb", "reading", nullptr);
  return make<IFileObject>(path, f, binary).value();
}

Value ifInit(NativeContext&, Value* a, int n) {
  Args g(a, n, "ifile");
  return ifileOpen(g.str(0), "text", g);
}

Value ifInitMode(NativeContext&, Value* a, int n) {
  Args g(a, n, "ifile");
  return ifileOpen(g.str(0), g.str(1), g);
}

Value ifReadLine(NativeContext&, Value* a, int n) {
  IFileObject& f = ifileOf(a, n, "ifile.readLine");
  std::lock_guard<std::mutex> lock(f.mu);
  std::string line;
  if (!f.nextLine(line)) throwError(errc::IO, "end of file " + quoted(f.path));
  return makeString(std::move(line));
}

Value ifEof(NativeContext&, Value* a, int n) {
  IFileObject& f = ifileOf(a, n, "ifile.eof");
  std::lock_guard<std::mutex> lock(f.mu);
  std::FILE* fp = f.open();
  const int c = std::getc(fp);
  if (c == EOF) {
    if (std::ferror(fp)) throwError(errc::IO, "error reading " + quoted(f.path) + ": " + reason(errno));
    return Value::boolean(true);
  }
  std::ungetc(c, fp);
  return Value::boolean(false);
}

Value ifReadAll(NativeContext&, Value* a, int n) {
  IFileObject& f = ifileOf(a, n, "ifile.readAll");
  std::lock_guard<std::mutex> lock(f.mu);
  return makeString(readRest(f.open(), f.path, nullptr));
}

Value ifLines(NativeContext&, Value* a, int n) {
  IFileObject& f = ifileOf(a, n, "ifile.lines");
  std::lock_guard<std::mutex> lock(f.mu);
  auto out = makeCollection();
  std::string line;
  while (f.nextLine(line)) out->items.push_back(makeString(line));
  return out.value();
}

Value ifReadBytes(NativeContext&, Value* a, int n) {
  Args g(a, n, "ifile.readBytes", true);
  IFileObject& f = ifileOf(a, n, "ifile.readBytes");
  const int64_t want = g.integer(1);
  if (want < 0) g.fail(errc::Value, "byte count must not be negative, got " + std::to_string(want));
  std::lock_guard<std::mutex> lock(f.mu);
  std::FILE* fp = f.open();
  std::vector<unsigned char> bytes;
  unsigned char buf[65536];
  while (static_cast<int64_t>(bytes.size()) < want) {
    const size_t chunk = static_cast<size_t>(std::min<int64_t>(want - static_cast<int64_t>(bytes.size()), sizeof buf));
    const size_t got = std::fread(buf, 1, chunk, fp);
    bytes.insert(bytes.end(), buf, buf + got);
    if (got < chunk) break;
  }
  if (std::ferror(fp)) throwError(errc::IO, "error reading " + quoted(f.path) + ": " + reason(errno));
  auto arr = makeArray(DType::Int, {static_cast<int64_t>(bytes.size())});
  for (size_t k = 0; k < bytes.size(); ++k) arr->i[k] = bytes[k];
  return arr.value();
}

Value ifSize(NativeContext&, Value* a, int n) {
  IFileObject& f = ifileOf(a, n, "ifile.size");
  std::lock_guard<std::mutex> lock(f.mu);
  struct stat st;
  if (fstat(fileno(f.open()), &st) != 0) throwError(errc::IO, "cannot stat " + quoted(f.path) + ": " + reason(errno));
  return Value::integer(static_cast<int64_t>(st.st_size));
}

Value fileClose(FileObject& f) {
  std::lock_guard<std::mutex> lock(f.mu);
  if (!f.fp) return Value();  // closing twice is harmless
  std::FILE* fp = f.fp;
  f.fp = nullptr;
  errno = 0;
  if (std::fclose(fp) != 0) throwError(errc::IO, "error closing " + quoted(f.path) + ": " + reason(errno));
  return Value();
}

Value ifClose(NativeContext&, Value* a, int n) { return fileClose(ifileOf(a, n, "ifile.close")); }

Value ifIsOpen(NativeContext&, Value* a, int n) {
  IFileObject& f = ifileOf(a, n, "ifile.isOpen");
  std::lock_guard<std::mutex> lock(f.mu);
  return Value::boolean(f.fp != nullptr);
}

// ---------------------------------------------------------------------------- ofile

Value ofileOpen(const std::string& path, const std::string& mode, const Args& g) {
  const char* fmode = nullptr;
  const char* purpose = "writing";
  bool binary = false;
  if (mode == "text") {
    fmode = "wb";
  } else if (mode == "binary") {
    fmode = "wb";
    binary = true;
  } else if (mode == "append") {
    fmode = "ab";
    purpose = "appending";
  } else {
    g.fail(errc::Value, "unknown mode \"" + mode + "\" (expected \"text\", \"binary\" or \"append\")");
  }
  std::FILE* f = openFile(path, fmode, purpose, nullptr);
  return make<OFileObject>(path, f, binary).value();
}

Value ofInit(NativeContext&, Value* a, int n) {
  Args g(a, n, "ofile");
  return ofileOpen(g.str(0), "text", g);
}

Value ofInitMode(NativeContext&, Value* a, int n) {
  Args g(a, n, "ofile");
  return ofileOpen(g.str(0), g.str(1), g);
}

// write(any...) / writeLine(any...): printed forms, as print; writeLine adds spaces and "\n".
Value ofWriteValues(Value* a, int n, const char* what, bool line) {
  OFileObject& f = ofileOf(a, n, what);
  std::string text;
  for (int k = 1; k < n; ++k) {
    if (line && k > 1) text += ' ';
    text += formatValue(a[k]);
  }
  if (line) text += '\n';
  std::lock_guard<std::mutex> lock(f.mu);
  writeAll(f.open(), text.data(), text.size(), f.path, nullptr);
  return Value();
}

Value ofWrite(NativeContext&, Value* a, int n) { return ofWriteValues(a, n, "ofile.write", false); }
Value ofWriteLine(NativeContext&, Value* a, int n) { return ofWriteValues(a, n, "ofile.writeLine", true); }

Value ofWriteBytes(NativeContext&, Value* a, int n) {
  Args g(a, n, "ofile.writeBytes", true);
  OFileObject& f = ofileOf(a, n, "ofile.writeBytes");
  const ArrayObject* arr = g.array(1);
  if (arr->dtype != DType::Int || arr->rank() != 1) {
    throwError(errc::Type, std::string("ofile.writeBytes: argument 1 must be array<int,1>, got array<") +
                               dtypeName(arr->dtype) + "," + std::to_string(arr->rank()) + ">");
  }
  std::lock_guard<std::mutex> lock(f.mu);
  std::FILE* fp = f.open();
  std::string bytes;
  bytes.reserve(arr->i.size());
  for (size_t k = 0; k < arr->i.size(); ++k) {
    const int64_t b = arr->i[k];
    if (b < 0 || b > 255) {
      g.fail(errc::Value, "byte " + std::to_string(b) + " at index " + std::to_string(k) + " is out of range 0..255");
    }
    bytes.push_back(static_cast<char>(static_cast<unsigned char>(b)));
  }
  writeAll(fp, bytes.data(), bytes.size(), f.path, nullptr);
  return Value();
}

Value ofFlush(NativeContext&, Value* a, int n) {
  OFileObject& f = ofileOf(a, n, "ofile.flush");
  std::lock_guard<std::mutex> lock(f.mu);
  errno = 0;
  if (std::fflush(f.open()) != 0) throwError(errc::IO, "cannot write to " + quoted(f.path) + ": " + reason(errno));
  return Value();
}

Value ofClose(NativeContext&, Value* a, int n) { return fileClose(ofileOf(a, n, "ofile.close")); }

Value ofIsOpen(NativeContext&, Value* a, int n) {
  OFileObject& f = ofileOf(a, n, "ofile.isOpen");
  std::lock_guard<std::mutex> lock(f.mu);
  return Value::boolean(f.fp != nullptr);
}

}  // namespace

// ---------------------------------------------------------------------------- fileio

namespace fileio {

std::string readText(const std::string& path, const char* what) {
  std::FILE* f = openFile(path, "rb", "reading", what);
  try {
    std::string s = readRest(f, path, what);
    std::fclose(f);
    return s;
  } catch (...) {
    std::fclose(f);
    throw;
  }
}

void writeText(const std::string& path, const std::string& text, const char* what) {
  std::FILE* f = openFile(path, "wb", "writing", what);
  try {
    writeAll(f, text.data(), text.size(), path, what);
  } catch (...) {
    std::fclose(f);
    throw;
  }
  errno = 0;
  if (std::fclose(f) != 0) ioFail(what, "cannot write to " + quoted(path) + ": " + reason(errno));
}

}  // namespace fileio

void registerFileTypes(Registry& r) {
  // Their methods never change an object's size, so the plain method table will do (see
  // Registry::TypeBuilder::method for types that grow).
  r.addType({"ifile", {}, "string", "A file open for reading; `for line : f` iterates its remaining lines."});
  r.addType({"ofile", {}, "", "A file open for writing."});
  native::addMethods(r, "ifile", {
      {"init", "(string) -> ifile", ifInit,
       "ifile f(path): open a text file for reading; tgIOError if it cannot be opened."},
      {"init", "(string, string) -> ifile", ifInitMode,
       "ifile f(path, mode): mode \"text\" (lines drop a trailing \"\\r\") or \"binary\"."},
      {"readLine", "() -> string", ifReadLine, "The next line without its newline; tgIOError \"end of file\" at the end."},
      {"eof", "() -> bool", ifEof, "Whether everything has been read."},
      {"readAll", "() -> string", ifReadAll, "The rest of the file as one string."},
      {"lines", "() -> collection", ifLines, "The remaining lines as a collection of strings."},
      {"readBytes", "(int) -> array<int,1>", ifReadBytes,
       "readBytes(n): up to n bytes (0..255); fewer at the end of the file."},
      {"size", "() -> int", ifSize, "Size of the file in bytes."},
      {"close", "() -> none", ifClose, "Close the file (further reads raise tgIOError); closing twice is harmless."},
      {"isOpen", "() -> bool", ifIsOpen, "Whether the file is still open."},
  });
  native::addMethods(r, "ofile", {
      {"init", "(string) -> ofile", ofInit, "ofile o(path): create or truncate a text file for writing."},
      {"init", "(string, string) -> ofile", ofInitMode,
       "ofile o(path, mode): mode \"text\", \"binary\" (truncate) or \"append\"."},
      {"write", "(any...) -> none", ofWrite, "Write the printed forms of the values, without separators or newline."},
      {"writeLine", "(any...) -> none", ofWriteLine, "Write the values separated by spaces, then a newline (like print)."},
      {"writeBytes", "(array<int,1>) -> none", ofWriteBytes,
       "writeBytes(bytes): raw bytes; each must be 0..255 (tgValueError otherwise)."},
      {"flush", "() -> none", ofFlush, "Push buffered output to the file."},
      {"close", "() -> none", ofClose, "Flush and close the file (further writes raise tgIOError); closing twice is harmless."},
      {"isOpen", "() -> bool", ofIsOpen, "Whether the file is still open."},
  });
}

}  // namespace tg
