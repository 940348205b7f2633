// The camera's exposure as an image pass: motion blur by filtering, the brightness
// field (see exposure.h).
#include "render/exposure.h"

#include <algorithm>
#include <cmath>
#include <numbers>


#include "core/random.h"
#include "render/renderer.h"

namespace formica::render {

namespace {

Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

Eigen::Matrix3d KMatrix(const Intrinsics& K) {
  Eigen::Matrix3d M;
  M << K.fx(), 0, K.cx(), 0, K.fx(), K.cy(), 0, 0, 1;
  return M;
}

Eigen::Vector2d Apply(const Eigen::Matrix3d& H, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = H * Eigen::Vector3d(p.x(), p.y(), 1.0);
  return Eigen::Vector2d(q.x() / q.z(), q.y() / q.z());
}

CameraView At(const CameraView& cam, const Twist& t, double tau) {
  CameraView c = cam;
  c.X_WC = Advance(cam.X_WC, t, tau);
  return c;
}

}  // namespace

Eigen::Isometry3d Advance(const Eigen::Isometry3d& X, const Twist& t, double tau) {
  // exp of the twist (phi = w tau, rho = v tau): R = exp([phi]), translation J rho.
  const Eigen::Vector3d phi = t.w * tau, rho = t.v * tau;
  const double th = phi.norm();
  const Eigen::Matrix3d S = Skew(phi);
  double a = 0.5, b = 1.0 / 6.0;  // (1 - cos th) / th^2, (th - sin th) / th^3 near 0
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (th > 1e-6) {
    a = (1 - std::cos(th)) / (th * th);
    b = (th - std::sin(th)) / (th * th * th);
    R = Eigen::AngleAxisd(th, phi / th).toRotationMatrix();
  } else {
    R += S + 0.5 * S * S;
  }
  const Eigen::Matrix3d J = Eigen::Matrix3d::Identity() + a * S + b * S * S;
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = R * X.linear();
  out.translation() = R * X.translation() + J * rho;
  return out;
}

std::vector<double> ExposureTimes(double exposure_s, int n) {
  std::vector<double> t(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) t[static_cast<std::size_t>(k)] = -exposure_s * (k + 0.5) / n;
  return t;
}

Eigen::Matrix3d PlaneHomography(const CameraView& cam_0, const CameraView& cam_k, double plane_z) {
  // A pixel x_k of cam_k sees X = o_k + s D (D = R_k K^-1 x_k, s = (z - o_k.z) / D.z);
  // cam_0 sees it at K R_0^T (X - o_0), which is linear in x_k up to the scale 1 / s.
  const Eigen::Matrix3d R0 = cam_0.X_WC.linear() * R_CO(), Rk = cam_k.X_WC.linear() * R_CO();
  const Eigen::Vector3d o0 = cam_0.X_WC.translation(), ok = cam_k.X_WC.translation();
  const Eigen::Matrix3d M = Rk + (ok - o0) * (Eigen::Vector3d::UnitZ().transpose() * Rk) / (plane_z - ok.z());
  return KMatrix(cam_0.K) * R0.transpose() * M * KMatrix(cam_k.K).inverse();
}

CameraView WithMargin(const CameraView& cam, int margin) {
  CameraView c = cam;
  const double f = cam.K.fx();
  c.K.width = cam.K.width + 2 * margin;
  c.K.height = cam.K.height + 2 * margin;
  c.K.hfov_rad = 2 * std::atan(0.5 * c.K.width / f);
  return c;
}

BlurPlan PlanBlur(const CameraView& cam, const Twist& t, double exposure_s, double plane_z, int max_samples,
                  int max_margin) {
  BlurPlan plan;
  const double w = cam.K.width, h = cam.K.height;
  const Eigen::Vector2d corners[4] = {{0, 0}, {w, 0}, {0, h}, {w, h}};
  // The image motion: each corner's shift at the exposure's middle and start (a turn's
  // path is an arc; its chord to the start is within a few per cent of its length).
  for (double f : {0.5, 1.0}) {
    const Eigen::Matrix3d H = PlaneHomography(cam, At(cam, t, -f * exposure_s), plane_z);
    for (const Eigen::Vector2d& c : corners) {
      const Eigen::Vector2d d = Apply(H, c) - c;
      if (std::isfinite(d.norm())) plan.max_shift_px = std::max(plan.max_shift_px, d.norm() / f);
    }
  }
  const int n = std::clamp(static_cast<int>(std::ceil(plan.max_shift_px)) + 1, 2, max_samples);
  plan.margin = std::min(static_cast<int>(std::ceil(plan.max_shift_px)) + 2, max_margin);
  const CameraView framed = WithMargin(cam, plan.margin);
  for (double tau : ExposureTimes(exposure_s, n)) plan.H.push_back(PlaneHomography(framed, At(cam, t, tau), plane_z));
  return plan;
}

PixelBox TagPixels(const SceneState& state, const CameraView& cam, const Twist& t, double exposure_s,
                   double tag_size_m, double tag_thickness_m) {
  const int w = cam.K.width, h = cam.K.height;
  const CameraView start = At(cam, t, -exposure_s);
  const Eigen::Vector3d c0 = cam.X_WC.translation(), c1 = start.X_WC.translation();
  // The floor the view can cover (the camera's height times the half-diagonal's slope, twice over).
  const double reach = 2 * std::max(c0.z(), c1.z()) * std::hypot(w, h) / cam.K.fx() + tag_size_m;
  // A rotating view sweeps arcs, not chords: grow by the arcs' bulge as well as 2 px.
  const double bulge = 0.25 * (t.w.norm() * exposure_s) * std::hypot(w, h) + 2;
  PixelBox box{w, h, 0, 0};
  for (const TagPose& tag : state.tags) {
    const Eigen::Vector3d p = tag.X_WT.translation();
    if (std::hypot(p.x() - c0.x(), p.y() - c0.y()) > reach + (c1 - c0).norm()) continue;
    const double s = 0.5 * tag_size_m, half_thick = 0.5 * tag_thickness_m;
    double lo_x = 1e9, lo_y = 1e9, hi_x = -1e9, hi_y = -1e9;
    for (const CameraView* c : {&cam, &start}) {
      // The tag's box, whatever its pose (a tilted or falling tag too): a box in front of
      // the camera projects within the bounds of its corners' images.
      for (double z : {-half_thick, half_thick}) {
        for (const Eigen::Vector2d& xy : {Eigen::Vector2d(s, s), Eigen::Vector2d(-s, s), Eigen::Vector2d(-s, -s), Eigen::Vector2d(s, -s)}) {
          const auto uv = ProjectToPixel(*c, tag.X_WT * Eigen::Vector3d(xy.x(), xy.y(), z));
          if (!uv) return PixelBox{0, 0, w, h};  // at or behind the camera: blur everything
          lo_x = std::min(lo_x, uv->x()), lo_y = std::min(lo_y, uv->y());
          hi_x = std::max(hi_x, uv->x()), hi_y = std::max(hi_y, uv->y());
        }
      }
    }
    const int x0 = std::clamp(static_cast<int>(std::floor(lo_x - bulge)), 0, w);
    const int y0 = std::clamp(static_cast<int>(std::floor(lo_y - bulge)), 0, h);
    const int x1 = std::clamp(static_cast<int>(std::ceil(hi_x + bulge)), 0, w);
    const int y1 = std::clamp(static_cast<int>(std::ceil(hi_y + bulge)), 0, h);
    if (x1 <= x0 || y1 <= y0) continue;  // this tag never reaches the image
    box = PixelBox{std::min(box.x0, x0), std::min(box.y0, y0), std::max(box.x1, x1), std::max(box.y1, y1)};
  }
  if (box.x1 <= box.x0 || box.y1 <= box.y0) return PixelBox{};  // no tag: nothing to blur
  return box;
}

void BlurAlongMotion(const Image& frame, const BlurPlan& plan, int width, int height, const PixelBox& box,
                     const PixelBox& live, std::vector<float>& out) {
  out.resize(static_cast<std::size_t>(width) * height);
  const PixelBox made = Clipped(live, width, height);
  const PixelBox blurred = Intersection(box, made);
  const int fw = frame.width, fh = frame.height;
  const std::uint8_t* px = frame.pixels.data();
  const int ch = frame.channels;
  const auto at = [&](int x, int y) { return static_cast<float>(px[(static_cast<std::size_t>(y) * fw + x) * ch]); };
  // The blurred pixels' sums start at 0.
  for (int j = blurred.y0; j < blurred.y1; ++j) {
    float* row = out.data() + static_cast<std::size_t>(j) * width;
    std::fill(row + blurred.x0, row + blurred.x1, 0.0f);
  }
  // In runs of pixels along a row: their sample points first (q = H (i + 0.5, j + 0.5, 1),
  // stepped along the row, then divided and clamped in a loop the compiler vectorises),
  // then the bilinear reads; each pixel's value is formed by the same operations in the
  // same order as one expression per pixel would.
  constexpr int kRun = 64;
  double qx[kRun], qy[kRun], qz[kRun], xs[kRun], ys[kRun];
  const double x_hi = fw - 1.0, y_hi = fh - 1.0;
  for (const Eigen::Matrix3d& H : plan.H) {
    for (int j = blurred.y0; j < blurred.y1; ++j) {
      const Eigen::Vector3d dq = H.col(0);
      Eigen::Vector3d q = H * Eigen::Vector3d(blurred.x0 + 0.5, j + 0.5, 1.0);
      float* row = out.data() + static_cast<std::size_t>(j) * width;
      for (int a = blurred.x0; a < blurred.x1; a += kRun) {
        const int n = std::min(kRun, blurred.x1 - a);
        for (int k = 0; k < n; ++k, q += dq) qx[k] = q.x(), qy[k] = q.y(), qz[k] = q.z();
        // The rendered frame's continuous coordinates (pixel centres at +0.5), the edge
        // repeated beyond the margin.
        for (int k = 0; k < n; ++k) {
          xs[k] = std::clamp(qx[k] / qz[k] - 0.5, 0.0, x_hi);
          ys[k] = std::clamp(qy[k] / qz[k] - 0.5, 0.0, y_hi);
        }
        for (int k = 0; k < n; ++k) {
          const double x = xs[k], y = ys[k];
          const int x0 = std::min(static_cast<int>(x), fw - 2), y0 = std::min(static_cast<int>(y), fh - 2);
          const float ax = static_cast<float>(x - x0), ay = static_cast<float>(y - y0);
          const float top = at(x0, y0) + ax * (at(x0 + 1, y0) - at(x0, y0));
          const float bottom = at(x0, y0 + 1) + ax * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
          row[a + k] += top + ay * (bottom - top);
        }
      }
    }
  }
  const float inv = 1.0f / static_cast<float>(plan.H.size());
  for (int j = made.y0; j < made.y1; ++j) {
    float* row = out.data() + static_cast<std::size_t>(j) * width;
    // Outside the blurred box: the frame's own pixel; inside: the mean of the samples.
    const std::uint8_t* src = px + (static_cast<std::size_t>(j + plan.margin) * fw + plan.margin) * ch;
    const bool rows_box = j >= blurred.y0 && j < blurred.y1;
    const int a = rows_box ? blurred.x0 : made.x1, b = rows_box ? blurred.x1 : made.x1;
    for (int i = made.x0; i < a; ++i) row[i] = static_cast<float>(src[static_cast<std::size_t>(i) * ch]);
    for (int i = a; i < b; ++i) row[i] *= inv;
    for (int i = b; i < made.x1; ++i) row[i] = static_cast<float>(src[static_cast<std::size_t>(i) * ch]);
  }
}

PixelBox BlurReads(const BlurPlan& plan, const PixelBox& box, const PixelBox& live, int framed_width, int framed_height) {
  const PixelBox all{0, 0, framed_width, framed_height};
  // The frame's own pixels, margin pixels on.
  const int m = plan.margin;
  PixelBox reads = Clipped(PixelBox{live.x0 + m, live.y0 + m, live.x1 + m, live.y1 + m}, framed_width, framed_height);
  const PixelBox blurred = Intersection(box, live);
  if (blurred.empty()) return reads;
  // A homography keeps a box in front of the camera as a convex quadrilateral, so the
  // samples of its pixel centres lie within the images of its four corner centres.
  const double u0 = blurred.x0 + 0.5, u1 = blurred.x1 - 0.5, v0 = blurred.y0 + 0.5, v1 = blurred.y1 - 0.5;
  double lo_x = 1e300, lo_y = 1e300, hi_x = -1e300, hi_y = -1e300;
  for (const Eigen::Matrix3d& H : plan.H) {
    for (const Eigen::Vector2d& c : {Eigen::Vector2d(u0, v0), Eigen::Vector2d(u1, v0), Eigen::Vector2d(u0, v1), Eigen::Vector2d(u1, v1)}) {
      const Eigen::Vector3d q = H * Eigen::Vector3d(c.x(), c.y(), 1.0);
      if (!(q.z() > 0) || !std::isfinite(q.x() / q.z()) || !std::isfinite(q.y() / q.z())) return all;
      lo_x = std::min(lo_x, q.x() / q.z() - 0.5), hi_x = std::max(hi_x, q.x() / q.z() - 0.5);
      lo_y = std::min(lo_y, q.y() / q.z() - 0.5), hi_y = std::max(hi_y, q.y() / q.z() - 0.5);
    }
  }
  // Bilinear reads pixels floor(s) and floor(s) + 1 (the edge clamped): a pixel of slack
  // either side for the rounding of the corners' images.
  const auto lo = [](double s) { return static_cast<int>(std::floor(std::max(s, -1e9))) - 1; };
  const auto hi = [](double s) { return static_cast<int>(std::floor(std::min(s, 1e9))) + 3; };
  return Union(reads, Clipped(PixelBox{lo(lo_x), lo(lo_y), hi(hi_x), hi(hi_y)}, framed_width, framed_height));
}

int DefocusReach(double sigma_px) { return sigma_px > 0 ? static_cast<int>(std::ceil(3 * sigma_px)) : 0; }

std::vector<float> DefocusKernel(double sigma_px) {
  const int r = DefocusReach(sigma_px);
  std::vector<float> k(static_cast<std::size_t>(2 * r + 1));
  float sum = 0;
  for (int d = -r; d <= r; ++d) sum += k[static_cast<std::size_t>(d + r)] = static_cast<float>(std::exp(-0.5 * d * d / (sigma_px * sigma_px)));
  for (float& v : k) v /= sum;
  return k;
}

void Defocus(std::vector<float>& grey, int width, int height, double sigma_px, const PixelBox& box,
             std::vector<float>& scratch) {
  if (sigma_px <= 0 || box.empty()) return;
  const std::vector<float> k = DefocusKernel(sigma_px);
  const int r = static_cast<int>(k.size() / 2);
  // Each output pixel is the sum over d = -r..r, in that order, of k[d] times its
  // neighbour d away (the image's edge repeated). The loops run d outside and the pixels
  // inside, so each pixel's sum is formed in the same order (the same bits) while
  // neighbouring pixels are summed side by side.
  // Rows first, over the box grown by the kernel's reach in y (the columns' pass reads them).
  const int y0 = std::max(0, box.y0 - r), y1 = std::min(height, box.y1 + r);
  const int bw = box.x1 - box.x0;
  const std::size_t rows_size = static_cast<std::size_t>(bw) * static_cast<std::size_t>(y1 - y0);
  scratch.assign(rows_size + static_cast<std::size_t>(bw), 0.0f);  // the row sums, then one row of column sums
  for (int j = y0; j < y1; ++j) {
    const float* __restrict row = grey.data() + static_cast<std::size_t>(j) * width;
    float* __restrict o = scratch.data() + static_cast<std::size_t>(j - y0) * bw - box.x0;  // o[i], i in the box
    for (int d = -r; d <= r; ++d) {
      const float kd = k[static_cast<std::size_t>(d + r)];
      // Pixels whose neighbour i + d lies in the row: [lo, hi); left of it the first
      // pixel repeats, right of it the last.
      const int lo = std::clamp(-d, box.x0, box.x1), hi = std::clamp(width - d, lo, box.x1);
      for (int i = box.x0; i < lo; ++i) o[i] += kd * row[0];
      for (int i = lo; i < hi; ++i) o[i] += kd * row[i + d];
      for (int i = hi; i < box.x1; ++i) o[i] += kd * row[width - 1];
    }
  }
  // Columns, from the row pass (rows outside it, beyond the image, repeat the edge).
  float* __restrict acc = scratch.data() + rows_size;
  for (int j = box.y0; j < box.y1; ++j) {
    std::fill(acc, acc + bw, 0.0f);
    for (int d = -r; d <= r; ++d) {
      const float kd = k[static_cast<std::size_t>(d + r)];
      const float* __restrict src = scratch.data() + static_cast<std::size_t>(std::clamp(j + d, y0, y1 - 1) - y0) * bw;
      for (int i = 0; i < bw; ++i) acc[i] += kd * src[i];
    }
    std::copy(acc, acc + bw, grey.data() + static_cast<std::size_t>(j) * width + box.x0);
  }
}

BrightnessField::BrightnessField(double amplitude, double scale_m, std::uint64_t seed) : amplitude_(amplitude) {
  Rng rng(seed);
  for (int k = 0; k < 32; ++k) {
    const double kx = rng.Normal() / scale_m, ky = rng.Normal() / scale_m;
    modes_.emplace_back(kx, ky, rng.Uniform(0, 2 * std::numbers::pi));
  }
}

double BrightnessField::Gain(double x_m, double y_m) const {
  double f = 0;
  for (const Eigen::Vector3d& m : modes_) f += std::cos(m.x() * x_m + m.y() * y_m + m.z());
  f *= std::sqrt(2.0 / static_cast<double>(modes_.size()));
  return std::max(0.0, 1.0 + amplitude_ * f);
}

void ApplyGain(const BrightnessField& field, const CameraView& cam, std::vector<float>& grey) {
  ApplyGain(field, cam, grey, PixelBox{0, 0, cam.K.width, cam.K.height});
}

void ApplyGain(const BrightnessField& field, const CameraView& cam, std::vector<float>& grey, const PixelBox& live) {
  const int w = cam.K.width, h = cam.K.height;
  const PixelBox box = Clipped(live, w, h);
  double g[4];  // at the corners (0,0), (w,0), (0,h), (w,h)
  const Eigen::Vector2d corners[4] = {{0, 0}, {double(w), 0}, {0, double(h)}, {double(w), double(h)}};
  for (int c = 0; c < 4; ++c) {
    const auto p = PixelToFloor(cam, corners[c]);
    g[c] = p ? field.Gain(p->x(), p->y()) : 1.0;
  }
  for (int j = box.y0; j < box.y1; ++j) {
    const double t = (j + 0.5) / h;
    const double left = g[0] + t * (g[2] - g[0]), right = g[1] + t * (g[3] - g[1]);
    for (int i = box.x0; i < box.x1; ++i) {
      const double s = (i + 0.5) / w;
      grey[static_cast<std::size_t>(j) * w + i] *= static_cast<float>(left + s * (right - left));
    }
  }
}

void ExposeFrame(Renderer& renderer, const SceneState& state, const CameraView& cam, const Twist& t,
                 const ExposureOptions& o, Image& out, ExposureScratch& work) {
  ExposeFrame(renderer, state, cam, t, o, TagPixels(state, cam, t, o.exposure_s, o.tag_size_m, o.tag_thickness_m), out, work);
}

void ExposeFrame(Renderer& renderer, const SceneState& state, const CameraView& cam, const Twist& t,
                 const ExposureOptions& o, const PixelBox& tag_box, Image& out, ExposureScratch& work) {
  const int w = cam.K.width, h = cam.K.height;
  const PixelBox all{0, 0, w, h};
  // The pixels made, and those the defocus reads to make them: the blurred image over
  // its reach round the tags' pixels among them.
  const PixelBox live = o.region ? Clipped(*o.region, w, h) : all;
  if (live.empty()) return;
  const PixelBox tags_live = Intersection(tag_box, live);
  const PixelBox filtered =
      o.defocus_px > 0 && !tags_live.empty() ? Union(live, Clipped(Grown(tags_live, DefocusReach(o.defocus_px)), w, h)) : live;
  Image& frame = work.rendered;
  std::vector<float>& grey = work.grey;
  if (o.exposure_s > 0) {
    const BlurPlan plan = PlanBlur(cam, t, o.exposure_s, o.plane_z);
    const CameraView framed = WithMargin(cam, plan.margin);
    renderer.Render(state, framed, frame, 1, BlurReads(plan, tag_box, filtered, framed.K.width, framed.K.height));
    BlurAlongMotion(frame, plan, w, h, tag_box, filtered, grey);
  } else {
    renderer.Render(state, cam, frame, 1, filtered);
    grey.resize(static_cast<std::size_t>(w) * h);
    for (int j = filtered.y0; j < filtered.y1; ++j) {
      const std::size_t row = static_cast<std::size_t>(j) * w;
      std::copy(frame.pixels.begin() + static_cast<std::ptrdiff_t>(row + filtered.x0),
                frame.pixels.begin() + static_cast<std::ptrdiff_t>(row + filtered.x1),
                grey.begin() + static_cast<std::ptrdiff_t>(row + filtered.x0));
    }
  }
  if (o.defocus_px > 0) {
    // Over the tags' pixels only: defocus shows in a decode only where a tag's black
    // lies beyond its white margin (0.5 cm, 7 px at 0.2 m) and 2 px, past 2 sd of a
    // 4.5 px spread (under 3% of the contrast is lost there).
    Defocus(grey, w, h, o.defocus_px, tags_live, work.rows);
  }
  if (o.light) ApplyGain(*o.light, cam, grey, live);
  if (out.width != w || out.height != h || out.channels != 1) out = Image(w, h, 1);
  AddNoiseAndRound(grey, w, o.noise_sigma, o.shot_sigma, o.noise_seed, live, out.pixels.data());
}

namespace internal {

double PixelNormalAfter(std::uint64_t seed, std::uint64_t p, std::uint64_t r) {
  // Rng::Normal's ziggurat (core/random.h), its words from the pixel's own counter; `r`,
  // the first, fell outside its layer's rectangle. Its loop is written out again rather
  // than shared through a template taking the words' source: Rng::Normal built that way
  // cost the grid 16% per evaluation (grid_distributions --time 2000, 0.397 against
  // 0.342 ms, full builds).
  using formica::internal::kZigguratR;
  const formica::internal::ZigguratTables& z = formica::internal::Ziggurat();
  std::uint64_t more = 0, k = 0;  // the further words' stream, made when first needed
  const auto next = [&] {
    if (k == 0) more = DeriveSeed(seed, p);
    return Mix64(more + k++ * kGamma);
  };
  const auto uniform = [&] { return static_cast<double>(next() >> 11) * 0x1.0p-53; };
  for (bool first = true;; first = false) {
    const auto [layer, negative, mag, x] = formica::internal::ReadZigguratWord(r, z);
    if (!first && mag < z.k[layer]) return x;  // inside the layer's rectangle
    if (layer == 0) {
      for (;;) {  // the tail beyond R
        const double xx = -std::log1p(-uniform()) / kZigguratR;
        const double yy = -std::log1p(-uniform());
        if (yy + yy > xx * xx) return negative ? -(kZigguratR + xx) : kZigguratR + xx;
      }
    }
    if ((z.f[layer - 1] - z.f[layer]) * uniform() + z.f[layer] < std::exp(-0.5 * x * x)) return x;  // the wedge
    r = next();
  }
}

}  // namespace internal

void AddNoiseAndRound(const std::vector<float>& work, int width, double noise_sigma, double shot_sigma,
                      std::uint64_t seed, const PixelBox& region, std::uint8_t* out) {
  const double read2 = noise_sigma * noise_sigma, shot2 = shot_sigma * shot_sigma / 255.0;
  const bool noisy = read2 > 0 || shot2 > 0;
  const int rows = width > 0 ? static_cast<int>(work.size() / static_cast<std::size_t>(width)) : 0;
  const PixelBox box = Clipped(region, width, rows);
  for (int j = box.y0; j < box.y1; ++j) {
    const std::size_t row = static_cast<std::size_t>(j) * width;
    if (!noisy) {
      for (std::size_t p = row + box.x0; p < row + box.x1; ++p) out[p] = RoundToGrey(work[p]);
      continue;
    }
    for (std::size_t p = row + box.x0; p < row + box.x1; ++p) {
      const double v = work[p];
      out[p] = RoundToGrey(v + PixelNormal(seed, p) * std::sqrt(read2 + shot2 * std::clamp(v, 0.0, 255.0)));
    }
  }
}

}  // namespace formica::render
