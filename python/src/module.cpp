// _meshdenoise: the compiled half of the `meshdenoise` Python package (python/meshdenoise/ is the
// other, pure-Python half, which is the public API). Everything about parameters comes from the
// library's tables (methods(), method_info(), get/set_parameter): this file names no method
// parameter.
//
// Arrays: V and F are passed to the library as read-only views (VerticesRef / FacesRef, free
// strides) of the numpy buffers, so C- and F-ordered arrays and positively strided views are not
// copied; reversed or broadcast strides, misaligned buffers and int64 F (the library's indices are
// int) are copied once (ArrayView). Results are moved into heap objects that numpy arrays wrap
// without a further copy (the arrays own them through a capsule, column-major, i.e. F-ordered).
// md.read keeps the rest of the file (MeshData) in an Attributes object for md.write.
// The GIL is released around every computation; the progress callable runs with it re-acquired.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "meshdenoise/denoise.h"
#include "meshdenoise/errors.h"
#include "meshdenoise/choose_options.h"
#include "meshdenoise/estimate.h"
#include "meshdenoise/inspect.h"
#include "meshdenoise/io.h"
#include "meshdenoise/mesh_data.h"
#include "meshdenoise/methods.h"
#include "meshdenoise/metrics.h"
#include "meshdenoise/noise.h"
#include "meshdenoise/parts.h"
#include "meshdenoise/shapes.h"
#include "meshdenoise/topology.h"
#include "meshdenoise/unfold.h"
#include "meshdenoise/vertex_update.h"

namespace py = pybind11;
using namespace meshdenoise;

namespace {

// ---- exceptions ---------------------------------------------------------------------------

PyObject* g_error = nullptr;
PyObject* g_io_error = nullptr;
PyObject* g_invalid_mesh_error = nullptr;
PyObject* g_invalid_parameter_error = nullptr;
PyObject* g_mismatch_error = nullptr;

PyObject* new_exception(py::module_& m, const char* name, PyObject* bases, const char* doc) {
  const std::string qualified = std::string("meshdenoise.") + name;
  PyObject* cls = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases, nullptr);
  if (!cls) throw py::error_already_set();
  m.add_object(name, py::handle(cls));  // the module keeps a reference; so do the globals
  return cls;
}

void register_exceptions(py::module_& m) {
  g_error = new_exception(m, "Error", PyExc_Exception, "Base class of every meshdenoise error.");
  auto bases = [](PyObject* a, PyObject* b) { return py::make_tuple(py::handle(a), py::handle(b)); };
  py::tuple io = bases(g_error, PyExc_OSError), value = bases(g_error, PyExc_ValueError);
  g_io_error = new_exception(m, "IoError", io.ptr(),
                             "A file could not be read or written, or its content is malformed "
                             "(an OSError).");
  g_invalid_mesh_error = new_exception(m, "InvalidMeshError", value.ptr(),
                                       "A mesh cannot be processed (a ValueError).");
  g_invalid_parameter_error =
      new_exception(m, "InvalidParameterError", value.ptr(),
                    "A parameter is unknown, of the wrong kind or out of range (a ValueError).");
  g_mismatch_error = new_exception(m, "MismatchError", value.ptr(),
                                   "Two meshes that must share connectivity do not (a ValueError).");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const IoError& e) {
      PyErr_SetString(g_io_error, e.what());
    } catch (const InvalidMeshError& e) {
      PyErr_SetString(g_invalid_mesh_error, e.what());
    } catch (const InvalidParameterError& e) {
      PyErr_SetString(g_invalid_parameter_error, e.what());
    } catch (const MismatchError& e) {
      PyErr_SetString(g_mismatch_error, e.what());
    } catch (const Error& e) {
      PyErr_SetString(g_error, e.what());
    }
  });
}

// ---- arrays -------------------------------------------------------------------------------

std::string describe(const py::handle& obj) {
  if (py::isinstance<py::array>(obj)) {
    const auto a = py::reinterpret_borrow<py::array>(obj);
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i)
      shape += (i ? ", " : "") + std::to_string(a.shape(i));
    shape += a.ndim() == 1 ? ",)" : ")";
    return std::string(py::str(a.dtype())) + " array of shape " + shape;
  }
  return std::string(py::str(py::type::handle_of(obj).attr("__name__")));
}

bool is_n_by_3(const py::array& a) { return a.ndim() == 2 && a.shape(1) == 3; }

bool native_kind(const py::array& a, char kind, py::ssize_t size) {
  const py::dtype d = a.dtype();
  return d.kind() == kind && d.itemsize() == size &&
         (d.attr("byteorder").cast<std::string>() != ">");
}

// Copies an (n, 3) array of any strides into a column-major Eigen matrix: for the layouts that
// cannot be viewed in place (see ArrayView) and for int64 indices.
template <class Scalar, class Out>
void copy_n_by_3(const py::array& a, Out& out) {
  const py::ssize_t n = a.shape(0);
  out.resize(n, 3);
  const auto* base = static_cast<const char*>(a.data());
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t j = 0; j < 3; ++j) {
      Scalar v;
      std::memcpy(&v, base + i * a.strides(0) + j * a.strides(1), sizeof v);
      out(i, j) = static_cast<typename Out::Scalar>(v);
    }
}

// Inputs that had to be copied (all threads), for the tests of what is not copied.
std::atomic<long long> g_input_copies{0};

// An (n, 3) numpy array as the library's read-only view (VerticesRef / FacesRef, whose strides
// are free): viewed in place when its strides are positive multiples of the item size and its
// data is aligned, which every C- or F-ordered array and most slices are; otherwise (reversed or
// broadcast strides, misaligned buffers) copied once. The array is kept alive with the view.
// Neither copyable nor movable: the view may point into `copy_`.
template <class M>
class ArrayView {
 public:
  using Scalar = typename M::Scalar;
  using Ref = Eigen::Ref<const M, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>;

  static bool viewable(const py::array& a) {
    constexpr auto sz = static_cast<py::ssize_t>(sizeof(Scalar));
    const auto ok = [&](py::ssize_t s, py::ssize_t extent) {
      return extent <= 1 || (s > 0 && s % sz == 0);
    };
    return ok(a.strides(0), a.shape(0)) && ok(a.strides(1), 3) &&
           reinterpret_cast<std::uintptr_t>(a.data()) % alignof(Scalar) == 0;
  }
  explicit ArrayView(const py::array& a) : array_(a), ref_(view(a)) {}
  explicit ArrayView(M copy) : copy_(std::move(copy)), ref_(copy_) { ++g_input_copies; }
  ArrayView(const ArrayView&) = delete;
  ArrayView& operator=(const ArrayView&) = delete;

  operator const Ref&() const { return ref_; }  // NOLINT: passed straight to the library
  const Ref& ref() const { return ref_; }
  const Ref* operator->() const { return &ref_; }

 private:
  static Ref view(const py::array& a) {
    constexpr auto sz = static_cast<py::ssize_t>(sizeof(Scalar));
    const py::ssize_t n = a.shape(0);
    // Eigen's column-major stride pair: outer between columns, inner between rows.
    const Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic> stride(a.strides(1) / sz,
                                                               n > 1 ? a.strides(0) / sz : 1);
    return Ref(Eigen::Map<const M, 0, Eigen::Stride<Eigen::Dynamic, Eigen::Dynamic>>(
        static_cast<const Scalar*>(a.data()), n, 3, stride));
  }

  py::object array_;  // keeps the viewed buffer alive (None for a copy)
  M copy_;
  Ref ref_;
};

using VerticesView = ArrayView<Vertices>;
using FacesView = ArrayView<Faces>;
static_assert(sizeof(Faces::Scalar) == 4, "int32 F is viewed as the library's int indices");

VerticesView to_vertices(const py::handle& obj, const char* name) {
  if (!py::isinstance<py::array>(obj) ||
      !native_kind(py::reinterpret_borrow<py::array>(obj), 'f', 8) ||
      !is_n_by_3(py::reinterpret_borrow<py::array>(obj)))
    throw py::type_error(std::string(name) +
                         " must be a numpy float64 array of shape (n, 3) (C or F order), got " +
                         describe(obj) + "; numpy.asarray(" + name +
                         ", dtype=numpy.float64) converts");
  const auto a = py::reinterpret_borrow<py::array>(obj);
  if (VerticesView::viewable(a)) return VerticesView(a);
  Vertices V;
  copy_n_by_3<double>(a, V);
  return VerticesView(std::move(V));
}

FacesView to_faces(const py::handle& obj, const char* name) {
  const bool ok = py::isinstance<py::array>(obj) &&
                  is_n_by_3(py::reinterpret_borrow<py::array>(obj)) &&
                  (native_kind(py::reinterpret_borrow<py::array>(obj), 'i', 4) ||
                   native_kind(py::reinterpret_borrow<py::array>(obj), 'i', 8));
  if (!ok)
    throw py::type_error(std::string(name) +
                         " must be a numpy int32 or int64 array of shape (m, 3) (C or F order), "
                         "got " + describe(obj) + "; numpy.asarray(" + name +
                         ", dtype=numpy.int64) converts");
  const auto a = py::reinterpret_borrow<py::array>(obj);
  if (a.dtype().itemsize() == 4 && FacesView::viewable(a)) return FacesView(a);
  Faces F;
  if (a.dtype().itemsize() == 4) {
    copy_n_by_3<std::int32_t>(a, F);
    return FacesView(std::move(F));
  }
  // int64: the library's indices are int, so these are always converted (and range-checked).
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, 3> wide;
  copy_n_by_3<std::int64_t>(a, wide);
  for (Eigen::Index i = 0; i < wide.rows(); ++i)
    for (int j = 0; j < 3; ++j)
      if (wide(i, j) < std::numeric_limits<int>::min() ||
          wide(i, j) > std::numeric_limits<int>::max())
        throw InvalidMeshError(std::string(name) + "[" + std::to_string(i) + ", " +
                               std::to_string(j) + "] = " + std::to_string(wide(i, j)) +
                               " does not fit a 32-bit vertex index");
  F = wide.cast<int>();
  return FacesView(std::move(F));
}

// A numpy array owning `m` (moved to the heap, freed with the array): no copy.
template <class M>
py::array owned(M&& m) {
  using Plain = std::decay_t<M>;
  using Scalar = typename Plain::Scalar;
  static_assert(!Plain::IsRowMajor);
  auto* heap = new Plain(std::move(m));
  py::capsule owner(heap, [](void* p) { delete static_cast<Plain*>(p); });
  const py::ssize_t rows = heap->rows(), cols = heap->cols(), sz = sizeof(Scalar);
  return py::array_t<Scalar>({rows, cols}, {sz, sz * rows}, heap->data(), owner);
}

py::array owned_vector(Eigen::VectorXd&& v) {
  auto* heap = new Eigen::VectorXd(std::move(v));
  py::capsule owner(heap, [](void* p) { delete static_cast<Eigen::VectorXd*>(p); });
  return py::array_t<double>({static_cast<py::ssize_t>(heap->size())}, heap->data(), owner);
}

// ---- progress -----------------------------------------------------------------------------

// Thrown through the library (progress.h allows it) when the Python callable raised or a signal
// (Ctrl-C) arrived; the Python error waits in `error` and is re-raised with the GIL held.
struct Cancelled {};

class ProgressBridge {
 public:
  explicit ProgressBridge(py::object callable) : callable_(std::move(callable)) {
    if (!callable_.is_none() && !PyCallable_Check(callable_.ptr()))
      throw py::type_error("progress must be callable as progress(stage, iteration, "
                           "max_iterations, residual) or None, got " + describe(callable_));
  }
  ~ProgressBridge() {
    py::gil_scoped_acquire gil;  // py objects are released with the GIL held
    error_.reset();
    callable_ = py::object();
  }

  ProgressCallback callback() {
    return [this](const Progress& p) {
      py::gil_scoped_acquire gil;
      try {
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
        if (!callable_.is_none())
          callable_(py::str(p.stage.data(), p.stage.size()), p.iteration, p.max_iterations,
                    p.residual);
      } catch (py::error_already_set& e) {
        error_.emplace(std::move(e));
        throw Cancelled{};
      }
    };
  }

  // Runs f() without the GIL; re-raises the callable's exception if it cancelled the run.
  template <class Fn>
  auto run(Fn&& f) -> decltype(f()) {
    std::optional<decltype(f())> out;
    {
      py::gil_scoped_release nogil;
      try {
        out.emplace(f());
      } catch (const Cancelled&) {
      }
    }
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
    return std::move(*out);
  }

 private:
  py::object callable_;
  std::optional<py::error_already_set> error_;
};

template <class Fn>
auto without_gil(Fn&& f) -> decltype(f()) {
  py::gil_scoped_release nogil;
  return f();
}

// ---- parameters ---------------------------------------------------------------------------

std::string kind_name(ParameterKind k) {
  switch (k) {
    case ParameterKind::Real: return "real";
    case ParameterKind::Integer: return "integer";
    case ParameterKind::Flag: return "flag";
    case ParameterKind::Choice: return "choice";
  }
  return "?";
}

// "vertex-update zhang" -> "vertex_update='zhang'"
std::string python_condition(std::string_view when) {
  const auto space = when.find(' ');
  if (space == std::string_view::npos) return snake_name(when);
  return snake_name(when.substr(0, space)) + "='" + std::string(when.substr(space + 1)) + "'";
}

py::object to_python(const ParameterInfo& p, const ParameterValue& v) {
  if (const auto* d = std::get_if<double>(&v)) {
    if (p.kind == ParameterKind::Integer) return py::int_(static_cast<long long>(*d));
    return py::float_(*d);
  }
  if (const auto* b = std::get_if<bool>(&v)) return py::bool_(*b);
  return py::str(std::get<std::string>(v));
}

// A Python keyword value as the library's ParameterValue, by the parameter's kind; TypeError for
// a value of the wrong Python type (the library checks ranges, integrality and choices).
ParameterValue from_python(const ParameterInfo& p, const py::handle& value, std::string_view method,
                           const std::string& keyword) {
  auto wrong = [&](const char* expected) {
    return py::type_error(std::string(method) + ": " + keyword + " takes " + expected + ", got " +
                          describe(value));
  };
  const bool is_bool = PyBool_Check(value.ptr()) || py::isinstance(value, py::module_::import("numpy").attr("bool_"));
  switch (p.kind) {
    case ParameterKind::Real:
      if (is_bool || !PyNumber_Check(value.ptr()) || py::isinstance<py::str>(value))
        throw wrong("a float");
      return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
    case ParameterKind::Integer: {
      if (is_bool) throw wrong("an int");
      // As a double, like the CLI's text: the library checks the range and that it is integral.
      if (PyIndex_Check(value.ptr()) || py::isinstance<py::float_>(value))
        return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
      throw wrong("an int");
    }
    case ParameterKind::Flag:
      if (!is_bool) throw wrong("a bool");
      return py::bool_(py::reinterpret_borrow<py::object>(value)).cast<bool>();
    case ParameterKind::Choice:
      if (!py::isinstance<py::str>(value)) throw wrong("a str");
      return value.cast<std::string>();
  }
  throw wrong("?");
}

std::string join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// The Python keyword of a parameter: its snake_name, with '_' appended when that is a reserved
// word (L0's lambda -> lambda_, PEP 8's convention). Result.parameters keeps the snake_name, as
// `denoise --json` does.
std::string python_keyword(std::string_view name) {
  std::string k = snake_name(name);
  static const py::handle iskeyword =  // leaked on purpose: must outlive no interpreter
      py::object(py::module_::import("keyword").attr("iskeyword")).release();
  if (iskeyword(k).cast<bool>()) k += "_";
  return k;
}

std::vector<std::string> keywords_of(const MethodInfo& m) {
  std::vector<std::string> out;
  for (const ParameterInfo& p : m.parameters) out.push_back(python_keyword(p.name));
  return out;
}

// The parameter of `m` whose Python keyword (or snake_name) is `keyword`, or nullptr.
const ParameterInfo* parameter_of_keyword(const MethodInfo& m, const std::string& keyword) {
  for (const ParameterInfo& p : m.parameters)
    if (python_keyword(p.name) == keyword || snake_name(p.name) == keyword) return &p;
  return nullptr;
}

// The parameter of `keyword` (either spelling), or a TypeError naming the method's keywords
// and the methods that have it.
const ParameterInfo& keyword_parameter(const MethodInfo& m, const std::string& keyword,
                                       const char* function) {
  if (const ParameterInfo* p = parameter_of_keyword(m, keyword)) return *p;
  std::vector<std::string> owners;
  for (const MethodInfo& other : methods())
    if (parameter_of_keyword(other, keyword)) owners.emplace_back(other.name);
  throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" +
                       keyword + "' for method '" + std::string(m.name) + "' (its keywords: " +
                       join(keywords_of(m)) + ")" +
                       (owners.empty() ? "" : "; '" + keyword + "' is a parameter of method " +
                                                  join(owners)));
}

// build_options' checks of each keyword and its value (type, range, choices) alone, before
// preset auto's choice, which takes seconds on a large mesh; whether a parameter applies is
// judged by build_options on the chosen set.
void py_check_keywords(const std::string& method, const py::dict& params,
                       const std::string& function) {
  const MethodInfo& m = method_info(method);
  for (const auto& [key, value] : params) {
    if (value.is_none()) continue;
    const std::string keyword = py::str(key);
    const ParameterInfo& p = keyword_parameter(m, keyword, function.c_str());
    check_parameter_value(p, from_python(p, value, m.name, keyword), m.name);
  }
}

// The method's options: preset (None: the defaults), then every keyword not None, then the
// library's validate(). Keywords that are no parameter of the method are a TypeError naming the
// method's keywords; a given parameter that does not apply (vertex_fidelity with
// vertex_update='sun') is an InvalidParameterError, as in the CLI.
MethodOptions build_options(const std::string& method, const py::object& preset,
                            const py::dict& params, const char* function) {
  const MethodInfo& m = method_info(method);
  if (!preset.is_none() && !py::isinstance<py::str>(preset))
    throw py::type_error(std::string(function) + "(): preset must be a str or None, got " +
                         describe(preset));
  // "defaults" (the CLI's --preset defaults) is None's spelling as a name.
  const std::string name = preset.is_none() ? std::string() : preset.cast<std::string>();
  const bool known = name.empty() || name == "defaults" ||
                     std::any_of(m.presets.begin(), m.presets.end(),
                                 [&](const auto& p) { return p.name == name; });
  if (!known) {
    std::vector<std::string> names{"'auto'"};
    for (const auto& p : m.presets) names.push_back("'" + std::string(p.name) + "'");
    throw InvalidParameterError(std::string(function) + "(): unknown preset '" + name +
                                "' for method '" + std::string(m.name) + "' (expected " +
                                join(names) + ", 'defaults' or None: the method's defaults)");
  }
  MethodOptions options = method_defaults(method, name == "defaults" ? std::string() : name);
  std::vector<std::string> given;
  for (const auto& [key, value] : params) {
    const std::string keyword = py::str(key);
    if (value.is_none()) continue;
    const ParameterInfo& p = keyword_parameter(m, keyword, function);
    set_parameter(options, p.name, from_python(p, value, m.name, keyword));
    given.emplace_back(p.name);
  }
  for (const std::string& name : given)
    if (!parameter_applies(options, name))
      throw InvalidParameterError(std::string(m.name) + ": " + python_keyword(name) +
                                  " applies only with " +
                                  python_condition(find_parameter(m, name)->applies_when));
  validate(options);
  return options;
}

// {snake_name: value or None if it does not apply}: the `parameters` object of `denoise --json`.
py::dict parameters_dict(const MethodOptions& options) {
  py::dict d;
  for (const ParameterInfo& p : method_info(method_name(options)).parameters) {
    const std::string key = snake_name(p.name);
    if (!parameter_applies(options, p.name)) d[py::str(key)] = py::none();
    else d[py::str(key)] = to_python(p, get_parameter(options, p.name));
  }
  return d;
}

py::dict range_dict(const Range& r) {
  py::dict d;
  d["min"] = r.min;
  d["max"] = r.max;
  d["min_open"] = r.min_open;
  d["max_open"] = r.max_open;
  d["text"] = r.text();
  return d;
}

py::dict parameter_dict(const MethodInfo& m, const ParameterInfo& p) {
  py::dict d;
  d["name"] = snake_name(p.name);
  d["keyword"] = python_keyword(p.name);
  d["option"] = "--" + std::string(p.name);
  d["symbol"] = std::string(p.symbol);
  d["doc"] = std::string(p.doc);
  d["unit"] = std::string(p.unit);
  d["kind"] = kind_name(p.kind);
  const bool numeric = p.kind == ParameterKind::Real || p.kind == ParameterKind::Integer;
  d["range"] = numeric ? py::object(range_dict(p.range)) : py::object(py::none());
  std::vector<std::string> choices(p.choices.begin(), p.choices.end());
  d["choices"] = choices;
  d["applies_when"] = p.applies_when.empty() ? py::object(py::none())
                                             : py::object(py::str(python_condition(p.applies_when)));
  d["default"] = to_python(p, get_parameter(method_defaults(m.name), p.name));
  py::dict per_preset;
  for (const PresetInfo& pr : m.presets)
    per_preset[py::str(std::string(pr.name))] = to_python(p, get_parameter(method_defaults(m.name, pr.name), p.name));
  d["preset_defaults"] = per_preset;
  return d;
}

py::list methods_list() {
  py::list out;
  for (const MethodInfo& m : methods()) {
    py::dict d;
    d["name"] = std::string(m.name);
    d["title"] = std::string(m.title);
    py::list presets;
    for (const PresetInfo& p : m.presets) {
      py::dict pd;
      pd["name"] = std::string(p.name);
      pd["doc"] = std::string(p.doc);
      presets.append(pd);
    }
    d["presets"] = presets;
    py::list params;
    for (const ParameterInfo& p : m.parameters) params.append(parameter_dict(m, p));
    d["parameters"] = params;
    // Normal filters return face normals and have a vertex stage; the others move positions.
    bool normal_filter = false;
    std::visit([&](const auto& o) { normal_filter = requires { o.vertex; }; }, method_defaults(m.name));
    d["normal_filter"] = normal_filter;
    out.append(d);
  }
  return out;
}

py::list vertex_update_parameters() {
  py::list params;
  for (const auto& p : VertexUpdateOptions::parameters()) {
    py::dict d;
    d["name"] = snake_name(p.info.name);
    d["keyword"] = python_keyword(p.info.name);
    d["option"] = "--" + std::string(p.info.name);
    d["symbol"] = std::string(p.info.symbol);
    d["doc"] = std::string(p.info.doc);
    d["unit"] = std::string(p.info.unit);
    d["kind"] = kind_name(p.info.kind);
    const bool numeric = p.info.kind == ParameterKind::Real || p.info.kind == ParameterKind::Integer;
    d["range"] = numeric ? py::object(range_dict(p.info.range)) : py::object(py::none());
    d["choices"] = std::vector<std::string>(p.info.choices.begin(), p.info.choices.end());
    d["applies_when"] = p.info.applies_when.empty()
                            ? py::object(py::none())
                            : py::object(py::str(python_condition(p.info.applies_when)));
    d["default"] = to_python(p.info, p.get(VertexUpdateOptions{}));
    d["preset_defaults"] = py::dict();
    params.append(d);
  }
  return params;
}

// ---- pipeline pieces ----------------------------------------------------------------------

struct Oriented {
  Faces F;
  Topology topo;
  int flipped = 0, non_orientable = 0;
};

// What denoise() does before its stage: consistent winding, topology.
Oriented orient(const VerticesRef& V, const FacesRef& F) {
  Oriented o{F, {}, 0, 0};
  const int nv = static_cast<int>(V.rows());
  o.topo = build_topology(o.F, nv);
  if (o.topo.num_inconsistent_edges > 0) {
    const OrientationReport r = orient_consistently(V, o.F, o.topo);
    o.flipped = r.flipped_faces;
    o.non_orientable = r.non_orientable_components;
    if (r.flipped_faces > 0) o.topo = build_topology(o.F, nv);
  }
  return o;
}

// Rows of `normals` of faces whose winding orient() reversed, negated (both directions).
void flip_reoriented(Vectors& normals, const FacesRef& given, const Faces& oriented) {
  if (normals.rows() != given.rows()) return;
  for (Eigen::Index f = 0; f < given.rows(); ++f)
    if (given(f, 1) != oriented(f, 1)) normals.row(f) *= -1.0;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The parameters a call with these arguments would use (validated): for md.batch's checks.
py::dict py_options(const std::string& method, const py::object& preset, const py::dict& params) {
  return parameters_dict(build_options(method, preset, params, "batch"));
}

// A fold repair's report under the keys of `denoise --json`'s unfold_input / unfold_output.
py::dict unfold_report(const UnfoldReport& u) {
  py::dict x;
  x["folded_faces"] = u.folded_before;
  x["folded_faces_left"] = u.folded_after;
  x["moved_vertices"] = u.moved_vertices;
  x["rounds"] = u.rounds;
  return x;
}

// A denoise() result as md.denoise's dict; `options` and (Vp, Fp), for alpha_bbox, are those of
// the first part where the mesh was denoised in parts.
py::dict result_dict(DenoiseResult&& r, const MethodOptions& options, const py::object& preset,
                     const VerticesRef& Vp, const FacesRef& Fp) {
  py::dict d;
  const MethodInfo& m = method_info(method_name(options));
  d["method"] = std::string(m.name);
  // The preset used, as `denoise --json` reports it: the first one when none was given.
  if (!preset.is_none()) d["preset"] = preset;
  else if (!m.presets.empty()) d["preset"] = std::string(m.presets.front().name);
  else d["preset"] = py::none();
  d["V"] = owned(std::move(r.V));
  d["normals"] = r.normals.rows() ? py::object(owned(std::move(r.normals))) : py::object(py::none());
  d["iterations"] = r.iterations;
  d["residual"] = r.residual;
  d["seconds"] = r.seconds;
  d["seconds_normals"] = r.seconds_normals;
  d["seconds_vertices"] = r.seconds_vertices;
  // Per-stage wall seconds and counts, as `denoise --json`'s stage_seconds and stage_counts.
  py::dict stages, counts;
  for (const auto& [name, seconds] : r.profile.seconds) stages[py::str(name)] = seconds;
  for (const auto& [name, n] : r.profile.counts) counts[py::str(name)] = n;
  d["stage_seconds"] = stages;
  d["stage_counts"] = counts;
  for (const DenoiseCountField& c : kDenoiseCountFields) d[py::str(std::string(c.key))] = r.*c.member;
  // The fold repair's reports, as `denoise --json` has them: None where it did not run.
  const UnfoldMode unfold = unfold_options(options).mode;
  d["unfold_input"] = unfold == UnfoldMode::Both ? py::object(unfold_report(r.unfold_input)) : py::none();
  d["unfold_output"] = unfold != UnfoldMode::Off ? py::object(unfold_report(r.unfold_output)) : py::none();
  d["parameters"] = parameters_dict(options);
  if (find_parameter(m, "alpha"))
    d["alpha_bbox"] = alpha_bbox_equivalent(std::get<double>(get_parameter(options, "alpha")), Vp, Fp);
  else
    d["alpha_bbox"] = py::none();
  return d;
}

py::dict py_denoise(const py::handle& Vobj, const py::handle& Fobj, const std::string& method,
                    const py::object& preset, const py::dict& params, const py::object& progress) {
  const MethodOptions options = build_options(method, preset, params, "denoise");
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  const TriMeshRef mesh{V, F};
  ProgressBridge bridge(progress);
  DenoiseResult r = bridge.run([&] { return denoise(mesh, options, bridge.callback()); });
  return result_dict(std::move(r), options, preset, mesh.V, mesh.F);
}

// F as an int32 array the library views without a copy: F itself where it is one, else its
// checked conversion (once, where md.denoise would convert it for each of its calls).
py::object py_viewable_faces(const py::handle& Fobj) {
  const FacesView F = to_faces(Fobj, "F");
  if (py::isinstance<py::array>(Fobj)) {
    const auto a = py::reinterpret_borrow<py::array>(Fobj);
    if (a.dtype().itemsize() == 4 && FacesView::viewable(a)) return py::reinterpret_borrow<py::object>(Fobj);
  }
  return owned(Faces(F.ref()));
}

// scale_parts() as [{"faces": int32 array, "vertices": int32 array}], largest first.
py::list py_scale_parts(const py::handle& Vobj, const py::handle& Fobj) {
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  const TriMeshRef mesh{V, F};
  std::vector<MeshPart> parts = without_gil([&] { return scale_parts(mesh); });
  py::list out;
  for (MeshPart& p : parts) {
    py::dict d;
    d["faces"] = py::array_t<int>(static_cast<py::ssize_t>(p.faces.size()), p.faces.data());
    d["vertices"] = py::array_t<int>(static_cast<py::ssize_t>(p.vertices.size()), p.vertices.data());
    out.append(d);
  }
  return out;
}

MeshPart to_part(const py::handle& part) {
  MeshPart p;
  p.faces = py::cast<std::vector<int>>(part["faces"]);
  p.vertices = py::cast<std::vector<int>>(part["vertices"]);
  return p;
}

// part_mesh() as (V, F) arrays.
py::tuple py_part_mesh(const py::handle& Vobj, const py::handle& Fobj, const py::handle& part) {
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  TriMesh m = part_mesh(TriMeshRef{V, F}, to_part(part));
  return py::make_tuple(owned(std::move(m.V)), owned(std::move(m.F)));
}

// denoise_parts(): parts as py_scale_parts gives them, each with "method" and "params" added (the
// auto choice under the caller's keywords). The first part's method and parameters head the
// dict, as `denoise --json`'s; "parts" lists each part's.
py::dict py_denoise_parts(const py::handle& Vobj, const py::handle& Fobj, const py::list& parts,
                          const py::object& progress) {
  std::vector<MeshPart> ps;
  std::vector<MethodOptions> options;
  for (const py::handle& part : parts) {
    ps.push_back(to_part(part));
    options.push_back(build_options(py::cast<std::string>(part["method"]), py::none(),
                                    py::cast<py::dict>(part["params"]), "denoise"));
  }
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  const TriMeshRef mesh{V, F};
  ProgressBridge bridge(progress);
  std::vector<PartResult> done;
  DenoiseResult r = bridge.run([&] { return denoise_parts(mesh, ps, options, bridge.callback(), &done); });
  const TriMesh first = part_mesh(mesh, ps.front());
  py::dict d = result_dict(std::move(r), options.front(), py::none(), first.V, first.F);
  py::list items;
  for (const PartResult& pr : done) {
    py::dict x;
    x["faces"] = pr.faces;
    x["vertices"] = pr.vertices;
    x["method"] = std::string(method_name(pr.options));
    x["parameters"] = parameters_dict(pr.options);
    x["iterations"] = pr.result.iterations;
    x["seconds"] = pr.result.seconds;
    items.append(x);
  }
  d["parts"] = items;
  return d;
}

py::dict py_filter_normals(const py::handle& Vobj, const py::handle& Fobj,
                           const std::string& method, const py::object& preset,
                           const py::dict& params, const py::object& progress) {
  const MethodOptions options = build_options(method, preset, params, "filter_normals");
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  ProgressBridge bridge(progress);
  struct Out {
    NormalFilterResult r;
    int flipped = 0, non_orientable = 0;
    double seconds = 0;
  };
  Out out = bridge.run([&] {
    validate_mesh(TriMeshRef{V, F});
    const auto t0 = std::chrono::steady_clock::now();
    Oriented o = orient(V, F);
    Out x;
    x.flipped = o.flipped;
    x.non_orientable = o.non_orientable;
    std::visit(
        [&](const auto& opt) {
          using O = std::decay_t<decltype(opt)>;
          if constexpr (std::is_same_v<O, AsoOptions>)
            x.r = aso_filter_normals(V, o.F, o.topo, opt, bridge.callback());
          else if constexpr (std::is_same_v<O, TvOptions>)
            x.r = tv_filter_normals(V, o.F, o.topo, opt, bridge.callback());
          else if constexpr (std::is_same_v<O, BnfLocalOptions>)
            x.r = bnf_local_filter_normals(V, o.F, o.topo, opt, bridge.callback());
          else if constexpr (std::is_same_v<O, BnfGlobalOptions>)
            x.r = bnf_global_filter_normals(V, o.F, o.topo, opt, bridge.callback());
          else
            throw InvalidParameterError("method " + std::string(O::method) +
                                        " moves vertex positions and has no normal-filtering "
                                        "stage; use denoise()");
        },
        options);
    flip_reoriented(x.r.normals, F, o.F);
    x.seconds = seconds_since(t0);
    return x;
  });
  py::dict d;
  d["method"] = std::string(method_name(options));
  d["normals"] = owned(std::move(out.r.normals));
  d["iterations"] = out.r.iterations;
  d["residual"] = out.r.residual;
  d["change"] = out.r.change;
  d["seconds"] = out.seconds;
  d["reoriented_faces"] = out.flipped;
  d["non_orientable_components"] = out.non_orientable;
  d["parameters"] = parameters_dict(options);
  return d;
}

py::dict py_unfold(const py::handle& Vobj, const py::handle& Fobj) {
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  struct Out {
    Vertices V;
    UnfoldReport r;
    double seconds = 0;
    int flipped = 0;
  };
  Out out = without_gil([&] {
    validate_mesh(TriMeshRef{V, F});
    const auto t0 = std::chrono::steady_clock::now();
    const Oriented o = orient(V, F);  // folds are judged in a consistent winding, as denoise() does
    Out x{Vertices(V.ref()), {}, 0, o.flipped};
    x.r = unfold(x.V, o.F, o.topo);
    x.seconds = seconds_since(t0);
    return x;
  });
  py::dict d = unfold_report(out.r);
  d["V"] = owned(std::move(out.V));
  d["seconds"] = out.seconds;
  d["reoriented_faces"] = out.flipped;
  return d;
}

py::dict py_update_vertices(const py::handle& Vobj, const py::handle& Fobj, const py::handle& Nobj,
                            const py::dict& params, const py::object& progress) {
  // The vertex stage's own table: the same keywords as the methods' vertex_* parameters.
  VertexUpdateOptions opt;
  std::vector<std::string> keywords, given;
  for (const auto& p : VertexUpdateOptions::parameters()) keywords.push_back(snake_name(p.info.name));
  for (const auto& [key, value] : params) {
    const std::string keyword = py::str(key);
    if (value.is_none()) continue;
    const Parameter<VertexUpdateOptions>* p = nullptr;
    for (const auto& q : VertexUpdateOptions::parameters())
      if (snake_name(q.info.name) == keyword) p = &q;
    if (!p)
      throw py::type_error("update_vertices() got an unexpected keyword argument '" + keyword +
                           "' (its keywords: " + join(keywords) + ")");
    const ParameterValue v = from_python(p->info, value, "update_vertices", keyword);
    check_parameter_value(p->info, v, "update_vertices");
    p->set(opt, v);
    given.push_back(keyword);
  }
  for (const auto& p : VertexUpdateOptions::parameters())
    if (p.applies && !p.applies(opt) &&
        std::find(given.begin(), given.end(), snake_name(p.info.name)) != given.end())
      throw InvalidParameterError("update_vertices: " + snake_name(p.info.name) +
                                  " applies only with " + python_condition(p.info.applies_when));
  opt.validate();
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  // A working copy: the normals of faces that orient() flips are negated.
  Vectors N = to_vertices(Nobj, "normals").ref();
  if (N.rows() != F->rows())
    throw MismatchError("update_vertices: normals has " + std::to_string(N.rows()) +
                        " rows but F has " + std::to_string(F->rows()) + " faces");
  ProgressBridge bridge(progress);
  struct Out {
    PositionResult r;
    double seconds = 0;
    int flipped = 0;
  };
  Out out = bridge.run([&] {
    validate_mesh(TriMeshRef{V, F});
    const auto t0 = std::chrono::steady_clock::now();
    Oriented o = orient(V, F);
    flip_reoriented(N, F, o.F);  // targets in the processing winding, as denoise() has them
    Out x;
    x.r = update_vertices(V, o.F, o.topo, N, opt, bridge.callback());
    x.seconds = seconds_since(t0);
    x.flipped = o.flipped;
    return x;
  });
  py::dict d;
  d["V"] = owned(std::move(out.r.V));
  d["iterations"] = out.r.iterations;
  d["residual"] = out.r.residual;
  d["seconds"] = out.seconds;
  d["reoriented_faces"] = out.flipped;
  py::dict used;
  for (const auto& p : VertexUpdateOptions::parameters())
    used[py::str(snake_name(p.info.name))] =
        (!p.applies || p.applies(opt)) ? to_python(p.info, p.get(opt)) : py::object(py::none());
  d["parameters"] = used;
  return d;
}

py::array py_add_noise(const py::handle& Vobj, const py::handle& Fobj, double level,
                       const std::string& direction, double fraction, py::object seed) {
  NoiseOptions o;
  o.level = level;
  o.fraction = fraction;
  if (direction == "normal") o.direction = NoiseDirection::Normal;
  else if (direction == "random") o.direction = NoiseDirection::Random;
  else throw InvalidParameterError("noise direction = '" + direction + "' is not normal or random");
  if (!PyIndex_Check(seed.ptr()) || PyBool_Check(seed.ptr()))
    throw py::type_error("add_noise: seed takes an int, got " + describe(seed));
  const py::int_ s(seed);
  if (s < py::int_(0) || s > py::int_(std::numeric_limits<std::uint64_t>::max()))
    throw InvalidParameterError("noise seed = " + std::string(py::repr(s)) +
                                " is out of range [0, 2^64)");
  o.seed = s.cast<std::uint64_t>();
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  return owned(without_gil([&] { return add_noise(V, F, o); }));
}

void check_same_connectivity(const VerticesRef& V, const FacesRef& F, const VerticesRef& Vr,
                             const FacesRef& Fr) {
  const std::string both = "result and reference";
  if (V.rows() != Vr.rows())
    throw MismatchError(both + " do not share connectivity: " + std::to_string(V.rows()) + " vs " +
                        std::to_string(Vr.rows()) + " vertices");
  if (F.rows() != Fr.rows())
    throw MismatchError(both + " do not share connectivity: " + std::to_string(F.rows()) + " vs " +
                        std::to_string(Fr.rows()) + " faces");
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    if (F.row(f) != Fr.row(f))
      throw MismatchError(both + " do not share connectivity: face " + std::to_string(f) + " differs");
}

py::dict py_normal_error(const py::handle& Vobj, const py::handle& Fobj, const py::handle& Robj) {
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  const VerticesView Vr = to_vertices(Robj, "V_ref");
  const NormalError e = without_gil([&] {
    validate_mesh(TriMeshRef{V, F});
    return normal_error(V, Vr, F);
  });
  py::dict d;
  d["msae"] = e.msae;
  d["mean_angle_deg"] = e.mean_angle_deg;
  d["flipped"] = e.flipped;
  return d;
}

py::array py_face_normal_angles(const py::handle& Vobj, const py::handle& Fobj, const py::handle& Robj) {
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  const VerticesView Vr = to_vertices(Robj, "V_ref");
  return owned_vector(without_gil([&] {
    validate_mesh(TriMeshRef{V, F});
    return face_normal_angles(V, Vr, F);
  }));
}

py::dict py_vertex_error(const py::handle& Vobj, const py::handle& Fobj, const py::handle& Robj,
                         const py::handle& RFobj) {
  const VerticesView V = to_vertices(Vobj, "V"), Vr = to_vertices(Robj, "V_ref");
  const FacesView F = to_faces(Fobj, "F"), Fr = to_faces(RFobj, "F_ref");
  const TriMeshRef result{V, F}, reference{Vr, Fr};
  const VertexError e = without_gil([&] { return vertex_error(result, reference); });
  py::dict d;
  d["ev2"] = e.ev2;
  d["ev2_bbox"] = e.ev2_bbox;
  return d;
}

// `meshdenoise eval --json` without the file names.
py::dict py_evaluate(const py::handle& Vobj, const py::handle& Fobj, const py::handle& Robj,
                     const py::handle& RFobj) {
  const VerticesView V = to_vertices(Vobj, "V"), Vr = to_vertices(Robj, "V_ref");
  const FacesView F = to_faces(Fobj, "F"), Fr = to_faces(RFobj, "F_ref");
  const TriMeshRef result{V, F}, reference{Vr, Fr};
  struct Out {
    NormalError ne;
    VertexError ve;
    double diagonal = 0;
  };
  const Out o = without_gil([&] {
    validate_mesh(result);
    validate_mesh(reference);
    check_same_connectivity(result.V, result.F, reference.V, reference.F);
    return Out{normal_error(result.V, reference.V, reference.F), vertex_error(result, reference),
               bounding_box_diagonal(reference.V, reference.F)};
  });
  py::dict d;
  d["msae"] = o.ne.msae;
  d["mean_angle_deg"] = o.ne.mean_angle_deg;
  d["flipped"] = o.ne.flipped;
  d["ev2"] = o.ve.ev2;
  d["ev2_bbox"] = o.ve.ev2_bbox;
  d["bbox_diagonal"] = o.diagonal;
  d["vertices"] = static_cast<int>(result.V.rows());
  d["faces"] = static_cast<int>(result.F.rows());
  return d;
}

// `meshdenoise info --json` without what only the reader knows (file, format, counts of the file).
py::dict py_info(const py::handle& Vobj, const py::handle& Fobj) {
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  const TriMeshRef mesh{V, F};
  const MeshReport r = without_gil([&] { return inspect_mesh(mesh); });
  py::dict d;
  for (const MeshReportField& f : kMeshReportFields)
    d[py::str(std::string(f.key))] = std::visit([&](auto member) { return py::cast(r.*member); }, f.member);
  for (const EstimateField& f : kEstimateFields)
    d[py::str(std::string(f.key))] =
        r.estimate ? std::visit([&](auto member) { return py::object(py::cast((*r.estimate).*member)); }, f.member)
                   : py::object(py::none());
  return d;
}

// Everything a file held beside V and F (its MeshData, with V and F moved out into the numpy
// arrays of md.Mesh), so that md.write writes it back as `meshdenoise denoise` does.
struct Attributes {
  MeshData data;                    // V and F empty
  std::vector<int> corners;         // #C polygon corners, polygon by polygon (polygon_corners)
  std::vector<std::size_t> starts;  // #P + 1
};

// A read-only numpy view of a member of the Attributes object `self` (which it keeps alive).
template <class M>
py::array matrix_view(const M& m, const py::object& self) {
  using Scalar = typename M::Scalar;
  const py::ssize_t rows = m.rows(), cols = m.cols(), sz = sizeof(Scalar);
  py::array a = py::array_t<Scalar>({rows, cols}, {sz, sz * rows}, m.data(), self);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}
template <class T>
py::array vector_view(const std::vector<T>& v, const py::object& self) {
  py::array a = py::array_t<T>({static_cast<py::ssize_t>(v.size())}, v.data(), self);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

py::dict report_dict(const ReadReport& report, const MeshData& data) {
  py::dict r, attrs, notes;
  for (const AttributeInfo& at : describe_attributes(data)) {
    py::dict one;
    one["type"] = at.type;
    one["count"] = at.count;
    attrs[py::str(at.name)] = one;
  }
  for (std::size_t i = 0; i < report.notes.size(); ++i) notes[py::str(std::to_string(i))] = report.notes[i];
  r["attributes"] = attrs;  // as `info --json`
  r["notes"] = notes;
  r["format"] = report.format;
  r["binary"] = report.binary;
  r["polygons_read"] = report.polygons_read;
  r["non_triangles"] = report.non_triangles;
  r["welded_vertices"] = report.welded_vertices;
  return r;
}

py::tuple py_read(const std::string& path) {
  ReadReport report;
  auto attributes = std::make_shared<Attributes>();
  MeshData& data = attributes->data;
  without_gil([&] {
    data = read_mesh_data(path, &report);
    polygon_corners(data, attributes->corners, attributes->starts);
    return 0;
  });
  py::dict r = report_dict(report, data);
  py::array V = owned(std::move(data.V)), F = owned(std::move(data.F));
  data.V.resize(0, 3);
  data.F.resize(0, 3);
  return py::make_tuple(V, F, r, py::cast(attributes));
}

// Writes V, F and (when not None) the attributes of a file that was read, with the stored normals
// recomputed from V unless keep_normals: the CLI's `denoise` / `batch`. Returns what the format
// could not hold (dropped_attributes()).
std::vector<std::string> py_write(const std::string& path, const py::handle& Vobj,
                                  const py::handle& Fobj, const py::object& attributes,
                                  bool binary, bool keep_normals) {
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  WriteOptions o;
  o.binary = binary;
  std::vector<std::string> dropped;
  if (attributes.is_none()) {
    const TriMeshRef mesh{V, F};
    without_gil([&] {
      write_mesh(path, mesh, o);
      return 0;
    });
    return dropped;
  }
  const auto& a = attributes.cast<const Attributes&>();
  without_gil([&] {
    MeshData data = a.data;
    data.V = V.ref();
    data.F = F.ref();
    if (!keep_normals) recompute_normals(data);
    write_mesh_data(path, data, o, &dropped);
    return 0;
  });
  return dropped;
}

void bind_attributes(py::module_& m) {
  using A = Attributes;
  auto matrix = [](auto member) {
    return [member](const py::object& self) {
      return matrix_view(self.cast<const A&>().data.*member, self);
    };
  };
  auto vector = [](auto member) {
    return [member](const py::object& self) {
      return vector_view(self.cast<const A&>().data.*member, self);
    };
  };
  auto type_name = [](auto member) {
    return [member](const A& a) { return std::string(scalar_name(a.data.*member)); };
  };
  py::class_<A, std::shared_ptr<A>>(
      m, "Attributes",
      "What a mesh file held beside V and F, as md.read found it (read-only): polygons, colours, "
      "normals, texture coordinates, OBJ statements, PLY comments and unknown PLY properties and "
      "elements. md.write writes all of it back. An attribute the file does not have is empty "
      "(0 rows). #P polygons, #C corners (the polygons' corners in file order).")
      .def_property_readonly("polygon_sizes", vector(&MeshData::polygon_sizes),
                             "#P corner counts; empty when every polygon is a triangle")
      .def_property_readonly(
          "polygons",
          [](const py::object& self) {
            const A& a = self.cast<const A&>();
            return py::make_tuple(vector_view(a.corners, self), vector_view(a.starts, self));
          },
          "(corners, starts): #C vertex indices, polygon p is corners[starts[p]:starts[p + 1]]")
      .def_property_readonly("vertex_colors", matrix(&MeshData::vertex_colors),
                             "#V x 3 or #V x 4 (r g b [a]), in vertex_color_type's range")
      .def_property_readonly("vertex_color_type", type_name(&MeshData::vertex_color_type),
                             "PLY type name: uchar (0..255) or float/double (0..1)")
      .def_property_readonly("vertex_normals", matrix(&MeshData::vertex_normals), "#V x 3")
      .def_property_readonly("vertex_texcoords", matrix(&MeshData::vertex_texcoords), "#V x 2")
      .def_property_readonly("face_colors", matrix(&MeshData::face_colors), "#P x 3 or #P x 4")
      .def_property_readonly("face_color_type", type_name(&MeshData::face_color_type),
                             "as vertex_color_type")
      .def_property_readonly("texcoords", matrix(&MeshData::texcoords), "OBJ vt: #VT x 2 (or 3)")
      .def_property_readonly("normals", matrix(&MeshData::normals), "OBJ vn: #VN x 3")
      .def_property_readonly("corner_texcoords", vector(&MeshData::corner_texcoords),
                             "#C rows of texcoords, -1 for none; empty when no corner has one")
      .def_property_readonly("corner_normals", vector(&MeshData::corner_normals),
                             "#C rows of normals, -1 for none; empty when no corner has one")
      .def_property_readonly("comments", [](const A& a) { return a.data.comments; },
                             "PLY comment / OFF comment lines")
      .def_property_readonly(
          "obj_statements",
          [](const A& a) {
            std::vector<std::string> out;
            for (const ObjStatement& s : a.data.obj_statements) out.push_back(s.text);
            return out;
          },
          "OBJ lines other than v, vt, vn and f (o, g, s, usemtl, mtllib, ...), in file order")
      .def_property_readonly(
          "ply_properties",
          [](const A& a) {
            std::vector<std::string> out;
            for (const RawColumn& c : a.data.vertex_extra) out.push_back("vertex " + c.name);
            for (const RawColumn& c : a.data.face_extra) out.push_back("face " + c.name);
            for (const RawElement& e : a.data.elements) out.push_back("element " + e.name);
            return out;
          },
          "unknown PLY vertex and face properties and elements, kept value-exact")
      .def("describe",
           [](const A& a) {
             py::list out;
             for (const AttributeInfo& at : describe_attributes(a.data))
               out.append(py::make_tuple(at.name, at.type, at.count));
             return out;
           },
           "[(name, type, count)] as `meshdenoise info` lists them")
      .def("__repr__", [](const A& a) {
        std::string s;
        for (const AttributeInfo& at : describe_attributes(a.data))
          s += (s.empty() ? "" : ", ") + at.name;
        return "<meshdenoise.Attributes: " + (s.empty() ? std::string("none") : s) + ">";
      });
}

// Generated test shapes (shapes.h), for tests and examples.
py::tuple py_shape(const std::string& name, int n) {
  TriMesh m;
  if (name == "cad_part") m = cad_part(n);
  else if (name == "cube") m = cube(n);
  else if (name == "icosphere") m = icosphere(n);
  else if (name == "plane_grid") m = plane_grid(n);
  else throw InvalidParameterError("unknown shape '" + name + "' (expected cad_part, cube, icosphere or plane_grid)");
  return py::make_tuple(owned(std::move(m.V)), owned(std::move(m.F)));
}

}  // namespace

namespace meshdenoise {
py::dict auto_choice_dict(const AutoChoice& c);  // auto_binding.cpp
}  // namespace meshdenoise

namespace {

// md.denoise(preset="auto"): the library's choose_options (estimate, the rule, for ASO the trial
// on patches; the defaults for a mesh too small to measure), as the CLI calls it. With
// may_switch false the method stays (SelectMethods::Aso), as the CLI's with a method parameter.
py::dict py_choose_options(const py::handle& Vobj, const py::handle& Fobj, const std::string& method,
                           bool may_switch) {
  const VerticesView V = to_vertices(Vobj, "V");
  const FacesView F = to_faces(Fobj, "F");
  SelectOptions select;
  if (!may_switch) select.methods = SelectMethods::Aso;
  // No callable: the bridge only checks for Ctrl-C between the choice's phases.
  ProgressBridge bridge{py::none()};
  const AutoChoice c = bridge.run([&] { return choose_options(V, F, method, select, bridge.callback()); });
  return meshdenoise::auto_choice_dict(c);
}

}  // namespace

PYBIND11_MODULE(_meshdenoise, m) {
  m.doc() = "Compiled core of the meshdenoise package; use `import meshdenoise`.";
  register_exceptions(m);
  m.def("choose_options", &py_choose_options, py::arg("V"), py::arg("F"), py::arg("method"),
        py::arg("may_switch"),
        "The auto preset's parameters for the mesh (choose_options).");
  bind_attributes(m);
  m.def("methods", &methods_list, "Every method with its presets and parameter tables.");
  m.def("vertex_update_parameters", &vertex_update_parameters,
        "The vertex stage's parameter table (update_vertices keywords).");
  m.def("options", &py_options, py::arg("method"), py::arg("preset"), py::arg("params"),
        "The validated parameters {snake_name: value} of a method with a preset and keywords.");
  m.def("denoise", &py_denoise, py::arg("V"), py::arg("F"), py::arg("method"), py::arg("preset"),
        py::arg("params"), py::arg("progress"));
  m.def("check_keywords", &py_check_keywords, py::arg("method"), py::arg("params"),
        py::arg("function"), "Keyword and value checks of a method's parameters (no preset).");
  m.def("viewable_faces", &py_viewable_faces, py::arg("F"),
        "F as an int32 array viewed without a copy (F itself where it is one).");
  m.def("scale_parts", &py_scale_parts, py::arg("V"), py::arg("F"),
        "Parts of one scale each (scale_parts): [{faces, vertices}], largest first.");
  m.def("part_mesh", &py_part_mesh, py::arg("V"), py::arg("F"), py::arg("part"),
        "One part as (V, F) (part_mesh).");
  m.def("denoise_parts", &py_denoise_parts, py::arg("V"), py::arg("F"), py::arg("parts"),
        py::arg("progress"));
  m.def("filter_normals", &py_filter_normals, py::arg("V"), py::arg("F"), py::arg("method"),
        py::arg("preset"), py::arg("params"), py::arg("progress"));
  m.def("update_vertices", &py_update_vertices, py::arg("V"), py::arg("F"), py::arg("normals"),
        py::arg("params"), py::arg("progress"));
  m.def("unfold", &py_unfold, py::arg("V"), py::arg("F"));
  m.def("add_noise", &py_add_noise, py::arg("V"), py::arg("F"), py::arg("level"),
        py::arg("direction"), py::arg("fraction"), py::arg("seed"));
  m.def("normal_error", &py_normal_error, py::arg("V"), py::arg("F"), py::arg("V_ref"));
  m.def("face_normal_angles", &py_face_normal_angles, py::arg("V"), py::arg("F"), py::arg("V_ref"));
  m.def("vertex_error", &py_vertex_error, py::arg("V"), py::arg("F"), py::arg("V_ref"),
        py::arg("F_ref"));
  m.def("evaluate", &py_evaluate, py::arg("V"), py::arg("F"), py::arg("V_ref"), py::arg("F_ref"));
  m.def("info", &py_info, py::arg("V"), py::arg("F"));
  m.def("read", &py_read, py::arg("path"));
  m.def("write", &py_write, py::arg("path"), py::arg("V"), py::arg("F"), py::arg("attributes"),
        py::arg("binary"), py::arg("keep_normals"));
  m.def("_input_copies", [] { return g_input_copies.load(); },
        "How many V/F arguments were copied instead of viewed in place, since import (tests).");
  m.def("shape", &py_shape, py::arg("name"), py::arg("n"));
  m.attr("__version__") = MESHDENOISE_VERSION;
}
