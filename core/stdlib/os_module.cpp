// Module "utils/os": paths, directories (std::filesystem) and whole-file text (readText,
// writeText; stdlib/file_types.h). Failures raise tgIOError.
#include <algorithm>
#include <filesystem>
#include <system_error>

#include "stdlib/file_types.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

namespace fs = std::filesystem;
using native::Args;

Value osScriptDir(NativeContext& ctx, Value*, int) {
  const std::string script = ctx.scriptPath();
  if (script.empty()) return makeString("");
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(script), ec);
  if (ec) p = fs::path(script);
  return makeString(p.lexically_normal().parent_path().string());
}

Value osCwd(NativeContext&, Value*, int) {
  std::error_code ec;
  fs::path p = fs::current_path(ec);
  if (ec) throwError(errc::IO, "os::cwd: " + ec.message());
  return makeString(p.string());
}

Value osRemove(NativeContext&, Value* a, int n) {
  Args g(a, n, "os::remove");
  std::error_code ec;
  bool removed = fs::remove(fs::path(g.str(0)), ec);
  if (ec) throwError(errc::IO, "os::remove: cannot remove \"" + g.str(0) + "\": " + ec.message());
  return Value::boolean(removed);
}

Value osJoin(NativeContext&, Value* a, int n) {
  Args g(a, n, "os::join");
  const std::string& base = g.str(0);
  const std::string& rest = g.str(1);
  if (base.empty()) return makeString(rest);
  return makeString((fs::path(base) / fs::path(rest)).string());
}

Value osExists(NativeContext&, Value* a, int n) {
  std::error_code ec;
  return Value::boolean(fs::exists(fs::path(Args(a, n, "os::exists").str(0)), ec));
}

Value osIsFile(NativeContext&, Value* a, int n) {
  std::error_code ec;
  return Value::boolean(fs::is_regular_file(fs::path(Args(a, n, "os::isFile").str(0)), ec));
}

Value osIsDir(NativeContext&, Value* a, int n) {
  std::error_code ec;
  return Value::boolean(fs::is_directory(fs::path(Args(a, n, "os::isDir").str(0)), ec));
}

Value osListDir(NativeContext&, Value* a, int n) {
  const std::string& dir = Args(a, n, "os::listDir").str(0);
  std::error_code ec;
  fs::directory_iterator it(fs::path(dir), ec);
  if (ec) throwError(errc::IO, "os::listDir: cannot list \"" + dir + "\": " + ec.message());
  std::vector<std::string> names;
  for (fs::directory_iterator end; it != end; it.increment(ec)) {
    if (ec) break;
    names.push_back(it->path().filename().string());
  }
  if (ec) throwError(errc::IO, "os::listDir: error reading \"" + dir + "\": " + ec.message());
  std::sort(names.begin(), names.end());
  auto out = makeCollection();
  out->items.reserve(names.size());
  for (auto& s : names) out->items.push_back(makeString(std::move(s)));
  return out.value();
}

Value osBasename(NativeContext&, Value* a, int n) {
  return makeString(fs::path(Args(a, n, "os::basename").str(0)).filename().string());
}

Value osDirname(NativeContext&, Value* a, int n) {
  return makeString(fs::path(Args(a, n, "os::dirname").str(0)).parent_path().string());
}

Value osReadText(NativeContext&, Value* a, int n) {
  return makeString(fileio::readText(Args(a, n, "os::readText").str(0), "os::readText"));
}

Value osWriteText(NativeContext&, Value* a, int n) {
  Args g(a, n, "os::writeText");
  fileio::writeText(g.str(0), g.str(1), "os::writeText");
  return Value();
}

}  // namespace

void registerOsModule(Registry& r) {
  r.addModule("utils/os", "Paths, the working directory, directory listings and whole-file text.");
  native::addFunctions(r, "utils/os", {
      {"scriptDir", "() -> string", osScriptDir, "Directory of the running script (\"\" in the REPL)."},
      {"cwd", "() -> string", osCwd, "The current working directory."},
      {"join", "(string, string) -> string", osJoin, "join(a, b): the path b inside directory a."},
      {"exists", "(string) -> bool", osExists, "Whether a file or directory exists at the path."},
      {"remove", "(string) -> bool", osRemove, "Deletes a file or empty directory; false if nothing was there (tgIOError otherwise)."},
      {"isFile", "(string) -> bool", osIsFile, "Whether the path names a regular file."},
      {"isDir", "(string) -> bool", osIsDir, "Whether the path names a directory."},
      {"listDir", "(string) -> collection", osListDir, "Sorted names of the entries of a directory."},
      {"basename", "(string) -> string", osBasename, "Last component of a path (\"a/b.stl\" -> \"b.stl\")."},
      {"dirname", "(string) -> string", osDirname, "Path without its last component (\"a/b.stl\" -> \"a\")."},
      {"readText", "(string) -> string", osReadText, "readText(path): the whole file as a string (tgIOError if unreadable)."},
      {"writeText", "(string, string) -> none", osWriteText, "writeText(path, text): create or overwrite the file with text."},
  });
}

}  // namespace tg
