// Internal to the library (not installed): the pieces the single-pass readers and the writers
// share. Each reader (io_obj.cpp, io_off.cpp, io_ply.cpp, io_stl.cpp) validates while it parses,
// never allocates by a count the file states before that count is checked against the bytes that
// remain, and throws IoError("<path>: <problem>") naming the line or item of the first problem.
#pragma once

#include <sys/mman.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "meshdenoise/errors.h"
#include "meshdenoise/io.h"
#include "meshdenoise/mesh_data.h"

namespace meshdenoise::io_detail {

using std::size_t;
using std::string_view;

[[noreturn]] void fail(const std::string& path, const std::string& what);
std::string at_line(size_t line);
/// A token for an error message: capped at 40 characters, non-printable bytes shown as '?'.
std::string quoted(string_view tok);

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

// ------------------------------------------------------------------------------------ numbers

enum class Num { ok, not_a_number, not_finite };

// from_chars rejects a leading '+', which istreams accept.
inline string_view strip_plus(string_view tok) {
  if (tok.size() > 1 && tok[0] == '+' && tok[1] != '+' && tok[1] != '-') tok.remove_prefix(1);
  return tok;
}

/// The whole token as a double (decimal or exponent notation); libstdc++'s from_chars is exact
/// (correctly rounded) and allocation-free.
inline Num parse_double(string_view tok, double& out) {
  tok = strip_plus(tok);
  const char* end = tok.data() + tok.size();
  const auto [ptr, ec] = std::from_chars(tok.data(), end, out, std::chars_format::general);
  if (ec == std::errc::invalid_argument || ptr != end) return Num::not_a_number;
  if (ec == std::errc::result_out_of_range || !std::isfinite(out)) return Num::not_finite;
  return Num::ok;
}

inline bool parse_int(string_view tok, long long& out) {
  tok = strip_plus(tok);
  const char* end = tok.data() + tok.size();
  const auto [ptr, ec] = std::from_chars(tok.data(), end, out);
  return ec == std::errc() && ptr == end;
}

std::string coordinate_problem(Num n, string_view tok);

/// Whitespace-separated tokens of one line.
struct Tokens {
  string_view rest;
  bool next(string_view& tok) {
    size_t i = 0;
    while (i < rest.size() && is_space(rest[i])) ++i;
    size_t j = i;
    while (j < rest.size() && !is_space(rest[j])) ++j;
    tok = rest.substr(i, j - i);
    rest.remove_prefix(j);
    return !tok.empty();
  }
};

// ------------------------------------------------------------------------------------ input

/// A file read front to back in large chunks (read(2), no iostreams, no mapping: the page cache
/// is not counted against the process), or a buffer in memory (tests, the fuzz driver). Lines
/// and byte runs are handed out as views that stay valid until the next call.
class Input {
 public:
  /// Opens a regular file; IoError for a missing file, a directory, an empty file, ...
  static Input open(const std::string& path);
  /// Reads `bytes` (not copied; must outlive the Input); `path` names it in messages.
  static Input memory(string_view bytes, std::string path);

  Input(Input&&) noexcept;
  ~Input();

  const std::string& path() const { return path_; }
  std::uint64_t size() const { return size_; }
  /// Bytes handed out so far.
  std::uint64_t offset() const { return consumed_ + pos_; }
  std::uint64_t remaining() const { return size_ - offset(); }
  /// Lines handed out so far (the number of the last line returned by line()).
  size_t line_number() const { return line_; }

  /// The next line without its terminator; false at the end of the input. Lines end in '\n'
  /// (a '\r' before it is left to the tokenizers), or in a lone '\r' when that is what ends
  /// the first line (classic Mac OS text).
  bool line(string_view& out);
  /// The next n bytes, contiguous; nullptr (nothing consumed) when fewer than n remain.
  const char* bytes(size_t n);
  /// Copies the next n bytes to dst; false (nothing consumed) when fewer remain.
  bool read(void* dst, size_t n);
  /// The first n bytes of the input without consuming them (n <= 4096); fewer at the end.
  string_view peek(size_t n);
  /// IoError if the file grew or shrank while it was read.
  void check_unchanged();

 private:
  Input() = default;
  bool fill(size_t want);  // make at least `want` bytes available from pos_; false if it cannot

  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  std::uint64_t consumed_ = 0;  // input offset of buf_[0]
  std::unique_ptr<char[]> own_;
  size_t cap_ = 0;
  const char* buf_ = nullptr;  // own_ or the memory buffer
  size_t pos_ = 0, end_ = 0;  // buf_[pos_, end_) is read but not yet handed out
  std::uint64_t read_total_ = 0;  // bytes read from the fd
  size_t line_ = 0;
  char eol_ = 0;  // the line terminator, decided at the first line()
};

/// Whitespace-separated tokens of an Input, read across lines (the ascii PLY and STL bodies).
class TokenStream {
 public:
  explicit TokenStream(Input& in) : in_(in), line_(in.line_number()) {}
  /// The next token; false at the end of the input.
  bool next(string_view& tok) {
    while (!cur_.next(tok)) {
      string_view l;
      if (!in_.line(l)) return false;
      cur_ = Tokens{l};
      line_ = in_.line_number();
    }
    return true;
  }
  /// The next token of the current line only; false at its end.
  bool next_in_line(string_view& tok) { return cur_.next(tok); }
  /// The line of the last token.
  size_t line() const { return line_; }
  /// Bytes of the current line not yet read.
  size_t unread_in_line() const { return cur_.rest.size(); }

 private:
  Input& in_;
  Tokens cur_{};
  size_t line_;
};

// ------------------------------------------------------------------------------------ staging

/// Rows of K values appended one at a time, in blocks mapped straight from the kernel, then moved
/// into a column-major Eigen array block by block, each block unmapped once copied: peak memory
/// stays near one copy of the array however it grew.
template <class T, int K>
class Staging {
 public:
  static constexpr size_t kRowsPerBlock = size_t(1) << 16;
  Staging() = default;
  Staging(const Staging&) = delete;
  Staging& operator=(const Staging&) = delete;
  ~Staging() { clear(); }

  size_t rows() const { return rows_; }
  T* push() {
    if (rows_ == blocks_.size() * kRowsPerBlock) {
      void* p = ::mmap(nullptr, kBlockBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS,
                       -1, 0);
      if (p == MAP_FAILED) throw std::bad_alloc();
      blocks_.push_back(static_cast<T*>(p));
    }
    T* row = blocks_[rows_ / kRowsPerBlock] + (rows_ % kRowsPerBlock) * K;
    ++rows_;
    return row;
  }
  const T* row(size_t i) const { return blocks_[i / kRowsPerBlock] + (i % kRowsPerBlock) * K; }
  T* row(size_t i) { return blocks_[i / kRowsPerBlock] + (i % kRowsPerBlock) * K; }

  /// Copies the rows into dest (resized to rows() x K, or x cols <= K) and frees the blocks.
  template <class M>
  void move_into(M& dest, int cols = K) {
    dest.resize(static_cast<Eigen::Index>(rows_), cols);
    for (size_t b = 0; b < blocks_.size(); ++b) {
      const size_t first = b * kRowsPerBlock, n = std::min(kRowsPerBlock, rows_ - first);
      const T* src = blocks_[b];
      for (int k = 0; k < cols; ++k) {
        auto* col = dest.data() + static_cast<size_t>(k) * rows_ + first;
        for (size_t i = 0; i < n; ++i) col[i] = static_cast<typename M::Scalar>(src[i * K + k]);
      }
      ::munmap(blocks_[b], kBlockBytes);
      blocks_[b] = nullptr;
    }
    blocks_.clear();
    rows_ = 0;
  }
  void clear() {
    for (T* b : blocks_)
      if (b) ::munmap(b, kBlockBytes);
    blocks_.clear();
    rows_ = 0;
  }

 private:
  static constexpr size_t kBlockBytes = kRowsPerBlock * K * sizeof(T);
  std::vector<T*> blocks_;
  size_t rows_ = 0;
};

/// Appends triangles (fans of polygons) to a staging area and tracks polygon sizes.
struct PolygonBuilder {
  Staging<int, 3> tris;
  std::vector<int> sizes;  // filled only once a non-triangle is seen
  size_t polygons = 0, corners = 0;
  int non_triangles = 0;
  bool all_triangles = true;
  void add(const int* c, size_t n) {
    for (size_t k = 1; k + 1 < n; ++k) {
      int* t = tris.push();
      t[0] = c[0];
      t[1] = c[k];
      t[2] = c[k + 1];
    }
    if (n != 3 && all_triangles) {
      sizes.assign(polygons, 3);
      all_triangles = false;
    }
    if (!all_triangles) sizes.push_back(static_cast<int>(n));
    if (n != 3) ++non_triangles;
    ++polygons;
    corners += n;
  }
};

// ------------------------------------------------------------------------------------ output

/// Buffered output to a file descriptor (IoError naming the path on a failed write) or a string; numbers by std::to_chars (shortest text
/// that reads back to the same value).
class Output {
 public:
  Output(int fd, std::string path) : fd_(fd), path_(std::move(path)) { buf_.reserve(kCap); }
  explicit Output(std::string* sink) : sink_(sink) { buf_.reserve(kCap); }
  ~Output() = default;

  void put(string_view s) {
    if (buf_.size() + s.size() > kCap) flush();
    if (s.size() > kCap) return emit(s.data(), s.size());
    buf_.append(s.data(), s.size());
  }
  void put(char c) {
    if (buf_.size() + 1 > kCap) flush();
    buf_.push_back(c);
  }
  template <class T>
  void num(T x) {
    char tmp[64];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, x);
    put(string_view(tmp, static_cast<size_t>(r.ptr - tmp)));
  }
  /// A value stored as `type` (ascii PLY, OFF, OBJ): integers as integers, float as float.
  void value(double x, ScalarType type);
  template <class T>
  void raw(T x) {
    char b[sizeof(T)];
    std::memcpy(b, &x, sizeof(T));
    put(string_view(b, sizeof(T)));
  }
  void bytes(const void* p, size_t n) { put(string_view(static_cast<const char*>(p), n)); }
  void flush();

 private:
  static constexpr size_t kCap = size_t(1) << 20;
  void emit(const char* p, size_t n);
  int fd_ = -1;
  std::string path_;
  std::string* sink_ = nullptr;
  std::string buf_;
};

// ------------------------------------------------------------------------------------ formats

enum class Format { obj, off, ply, stl };
/// The format of a path's extension, or IoError.
Format format_of(const std::string& path);
const char* format_name(Format f);

void read_obj(Input& in, MeshData& mesh, ReadReport& report);
void read_off(Input& in, MeshData& mesh, ReadReport& report);
void read_ply(Input& in, MeshData& mesh, ReadReport& report);
void read_stl(Input& in, MeshData& mesh, ReadReport& report);

/// Everything a reader must check once the arrays are built (counts in int range, at least one
/// proper face, per-polygon arrays agree), shared by the readers.
void finish_mesh(const std::string& path, MeshData& mesh, PolygonBuilder& polys,
                 ReadReport& report);

/// Reads `bytes` as a file of the given format (the fuzz driver and the tests use this).
MeshData read_memory(string_view bytes, Format format, ReadReport* report = nullptr);

/// Writers; the caller has validated the mesh. What a format cannot hold is left out (and named
/// by dropped_attributes).
void write_obj(Output& out, const MeshData& mesh);
void write_off(Output& out, const MeshData& mesh);
void write_ply(Output& out, const MeshData& mesh, bool binary);
void write_stl(Output& out, const MeshData& mesh, bool binary);

/// What writing `mesh` as `format` leaves out, one phrase each ("face colors (OBJ has none)").
std::vector<std::string> dropped_attributes(const MeshData& mesh, Format format, bool binary);

/// Encodes the mesh into memory (the fuzz driver's round trip).
std::string write_memory(const MeshData& mesh, Format format, bool binary,
                         std::vector<std::string>* dropped = nullptr);

/// Per-vertex texture coordinates from OBJ's per-corner ones when every corner of a vertex uses
/// the same (u, v); false (out untouched) when some vertex has several (a seam) or none.
bool per_vertex_texcoords(const MeshData& mesh, TexCoords& out);
/// Per-vertex normals from OBJ's per-corner ones, under the same condition.
bool per_vertex_normals(const MeshData& mesh, Vectors& out);

}  // namespace meshdenoise::io_detail
