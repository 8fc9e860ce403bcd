// PLY, ascii and binary of either byte order: the header, then one pass over the body element by
// element. Keeps positions, polygons, vertex normals / colours / texture coordinates, face
// colours, comments and obj_info lines, and every other property and element as a typed column.
#include <algorithm>
#include <bit>

#include "io_detail.h"

namespace meshdenoise::io_detail {

namespace {

bool ply_type(string_view name, ScalarType& t) {
  static const struct {
    const char* a;
    const char* b;
    ScalarType t;
  } kTypes[] = {{"char", "int8", ScalarType::int8},      {"uchar", "uint8", ScalarType::uint8},
                {"short", "int16", ScalarType::int16},   {"ushort", "uint16", ScalarType::uint16},
                {"int", "int32", ScalarType::int32},     {"uint", "uint32", ScalarType::uint32},
                {"float", "float32", ScalarType::float32}, {"double", "float64", ScalarType::float64}};
  for (const auto& k : kTypes)
    if (name == k.a || name == k.b) {
      t = k.t;
      return true;
    }
  return false;
}

bool is_float(ScalarType t) { return t == ScalarType::float32 || t == ScalarType::float64; }

void int_range(ScalarType t, long long& lo, long long& hi) {
  switch (t) {
    case ScalarType::int8: lo = -128, hi = 127; break;
    case ScalarType::uint8: lo = 0, hi = 255; break;
    case ScalarType::int16: lo = -32768, hi = 32767; break;
    case ScalarType::uint16: lo = 0, hi = 65535; break;
    case ScalarType::int32:
      lo = std::numeric_limits<std::int32_t>::min(), hi = std::numeric_limits<std::int32_t>::max();
      break;
    default: lo = 0, hi = std::numeric_limits<std::uint32_t>::max(); break;
  }
}

// Roles a property can take; anything else is kept raw.
enum class Role : std::uint8_t { raw, x, y, z, nx, ny, nz, r, g, b, a, u, v, indices };

struct Prop {
  std::string name;
  bool list = false;
  ScalarType count_type = ScalarType::uint8, type = ScalarType::float32;
  Role role = Role::raw;
  int raw = -1;  // column in the element's raw columns
};

struct Element {
  std::string name;
  unsigned long long count = 0;
  std::vector<Prop> props;
  size_t line = 0;
  bool is_vertex() const { return name == "vertex" || name == "vertices"; }
  bool is_face() const { return name == "face" || name == "faces"; }
  Prop* find(string_view n) {
    for (auto& p : props)
      if (p.name == n && p.role == Role::raw) return &p;
    return nullptr;
  }
};

std::string item_of(const Element& e, unsigned long long i) {
  return "element '" + e.name + "' item " + std::to_string(i) + ": ";
}

// Value of `t` at p (file byte order `big`), as a double: exact for every PLY type.
inline double load(const char* p, ScalarType t, bool big) {
  unsigned char b[8];
  const size_t n = scalar_size(t);
  std::memcpy(b, p, n);
  if (big) std::reverse(b, b + n);
  switch (t) {
    case ScalarType::int8: return static_cast<std::int8_t>(b[0]);
    case ScalarType::uint8: return b[0];
    case ScalarType::int16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
    case ScalarType::uint16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
    case ScalarType::int32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
    case ScalarType::uint32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
    case ScalarType::float32: { float v; std::memcpy(&v, b, 4); return v; }
    case ScalarType::float64: { double v; std::memcpy(&v, b, 8); return v; }
  }
  return 0;
}

// Appends a value of type t given as a double (ascii) to a raw column.
void append_value(RawColumn& c, double x) {
  unsigned char b[8];
  switch (c.type) {
    case ScalarType::int8: { auto v = static_cast<std::int8_t>(x); std::memcpy(b, &v, 1); break; }
    case ScalarType::uint8: { auto v = static_cast<std::uint8_t>(x); std::memcpy(b, &v, 1); break; }
    case ScalarType::int16: { auto v = static_cast<std::int16_t>(x); std::memcpy(b, &v, 2); break; }
    case ScalarType::uint16: { auto v = static_cast<std::uint16_t>(x); std::memcpy(b, &v, 2); break; }
    case ScalarType::int32: { auto v = static_cast<std::int32_t>(x); std::memcpy(b, &v, 4); break; }
    case ScalarType::uint32: { auto v = static_cast<std::uint32_t>(x); std::memcpy(b, &v, 4); break; }
    case ScalarType::float32: { auto v = static_cast<float>(x); std::memcpy(b, &v, 4); break; }
    case ScalarType::float64: std::memcpy(b, &x, 8); break;
  }
  c.bytes.insert(c.bytes.end(), b, b + scalar_size(c.type));
}

// Appends a binary value (file byte order) to a raw column, in host order.
void append_bytes(RawColumn& c, const char* p, bool big) {
  const size_t n = scalar_size(c.type);
  const size_t at = c.bytes.size();
  c.bytes.resize(at + n);
  std::memcpy(c.bytes.data() + at, p, n);
  if (big) std::reverse(c.bytes.begin() + static_cast<std::ptrdiff_t>(at), c.bytes.end());
}

ScalarType wider(ScalarType a, ScalarType b) {
  return a == ScalarType::float64 || b == ScalarType::float64 ? ScalarType::float64
                                                              : ScalarType::float32;
}

}  // namespace

void read_ply(Input& in, MeshData& mesh, ReadReport& report) {
  const std::string& path = in.path();
  // ---- header
  std::vector<Element> elements;
  int format = -1;  // 0 ascii, 1 little endian, 2 big endian
  bool ended = false;
  string_view line;
  while (!ended && in.line(line)) {
    const size_t line_no = in.line_number();
    Tokens t{line};
    string_view key, a, b, c, d;
    const bool has_key = t.next(key);
    if (line_no == 1) {
      if (key != "ply") fail(path, "not a PLY file (the first line is not 'ply')");
    } else if (!has_key) {
      fail(path, at_line(line_no) + "empty line in the PLY header");
    } else if (key == "format") {  // second by the spec; comments before it are read too
      if (format >= 0) fail(path, at_line(line_no) + "a second 'format' line");
      if (!elements.empty()) fail(path, at_line(line_no) + "'format' after an element");
      if (!t.next(a) || !t.next(b))
        fail(path, at_line(line_no) +
                       "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      if (a == "ascii")
        format = 0;
      else if (a == "binary_little_endian")
        format = 1;
      else if (a == "binary_big_endian")
        format = 2;
      else
        fail(path, at_line(line_no) + "unknown PLY format " + quoted(a));
    } else if (format < 0 && key != "comment" && key != "obj_info") {
      fail(path, at_line(line_no) +
                     "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
    } else if (key == "element") {
      long long n;
      if (!t.next(a) || !t.next(b) || !std::isdigit(static_cast<unsigned char>(b[0])) ||
          !parse_int(b, n))
        fail(path, at_line(line_no) + "expected 'element <name> <count>'");
      elements.push_back({std::string(a), static_cast<unsigned long long>(n), {}, line_no});
    } else if (key == "property") {
      if (elements.empty()) fail(path, at_line(line_no) + "property before any element");
      Prop p;
      if (!t.next(a) || !t.next(b))
        fail(path, at_line(line_no) + "expected 'property <type> <name>'");
      if (a == "list") {
        if (!t.next(c) || !t.next(d))
          fail(path, at_line(line_no) + "expected 'property list <count type> <type> <name>'");
        p.list = true;
        if (!ply_type(b, p.count_type) || is_float(p.count_type))
          fail(path, at_line(line_no) + "unsupported list count type " + quoted(b));
        if (!ply_type(c, p.type)) fail(path, at_line(line_no) + "unknown property type " + quoted(c));
        p.name = d;
      } else {
        if (!ply_type(a, p.type)) fail(path, at_line(line_no) + "unknown property type " + quoted(a));
        p.name = b;
      }
      elements.back().props.push_back(p);
    } else if (key == "comment" || key == "obj_info") {
      string_view text = line.substr(static_cast<size_t>(key.data() + key.size() - line.data()));
      while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
      while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
      (key == "comment" ? mesh.comments : mesh.obj_infos).emplace_back(text);
    } else if (key == "end_header") {
      ended = true;
    }  // unknown keywords: ignored
  }
  if (!ended) fail(path, "the PLY header has no 'end_header' line (truncated?)");

  // ---- roles
  Element* vertex = nullptr;
  Element* face = nullptr;
  for (auto& e : elements) {
    if (e.count > 0 && e.props.empty())
      fail(path, at_line(e.line) + "element '" + e.name + "' has items but no properties");
    if (e.is_vertex()) {
      if (vertex) fail(path, at_line(e.line) + "more than one vertex element");
      vertex = &e;
      const Role axes[3] = {Role::x, Role::y, Role::z};
      for (int k = 0; k < 3; ++k) {
        const std::string name(1, "xyz"[k]);
        Prop* p = e.find(name);
        if (!p) fail(path, at_line(e.line) + "the vertex element has no property '" + name + "'");
        if (p->list) fail(path, at_line(e.line) + "vertex property '" + name + "' is a list");
        p->role = axes[k];
      }
      ScalarType pt = ScalarType::float32;
      for (const auto& p : e.props)
        if (p.role == Role::x || p.role == Role::y || p.role == Role::z)  // integers: as doubles
          pt = wider(pt, is_float(p.type) ? p.type : ScalarType::float64);
      mesh.position_type = pt;
      // Normals: nx ny nz, all float or double.
      Prop *nx = e.find("nx"), *ny = e.find("ny"), *nz = e.find("nz");
      if (nx && ny && nz && !nx->list && !ny->list && !nz->list && is_float(nx->type) &&
          is_float(ny->type) && is_float(nz->type)) {
        nx->role = Role::nx, ny->role = Role::ny, nz->role = Role::nz;
        mesh.normal_type = wider(wider(nx->type, ny->type), nz->type);
      }
      // Texture coordinates: the first complete pair.
      static const char* const kUv[][2] = {
          {"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}};
      for (const auto& names : kUv) {
        Prop *u = e.find(names[0]), *v = e.find(names[1]);
        if (u && v && !u->list && !v->list && is_float(u->type) && is_float(v->type)) {
          u->role = Role::u, v->role = Role::v;
          mesh.texcoord_type = wider(u->type, v->type);
          mesh.texcoord_names[0] = names[0];
          mesh.texcoord_names[1] = names[1];
          break;
        }
      }
    } else if (e.is_face()) {
      if (face) fail(path, at_line(e.line) + "more than one face element");
      face = &e;
      Prop* list = nullptr;
      for (const char* name : {"vertex_indices", "vertex_index"}) {
        Prop* p = e.find(name);
        if (!list && p && p->list && !is_float(p->type)) list = p;  // any integer type
      }
      if (!list)
        fail(path, at_line(e.line) +
                       "the face element needs a list property 'vertex_indices' "
                       "(or 'vertex_index') of an integer type");
      list->role = Role::indices;
    }
    // Colours: red green blue [alpha] of one type, uchar or float or double.
    if (e.is_vertex() || e.is_face()) {
      Prop *r = e.find("red"), *g = e.find("green"), *b = e.find("blue"), *a = e.find("alpha");
      auto fits = [&](const Prop* p, ScalarType t) { return p && !p->list && p->type == t; };
      if (r && (r->type == ScalarType::uint8 || is_float(r->type)) && fits(g, r->type) &&
          fits(b, r->type)) {
        r->role = Role::r, g->role = Role::g, b->role = Role::b;
        if (fits(a, r->type)) a->role = Role::a;
        (e.is_vertex() ? mesh.vertex_color_type : mesh.face_color_type) = r->type;
      }
    }
  }
  if (!vertex) fail(path, "the file has no vertex element");
  if (!face || face->count == 0) fail(path, "the file has no faces");
  if (vertex->count > static_cast<unsigned long long>(std::numeric_limits<int>::max()) ||
      face->count > static_cast<unsigned long long>(std::numeric_limits<int>::max()))
    fail(path, "vertex or face count out of range");

  // ---- sizes before any allocation: every item takes at least this many bytes
  const bool binary = format != 0, big = format == 2;
  report.binary = binary;
  {
    const unsigned long long left = in.remaining();
    unsigned long long need = 0;
    for (const auto& e : elements) {
      unsigned long long per_item = 0;
      for (const auto& p : e.props)
        per_item += binary ? scalar_size(p.list ? p.count_type : p.type) : 2;
      if (per_item > 0 && (e.count > (left + 1) / per_item || need + e.count * per_item > left + !binary))
        fail(path, "the header declares " + std::to_string(e.count) + " items of element '" +
                       e.name + "', which need more than the " + std::to_string(left) +
                       " bytes after the header (truncated, or the counts are wrong)");
      need += e.count * per_item;
    }
  }

  // ---- destinations
  const unsigned long long nv = vertex->count, nf = face->count;
  mesh.V.resize(static_cast<Eigen::Index>(nv), 3);
  auto has = [](const Element& e, Role r) {
    return std::any_of(e.props.begin(), e.props.end(), [&](const Prop& p) { return p.role == r; });
  };
  if (has(*vertex, Role::nx)) mesh.vertex_normals.resize(static_cast<Eigen::Index>(nv), 3);
  if (has(*vertex, Role::u)) mesh.vertex_texcoords.resize(static_cast<Eigen::Index>(nv), 2);
  if (has(*vertex, Role::r))
    mesh.vertex_colors.resize(static_cast<Eigen::Index>(nv), has(*vertex, Role::a) ? 4 : 3);
  if (has(*face, Role::r))
    mesh.face_colors.resize(static_cast<Eigen::Index>(nf), has(*face, Role::a) ? 4 : 3);
  PolygonBuilder polys;
  auto columns_for = [&](Element& e) -> std::vector<RawColumn>* {
    std::vector<RawColumn>* cols;
    if (e.is_vertex()) {
      cols = &mesh.vertex_extra;
    } else if (e.is_face()) {
      cols = &mesh.face_extra;
    } else {
      mesh.elements.push_back({e.name, static_cast<size_t>(e.count), {}});
      cols = &mesh.elements.back().columns;
    }
    for (auto& p : e.props) {
      if (p.role != Role::raw) continue;
      p.raw = static_cast<int>(cols->size());
      RawColumn c;
      c.name = p.name;
      c.type = p.type;
      c.is_list = p.list;
      c.count_type = p.count_type;
      if (p.list) {
        c.offsets.reserve(static_cast<size_t>(e.count) + 1);
        c.offsets.push_back(0);
      } else {
        c.bytes.reserve(static_cast<size_t>(e.count) * scalar_size(p.type));
      }
      cols->push_back(std::move(c));
    }
    return cols;
  };

  // ---- body
  bool normals_ok = true, colors_ok = true, fcolors_ok = true, uv_ok = true;
  auto drop = [&](bool& ok, const char* what, const Element& e, unsigned long long i) {
    if (ok)
      report.notes.push_back(std::string(what) + " not kept: " + item_of(e, i) +
                             "a value is not finite");
    ok = false;
  };
  std::vector<int> corners;
  // Stores a scalar value of a role for item i of element e.
  auto store = [&](const Element& e, const Prop& p, unsigned long long i, double x) {
    const auto r = static_cast<Eigen::Index>(i);
    switch (p.role) {
      case Role::x:
      case Role::y:
      case Role::z:
        if (!std::isfinite(x))
          fail(path, "vertex " + std::to_string(i) + " has a non-finite coordinate (NaN or inf)");
        mesh.V(r, static_cast<int>(p.role) - static_cast<int>(Role::x)) = x;
        break;
      case Role::nx:
      case Role::ny:
      case Role::nz:
        if (!std::isfinite(x)) drop(normals_ok, "vertex normals", e, i);
        mesh.vertex_normals(r, static_cast<int>(p.role) - static_cast<int>(Role::nx)) = x;
        break;
      case Role::u:
      case Role::v:
        if (!std::isfinite(x)) drop(uv_ok, "texture coordinates", e, i);
        mesh.vertex_texcoords(r, static_cast<int>(p.role) - static_cast<int>(Role::u)) = x;
        break;
      case Role::r:
      case Role::g:
      case Role::b:
      case Role::a: {
        const int k = static_cast<int>(p.role) - static_cast<int>(Role::r);
        if (e.is_vertex()) {
          if (!std::isfinite(x)) drop(colors_ok, "vertex colors", e, i);
          mesh.vertex_colors(r, k) = x;
        } else {
          if (!std::isfinite(x)) drop(fcolors_ok, "face colors", e, i);
          mesh.face_colors(r, k) = x;
        }
        break;
      }
      default: break;
    }
  };
  auto corner_check = [&](long long n, unsigned long long item) {
    if (n < 3)
      fail(path, "face " + std::to_string(item) + " has " + std::to_string(n) +
                     " corners; at least 3 are needed");
  };
  auto index_check = [&](long long v, unsigned long long item) {
    if (v < 0 || static_cast<unsigned long long>(v) >= nv)
      fail(path, "face " + std::to_string(item) + " references vertex " + std::to_string(v) +
                     ", but the file has " + std::to_string(nv) + " vertices");
  };

  if (binary) {
    for (auto& e : elements) {
      std::vector<RawColumn>* cols = columns_for(e);
      bool fixed = true;
      size_t rec = 0;
      for (const auto& p : e.props) {
        fixed = fixed && !p.list;
        rec += scalar_size(p.list ? p.count_type : p.type);
      }
      for (unsigned long long i = 0; i < e.count; ++i) {
        const char* item = fixed ? in.bytes(rec) : nullptr;
        if (fixed && !item) fail(path, item_of(e, i) + "the file ends inside this item (truncated)");
        for (const auto& p : e.props) {
          const size_t cs = scalar_size(p.list ? p.count_type : p.type);
          const char* at = fixed ? item : in.bytes(cs);
          if (!at) fail(path, item_of(e, i) + "the file ends inside this item (truncated)");
          if (fixed) item += cs;
          if (!p.list) {
            if (p.role == Role::raw)
              append_bytes((*cols)[static_cast<size_t>(p.raw)], at, big);
            else
              store(e, p, i, load(at, p.type, big));
            continue;
          }
          const double count = load(at, p.count_type, big);
          if (count < 0)
            fail(path, item_of(e, i) + "negative list count " +
                           std::to_string(static_cast<long long>(count)));
          const size_t ts = scalar_size(p.type);
          if (count > static_cast<double>(in.remaining() / ts))
            fail(path, item_of(e, i) + "list count " +
                           std::to_string(static_cast<unsigned long long>(count)) +
                           " exceeds what remains of the file (absurd count, or truncated)");
          const size_t n = static_cast<size_t>(count);
          const char* data = in.bytes(n * ts);
          if (!data) fail(path, item_of(e, i) + "the file ends inside this item (truncated)");
          if (p.role == Role::indices) {
            corner_check(static_cast<long long>(n), i);
            corners.resize(n);
            for (size_t k = 0; k < n; ++k) {
              const double v = load(data + k * ts, p.type, big);
              index_check(static_cast<long long>(v), i);
              corners[k] = static_cast<int>(v);
            }
            polys.add(corners.data(), n);
          } else {
            RawColumn& c = (*cols)[static_cast<size_t>(p.raw)];
            for (size_t k = 0; k < n; ++k) append_bytes(c, data + k * ts, big);
            c.offsets.push_back(c.values());
          }
        }
      }
    }
    if (in.remaining() != 0)
      fail(path,
           std::to_string(in.remaining()) +
               " bytes of unexpected data after the last element (are the header counts wrong?)");
  } else {
    // ascii: whitespace-separated tokens, read across lines
    TokenStream tokens(in);
    string_view tok;
    auto token = [&] { return tokens.next(tok); };
    for (auto& e : elements) {
      std::vector<RawColumn>* cols = columns_for(e);
      for (unsigned long long i = 0; i < e.count; ++i)
        for (const auto& p : e.props) {
          auto next = [&]() {
            if (!token())
              fail(path, item_of(e, i) +
                             "the file ends inside this item (truncated, or the header "
                             "counts are wrong)");
          };
          auto integer = [&](ScalarType t) {
            long long v, lo, hi;
            int_range(t, lo, hi);
            if (!parse_int(tok, v) || v < lo || v > hi)
              fail(path, at_line(tokens.line()) + item_of(e, i) + "property '" + p.name +
                             "': " + quoted(tok) + " is not a valid integer of its type");
            return v;
          };
          // A float value: a number is required; non-finite values are an error for
          // coordinates only (dropped roles and raw columns keep going).
          auto real = [&](ScalarType t, bool coordinate) {
            double x = 0;
            Num n = parse_double(tok, x);
            if (n == Num::ok && t == ScalarType::float32 &&
                std::abs(x) > std::numeric_limits<float>::max())
              n = Num::not_finite;
            if (n == Num::not_finite && !coordinate) {
              // inf, nan or out of range: kept as the type's value (the role is dropped).
              const string_view s = strip_plus(tok);
              const auto r = std::from_chars(s.data(), s.data() + s.size(), x,
                                             std::chars_format::general);
              if (r.ec == std::errc::result_out_of_range ||
                  (t == ScalarType::float32 && std::abs(x) > std::numeric_limits<float>::max()))
                x = (s[0] == '-' ? -1 : 1) * std::numeric_limits<double>::infinity();
              return x;
            }
            if (n != Num::ok)
              fail(path, at_line(tokens.line()) + item_of(e, i) + "property '" + p.name +
                             "': " + coordinate_problem(n, tok));
            // The value the property holds: a float property rounds to float.
            return t == ScalarType::float32 ? static_cast<double>(static_cast<float>(x)) : x;
          };
          next();
          if (!p.list) {
            const bool coordinate = p.role == Role::x || p.role == Role::y || p.role == Role::z;
            const double x = is_float(p.type) ? real(p.type, coordinate)
                                              : static_cast<double>(integer(p.type));
            if (p.role == Role::raw)
              append_value((*cols)[static_cast<size_t>(p.raw)], x);
            else
              store(e, p, i, x);
            continue;
          }
          const long long n = integer(p.count_type);
          // Each list entry takes at least two bytes: bound the count before using it.
          if (static_cast<unsigned long long>(n) > (in.remaining() + tokens.unread_in_line() + 2) / 2)
            fail(path, at_line(tokens.line()) + item_of(e, i) + "list count " + std::to_string(n) +
                           " exceeds what remains of the file (absurd count, or truncated)");
          if (p.role == Role::indices) {
            corner_check(n, i);
            corners.resize(static_cast<size_t>(n));
            for (long long k = 0; k < n; ++k) {
              next();
              const long long v = integer(p.type);
              index_check(v, i);
              corners[static_cast<size_t>(k)] = static_cast<int>(v);
            }
            polys.add(corners.data(), corners.size());
          } else {
            RawColumn& c = (*cols)[static_cast<size_t>(p.raw)];
            for (long long k = 0; k < n; ++k) {
              next();
              append_value(c, is_float(p.type) ? real(p.type, false)
                                               : static_cast<double>(integer(p.type)));
            }
            c.offsets.push_back(c.values());
          }
        }
    }
    if (token())
      fail(path, at_line(tokens.line()) +
                     "unexpected data after the last element (are the header counts wrong?)");
  }
  // Dropped roles: back to empty arrays, as for a file without them.
  if (!normals_ok) mesh.vertex_normals = Vectors();
  if (!uv_ok) mesh.vertex_texcoords = TexCoords();
  if (!colors_ok) mesh.vertex_colors = Colors();
  if (!fcolors_ok) mesh.face_colors = Colors();
  finish_mesh(path, mesh, polys, report);
}

// ------------------------------------------------------------------------------------ writing

namespace {

// Writes value x of type t: text (ascii) or little-endian bytes (binary).
void put_value(Output& out, double x, ScalarType t, bool binary) {
  if (!binary) return out.value(x, t);
  switch (t) {
    case ScalarType::int8: return out.raw(static_cast<std::int8_t>(x));
    case ScalarType::uint8: return out.raw(static_cast<std::uint8_t>(x));
    case ScalarType::int16: return out.raw(static_cast<std::int16_t>(x));
    case ScalarType::uint16: return out.raw(static_cast<std::uint16_t>(x));
    case ScalarType::int32: return out.raw(static_cast<std::int32_t>(x));
    case ScalarType::uint32: return out.raw(static_cast<std::uint32_t>(x));
    case ScalarType::float32: return out.raw(static_cast<float>(x));
    case ScalarType::float64: return out.raw(x);
  }
}

// Value k of a raw column, exactly as stored.
void put_raw(Output& out, const RawColumn& c, size_t k, bool binary) {
  const size_t s = scalar_size(c.type);
  if (binary) return out.bytes(c.bytes.data() + k * s, s);
  if (c.type == ScalarType::float32) {
    float v;
    std::memcpy(&v, c.bytes.data() + k * 4, 4);
    return out.num(v);
  }
  if (c.type == ScalarType::float64) return out.num(c.value(k));
  out.num(static_cast<long long>(c.value(k)));
}

void header_columns(Output& out, const std::vector<RawColumn>& cols) {
  for (const RawColumn& c : cols) {
    out.put("property ");
    if (c.is_list) out.put("list "), out.put(scalar_name(c.count_type)), out.put(' ');
    out.put(scalar_name(c.type)), out.put(' '), out.put(c.name), out.put('\n');
  }
}

// Item i of the raw columns: values separated by spaces (ascii) or packed (binary).
void item_columns(Output& out, const std::vector<RawColumn>& cols, size_t i, bool binary) {
  for (const RawColumn& c : cols) {
    if (!c.is_list) {
      if (!binary) out.put(' ');
      put_raw(out, c, i, binary);
      continue;
    }
    const auto first = c.offsets[i], last = c.offsets[i + 1];
    if (!binary) out.put(' ');
    put_value(out, static_cast<double>(last - first), c.count_type, binary);
    for (auto k = first; k < last; ++k) {
      if (!binary) out.put(' ');
      put_raw(out, c, static_cast<size_t>(k), binary);
    }
  }
}

const char* const kColorNames[] = {"red", "green", "blue", "alpha"};

}  // namespace

void write_ply(Output& out, const MeshData& m, bool binary) {
  static_assert(std::endian::native == std::endian::little,
                "binary mesh output assumes a little-endian host");
  // Per-corner OBJ attributes become per-vertex ones when every vertex has one value.
  TexCoords uv = m.vertex_texcoords;
  ScalarType uv_type = m.texcoord_type;
  if (uv.rows() == 0 && m.texcoords.rows() > 0 && per_vertex_texcoords(m, uv))
    uv_type = ScalarType::float64;
  Vectors nr = m.vertex_normals;
  ScalarType nr_type = m.normal_type;
  if (nr.rows() == 0 && m.normals.rows() > 0 && per_vertex_normals(m, nr))
    nr_type = ScalarType::float64;
  const size_t P = m.polygon_count();
  int max_size = 3;
  for (int s : m.polygon_sizes) max_size = std::max(max_size, s);
  const ScalarType count_type = max_size <= 255 ? ScalarType::uint8 : ScalarType::uint32;

  out.put("ply\nformat "), out.put(binary ? "binary_little_endian" : "ascii"), out.put(" 1.0\n");
  for (const std::string& c : m.comments) out.put("comment "), out.put(c), out.put('\n');
  for (const ObjStatement& s : m.obj_statements)
    if (!s.text.empty() && s.text[0] == '#') {
      string_view t = string_view(s.text).substr(1);
      while (!t.empty() && is_space(t.front())) t.remove_prefix(1);
      out.put("comment "), out.put(t), out.put('\n');
    }
  for (const std::string& c : m.obj_infos) out.put("obj_info "), out.put(c), out.put('\n');
  out.put("element vertex "), out.num(m.V.rows()), out.put('\n');
  for (const char* a : {"x", "y", "z"})
    out.put("property "), out.put(scalar_name(m.position_type)), out.put(' '), out.put(a),
        out.put('\n');
  if (nr.rows())
    for (const char* a : {"nx", "ny", "nz"})
      out.put("property "), out.put(scalar_name(nr_type)), out.put(' '), out.put(a), out.put('\n');
  for (Eigen::Index k = 0; k < m.vertex_colors.cols() && m.vertex_colors.rows(); ++k)
    out.put("property "), out.put(scalar_name(m.vertex_color_type)), out.put(' '),
        out.put(kColorNames[k]), out.put('\n');
  if (uv.rows())
    for (const std::string& a : m.texcoord_names)
      out.put("property "), out.put(scalar_name(uv_type)), out.put(' '), out.put(a), out.put('\n');
  header_columns(out, m.vertex_extra);
  out.put("element face "), out.num(P), out.put('\n');
  out.put("property list "), out.put(scalar_name(count_type)), out.put(" int vertex_indices\n");
  for (Eigen::Index k = 0; k < m.face_colors.cols() && m.face_colors.rows(); ++k)
    out.put("property "), out.put(scalar_name(m.face_color_type)), out.put(' '),
        out.put(kColorNames[k]), out.put('\n');
  header_columns(out, m.face_extra);
  for (const RawElement& e : m.elements) {
    out.put("element "), out.put(e.name), out.put(' '), out.num(e.count), out.put('\n');
    header_columns(out, e.columns);
  }
  out.put("end_header\n");

  auto sep = [&](bool first) {
    if (!binary && !first) out.put(' ');
  };
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    for (int k = 0; k < 3; ++k) sep(k == 0), put_value(out, m.V(i, k), m.position_type, binary);
    for (int k = 0; k < 3 && nr.rows(); ++k) sep(false), put_value(out, nr(i, k), nr_type, binary);
    for (Eigen::Index k = 0; k < m.vertex_colors.cols() && m.vertex_colors.rows(); ++k)
      sep(false), put_value(out, m.vertex_colors(i, k), m.vertex_color_type, binary);
    for (int k = 0; k < 2 && uv.rows(); ++k) sep(false), put_value(out, uv(i, k), uv_type, binary);
    item_columns(out, m.vertex_extra, static_cast<size_t>(i), binary);
    if (!binary) out.put('\n');
  }
  Eigen::Index t = 0;
  for (size_t p = 0; p < P; ++p) {
    const int k = m.polygon_sizes.empty() ? 3 : m.polygon_sizes[p];
    put_value(out, k, count_type, binary);
    sep(false), put_value(out, m.F(t, 0), ScalarType::int32, binary);
    sep(false), put_value(out, m.F(t, 1), ScalarType::int32, binary);
    for (int j = 0; j < k - 2; ++j, ++t) sep(false), put_value(out, m.F(t, 2), ScalarType::int32, binary);
    for (Eigen::Index q = 0; q < m.face_colors.cols() && m.face_colors.rows(); ++q)
      sep(false), put_value(out, m.face_colors(static_cast<Eigen::Index>(p), q), m.face_color_type,
                            binary);
    item_columns(out, m.face_extra, p, binary);
    if (!binary) out.put('\n');
  }
  for (const RawElement& e : m.elements)
    for (size_t i = 0; i < e.count; ++i) {
      // item_columns puts a separator before every value; drop the first for ascii.
      std::string line;
      if (binary) {
        item_columns(out, e.columns, i, true);
      } else {
        Output tmp(&line);
        item_columns(tmp, e.columns, i, false);
        tmp.flush();
        out.put(string_view(line).substr(line.empty() ? 0 : 1));
        out.put('\n');
      }
    }
}

}  // namespace meshdenoise::io_detail
