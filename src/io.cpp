// Mesh file I/O: dispatch by extension, the chunked input, the buffered output, the checks every
// reader ends with, and atomic writes. The formats are in io_obj.cpp, io_off.cpp, io_ply.cpp and
// io_stl.cpp; docs/io.md describes what each keeps.
#include "meshdenoise/io.h"

#include <cstdio>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "io_detail.h"
#include "meshdenoise/errors.h"

namespace meshdenoise {
namespace io_detail {

namespace fs = std::filesystem;

void fail(const std::string& path, const std::string& what) { throw IoError(path + ": " + what); }

std::string at_line(size_t line) { return "line " + std::to_string(line) + ": "; }

std::string quoted(string_view tok) {
  std::string s = "'";
  for (char c : tok.substr(0, 40)) s += (c >= 32 && c < 127) ? c : '?';
  if (tok.size() > 40) s += "...";
  return s + "'";
}

std::string coordinate_problem(Num n, string_view tok) {
  return n == Num::not_finite
             ? "coordinate " + quoted(tok) + " is not finite (NaN, inf or out of range)"
             : "coordinate " + quoted(tok) + " is not a number";
}

// ------------------------------------------------------------------------------------ Input

namespace {
constexpr size_t kChunk = size_t(4) << 20;  // read(2) size and initial buffer
}

Input Input::open(const std::string& path) {
  Input in;
  in.path_ = path;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (st.type() == fs::file_type::not_found) fail(path, "no such file");
  if (ec) fail(path, "cannot access: " + ec.message());
  if (fs::is_directory(st)) fail(path, "is a directory, not a mesh file");
  if (!fs::is_regular_file(st)) fail(path, "is not a regular file");
  in.fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (in.fd_ < 0) fail(path, std::string("cannot open for reading: ") + std::strerror(errno));
  struct stat s;
  if (::fstat(in.fd_, &s) != 0) fail(path, std::string("cannot stat: ") + std::strerror(errno));
  if (!S_ISREG(s.st_mode)) fail(path, "is not a regular file");
  in.size_ = static_cast<std::uint64_t>(s.st_size);
  if (in.size_ == 0) fail(path, "the file is empty");
  ::posix_fadvise(in.fd_, 0, 0, POSIX_FADV_SEQUENTIAL);
  in.cap_ = static_cast<size_t>(std::min<std::uint64_t>(kChunk, in.size_ + 1));
  in.own_.reset(new char[in.cap_]);
  in.buf_ = in.own_.get();
  return in;
}

Input Input::memory(string_view bytes, std::string path) {
  Input in;
  in.path_ = std::move(path);
  if (bytes.empty()) fail(in.path_, "the file is empty");
  in.size_ = bytes.size();
  in.buf_ = bytes.data();
  in.end_ = bytes.size();
  in.read_total_ = bytes.size();
  return in;
}

Input::Input(Input&& o) noexcept
    : path_(std::move(o.path_)), fd_(o.fd_), size_(o.size_), consumed_(o.consumed_),
      own_(std::move(o.own_)), cap_(o.cap_), buf_(o.buf_), pos_(o.pos_), end_(o.end_),
      read_total_(o.read_total_), line_(o.line_), eol_(o.eol_) {
  o.fd_ = -1;
}

Input::~Input() {
  if (fd_ >= 0) ::close(fd_);
}

bool Input::fill(size_t want) {
  if (end_ - pos_ >= want) return true;
  if (fd_ < 0) return false;
  if (cap_ - pos_ < want || pos_ > cap_ / 2) {  // move the unread tail to the front
    std::memmove(own_.get(), own_.get() + pos_, end_ - pos_);
    consumed_ += pos_;
    end_ -= pos_;
    pos_ = 0;
  }
  if (cap_ < want) {  // a line or run longer than the buffer: grow (bounded by the file size)
    const size_t cap = std::max(want, std::min<size_t>(2 * cap_, static_cast<size_t>(size_) + 1));
    std::unique_ptr<char[]> bigger(new char[cap]);
    std::memcpy(bigger.get(), own_.get(), end_);
    own_ = std::move(bigger);
    buf_ = own_.get();
    cap_ = cap;
  }
  while (end_ - pos_ < want && read_total_ < size_) {
    const size_t room = std::min<std::uint64_t>(cap_ - end_, size_ - read_total_);
    const ssize_t n = ::read(fd_, own_.get() + end_, room);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail(path_, std::string("read error: ") + std::strerror(errno));
    if (n == 0) fail(path_, "read error (the file changed while it was read?)");
    end_ += static_cast<size_t>(n);
    read_total_ += static_cast<std::uint64_t>(n);
  }
  return end_ - pos_ >= want;
}

bool Input::line(string_view& out) {
  if (eol_ == 0) {
    // A '\r' not followed by '\n' before the first '\n' makes '\r' the terminator.
    const string_view head = peek(4096);
    const size_t cr = head.find('\r');
    eol_ = cr != string_view::npos && cr < head.find('\n') && cr + 1 < head.size() &&
                   head[cr + 1] != '\n'
               ? '\r'
               : '\n';
  }
  size_t scanned = pos_;
  for (;;) {
    const void* nl = scanned < end_ ? std::memchr(buf_ + scanned, eol_, end_ - scanned) : nullptr;
    if (nl) {
      const size_t e = static_cast<size_t>(static_cast<const char*>(nl) - buf_);
      out = string_view(buf_ + pos_, e - pos_);
      pos_ = e + 1;
      ++line_;
      return true;
    }
    if (read_total_ >= size_ || fd_ < 0) {
      if (pos_ == end_) return false;
      out = string_view(buf_ + pos_, end_ - pos_);
      pos_ = end_;
      ++line_;
      return true;
    }
    const size_t have = end_ - pos_;
    fill(have + 1);
    scanned = pos_ + have;
  }
}

const char* Input::bytes(size_t n) {
  if (remaining() < n || !fill(n)) return nullptr;
  const char* p = buf_ + pos_;
  pos_ += n;
  return p;
}

bool Input::read(void* dst, size_t n) {
  if (remaining() < n) return false;
  const size_t buffered = std::min(n, end_ - pos_);
  std::memcpy(dst, buf_ + pos_, buffered);
  pos_ += buffered;
  if (buffered == n) return true;
  // The rest straight from the file into dst.
  char* d = static_cast<char*>(dst) + buffered;
  size_t left = n - buffered;
  consumed_ += end_;
  pos_ = end_ = 0;
  while (left > 0) {
    const ssize_t r = ::read(fd_, d, left);
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) fail(path_, std::string("read error: ") + std::strerror(errno));
    if (r == 0) fail(path_, "read error (the file changed while it was read?)");
    d += r;
    left -= static_cast<size_t>(r);
    read_total_ += static_cast<std::uint64_t>(r);
    consumed_ += static_cast<std::uint64_t>(r);
  }
  return true;
}

string_view Input::peek(size_t n) {
  fill(std::min<std::uint64_t>(n, remaining()));
  return string_view(buf_ + pos_, std::min(n, end_ - pos_));
}

void Input::check_unchanged() {
  if (fd_ < 0) return;
  struct stat s;
  char extra;
  if (::fstat(fd_, &s) != 0 || static_cast<std::uint64_t>(s.st_size) != size_ ||
      ::read(fd_, &extra, 1) != 0)
    fail(path_, "read error (the file changed while it was read?)");
}

// ------------------------------------------------------------------------------------ Output

void Output::value(double x, ScalarType type) {
  switch (type) {
    case ScalarType::float32: return num(static_cast<float>(x));
    case ScalarType::float64: return num(x);
    default: return num(static_cast<long long>(x));
  }
}

void Output::emit(const char* p, size_t n) {
  if (sink_) {
    sink_->append(p, n);
    return;
  }
  while (n > 0) {
    const ssize_t w = ::write(fd_, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) fail(path_, std::string("write error: ") + std::strerror(errno));
    p += w;
    n -= static_cast<size_t>(w);
  }
}

void Output::flush() {
  emit(buf_.data(), buf_.size());
  buf_.clear();
}

// ------------------------------------------------------------------------------------ formats

Format format_of(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".obj") return Format::obj;
  if (ext == ".off") return Format::off;
  if (ext == ".ply") return Format::ply;
  if (ext == ".stl") return Format::stl;
  fail(path,
       (ext.empty() ? std::string("no file extension") : "unknown file extension '" + ext + "'") +
           "; expected .obj, .off, .ply or .stl");
}

const char* format_name(Format f) {
  static const char* const names[] = {"obj", "off", "ply", "stl"};
  return names[static_cast<int>(f)];
}

void finish_mesh(const std::string& path, MeshData& mesh, PolygonBuilder& polys,
                 ReadReport& report) {
  constexpr size_t kMaxInt = static_cast<size_t>(std::numeric_limits<int>::max());
  if (static_cast<size_t>(mesh.V.rows()) > kMaxInt) fail(path, "too many vertices");
  if (polys.polygons > kMaxInt || polys.tris.rows() > kMaxInt || polys.corners > kMaxInt)
    fail(path, "too many faces");
  report.polygons_read = static_cast<int>(polys.polygons);
  report.non_triangles = polys.non_triangles;
  polys.tris.move_into(mesh.F);
  mesh.polygon_sizes = std::move(polys.sizes);
  // Zero-area faces among good ones are kept (faces must keep their indices); a mesh with no
  // proper face at all cannot be processed.
  try {
    check_has_proper_face(TriMeshRef{mesh.V, mesh.F});
  } catch (const InvalidMeshError& e) {
    fail(path, e.what());
  }
}

namespace {

MeshData read_input(Input& in, Format format, ReadReport* report) {
  ReadReport r;
  r.format = format_name(format);
  MeshData mesh;
  // A UTF-8 byte order mark, as some Windows editors write, before a text header (a binary STL's
  // 80 header bytes are free-form, so there only before "solid").
  constexpr std::string_view bom = "\xEF\xBB\xBF";
  const string_view start = in.peek(8);
  if (start.substr(0, 3) == bom && (format != Format::stl || start.substr(3, 5) == "solid"))
    in.bytes(3);
  switch (format) {
    case Format::obj: read_obj(in, mesh, r); break;
    case Format::off: read_off(in, mesh, r); break;
    case Format::ply: read_ply(in, mesh, r); break;
    case Format::stl: read_stl(in, mesh, r); break;
  }
  in.check_unchanged();
  // The readers reject non-finite values; finite ones too large to compute with are named here.
  try {
    check_coordinate_range(mesh.V);
  } catch (const InvalidMeshError& e) {
    fail(in.path(), e.what());
  }
  if (report) *report = std::move(r);
  return mesh;
}

}  // namespace

MeshData read_memory(string_view bytes, Format format, ReadReport* report) {
  Input in = Input::memory(bytes, std::string("<memory>.") + format_name(format));
  return read_input(in, format, report);
}

namespace {

void encode(Output& out, const MeshData& mesh, Format format, bool binary) {
  switch (format) {
    case Format::obj: write_obj(out, mesh); break;
    case Format::off: write_off(out, mesh); break;
    case Format::ply: write_ply(out, mesh, binary); break;
    case Format::stl: write_stl(out, mesh, binary); break;
  }
  out.flush();
}

// Writes through `produce` into a new temporary sibling of `path`, then renames it over `path`.
template <class Produce>
void write_atomically(const std::string& path, Produce&& produce) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    // Appended piece by piece: g++ 12 warns falsely (-Wrestrict) on "." + string + ... here.
    std::string name = ".";
    name += target.filename().string();
    name += ".tmp-";
    name += std::to_string(::getpid());
    name += '-';
    name += std::to_string(counter++);
    tmp = (dir / name).string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0)
    fail(path, "cannot create a temporary file in '" + dir.string() + "': " + std::strerror(errno));
  auto abandon = [&](const std::string& what) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, what + ": " + std::strerror(err));
  };
  try {
    Output out(fd, path);
    produce(out);
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::fsync(fd) != 0) abandon("write error (fsync)");
  const int rc = ::close(fd);
  fd = -1;
  if (rc != 0) abandon("write error (close)");
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    if (errno == EISDIR) {
      ::unlink(tmp.c_str());
      fail(path, "is a directory");
    }
    abandon("cannot move the temporary file into place");
  }
}

// The checks write_mesh makes before creating any file.
void check_writable(const std::string& path, Format format, const MeshData& mesh,
                    const WriteOptions& options) {
  if (options.binary && (format == Format::obj || format == Format::off))
    fail(path, "binary output is available for .ply and .stl only");
  try {
    validate_mesh_data(mesh);
  } catch (const InvalidMeshError& e) {
    fail(path, std::string("cannot write an invalid mesh: ") + e.what());
  }
}

}  // namespace

namespace {

// One value per vertex from per-corner indices into `values`, when every corner of a vertex
// uses the same row (by value) and every referenced vertex has one.
template <class M>
bool per_vertex(const MeshData& m, const std::vector<int>& corner_index, const M& values, int cols,
                M& out) {
  if (corner_index.empty() || values.rows() == 0) return false;
  std::vector<int> corners;
  std::vector<size_t> starts;
  polygon_corners(m, corners, starts);
  std::vector<int> chosen(static_cast<size_t>(m.V.rows()), -1);
  for (size_t c = 0; c < corners.size(); ++c) {
    const int i = corner_index[c];
    if (i < 0) return false;
    int& v = chosen[static_cast<size_t>(corners[c])];
    if (v < 0) {
      v = i;
    } else if (v != i) {
      for (int k = 0; k < cols; ++k)
        if (values(v, k) != values(i, k)) return false;
    }
  }
  out.setZero(m.V.rows(), cols);
  for (size_t v = 0; v < chosen.size(); ++v)
    if (chosen[v] >= 0) out.row(static_cast<Eigen::Index>(v)) = values.row(chosen[v]).leftCols(cols);
  return true;
}

}  // namespace

bool per_vertex_texcoords(const MeshData& mesh, TexCoords& out) {
  if (mesh.texcoords.cols() < 2) return false;
  return per_vertex(mesh, mesh.corner_texcoords, mesh.texcoords, 2, out);
}

bool per_vertex_normals(const MeshData& mesh, Vectors& out) {
  return per_vertex(mesh, mesh.corner_normals, mesh.normals, 3, out);
}

std::vector<std::string> dropped_attributes(const MeshData& m, Format format, bool binary) {
  (void)binary;
  std::vector<std::string> d;
  const std::string F = format == Format::obj ? "OBJ" : format == Format::off ? "OFF"
                        : format == Format::ply ? "PLY" : "STL";
  const std::string none = " (" + F + " has none)";
  size_t statements = 0, comments = 0;
  for (const ObjStatement& s : m.obj_statements)
    (!s.text.empty() && s.text[0] == '#' ? comments : statements)++;
  std::vector<std::string> raw;
  for (const RawColumn& c : m.vertex_extra) raw.push_back("vertex '" + c.name + "'");
  for (const RawColumn& c : m.face_extra) raw.push_back("face '" + c.name + "'");
  for (const RawElement& e : m.elements) raw.push_back("element '" + e.name + "'");
  auto list = [](const std::vector<std::string>& v) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
    return s;
  };
  const bool corner_tex = m.vertex_texcoords.rows() == 0 && m.texcoords.rows() > 0;
  const bool corner_nrm = m.vertex_normals.rows() == 0 && m.normals.rows() > 0;
  TexCoords uv;
  Vectors nr;
  const std::string seams = " (" + F + " holds one per vertex; some vertex has several)";
  switch (format) {
    case Format::obj:
      if (m.face_colors.rows()) d.push_back("face colors" + none);
      if (!raw.empty()) d.push_back("PLY properties and elements " + list(raw) + none);
      break;
    case Format::off:
    case Format::ply:
      if (statements)
        d.push_back(std::to_string(statements) +
                    " OBJ statements (groups, objects, materials, smoothing, ...)" + none);
      if (corner_tex && !per_vertex_texcoords(m, uv)) d.push_back("texture coordinates" + seams);
      if (corner_tex && m.texcoords.cols() > 2) d.push_back("texture coordinate w" + none);
      if (corner_nrm && !per_vertex_normals(m, nr)) d.push_back("normals" + seams);
      if (format == Format::off) {
        if (!raw.empty()) d.push_back("PLY properties and elements " + list(raw) + none);
        if (!m.obj_infos.empty()) d.push_back("PLY obj_info lines" + none);
      }
      break;
    case Format::stl: {
      if (!m.polygon_sizes.empty())
        d.push_back("polygons (STL holds triangles: written as their " +
                    std::to_string(m.F.rows()) + " fan triangles)");
      if (m.vertex_colors.rows()) d.push_back("vertex colors" + none);
      if (m.vertex_normals.rows() || m.normals.rows()) d.push_back("vertex normals" + none);
      if (m.vertex_texcoords.rows() || m.texcoords.rows()) d.push_back("texture coordinates" + none);
      if (m.face_colors.rows()) d.push_back("face colors" + none);
      if (statements)
        d.push_back(std::to_string(statements) +
                    " OBJ statements (groups, objects, materials, smoothing, ...)" + none);
      if (!m.comments.empty() || comments || !m.obj_infos.empty()) d.push_back("comments" + none);
      if (!raw.empty()) d.push_back("PLY properties and elements " + list(raw) + none);
      std::vector<char> used(static_cast<size_t>(m.V.rows()), 0);
      for (Eigen::Index i = 0; i < m.F.size(); ++i) used[static_cast<size_t>(m.F.data()[i])] = 1;
      const auto unused = std::count(used.begin(), used.end(), 0);
      if (unused)
        d.push_back(std::to_string(unused) + " unreferenced vertices (STL stores triangles only)");
      break;
    }
  }
  return d;
}

std::string write_memory(const MeshData& mesh, Format format, bool binary,
                         std::vector<std::string>* dropped) {
  std::string bytes;
  Output out(&bytes);
  encode(out, mesh, format, binary);
  if (dropped) *dropped = dropped_attributes(mesh, format, binary);
  return bytes;
}

}  // namespace io_detail

using namespace io_detail;

MeshData read_mesh_data(const std::string& path, ReadReport* report) {
  const Format format = format_of(path);
  Input in = Input::open(path);
  return read_input(in, format, report);
}

TriMesh read_mesh(const std::string& path, ReadReport* report) {
  MeshData data = read_mesh_data(path, report);
  return TriMesh{std::move(data.V), std::move(data.F)};
}

void write_mesh_data(const std::string& path, const MeshData& mesh, const WriteOptions& options,
                     std::vector<std::string>* dropped) {
  const Format format = format_of(path);
  check_writable(path, format, mesh, options);
  write_atomically(path, [&](Output& out) { encode(out, mesh, format, options.binary); });
  if (dropped) *dropped = dropped_attributes(mesh, format, options.binary);
}

void write_mesh(const std::string& path, const TriMeshRef& mesh, const WriteOptions& options) {
  const Format format = format_of(path);
  if (options.binary && (format == Format::obj || format == Format::off))
    fail(path, "binary output is available for .ply and .stl only");
  try {
    validate_mesh(mesh);
  } catch (const InvalidMeshError& e) {
    fail(path, std::string("cannot write an invalid mesh: ") + e.what());
  }
  MeshData data;
  data.V = mesh.V;
  data.F = mesh.F;
  write_atomically(path, [&](Output& out) { encode(out, data, format, options.binary); });
}

std::vector<std::string> dropped_attributes(const MeshData& mesh, const std::string& path,
                                            const WriteOptions& options) {
  return io_detail::dropped_attributes(mesh, format_of(path), options.binary);
}

}  // namespace meshdenoise
