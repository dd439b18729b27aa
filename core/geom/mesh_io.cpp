// Mesh file I/O: the format from a file name, reading and writing whole files, and the
// checks every loaded soup goes through (the formats are in mesh_io_<format>.cpp).
#include "geom/mesh_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#if !defined(__EMSCRIPTEN__) && __has_include(<sys/mman.h>)
#include <sys/mman.h>
#define TG_MESHIO_MMAP 1
#else
#define TG_MESHIO_MMAP 0
#endif

#include <cerrno>
#include <cmath>
#include <cstring>
#include <memory>

#include "geom/geom_error.h"
#include "geom/mesh_io_detail.h"

namespace tg::geom {

namespace {

enum class Format { Stl, Obj, Off, Ply, Unknown };

Format formatNamed(std::string_view f) {
  if (!f.empty() && f.front() == '.') f.remove_prefix(1);
  using meshio::equalsIgnoreCase;
  if (equalsIgnoreCase(f, "stl")) return Format::Stl;
  if (equalsIgnoreCase(f, "obj")) return Format::Obj;
  if (equalsIgnoreCase(f, "off")) return Format::Off;
  if (equalsIgnoreCase(f, "ply")) return Format::Ply;
  return Format::Unknown;
}

// The extension of the path's last component, with its dot ("" if none).
std::string_view extensionOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  const size_t base = slash == std::string::npos ? 0 : slash + 1;
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || dot < base || dot == base) return {};
  return std::string_view(path).substr(dot);
}

Format formatOfPath(const std::string& path, const char* verb) {
  const std::string_view ext = extensionOf(path);
  const Format f = ext.empty() ? Format::Unknown : formatNamed(ext);
  if (f == Format::Unknown) {
    fail(ErrorKind::IO, std::string("cannot ") + verb + " \"" + path + "\": " +
                            (ext.empty() ? std::string("no file extension")
                                         : "unknown mesh format \"" + std::string(ext) + "\"") +
                            " (expected .stl, .obj, .off or .ply)");
  }
  return f;
}

[[noreturn]] void failErrno(const char* verb, const std::string& path, int err) {
  fail(ErrorKind::IO, std::string("cannot ") + verb + " \"" + path + "\": " + std::strerror(err));
}

struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// A file's bytes: mapped (large regular files, natively) or read into one buffer.
class FileBytes {
 public:
  explicit FileBytes(const std::string& path);
  ~FileBytes() {
#if TG_MESHIO_MMAP
    if (map_) ::munmap(map_, size_);
#endif
  }
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  std::string_view view() const { return {data_, size_}; }

 private:
  const char* data_ = "";
  size_t size_ = 0;
  std::unique_ptr<char[]> buffer_;
#if TG_MESHIO_MMAP
  void* map_ = nullptr;
#endif
};

FileBytes::FileBytes(const std::string& path) {
  Fd f{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (f.fd < 0) failErrno("open", path, errno);
  struct stat st;
  if (::fstat(f.fd, &st) != 0) failErrno("read", path, errno);
  if (S_ISDIR(st.st_mode)) failErrno("read", path, EISDIR);
  const bool regular = S_ISREG(st.st_mode);
#if TG_MESHIO_MMAP
  // Mapping a large file saves copying it and faulting in a buffer as large (a 50 MB STL
  // loads in about two thirds of the time). MAP_POPULATE maps it in one go.
  if (regular && st.st_size >= (off_t(1) << 20)) {
    void* m = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE,
                     f.fd, 0);
    if (m != MAP_FAILED) {
      map_ = m;
      data_ = static_cast<const char*>(m);
      size_ = static_cast<size_t>(st.st_size);
      return;
    }
  }
#endif
  // One read for a regular file (its size from fstat), growing chunks for anything else.
  size_t capacity = regular && st.st_size > 0 ? static_cast<size_t>(st.st_size) + 1 : 65536;
  buffer_.reset(new char[capacity]);  // uninitialised: read() fills it
  size_t have = 0;
  for (;;) {
    if (have == capacity) {
      const size_t bigger = capacity * 2;
      std::unique_ptr<char[]> b(new char[bigger]);
      std::memcpy(b.get(), buffer_.get(), have);
      buffer_ = std::move(b);
      capacity = bigger;
    }
    const ssize_t n = ::read(f.fd, buffer_.get() + have, capacity - have);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      failErrno("read", path, errno);
    }
    have += static_cast<size_t>(n);
  }
  data_ = buffer_.get();
  size_ = have;
}

void writeWholeFile(const std::string& path, std::string_view bytes) {
  Fd f{::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644)};
  if (f.fd < 0) failErrno("write", path, errno);
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(f.fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      failErrno("write", path, errno);
    }
    done += static_cast<size_t>(n);
  }
  const int fd = f.fd;
  f.fd = -1;
  if (::close(fd) != 0) failErrno("write", path, errno);
}

PolygonSoup readAs(Format f, std::string_view bytes, const std::string& name,
                   LoadReport* report) {
  LoadReport local;
  local.file = name;
  PolygonSoup soup;
  switch (f) {
    case Format::Stl: soup = meshio::readStl(bytes, name, local); break;
    case Format::Obj: soup = meshio::readObj(bytes, name, local); break;
    case Format::Off: soup = meshio::readOff(bytes, name, local); break;
    case Format::Ply: soup = meshio::readPly(bytes, name, local); break;
    default: break;
  }
  meshio::finishSoup(soup, local);
  if (report) *report = std::move(local);
  return soup;
}

std::string writeAs(Format f, const PolygonSoup& soup, const MeshWriteOptions& options) {
  meshio::checkSoupForWriting(soup);
  switch (f) {
    case Format::Stl: return meshio::writeStl(soup, options.ascii);
    case Format::Obj: return meshio::writeObj(soup);
    case Format::Off: return meshio::writeOff(soup);
    case Format::Ply: return meshio::writePly(soup, options.ascii);
    default: return {};
  }
}

}  // namespace

PolygonSoup readMesh(const std::string& path, LoadReport* report) {
  const Format f = formatOfPath(path, "read");
  const FileBytes bytes(path);
  return readAs(f, bytes.view(), path, report);
}

PolygonSoup readMeshBytes(std::string_view bytes, const std::string& format,
                          const std::string& name, LoadReport* report) {
  const Format f = formatNamed(format);
  if (f == Format::Unknown) {
    fail(ErrorKind::IO, "cannot read \"" + name + "\": unknown mesh format \"" + format +
                            "\" (expected stl, obj, off or ply)");
  }
  return readAs(f, bytes, name, report);
}

void writeMesh(const std::string& path, const PolygonSoup& soup, const MeshWriteOptions& options) {
  const Format f = formatOfPath(path, "write");
  writeWholeFile(path, writeAs(f, soup, options));
}

std::string writeMeshBytes(const PolygonSoup& soup, const std::string& format,
                           const MeshWriteOptions& options) {
  const Format f = formatNamed(format);
  if (f == Format::Unknown) {
    fail(ErrorKind::IO, "cannot write mesh: unknown mesh format \"" + format +
                            "\" (expected stl, obj, off or ply)");
  }
  return writeAs(f, soup, options);
}

namespace meshio {

void withFileBytes(const std::string& path, const std::function<void(std::string_view)>& use) {
  const FileBytes bytes(path);
  use(bytes.view());
}

void writeFileBytes(const std::string& path, std::string_view bytes) { writeWholeFile(path, bytes); }

void finishSoup(PolygonSoup& soup, LoadReport& report) {
  const int64_t nv = soup.vertexCount();
  const double* pos = soup.positions.data();
  // vertices with a NaN / infinite coordinate
  std::vector<char> bad;
  int64_t badCount = 0;
  for (int64_t v = 0; v < nv; ++v) {
    if (std::isfinite(pos[3 * v]) && std::isfinite(pos[3 * v + 1]) && std::isfinite(pos[3 * v + 2]))
      continue;
    if (bad.empty()) bad.assign(static_cast<size_t>(nv), 0);
    bad[static_cast<size_t>(v)] = 1;
    ++badCount;
  }
  // faces: drop those on a bad vertex and the degenerate ones (compacted in place)
  std::vector<int64_t> stamp;  // per vertex: last face seen + 1 (faces of more than 3 vertices)
  int64_t* idx = soup.faceIndices.data();
  const int64_t nf = soup.faceCount();
  int64_t kept = 0, out = 0, droppedBad = 0, droppedDegenerate = 0;
  int64_t b = soup.faceStart[0];
  for (int64_t f = 0; f < nf; ++f) {
    const int64_t e = soup.faceStart[f + 1];
    bool drop = false;
    if (badCount) {
      for (int64_t i = b; i < e && !drop; ++i) drop = bad[static_cast<size_t>(idx[i])] != 0;
      if (drop) ++droppedBad;
    }
    if (!drop) {
      if (e - b == 3) {
        drop = idx[b] == idx[b + 1] || idx[b] == idx[b + 2] || idx[b + 1] == idx[b + 2];
      } else {
        if (stamp.empty()) stamp.assign(static_cast<size_t>(nv), 0);
        for (int64_t i = b; i < e && !drop; ++i) {
          int64_t& s = stamp[static_cast<size_t>(idx[i])];
          drop = s == f + 1;
          s = f + 1;
        }
      }
      if (drop) ++droppedDegenerate;
    }
    if (!drop) {
      if (out != b) std::memmove(idx + out, idx + b, static_cast<size_t>(e - b) * sizeof(int64_t));
      out += e - b;
      soup.faceStart[static_cast<size_t>(++kept)] = out;
    }
    b = e;
  }
  soup.faceStart.resize(static_cast<size_t>(kept) + 1);
  soup.faceIndices.resize(static_cast<size_t>(out));
  // remove the bad vertices, renumbering the rest
  if (badCount) {
    std::vector<int64_t> newId(static_cast<size_t>(nv));
    int64_t next = 0;
    double* p = soup.positions.data();
    for (int64_t v = 0; v < nv; ++v) {
      if (bad[static_cast<size_t>(v)]) continue;
      newId[static_cast<size_t>(v)] = next;
      if (next != v) std::memmove(p + 3 * next, p + 3 * v, 3 * sizeof(double));
      ++next;
    }
    soup.positions.resize(static_cast<size_t>(3 * next));
    for (int64_t& i : soup.faceIndices) i = newId[static_cast<size_t>(i)];
  }
  if (badCount) {
    report.nonFiniteVertices += badCount;
    report.notes.push_back(std::to_string(badCount) + " vertices with NaN or infinite coordinates removed, " +
                           std::to_string(droppedBad) + " faces touching them dropped");
  }
  if (droppedDegenerate) {
    report.notes.push_back(std::to_string(droppedDegenerate) +
                           " degenerate faces (a vertex repeated) dropped");
  }
  report.facesDropped += droppedBad + droppedDegenerate;
}

void checkSoupForWriting(const PolygonSoup& soup) {
  if (soup.positions.size() % 3 != 0)
    fail(ErrorKind::Value, "mesh positions: " + std::to_string(soup.positions.size()) +
                               " numbers, not a multiple of 3");
  if (soup.faceStart.empty() || soup.faceStart[0] != 0)
    fail(ErrorKind::Value, "mesh face offsets must start with 0");
  if (soup.faceStart.back() != static_cast<int64_t>(soup.faceIndices.size()))
    fail(ErrorKind::Value, "mesh face offsets end at " + std::to_string(soup.faceStart.back()) +
                               ", but there are " + std::to_string(soup.faceIndices.size()) +
                               " face vertex ids");
  const int64_t nv = soup.vertexCount();
  for (int64_t f = 0; f < soup.faceCount(); ++f) {
    const int64_t b = soup.faceStart[f], e = soup.faceStart[f + 1];
    if (e > static_cast<int64_t>(soup.faceIndices.size()))
      fail(ErrorKind::Value, "face " + std::to_string(f) + " ends at offset " + std::to_string(e) +
                                 ", past the " + std::to_string(soup.faceIndices.size()) +
                                 " face vertex ids");
    if (e - b < 3)
      fail(ErrorKind::Value, "face " + std::to_string(f) + " has " + std::to_string(e - b) +
                                 " vertices (at least 3 needed)");
    for (int64_t i = b; i < e; ++i) {
      const int64_t v = soup.faceIndices[static_cast<size_t>(i)];
      if (v < 0 || v >= nv) failIndex("vertex", v, nv, "mesh");
    }
  }
}

}  // namespace meshio

}  // namespace tg::geom
