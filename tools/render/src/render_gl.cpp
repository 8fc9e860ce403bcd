#include "meshdenoise_render/render_gl.h"

#include <GL/gl.h>
#include <GL/osmesa.h>
#include <dlfcn.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>

#include "meshdenoise/errors.h"

namespace meshdenoise::tools::render {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxBuffer = 8192;  // rendered size (after supersampling) along either axis

// OSMesa (and, through it, Mesa's LLVM) is opened on the first render rather than linked: linked,
// it was loaded by every command of the CLI, 48 MB of resident memory and 50-90 ms each
// (`meshdenoise info` 15.5 -> 63.8 MB). OSMesa exports the GL entry points itself.
#define MESHDENOISE_GL_FUNCTIONS(X)                                                              \
  X(OSMesaCreateContextExt) X(OSMesaMakeCurrent) X(OSMesaDestroyContext) X(glViewport)          \
  X(glClearColor) X(glClear) X(glEnable) X(glMatrixMode) X(glLoadIdentity) X(glOrtho)            \
  X(glLightfv) X(glLightModelfv) X(glLightModeli) X(glColorMaterial) X(glMaterialfv)             \
  X(glMaterialf) X(glShadeModel) X(glLoadMatrixd) X(glEnableClientState) X(glVertexPointer)      \
  X(glNormalPointer) X(glColorPointer) X(glDrawArrays) X(glFinish) X(glGetError)

struct Gl {
#define MESHDENOISE_DECLARE(name) decltype(&::name) name = nullptr;
  MESHDENOISE_GL_FUNCTIONS(MESHDENOISE_DECLARE)
#undef MESHDENOISE_DECLARE
};

// The library the build linked against (its real path), then its soname and the bare name.
const Gl& gl() {
  static Gl table;
  static std::string failure;
  static std::once_flag once;
  std::call_once(once, [] {
    void* handle = nullptr;
    std::string tried;
    for (const char* name : {MESHDENOISE_OSMESA_PATH, MESHDENOISE_OSMESA_SONAME, "libOSMesa.so"}) {
      if (!*name) continue;
      handle = dlopen(name, RTLD_NOW | RTLD_LOCAL);
      if (handle) break;
      if (!tried.empty()) tried += ", ";
      tried += name;
    }
    if (!handle) {
      failure = "render: cannot load OSMesa (tried " + tried + "; Debian: libosmesa6)";
      return;
    }
#define MESHDENOISE_RESOLVE(name)                                                   \
    table.name = reinterpret_cast<decltype(&::name)>(dlsym(handle, #name));          \
    if (!table.name && failure.empty()) failure = "render: OSMesa lacks " #name;
    MESHDENOISE_GL_FUNCTIONS(MESHDENOISE_RESOLVE)
#undef MESHDENOISE_RESOLVE
  });
  if (!failure.empty()) throw Error(failure);
  return table;
}

Eigen::Vector3d axis_vector(const std::string& name) {
  const double s = name.size() == 2 && name[0] == '-' ? -1 : 1;
  const char c = name.back();
  return s * Eigen::Vector3d(c == 'x', c == 'y', c == 'z');
}

// Front direction (towards the viewer at azimuth 0) for each up axis: the usual conventions of
// y-up (front +z) and z-up (front -y) models; x-up looks from +z.
Eigen::Vector3d front_axis(const std::string& up) {
  const char c = up.back();
  if (c == 'z') return -Eigen::Vector3d::UnitY() * (up[0] == '-' ? -1 : 1);
  return Eigen::Vector3d::UnitZ();
}

struct Camera {
  Eigen::Vector3d target;     // centre of the view
  Eigen::Vector3d x, y, z;    // eye basis: right, up, towards the viewer
  double half_w = 1, half_h = 1, depth = 1;  // ortho half extents; distance eye-target
};

Camera make_camera(const FrameBox& frame, const ViewSpec& view, int width, int height) {
  const Eigen::Vector3d centre = 0.5 * (frame.min + frame.max);
  const double radius = std::max(0.5 * (frame.max - frame.min).norm(), 1e-300);
  Camera cam;
  cam.target = centre;
  if (view.center)
    for (int k = 0; k < 3; ++k)
      cam.target[k] = frame.min[k] + (*view.center)[k] * (frame.max[k] - frame.min[k]);
  const Eigen::Vector3d up = axis_vector(view.up);
  const Eigen::Vector3d front = front_axis(view.up);
  const Eigen::Vector3d right = up.cross(front);
  const double az = view.azimuth * kPi / 180, el = view.elevation * kPi / 180;
  cam.z = (std::cos(el) * (std::cos(az) * front + std::sin(az) * right) + std::sin(el) * up)
              .normalized();
  Eigen::Vector3d x = up.cross(cam.z);
  if (x.norm() < 1e-9) x = right;  // looking straight along the up axis
  cam.x = x.normalized();
  cam.y = cam.z.cross(cam.x);
  // Fit the projected corners of the box (tighter than the bounding sphere for flat parts).
  double hx = 0, hy = 0;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1) ? frame.max.x() : frame.min.x(),
                                 (k & 2) ? frame.max.y() : frame.min.y(),
                                 (k & 4) ? frame.max.z() : frame.min.z());
    hx = std::max(hx, std::abs((corner - centre).dot(cam.x)));
    hy = std::max(hy, std::abs((corner - centre).dot(cam.y)));
  }
  const double aspect = static_cast<double>(width) / height;
  cam.half_h = std::max({hy, hx / aspect, 1e-300}) * 1.04 / view.zoom;
  cam.half_w = cam.half_h * aspect;
  cam.depth = 4 * radius + (cam.target - centre).norm();
  return cam;
}

struct OsMesaContext {
  const Gl& g;
  OSMesaContext ctx = nullptr;
  explicit OsMesaContext(const Gl& table) : g(table) {
    ctx = g.OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  }
  ~OsMesaContext() {
    if (ctx) g.OSMesaDestroyContext(ctx);
  }
};

}  // namespace

FrameBox frame_of(const Vertices& V, const Faces& F) {
  FrameBox box;
  bool any = false;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = V.row(F(f, k)).transpose();
      if (!any) {
        box.min = box.max = p;
        any = true;
      }
      box.min = box.min.cwiseMin(p);
      box.max = box.max.cwiseMax(p);
    }
  return box;
}

Image render_mesh(const Vertices& V, const Faces& F, const FrameBox& frame, const ViewSpec& view,
                  const RenderOptions& options) {
  int ss = std::max(1, options.supersample);
  while (ss > 1 && std::max(options.width, options.height) * ss > kMaxBuffer) --ss;
  const int W = options.width * ss, H = options.height * ss;
  const Camera cam = make_camera(frame, view, options.width, options.height);
  const Eigen::Vector3d centre = 0.5 * (frame.min + frame.max);
  // GL works in floats with fixed clip bounds: coordinates relative to the box centre in units
  // of its half diagonal keep any mesh from 1e-30 to 1e30 in range (a 1e-7 mesh drew blank).
  const double radius = 0.5 * (frame.max - frame.min).norm();
  const double unit = radius > 0 ? 1 / radius : 1.0;

  // Unshared triangles with one normal per face: flat shading independent of GL's provoking
  // vertex.
  const Eigen::Index nf = F.rows();
  std::vector<float> xyz(nf * 9), nrm(nf * 9), rgb(nf * 9);
  const Vectors N = face_normals(V, F);
  for (Eigen::Index f = 0; f < nf; ++f) {
    const auto c = options.face_colours.size() == static_cast<std::size_t>(nf)
                       ? options.face_colours[f]
                       : options.base_colour;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d p = (V.row(F(f, k)).transpose() - centre) * unit;
      for (int d = 0; d < 3; ++d) {
        xyz[f * 9 + k * 3 + d] = static_cast<float>(p[d]);
        nrm[f * 9 + k * 3 + d] = static_cast<float>(N(f, d));
        rgb[f * 9 + k * 3 + d] = c[d];
      }
    }
  }

  const Gl& g = gl();
  OsMesaContext context(g);
  if (!context.ctx) throw Error("render: cannot create an OSMesa (offscreen OpenGL) context");
  std::vector<std::uint8_t> buffer(static_cast<std::size_t>(W) * H * 4);
  if (!g.OSMesaMakeCurrent(context.ctx, buffer.data(), GL_UNSIGNED_BYTE, W, H))
    throw Error("render: cannot bind a " + std::to_string(W) + " x " + std::to_string(H) +
                " offscreen buffer");

  g.glViewport(0, 0, W, H);
  g.glClearColor(1, 1, 1, 1);
  g.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  g.glEnable(GL_DEPTH_TEST);
  g.glMatrixMode(GL_PROJECTION);
  g.glLoadIdentity();
  const double depth = cam.depth * unit, r = radius * unit;  // r is 1 (0 for a point)
  g.glOrtho(-cam.half_w * unit, cam.half_w * unit, -cam.half_h * unit, cam.half_h * unit,
            std::max(1e-6, depth - 3 * r - 1e-9), depth + 3 * r + 1e-9);

  // Lights fixed to the camera: a key light from the upper left, a weak fill from the right.
  g.glMatrixMode(GL_MODELVIEW);
  g.glLoadIdentity();
  const GLfloat key_pos[] = {-0.45f, 0.6f, 1.0f, 0.0f}, fill_pos[] = {0.7f, -0.1f, 0.5f, 0.0f};
  const GLfloat key_diffuse[] = {0.72f, 0.72f, 0.72f, 1}, fill_diffuse[] = {0.25f, 0.25f, 0.27f, 1};
  const GLfloat specular[] = {0.18f, 0.18f, 0.18f, 1}, none[] = {0, 0, 0, 1};
  const GLfloat ambient[] = {0.26f, 0.26f, 0.26f, 1};
  g.glEnable(GL_LIGHTING);
  g.glEnable(GL_LIGHT0);
  g.glEnable(GL_LIGHT1);
  g.glLightfv(GL_LIGHT0, GL_POSITION, key_pos);
  g.glLightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
  g.glLightfv(GL_LIGHT0, GL_SPECULAR, specular);
  g.glLightfv(GL_LIGHT1, GL_POSITION, fill_pos);
  g.glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
  g.glLightfv(GL_LIGHT1, GL_SPECULAR, none);
  g.glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  g.glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);  // open meshes show their inside
  g.glEnable(GL_COLOR_MATERIAL);
  g.glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
  g.glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, specular);
  g.glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 40);
  g.glShadeModel(GL_FLAT);

  // View matrix (column major): rows of the eye basis, eye at target + z * depth.
  const Eigen::Vector3d eye = (cam.target - centre) * unit + depth * cam.z;
  GLdouble m[16] = {cam.x[0], cam.y[0], cam.z[0], 0, cam.x[1], cam.y[1], cam.z[1], 0,
                    cam.x[2], cam.y[2], cam.z[2], 0, -cam.x.dot(eye), -cam.y.dot(eye),
                    -cam.z.dot(eye), 1};
  g.glLoadMatrixd(m);

  g.glEnableClientState(GL_VERTEX_ARRAY);
  g.glEnableClientState(GL_NORMAL_ARRAY);
  g.glEnableClientState(GL_COLOR_ARRAY);
  g.glVertexPointer(3, GL_FLOAT, 0, xyz.data());
  g.glNormalPointer(GL_FLOAT, 0, nrm.data());
  g.glColorPointer(3, GL_FLOAT, 0, rgb.data());
  g.glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(nf * 3));
  g.glFinish();
  const GLenum err = g.glGetError();
  if (err != GL_NO_ERROR) throw Error("render: OpenGL error " + std::to_string(err));

  // OSMesa's rows run bottom to top.
  Image image(W, H);
  for (int y = 0; y < H; ++y) {
    const std::uint8_t* src = &buffer[static_cast<std::size_t>(H - 1 - y) * W * 4];
    std::uint8_t* dst = image.at(0, y);
    for (int x = 0; x < W; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return downsample(image, ss);
}

std::array<int, 4> detail_rectangle(const FrameBox& frame, const ViewSpec& full,
                                    const ViewSpec& detail, int width, int height) {
  const Camera a = make_camera(frame, full, width, height);
  const Camera b = make_camera(frame, detail, width, height);
  const Eigen::Vector3d d = b.target - a.target;
  const double cx = (d.dot(a.x) / a.half_w + 1) * 0.5 * width;
  const double cy = (1 - d.dot(a.y) / a.half_h) * 0.5 * height;
  const double w = b.half_w / a.half_w * width, h = b.half_h / a.half_h * height;
  return {static_cast<int>(std::lround(cx - w / 2)), static_cast<int>(std::lround(cy - h / 2)),
          static_cast<int>(std::lround(w)), static_cast<int>(std::lround(h))};
}

}  // namespace meshdenoise::tools::render
