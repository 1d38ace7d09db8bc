#include "render/render.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>

#ifdef PFC_HAVE_PNG
#include <png.h>
#endif

#include <CLI/CLI.hpp>
#include <Eigen/Geometry>

#include "io/atomic_file.h"
#include "core/error.h"
#include "geometry/normals.h"

namespace pfc {

namespace {

using Vec3 = Eigen::Vector3d;

Vec3 to_eigen(const Mesh::Point& p) { return Vec3(p[0], p[1], p[2]); }

float clamp01(double v) { return static_cast<float>(std::min(1.0, std::max(0.0, v))); }

Color lerp(const Color& a, const Color& b, double t) {
  return Color{clamp01(a.r + (b.r - a.r) * t), clamp01(a.g + (b.g - a.g) * t),
               clamp01(a.b + (b.b - a.b) * t)};
}

Color hsv(double h, double s, double v) {
  h = std::fmod(h, 1.0) * 6.0;
  const int i = static_cast<int>(h) % 6;
  const double f = h - std::floor(h);
  const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  switch (i) {
    case 0: return Color{clamp01(v), clamp01(t), clamp01(p)};
    case 1: return Color{clamp01(q), clamp01(v), clamp01(p)};
    case 2: return Color{clamp01(p), clamp01(v), clamp01(t)};
    case 3: return Color{clamp01(p), clamp01(q), clamp01(v)};
    case 4: return Color{clamp01(t), clamp01(p), clamp01(v)};
    default: return Color{clamp01(v), clamp01(p), clamp01(q)};
  }
}

std::uint8_t to_byte(float v) {
  return static_cast<std::uint8_t>(std::min(1.0f, std::max(0.0f, v)) * 255.0f + 0.5f);
}

const Color kGrey{0.78f, 0.78f, 0.78f};     // meshes without colours
const Color kOutline{0.08f, 0.08f, 0.08f};  // marker outlines, colour-bar frame

// Bounding-box diagonal of a mesh, mesh units.
double diagonal(const Mesh& mesh) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (auto vh : mesh.vertices()) {
    const Vec3 p = to_eigen(mesh.point(vh));
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return mesh.n_vertices() ? (hi - lo).norm() : 0.0;
}

// The supersampled frame: colour (8-bit RGB) and depth per sample.
class Canvas {
 public:
  Canvas(int width, int height, int ss, const Color& background)
      : w_(width * ss), h_(height * ss), ss_(ss), rgb_(size_t(3) * w_ * h_),
        depth_(size_t(w_) * h_, -std::numeric_limits<float>::infinity()) {
    const std::uint8_t c[3] = {to_byte(background.r), to_byte(background.g), to_byte(background.b)};
    for (int x = 0; x < w_; ++x) std::memcpy(&rgb_[3 * size_t(x)], c, 3);
    for (int y = 1; y < h_; ++y) std::memcpy(&rgb_[3 * size_t(y) * w_], rgb_.data(), 3 * size_t(w_));
  }

  // Rasterizes `mesh` (colours #V or empty) seen by `cam`, lit by a light
  // `light` (unit, camera frame: x right, y up, z towards the viewer).
  void draw_mesh(const Mesh& mesh, const std::vector<Color>& colors, const Camera& cam,
                 const Vec3& light, double ambient) {
    const size_t nv = mesh.n_vertices();
    const std::vector<OpenMesh::Vec3d> normals = vertex_normals(mesh);  // #V unit, zero at isolated vertices
    std::vector<Eigen::Vector3f> sp(nv), sn(nv), sc(nv);  // sample coords + depth, camera-frame normal, colour
    for (size_t i = 0; i < nv; ++i) {
      const Vec3 p = cam.project(to_eigen(mesh.point(Mesh::VertexHandle(int(i)))));
      sp[i] = Eigen::Vector3f(float(p.x() * ss_), float(p.y() * ss_), float(p.z()));
      const Vec3 n = to_eigen(normals[i]);
      sn[i] = Eigen::Vector3f(float(n.dot(cam.right_)), float(n.dot(cam.up_)), float(n.dot(cam.eye_)));
      const Color c = colors.empty() ? kGrey : colors[i];
      sc[i] = Eigen::Vector3f(c.r, c.g, c.b);
    }
    const Eigen::Vector3f l = light.cast<float>();
    const float amb = float(ambient);
    // Nearest triangles first, so the depth test rejects hidden samples before shading them
    // (ties by face id: deterministic).
    std::vector<std::array<int, 3>> tris;
    tris.reserve(mesh.n_faces());
    for (auto fh : mesh.faces()) {
      std::array<int, 3> v{};
      int k = 0;
      for (auto vh : mesh.fv_range(fh)) v[k++] = vh.idx();
      tris.push_back(v);
    }
    std::vector<std::pair<float, int>> order(tris.size());
    for (size_t f = 0; f < tris.size(); ++f)
      order[f] = {-std::max({sp[tris[f][0]].z(), sp[tris[f][1]].z(), sp[tris[f][2]].z()}), int(f)};
    std::sort(order.begin(), order.end());
    for (const auto& of : order) {
      const std::array<int, 3>& v = tris[of.second];
      const Eigen::Vector3f &a = sp[v[0]], &b = sp[v[1]], &c = sp[v[2]];
      const float area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
      if (!(std::fabs(area) > 0)) continue;
      const int x0 = std::max(0, int(std::ceil(std::min({a.x(), b.x(), c.x()}) - 0.5f)));
      const int x1 = std::min(w_ - 1, int(std::floor(std::max({a.x(), b.x(), c.x()}) - 0.5f)));
      const int y0 = std::max(0, int(std::ceil(std::min({a.y(), b.y(), c.y()}) - 0.5f)));
      const int y1 = std::min(h_ - 1, int(std::floor(std::max({a.y(), b.y(), c.y()}) - 0.5f)));
      if (x0 > x1 || y0 > y1) continue;
      const float inv = 1.0f / area;
      // Barycentric weights (signed areas over the triangle's area) are linear in x:
      // w_i(x) = w_i(x0) + (x - x0) d_i along a row.
      const float d0 = (b.y() - c.y()) * inv, d1 = (c.y() - a.y()) * inv, d2 = -d0 - d1;
      for (int y = y0; y <= y1; ++y) {
        const float py = y + 0.5f, px0 = x0 + 0.5f;
        const float r0 = ((b.x() - px0) * (c.y() - py) - (b.y() - py) * (c.x() - px0)) * inv;
        const float r1 = ((c.x() - px0) * (a.y() - py) - (c.y() - py) * (a.x() - px0)) * inv;
        const float r2 = 1.0f - r0 - r1;
        // The row's span inside all three half-planes (one sample of slack; tested below).
        float lo = 0, hi = float(x1 - x0);
        for (const auto& [r, d] : {std::pair<float, float>{r0, d0}, {r1, d1}, {r2, d2}}) {
          if (d > 0) lo = std::max(lo, -r / d - 1);
          else if (d < 0) hi = std::min(hi, r / -d + 1);
          else if (r < 0) hi = -1;
        }
        if (lo > hi) continue;
        const int xa = x0 + int(std::floor(lo)), xb = x0 + int(std::ceil(std::min(hi, float(x1 - x0))));
        for (int x = std::max(x0, xa); x <= xb; ++x) {
          const float t = float(x - x0);
          const float w0 = r0 + t * d0, w1 = r1 + t * d1, w2 = 1.0f - w0 - w1;
          if (w0 < 0 || w1 < 0 || w2 < 0) continue;
          const float z = w0 * a.z() + w1 * b.z() + w2 * c.z();
          const size_t s = size_t(y) * w_ + x;
          if (!(z > depth_[s])) continue;
          depth_[s] = z;
          Eigen::Vector3f n = w0 * sn[v[0]] + w1 * sn[v[1]] + w2 * sn[v[2]];
          const float nl = n.norm();
          const float diffuse = nl > 0 ? std::fabs(n.dot(l)) / nl : 0.0f;  // two-sided
          const float shade = amb + (1.0f - amb) * diffuse;
          const Eigen::Vector3f col = (w0 * sc[v[0]] + w1 * sc[v[1]] + w2 * sc[v[2]]) * shade;
          for (int ch = 0; ch < 3; ++ch) rgb_[3 * s + ch] = to_byte(col[ch]);
        }
      }
    }
  }

  // Depth of the nearest surface at pixel (x, y) (pixels), -inf where none.
  float depth_at(double x, double y) const {
    const int sx = int(std::floor(x * ss_)), sy = int(std::floor(y * ss_));
    if (sx < 0 || sy < 0 || sx >= w_ || sy >= h_) return -std::numeric_limits<float>::infinity();
    return depth_[size_t(sy) * w_ + sx];
  }

  // Shapes in pixel coordinates, blended with opacity `alpha`; a sample is
  // covered if its centre is inside, so the resolved image is anti-aliased.
  void fill_disc(double x, double y, double r, const Color& c, double alpha) {
    fill_shape(x - r, y - r, x + r, y + r, c, alpha,
               [&](double px, double py) { return (px - x) * (px - x) + (py - y) * (py - y) <= r * r; });
  }
  void fill_rect(double x0, double y0, double x1, double y1, const Color& c, double alpha) {
    fill_shape(x0, y0, x1, y1, c, alpha, [](double, double) { return true; });
  }
  void fill_diamond(double x, double y, double r, const Color& c, double alpha) {
    fill_shape(x - r, y - r, x + r, y + r, c, alpha,
               [&](double px, double py) { return std::fabs(px - x) + std::fabs(py - y) <= r; });
  }
  // A segment of width `width` with round caps, scanned row by row.
  void draw_segment(double x0, double y0, double x1, double y1, double width, const Color& c,
                    double alpha) {
    const double r = 0.5 * width * ss_;
    x0 *= ss_; y0 *= ss_; x1 *= ss_; y1 *= ss_;
    const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
    const int ya = std::max(0, int(std::floor(std::min(y0, y1) - r)));
    const int yb = std::min(h_ - 1, int(std::ceil(std::max(y0, y1) + r)));
    for (int sy = ya; sy <= yb; ++sy) {
      const double py = sy + 0.5;
      // The segment's x range over the rows within r of this one.
      double ta = 0, tb = 1;
      if (std::fabs(dy) > 1e-12) {
        ta = (py - r - y0) / dy;
        tb = (py + r - y0) / dy;
        if (ta > tb) std::swap(ta, tb);
        // Rows beyond an end see only that end's cap.
        if (tb < 0) ta = tb = 0;
        else if (ta > 1) ta = tb = 1;
        ta = std::max(0.0, ta);
        tb = std::min(1.0, tb);
      }
      const double xa = std::min(x0 + ta * dx, x0 + tb * dx) - r;
      const double xb = std::max(x0 + ta * dx, x0 + tb * dx) + r;
      const int sxa = std::max(0, int(std::floor(xa))), sxb = std::min(w_ - 1, int(std::ceil(xb)));
      for (int sx = sxa; sx <= sxb; ++sx) {
        const double px = sx + 0.5;
        double t = len2 > 0 ? ((px - x0) * dx + (py - y0) * dy) / len2 : 0.0;
        t = std::min(1.0, std::max(0.0, t));
        const double ex = px - (x0 + t * dx), ey = py - (y0 + t * dy);
        if (ex * ex + ey * ey <= r * r) blend(size_t(sy) * w_ + sx, c, alpha);
      }
    }
  }

  // Box-filtered down to pixels.
  Image resolve() const {
    Image img;
    img.width = w_ / ss_;
    img.height = h_ / ss_;
    img.rgb.resize(size_t(3) * img.width * img.height);
    const int n = ss_ * ss_;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        int sum[3] = {0, 0, 0};
        for (int j = 0; j < ss_; ++j) {
          const std::uint8_t* row = &rgb_[3 * (size_t(y * ss_ + j) * w_ + size_t(x) * ss_)];
          for (int i = 0; i < ss_; ++i)
            for (int ch = 0; ch < 3; ++ch) sum[ch] += row[3 * i + ch];
        }
        for (int ch = 0; ch < 3; ++ch)
          img.rgb[3 * (size_t(y) * img.width + x) + ch] = std::uint8_t((sum[ch] + n / 2) / n);
      }
    return img;
  }

 private:
  template <class Inside>
  void fill_shape(double x0, double y0, double x1, double y1, const Color& c, double alpha,
                  const Inside& inside) {
    const int sxa = std::max(0, int(std::floor(x0 * ss_))), sxb = std::min(w_ - 1, int(std::ceil(x1 * ss_)));
    const int sya = std::max(0, int(std::floor(y0 * ss_))), syb = std::min(h_ - 1, int(std::ceil(y1 * ss_)));
    for (int sy = sya; sy <= syb; ++sy)
      for (int sx = sxa; sx <= sxb; ++sx) {
        const double px = (sx + 0.5) / ss_, py = (sy + 0.5) / ss_;
        if (px >= x0 && px <= x1 && py >= y0 && py <= y1 && inside(px, py))
          blend(size_t(sy) * w_ + sx, c, alpha);
      }
  }

  void blend(size_t s, const Color& c, double alpha) {
    const float a = clamp01(alpha);
    const float src[3] = {c.r, c.g, c.b};
    for (int ch = 0; ch < 3; ++ch)
      rgb_[3 * s + ch] = to_byte(a * src[ch] + (1 - a) * (rgb_[3 * s + ch] / 255.0f));
  }

  int w_, h_, ss_;
  std::vector<std::uint8_t> rgb_;  // 3 * w_ * h_ bytes
  std::vector<float> depth_;       // w_ * h_, mesh units towards the viewer
};

void draw_mark(Canvas& canvas, double x, double y, MarkKind kind, double r, const Color& fill,
               double alpha) {
  const double o = std::max(1.0, 0.3 * r);  // outline width, pixels
  switch (kind) {
    case MarkKind::Min:
      canvas.fill_rect(x - r - o, y - r - o, x + r + o, y + r + o, kOutline, alpha);
      canvas.fill_rect(x - r, y - r, x + r, y + r, fill, alpha);
      break;
    case MarkKind::Max:
      canvas.fill_disc(x, y, r + o, kOutline, alpha);
      canvas.fill_disc(x, y, r, fill, alpha);
      break;
    case MarkKind::Saddle:
      canvas.fill_diamond(x, y, 1.2 * (r + o), kOutline, alpha);
      canvas.fill_diamond(x, y, 1.2 * r, fill, alpha);
      break;
  }
}

// ---- binary PLY writing -------------------------------------------------------
template <class T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // little-endian hosts (x86, arm64)
  out.append(b, sizeof(T));
}

}  // namespace

// ---- colours ----------------------------------------------------------------

Color parse_color(const std::string& spec) {
  if (spec == "white") return Color{1, 1, 1};
  if (spec == "black") return Color{0, 0, 0};
  if (spec == "grey" || spec == "gray") return Color{0.5f, 0.5f, 0.5f};
  unsigned r = 0, g = 0, b = 0;
  char tail = 0;
  if (spec.size() == 7 && spec[0] == '#' &&
      std::sscanf(spec.c_str() + 1, "%2x%2x%2x%c", &r, &g, &b, &tail) == 3)
    return Color{r / 255.0f, g / 255.0f, b / 255.0f};
  if (std::sscanf(spec.c_str(), "%u,%u,%u%c", &r, &g, &b, &tail) == 3 && r < 256 && g < 256 && b < 256)
    return Color{r / 255.0f, g / 255.0f, b / 255.0f};
  throw Error("bad colour '" + spec + "' (white, black, grey, #rrggbb or r,g,b)");
}

Color diverging_color(double t) {
  const Color blue{0.13f, 0.27f, 0.75f}, white{0.97f, 0.97f, 0.97f}, red{0.75f, 0.1f, 0.12f};
  if (!std::isfinite(t)) return kGrey;
  t = std::min(1.0, std::max(-1.0, t));
  return t < 0 ? lerp(white, blue, -t) : lerp(white, red, t);
}

Color pair_color(int i) {
  const double golden = 0.6180339887498949;
  const double h = std::fmod(0.03 + i * golden, 1.0);
  const double v = (i / 3) % 2 ? 0.78 : 0.95;  // alternate brightness to separate near hues
  return hsv(h, 0.85, v);
}

Color class_color(const std::string& cls) {
  if (cls == "correct") return Color{0.1f, 0.7f, 0.2f};
  if (cls == "symmetric") return Color{1.0f, 0.55f, 0.0f};
  if (cls == "mismatch") return Color{0.9f, 0.08f, 0.08f};
  return Color{0.5f, 0.5f, 0.5f};
}

Color mark_color(MarkKind kind) {
  switch (kind) {
    case MarkKind::Min: return Color{0.15f, 0.35f, 0.95f};
    case MarkKind::Max: return Color{0.92f, 0.12f, 0.12f};
    default: return Color{0.15f, 0.75f, 0.25f};
  }
}

FieldRange symmetric_range(const std::vector<double>& field, double percentile) {
  if (!(percentile >= 0 && percentile <= 100)) throw Error("percentile must be in [0, 100]");
  std::vector<double> a;
  a.reserve(field.size());
  for (double v : field)
    if (std::isfinite(v)) a.push_back(std::fabs(v));
  double q = 0;
  if (!a.empty()) {
    // Linear interpolation between order statistics.
    const double pos = percentile / 100.0 * double(a.size() - 1);
    const size_t i = size_t(std::floor(pos));
    std::nth_element(a.begin(), a.begin() + i, a.end());
    const double lo = a[i];
    double hi = lo;
    if (i + 1 < a.size()) hi = *std::min_element(a.begin() + i + 1, a.end());
    q = lo + (hi - lo) * (pos - double(i));
  }
  if (!(q > 0)) q = 1;
  return FieldRange{-q, q};
}

std::vector<Color> field_colors(const std::vector<double>& field, const FieldRange& range) {
  std::vector<Color> c(field.size());
  const double mid = 0.5 * (range.lo + range.hi), half = 0.5 * (range.hi - range.lo);
  for (size_t i = 0; i < field.size(); ++i)
    c[i] = diverging_color(half > 0 ? (field[i] - mid) / half : 0.0);
  return c;
}

// ---- camera -----------------------------------------------------------------

ViewParams parse_view(const std::string& spec) {
  ViewParams v;
  if (spec == "side") v.eye = Vec3(1, 0, 0);
  else if (spec == "other-side") v.eye = Vec3(-1, 0, 0);
  else if (spec == "front") v.eye = Vec3(0, 1, 0);
  else if (spec == "back") v.eye = Vec3(0, -1, 0);
  else if (spec == "top") { v.eye = Vec3(0, 0, 1); v.up = Vec3(0, 1, 0); }
  else if (spec == "bottom") { v.eye = Vec3(0, 0, -1); v.up = Vec3(0, 1, 0); }
  else {
    double x = 0, y = 0, z = 0;
    char tail = 0;
    if (std::sscanf(spec.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &tail) != 3 ||
        !(std::isfinite(x) && std::isfinite(y) && std::isfinite(z)) || Vec3(x, y, z).norm() == 0)
      throw Error("bad view '" + spec + "' (side, other-side, front, back, top, bottom or x,y,z)");
    v.eye = Vec3(x, y, z);
    if (std::fabs(v.eye.normalized().z()) > 0.99) v.up = Vec3(0, 1, 0);
  }
  return v;
}

Eigen::Vector3d Camera::project(const Eigen::Vector3d& p) const {
  const Vec3 d = p - center_;
  return Vec3(cx_ + scale_ * d.dot(right_), cy_ - scale_ * d.dot(up_), d.dot(eye_));
}

std::vector<Camera> fit_cameras(const std::vector<const Mesh*>& meshes,
                                const std::vector<Viewport>& viewports, const ViewParams& view,
                                double margin) {
  if (meshes.size() != viewports.size()) throw Error("fit_cameras: one viewport per mesh");
  const Vec3 eye = view.eye.normalized();
  Vec3 up = view.up - view.up.dot(eye) * eye;
  if (up.norm() < 1e-9) up = Vec3(0, 1, 0) - eye.y() * eye;
  up.normalize();
  const Vec3 right = up.cross(eye);
  std::vector<Camera> cams(meshes.size());
  double scale = std::numeric_limits<double>::infinity();
  for (size_t m = 0; m < meshes.size(); ++m) {
    Camera& c = cams[m];
    c.right_ = right;
    c.up_ = up;
    c.eye_ = eye;
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (auto vh : meshes[m]->vertices()) {
      const Vec3 p = to_eigen(meshes[m]->point(vh));
      const double q[3] = {p.dot(right), p.dot(up), p.dot(eye)};
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], q[k]);
        hi[k] = std::max(hi[k], q[k]);
      }
    }
    if (meshes[m]->n_vertices() == 0) lo[0] = lo[1] = lo[2] = hi[0] = hi[1] = hi[2] = 0;
    c.center_ = 0.5 * (lo[0] + hi[0]) * right + 0.5 * (lo[1] + hi[1]) * up + 0.5 * (lo[2] + hi[2]) * eye;
    const Viewport& vp = viewports[m];
    c.cx_ = vp.x0 + 0.5 * vp.width;
    c.cy_ = vp.y0 + 0.5 * vp.height;
    const double fw = vp.width * (1 - 2 * margin), fh = vp.height * (1 - 2 * margin);
    if (hi[0] > lo[0]) scale = std::min(scale, fw / (hi[0] - lo[0]));
    if (hi[1] > lo[1]) scale = std::min(scale, fh / (hi[1] - lo[1]));
  }
  if (!std::isfinite(scale) || !(scale > 0)) scale = 1;
  for (Camera& c : cams) c.scale_ = scale;
  return cams;
}

// ---- PNG ----------------------------------------------------------------------

std::string encode_png(const Image& image) {
#ifdef PFC_HAVE_PNG
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != size_t(3) * image.width * image.height)
    throw Error("encode_png: bad image");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) throw Error("cannot initialize libpng");
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    throw Error("cannot initialize libpng");
  }
  std::string out;
  std::vector<png_bytep> rows(image.height);
  for (int y = 0; y < image.height; ++y)
    rows[y] = const_cast<png_bytep>(image.rgb.data() + size_t(3) * image.width * y);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw Error("PNG encoding failed");
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<char*>(data), n);
      },
      [](png_structp) {});
  png_set_IHDR(png, info, png_uint_32(image.width), png_uint_32(image.height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 6);
  png_set_rows(png, info, rows.data());
  png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
#else
  (void)image;
  throw Error("built without libpng: cannot write PNG");
#endif
}

void write_png(const std::string& path, const Image& image) {
  write_file_atomic(path, encode_png(image));
}

// ---- scenes -------------------------------------------------------------------

HiddenMarks parse_hidden_marks(const std::string& name) {
  if (name == "dim") return HiddenMarks::Dim;
  if (name == "omit") return HiddenMarks::Omit;
  if (name == "show") return HiddenMarks::Show;
  throw Error("bad hidden-marks mode '" + name + "' (dim, omit or show)");
}

namespace {

void check_scene(const Scene& scene, const RenderParams& params) {
  if (params.width < 8 || params.height < 8 || params.width > 16384 || params.height > 16384)
    throw Error("image size must be between 8x8 and 16384x16384 pixels");
  if (params.supersample < 1 || params.supersample > 4) throw Error("supersample must be in 1..4");
  if (scene.meshes.empty() || scene.meshes.size() > 2) throw Error("a scene has 1 or 2 meshes");
  for (const SceneMesh& sm : scene.meshes) {
    if (!sm.mesh) throw Error("scene mesh missing");
    const int nv = int(sm.mesh->n_vertices());
    if (!sm.colors.empty() && int(sm.colors.size()) != nv)
      throw Error("colours: " + std::to_string(sm.colors.size()) + " values for " +
                  std::to_string(nv) + " vertices");
    for (const Mark& m : sm.marks)
      if (m.vertex < 0 || m.vertex >= nv)
        throw Error("marked vertex " + std::to_string(m.vertex) + " out of range [0, " +
                    std::to_string(nv) + ")");
  }
  if (!scene.links.empty() && scene.meshes.size() != 2) throw Error("links need two meshes");
  for (const Link& l : scene.links)
    if (l.a < 0 || l.b < 0 || l.a >= int(scene.meshes[0].marks.size()) ||
        l.b >= int(scene.meshes[1].marks.size()))
      throw Error("link to a mark out of range");
}

// The viewports of the meshes (side by side), the colour bar's strip, and the cameras.
struct Layout {
  std::vector<Camera> cameras;
  Viewport bar;
};

Layout layout(const Scene& scene, const RenderParams& params) {
  const double w = params.width, h = params.height;
  const double bar_w = scene.color_bar ? std::max(40.0, 0.09 * w) : 0.0;
  const double mw = (w - bar_w) / double(scene.meshes.size());
  std::vector<Viewport> vps;
  std::vector<const Mesh*> meshes;
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    vps.push_back(Viewport{i * mw, 0, mw, h});
    meshes.push_back(scene.meshes[i].mesh);
  }
  Layout l;
  l.cameras = fit_cameras(meshes, vps, params.view, params.margin);
  l.bar = Viewport{w - bar_w, 0, bar_w, h};
  return l;
}

void draw_color_bar(Canvas& canvas, const Viewport& area, const FieldRange& range,
                    const Color& background) {
  // Frame and ticks dark on a light background, light on a dark one.
  const Color ink = 0.3 * background.r + 0.6 * background.g + 0.1 * background.b > 0.5
                        ? kOutline : Color{0.85f, 0.85f, 0.85f};
  const double bw = 0.3 * area.width, x0 = area.x0 + 0.3 * area.width, x1 = x0 + bw;
  const double y0 = area.y0 + 0.1 * area.height, y1 = area.y0 + 0.9 * area.height;
  const double o = std::max(1.0, area.height / 400.0);
  canvas.fill_rect(x0 - o, y0 - o, x1 + o, y1 + o, ink, 1);
  const int steps = 256;
  for (int i = 0; i < steps; ++i) {
    const double ya = y0 + (y1 - y0) * i / steps, yb = y0 + (y1 - y0) * (i + 1) / steps;
    const double t = 1.0 - 2.0 * (i + 0.5) / steps;  // top = hi (+1), bottom = lo (-1)
    canvas.fill_rect(x0, ya, x1, yb, diverging_color(t), 1);
  }
  // Ticks: both ends, the midpoint, and 0 if inside the range.
  auto tick = [&](double y, double len) { canvas.fill_rect(x1, y - o, x1 + len, y + o, ink, 1); };
  tick(y0, 0.5 * bw);
  tick(y1, 0.5 * bw);
  tick(0.5 * (y0 + y1), 0.3 * bw);
  if (range.lo < 0 && range.hi > 0) {
    const double y = y1 - (y1 - y0) * (0 - range.lo) / (range.hi - range.lo);
    tick(y, 0.7 * bw);
  }
}

}  // namespace

Image render_scene(const Scene& scene, const RenderParams& params) {
  check_scene(scene, params);
  const Layout l = layout(scene, params);
  Canvas canvas(params.width, params.height, params.supersample, params.background);
  const Vec3 light = Vec3(-0.3, 0.45, 1.0).normalized();  // camera frame: from upper left, in front
  for (size_t i = 0; i < scene.meshes.size(); ++i)
    canvas.draw_mesh(*scene.meshes[i].mesh, scene.meshes[i].colors, l.cameras[i], light,
                     params.ambient);

  const double r = params.marker_radius > 0 ? params.marker_radius
                                            : std::max(4.0, params.height / 110.0);
  const double lw = params.line_width > 0 ? params.line_width : std::max(1.5, params.height / 400.0);
  // Where every mark lands, and whether the surface hides it (tested before anything is drawn on top).
  std::vector<std::vector<Vec3>> proj(scene.meshes.size());
  std::vector<std::vector<bool>> vis(scene.meshes.size());
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const Mesh& mesh = *scene.meshes[i].mesh;
    const double tol = params.depth_tolerance * diagonal(mesh);
    for (const Mark& m : scene.meshes[i].marks) {
      const Vec3 p = l.cameras[i].project(to_eigen(mesh.point(Mesh::VertexHandle(m.vertex))));
      proj[i].push_back(p);
      vis[i].push_back(!(canvas.depth_at(p.x(), p.y()) > p.z() + tol));
    }
  }
  for (const Link& k : scene.links) {
    const Vec3 &pa = proj[0][k.a], &pb = proj[1][k.b];
    // A line to a hidden mark stays (the pairs remain countable) but fainter.
    const bool faint = params.hidden != HiddenMarks::Show && !(vis[0][k.a] && vis[1][k.b]);
    const double alpha = faint ? std::max(0.45, params.hidden_alpha) : 1.0;
    canvas.draw_segment(pa.x(), pa.y(), pb.x(), pb.y(), lw + 1.5, kOutline, 0.5 * alpha);
    canvas.draw_segment(pa.x(), pa.y(), pb.x(), pb.y(), lw, k.color, alpha);
  }
  // Hidden marks first, so visible ones are drawn over them.
  for (int pass = 0; pass < 2; ++pass)
    for (size_t i = 0; i < scene.meshes.size(); ++i)
      for (size_t j = 0; j < scene.meshes[i].marks.size(); ++j) {
        const bool visible = vis[i][j];
        if (visible != (pass == 1)) continue;
        if (!visible && params.hidden == HiddenMarks::Omit) continue;
        const double alpha = visible || params.hidden == HiddenMarks::Show ? 1.0 : params.hidden_alpha;
        const Mark& m = scene.meshes[i].marks[j];
        draw_mark(canvas, proj[i][j].x(), proj[i][j].y(), m.kind, r, m.color, alpha);
      }
  if (scene.color_bar) draw_color_bar(canvas, l.bar, scene.bar_range, params.background);
  return canvas.resolve();
}

// ---- PLY export ---------------------------------------------------------------

void write_scene_ply(const std::string& path, const std::string& lines_path, const Scene& scene,
                     const RenderParams& params) {
  check_scene(scene, params);
  const Layout l = layout(scene, params);
  // Mesh i shifted so that its picture's centre sits where it does in the image.
  std::vector<Vec3> shift(scene.meshes.size());
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const Camera& c = l.cameras[i];
    shift[i] = (c.cx_ - l.cameras[0].cx_) / c.scale_ * c.right_ - (c.center_ - l.cameras[0].center_);
  }
  // A small sphere per mark: an icosahedron subdivided once (42 vertices, 80 faces).
  std::vector<Vec3> ico;
  std::vector<std::array<int, 3>> ico_f;
  {
    const double t = (1 + std::sqrt(5.0)) / 2;
    ico = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    ico_f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
             {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    std::vector<std::array<int, 3>> f2;
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      ico.push_back(0.5 * (ico[a] + ico[b]));
      return mid[key] = int(ico.size()) - 1;
    };
    for (const auto& f : ico_f) {
      const int a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      f2.push_back({f[0], a, c});
      f2.push_back({f[1], b, a});
      f2.push_back({f[2], c, b});
      f2.push_back({a, b, c});
    }
    ico_f = f2;
    for (Vec3& p : ico) p.normalize();
  }
  std::vector<Vec3> pts;
  std::vector<Color> cols;
  std::vector<std::array<int, 3>> faces;
  std::vector<std::vector<Vec3>> mark_pos(scene.meshes.size());
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const Mesh& mesh = *scene.meshes[i].mesh;
    const int base = int(pts.size());
    for (auto vh : mesh.vertices()) {
      pts.push_back(to_eigen(mesh.point(vh)) + shift[i]);
      cols.push_back(scene.meshes[i].colors.empty() ? kGrey : scene.meshes[i].colors[vh.idx()]);
    }
    for (auto fh : mesh.faces()) {
      std::array<int, 3> f{};
      int k = 0;
      for (auto vh : mesh.fv_range(fh)) f[k++] = base + vh.idx();
      faces.push_back(f);
    }
    const double rad = 0.008 * diagonal(mesh);
    for (const Mark& m : scene.meshes[i].marks) {
      const Vec3 c = to_eigen(mesh.point(Mesh::VertexHandle(m.vertex))) + shift[i];
      mark_pos[i].push_back(c);
      const int b = int(pts.size());
      for (const Vec3& p : ico) {
        pts.push_back(c + rad * p);
        cols.push_back(m.color);
      }
      for (const auto& f : ico_f) faces.push_back({b + f[0], b + f[1], b + f[2]});
    }
  }
  std::string out =
      "ply\nformat binary_little_endian 1.0\ncomment pfc-render scene\nelement vertex " +
      std::to_string(pts.size()) +
      "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
      "property uchar green\nproperty uchar blue\nelement face " +
      std::to_string(faces.size()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t i = 0; i < pts.size(); ++i) {
    for (int k = 0; k < 3; ++k) put(out, float(pts[i][k]));
    put(out, to_byte(cols[i].r));
    put(out, to_byte(cols[i].g));
    put(out, to_byte(cols[i].b));
  }
  for (const auto& f : faces) {
    put(out, std::uint8_t(3));
    for (int k = 0; k < 3; ++k) put(out, std::int32_t(f[k]));
  }
  write_file_atomic(path, out);
  if (lines_path.empty()) return;
  std::string lo =
      "ply\nformat binary_little_endian 1.0\ncomment pfc-render correspondences\nelement vertex " +
      std::to_string(2 * scene.links.size()) +
      "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
      "property uchar green\nproperty uchar blue\nelement edge " +
      std::to_string(scene.links.size()) +
      "\nproperty int vertex1\nproperty int vertex2\nproperty uchar red\nproperty uchar green\n"
      "property uchar blue\nend_header\n";
  for (const Link& k : scene.links)
    for (const Vec3& p : {mark_pos[0][k.a], mark_pos[1][k.b]}) {
      for (int c = 0; c < 3; ++c) put(lo, float(p[c]));
      put(lo, to_byte(k.color.r));
      put(lo, to_byte(k.color.g));
      put(lo, to_byte(k.color.b));
    }
  for (size_t i = 0; i < scene.links.size(); ++i) {
    put(lo, std::int32_t(2 * i));
    put(lo, std::int32_t(2 * i + 1));
    put(lo, to_byte(scene.links[i].color.r));
    put(lo, to_byte(scene.links[i].color.g));
    put(lo, to_byte(scene.links[i].color.b));
  }
  write_file_atomic(lines_path, lo);
}

// ---- marks from pfc files -------------------------------------------------------

std::vector<Mark> marks_from_document(const json& doc, const MeshInfo& mesh,
                                      const std::string& path, bool include_saddles) {
  const std::string format = doc.value("format", std::string());
  if (format != "pfc.critical" && format != "pfc.persistence")
    throw Error("'" + path + "': expected a pfc.critical or pfc.persistence file, found '" +
                format + "'");
  check_mesh(doc, mesh, path);
  const json& list = require(doc, format == "pfc.critical" ? "critical" : "features", path);
  if (!list.is_array()) throw Error("'" + path + "': the point list is not an array");
  std::vector<Mark> marks;
  for (const json& item : list) {
    const std::string type = require(item, "type", path).get<std::string>();
    const int vertex = require(item, "vertex", path).get<int>();
    MarkKind kind;
    if (type == "min") kind = MarkKind::Min;
    else if (type == "max") kind = MarkKind::Max;
    else if (type == "saddle") {
      if (!include_saddles) continue;
      kind = MarkKind::Saddle;
    } else {
      throw Error("'" + path + "': unknown point type '" + type + "'");
    }
    if (vertex < 0 || vertex >= mesh.n_vertices)
      throw Error("'" + path + "': vertex " + std::to_string(vertex) + " out of range");
    marks.push_back(Mark{vertex, kind, mark_color(kind)});
  }
  return marks;
}

MatchMarks marks_from_matches(const Matches& matches, const json* evaluation,
                              const std::string& evaluation_path) {
  const json* ev_pairs = nullptr;
  if (evaluation) {
    ev_pairs = &require(*evaluation, "pairs", evaluation_path);
    if (!ev_pairs->is_array() || ev_pairs->size() != matches.pairs.size())
      throw Error("'" + evaluation_path + "': " + std::to_string(ev_pairs->size()) +
                  " evaluated pairs for " + std::to_string(matches.pairs.size()) + " matches");
  }
  MatchMarks mm;
  for (size_t i = 0; i < matches.pairs.size(); ++i) {
    const Feature& fa = matches.a.features[matches.pairs[i].pair.a];
    const Feature& fb = matches.b.features[matches.pairs[i].pair.b];
    const Color c = pair_color(int(i));
    mm.a.push_back(Mark{fa.vertex, fa.type == FeatureType::Min ? MarkKind::Min : MarkKind::Max, c});
    mm.b.push_back(Mark{fb.vertex, fb.type == FeatureType::Min ? MarkKind::Min : MarkKind::Max, c});
    Link link{int(i), int(i), c};
    if (ev_pairs) {
      const json& e = (*ev_pairs)[i];
      if (require(e, "vertex_a", evaluation_path).get<int>() != fa.vertex ||
          require(e, "vertex_b", evaluation_path).get<int>() != fb.vertex)
        throw Error("'" + evaluation_path + "': pair " + std::to_string(i) +
                    " is not that of the matches file");
      link.color = class_color(require(e, "class", evaluation_path).get<std::string>());
    }
    mm.links.push_back(link);
  }
  return mm;
}

// ---- pfc-render ---------------------------------------------------------------

void add_render_options(CLI::App& app, RenderOptions& o, const std::string& default_size) {
  app.add_option("-o,--output", o.output, "PNG file; '-' = stdout (written atomically)")
      ->capture_default_str()->type_name("FILE");
  app.add_option("--size", o.size, "WxH, pixels (default " + default_size + ")")->type_name("WxH");
  app.add_option("--view", o.view,
                 "side | other-side | front | back | top | bottom | x,y,z (direction towards the\n"
                 "camera; up is +z, or +y when looking along z; TOSCA meshes are z-up)")
      ->capture_default_str()->type_name("VIEW");
  app.add_option("--background", o.background, "white | black | grey | #rrggbb | r,g,b")
      ->capture_default_str()->type_name("COLOUR");
  app.add_option("--supersample", o.params.supersample, "INT in 1..4: samples per pixel per axis")
      ->capture_default_str()->check(CLI::Range(1, 4));
  app.add_option("--margin", o.params.margin, "REAL in [0, 0.45]: border, fraction of the view")
      ->capture_default_str()->check(CLI::Range(0.0, 0.45));
  app.add_option("--marker-size", o.params.marker_radius,
                 "REAL >= 0, pixels: marker radius (0 = height / 110)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--line-width", o.params.line_width, "REAL >= 0, pixels (0 = height / 400)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--hidden", o.hidden, "marks behind the surface: dim | omit | show")
      ->capture_default_str()->type_name("MODE")->check(CLI::IsMember({"dim", "omit", "show"}));
  app.add_option("--depth-tolerance", o.params.depth_tolerance,
                 "REAL >= 0: a mark is hidden if a surface is nearer by more than this\n"
                 "fraction of the bounding-box diagonal")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--ply", o.ply,
                 "also write the scene as PLY with vertex colours (marks as small spheres);\n"
                 "matches: lines to <FILE without .ply>.lines.ply")
      ->type_name("FILE");
}

void apply_render_options(RenderOptions& o, int default_width, int default_height) {
  o.params.width = default_width;
  o.params.height = default_height;
  if (!o.size.empty()) {
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(o.size.c_str(), "%dx%d%c", &w, &h, &tail) != 2)
      throw Error("bad --size '" + o.size + "' (WxH, e.g. 1600x800)");
    o.params.width = w;
    o.params.height = h;
  }
  o.params.view = parse_view(o.view);
  o.params.background = parse_color(o.background);
  o.params.hidden = parse_hidden_marks(o.hidden);
}

Scene run_render_field(const Mesh& mesh, const std::vector<double>& values, double percentile,
                       const std::string& range) {
  Scene scene;
  scene.bar_range = symmetric_range(values, percentile);
  if (!range.empty()) {
    char tail = 0;
    if (std::sscanf(range.c_str(), "%lf,%lf%c", &scene.bar_range.lo, &scene.bar_range.hi, &tail) != 2 ||
        !(scene.bar_range.hi > scene.bar_range.lo))
      throw Error("bad --range '" + range + "' (LO,HI with LO < HI)");
  }
  scene.meshes.push_back({&mesh, field_colors(values, scene.bar_range), {}});
  scene.color_bar = true;
  return scene;
}

Scene run_render_points(const MeshFile& file, const std::string& path, const std::string& points_path,
                        bool saddles, const std::string& field) {
  const json doc = json::parse(read_file(points_path), nullptr, false);
  if (doc.is_discarded()) throw Error("'" + points_path + "': not valid JSON");
  read_document(points_path, doc.value("format", std::string()), 1);  // envelope and version checks
  Scene scene;
  SceneMesh sm{&file.mesh, {}, {}};
  sm.marks = marks_from_document(doc, mesh_info(file.mesh), points_path, saddles);
  if (!field.empty()) {
    const std::vector<double>& values = require_field(file, field, path);
    scene.bar_range = symmetric_range(values, 98);
    sm.colors = field_colors(values, scene.bar_range);
    scene.color_bar = true;
  }
  scene.meshes.push_back(std::move(sm));
  return scene;
}

Scene run_render_matches(const Matches& matches, const std::string& matches_path, const Mesh& mesh_a,
                         const Mesh& mesh_b, const std::string& evaluation_path) {
  check_mesh(matches.a.mesh, mesh_info(mesh_a), matches_path);
  check_mesh(matches.b.mesh, mesh_info(mesh_b), matches_path);
  json ev;
  if (!evaluation_path.empty()) ev = read_document(evaluation_path, "pfc.evaluation", 1);
  MatchMarks mm = marks_from_matches(matches, evaluation_path.empty() ? nullptr : &ev, evaluation_path);
  Scene scene;
  scene.meshes.push_back({&mesh_a, {}, std::move(mm.a)});
  scene.meshes.push_back({&mesh_b, {}, std::move(mm.b)});
  scene.links = std::move(mm.links);
  return scene;
}

TransferPattern transfer_pattern(const Mesh& mesh_a, int cells) {
  if (cells < 1) throw Error("transfer pattern: cells must be >= 1");
  TransferPattern p;
  p.cells = cells;
  if (mesh_a.n_vertices() == 0) return p;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (auto vh : mesh_a.vertices()) {
    const Vec3 q = to_eigen(mesh_a.point(vh));
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  p.origin = lo;
  p.longest = std::max((hi - lo).maxCoeff(), 1e-300);
  p.extent = ((hi - lo) / p.longest).cwiseMax(1e-12);
  return p;
}

std::vector<Eigen::Vector3d> transfer_coordinates(const Mesh& mesh_a, const TransferPattern& pattern) {
  std::vector<Eigen::Vector3d> u;
  u.reserve(mesh_a.n_vertices());
  for (auto vh : mesh_a.vertices()) u.push_back((to_eigen(mesh_a.point(vh)) - pattern.origin) / pattern.longest);
  return u;
}

Color pattern_color(const Eigen::Vector3d& u, const TransferPattern& pattern) {
  // Base colour: u spread over the box per axis, kept away from black.
  const Vec3 t = u.cwiseQuotient(pattern.extent).cwiseMax(0.0).cwiseMin(1.0);
  long parity = 0;
  for (int k = 0; k < 3; ++k) parity += static_cast<long>(std::floor(u[k] * pattern.cells));
  const double shade = (parity % 2 == 0) ? 1.0 : 0.55;
  return {clamp01(shade * (0.15 + 0.85 * t[0])), clamp01(shade * (0.15 + 0.85 * t[1])),
          clamp01(shade * (0.15 + 0.85 * t[2]))};
}

std::vector<Eigen::Vector3d> coordinates_through_map(const std::vector<Eigen::Vector3d>& coords_a,
                                                     const std::vector<Triangle>& faces_a,
                                                     const std::vector<SurfacePoint>& b_to_a) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(b_to_a.size());
  for (size_t j = 0; j < b_to_a.size(); ++j) {
    const SurfacePoint& sp = b_to_a[j];
    if (!has_image(sp)) {  // no image: NaN, coloured grey by run_render_transfer
      out.push_back(Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
      continue;
    }
    if (sp.face < 0 || sp.face >= static_cast<int>(faces_a.size()))
      throw Error("transfer: face " + std::to_string(sp.face) + " of vertex " + std::to_string(j) +
                  " out of range [0, " + std::to_string(faces_a.size()) + ")");
    const Triangle& f = faces_a[static_cast<size_t>(sp.face)];
    Vec3 u = Vec3::Zero();
    for (int k = 0; k < 3; ++k) {
      if (f[k] < 0 || f[k] >= static_cast<int>(coords_a.size())) throw Error("transfer: face vertex out of range");
      u += sp.bary[k] * coords_a[static_cast<size_t>(f[k])];
    }
    out.push_back(u);
  }
  return out;
}

Scene run_render_transfer(const DenseMap& map, const std::string& map_path, const Mesh& mesh_a,
                          const Mesh& mesh_b, int cells) {
  check_mesh(map.a, mesh_info(mesh_a), map_path);
  check_mesh(map.b, mesh_info(mesh_b), map_path);
  if (map.b_to_a.size() != mesh_b.n_vertices())
    throw Error(map_path + ": b_to_a has " + std::to_string(map.b_to_a.size()) + " points, mesh b " +
                std::to_string(mesh_b.n_vertices()) + " vertices");
  const TransferPattern pattern = transfer_pattern(mesh_a, cells);
  const std::vector<Vec3> ua = transfer_coordinates(mesh_a, pattern);
  const std::vector<Vec3> ub = coordinates_through_map(ua, mesh_triangles(mesh_a, map_path), map.b_to_a);
  Scene scene;
  SceneMesh a{&mesh_a, {}, {}}, b{&mesh_b, {}, {}};
  for (const Vec3& u : ua) a.colors.push_back(pattern_color(u, pattern));
  // B's vertices without an image (outside the largest component the map covers): grey.
  for (const Vec3& u : ub) b.colors.push_back(u.allFinite() ? pattern_color(u, pattern) : Color{0.5f, 0.5f, 0.5f});
  scene.meshes.push_back(std::move(a));
  scene.meshes.push_back(std::move(b));
  return scene;
}

void write_render(const Scene& scene, const RenderOptions& o, bool lines) {
  write_png(o.output, render_scene(scene, o.params));
  if (o.ply.empty()) return;
  const std::string& ply = o.ply;
  const std::string stem =
      ply.size() > 4 && ply.compare(ply.size() - 4, 4, ".ply") == 0 ? ply.substr(0, ply.size() - 4) : ply;
  write_scene_ply(ply, lines ? stem + ".lines.ply" : std::string(), scene, o.params);
}

}  // namespace pfc
