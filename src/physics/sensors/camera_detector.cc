// The camera detector: render, image noise, decode, match (see camera_detector.h).
#include "physics/sensors/camera_detector.h"

#include <limits>
#include <algorithm>
#include <chrono>
#include <cmath>

#include <btBulletDynamicsCommon.h>

#include "physics/frames.h"
#include "physics/metrics.h"
#include "physics/physics_world.h"
#include "physics/render_scene.h"
#include "physics/sensors/footprint.h"
#include "render/exposure.h"
#include "render/renderer.h"
#include "vision/tag_detector.h"
#include "physics/physics_keys.h"

namespace formica::physics {

render::CameraView DownCameraView(const PhysicsSpec& spec, const PhysicsWorld& world, int i) {
  render::CameraView cam;
  cam.X_WC = world.CameraPose(i);
  cam.K = render::Intrinsics{spec.camera_width, spec.camera_height, spec.camera_hfov_rad, 0.01, 50};
  return cam;
}

CameraDetector::CameraDetector(const PhysicsSpec& spec, const RobotPlan& plan, const render::SceneDesc& scene,
                               const PhysicsWorld& world, const FootprintGeometry& view, std::uint64_t behaviour_seed,
                               PhysicsMetrics& metrics)
    : spec_(spec), plan_(plan), world_(world), view_(view), metrics_(metrics) {
  camera_every_ = static_cast<int>(std::lround(spec_.control_rate_hz / spec_.camera_rate_hz));
  // With gating, a noisy frame's decoder is shown the tags' pixels and its context only
  // (the floor's noise elsewhere is most of its work and holds no tag). A noise-free
  // floor is flat, which the threshold already skips, and the grey mask's own edge
  // would cost more than it saves (paper-physics-camera: 0.46 s against 0.39 s of
  // decoding per evaluation).
  masked_decode_ = spec_.camera_gating && (spec_.camera_noise_sigma > 0 || spec_.camera_shot_sigma > 0);
  image_seed_ = DeriveSeed(behaviour_seed, StreamTag::kImage);
  renderer_ = std::make_unique<render::Renderer>(scene);
  vision::DetectorOptions options;
  options.decimate = spec_.camera_decimate;
  tag_detector_ = std::make_unique<vision::TagDetector>(options);
  if (spec_.camera_light_amplitude > 0) {
    light_ = std::make_unique<render::BrightnessField>(spec_.camera_light_amplitude, spec_.camera_light_scale_m,
                                                       static_cast<std::uint64_t>(spec_.camera_light_seed));
  }
}

CameraDetector::~CameraDetector() = default;

bool CameraDetector::SeesPass(Rng& draws) {
  (void)draws;
  return false;
}

bool CameraDetector::Senses(int k, bool pass_sees) const {
  (void)pass_sees;
  return std::find(decoded_.begin(), decoded_.end(), k) != decoded_.end();
}

void CameraDetector::Measure(int i, int k, std::vector<Sighting>& seen) const {
  (void)i;
  for (const Sighting& m : measured_) {
    if (m.tag == k) seen.push_back(m);
  }
}

bool CameraDetector::WholeInView(int i, int k) const {
  const render::CameraView cam = DownCameraView(spec_, world_, i);
  const Eigen::Isometry3d X_WT = FromBt(world_.tags()[static_cast<std::size_t>(k)].body->getWorldTransform());
  // The black square (8 of the image's 10 cells) is what the detector must see whole.
  const double h = 0.4 * spec_.tag.size_m, z = 0.5 * spec_.tag.thickness_m;
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(h, h, z), Eigen::Vector3d(-h, h, z), Eigen::Vector3d(-h, -h, z), Eigen::Vector3d(h, -h, z)}) {
    const auto uv = render::ProjectToPixel(cam, X_WT * c);
    if (!uv || uv->x() < 0 || uv->y() < 0 || uv->x() >= cam.K.width || uv->y() >= cam.K.height) return false;
  }
  return true;
}

void CameraDetector::Expose(int i, long period, const render::CameraView& cam, const render::SceneState& state,
                            const render::Twist& twist, const render::PixelBox& tag_box,
                            const render::PixelBox& decode_box) {
  render::ExposureOptions o;
  o.exposure_s = spec_.camera_exposure_s;
  o.plane_z = spec_.tag.thickness_m;
  o.tag_size_m = spec_.tag.size_m;
  o.tag_thickness_m = spec_.tag.thickness_m;
  o.noise_sigma = spec_.camera_noise_sigma;
  o.shot_sigma = spec_.camera_shot_sigma;
  o.defocus_px = spec_.camera_defocus_px;
  o.light = light_.get();
  o.noise_seed = NoiseSeed(i, period);
  o.region = DecodedRegion(cam, decode_box);
  render::ExposeFrame(*renderer_, state, cam, twist, o, tag_box, frame_, exposure_);
}

std::uint64_t CameraDetector::NoiseSeed(int i, long period) const {
  // One seed per robot and frame, and a draw per pixel (render::PixelNormal), so
  // skipping a frame (gating) or a pixel moves no other draw.
  return DeriveSeed(DeriveSeed(image_seed_, static_cast<std::uint64_t>(i)), static_cast<std::uint64_t>(period));
}

std::optional<render::PixelBox> CameraDetector::DecodedRegion(const render::CameraView& cam,
                                                              const render::PixelBox& tag_box) const {
  // With a masked decode, only the pixels the decoder will read (the tags' and their
  // context, below) are rendered, filtered and given noise: each pixel's value and noise draw are
  // its own, so they get the values a whole image's pass would.
  if (!masked_decode_) return std::nullopt;
  const auto [x0, y0, x1, y1] = tag_detector_->ContextOf({tag_box.x0, tag_box.y0, tag_box.x1, tag_box.y1}, cam.K.width,
                                                         cam.K.height);
  return render::PixelBox{x0, y0, x1, y1};
}

int CameraDetector::MatchTag(int id, Vec2 p_W) const {
  // The tag whose image the detector decoded: of those printed with `id`, the one
  // lying nearest the decoded position (ids repeat only beyond 587 tags).
  const std::vector<PhysicsTag>& tags = world_.tags();
  int best = -1;
  double best_d = 0.15;  // a decoded position is never this far from its tag
  for (std::size_t k = static_cast<std::size_t>(id); k < tags.size(); k += kTag36h11Ids) {  // TagId(k) == id
    const btVector3& o = tags[k].body->getWorldTransform().getOrigin();
    const double d = (Vec2(o.x(), o.y()) - p_W).norm();
    if (d < best_d) best_d = d, best = static_cast<int>(k);
  }
  return best;
}

bool CameraDetector::NothingNew(int i, const std::vector<int>& known) const {
  // The tags whose sensing the frame could change: those wholly in view with whole tags
  // (the decoder reports no other), else those in the footprint (TagSensing asks of no
  // other). Each already sensed in its pass: decoding them again changes nothing.
  auto is_known = [&](int k) { return std::find(known.begin(), known.end(), k) != known.end(); };
  if (spec_.camera_whole_tags) return std::all_of(whole_.begin(), whole_.end(), is_known);
  const std::vector<int> in_view = view_.TagsInFootprint(i);
  return std::all_of(in_view.begin(), in_view.end(), is_known);
}

void CameraDetector::Take(int i, long period, const std::vector<int>& known) {
  decoded_.clear();
  measured_.clear();
  if (spec_.camera_gating && !view_.MayBeInView(i)) {
    ++metrics_.frames_gated;
    return;
  }
  using Clock = std::chrono::steady_clock;
  const bool timing = times_ != nullptr;
  const auto t0 = timing ? Clock::now() : Clock::time_point{};
  const render::CameraView cam = DownCameraView(spec_, world_, i);
  const Eigen::Isometry3d& X_WC = cam.X_WC;
  // The chassis' true twist moves the camera during the exposure (blur per pixel along
  // the path of the floor point it sees, the tags' top plane).
  render::Twist twist;
  if (spec_.camera_exposure_s > 0) world_.ChassisTwist(i, twist.w, twist.v);
  const render::SceneState state = world_.Snapshot();
  // The pixels any tag can cover during the exposure: none, and the image holds no tag to
  // decode (the footprint's test above is coarser: its bounds, grown).
  const render::PixelBox tag_box =
      render::TagPixels(state, cam, twist, spec_.camera_exposure_s, spec_.tag.size_m, spec_.tag.thickness_m);
  // With whole tags only: the tags the decoder may report (their black square wholly in
  // the image; a tag so placed has its centre in the footprint) and their pixels, the only
  // ones it needs; none, and the frame has nothing to decode.
  render::PixelBox decode_box = tag_box;
  if (spec_.camera_whole_tags && !tag_box.empty()) {
    whole_.clear();
    render::SceneState whole_state;
    for (int k : view_.TagsInFootprint(i)) {
      if (!WholeInView(i, k)) continue;
      whole_.push_back(k);
      whole_state.tags.push_back(state.tags[static_cast<std::size_t>(k)]);
    }
    decode_box = whole_.empty() ? render::PixelBox{}
                                : render::TagPixels(whole_state, cam, twist, spec_.camera_exposure_s, spec_.tag.size_m,
                                                    spec_.tag.thickness_m);
  }
  if (((spec_.camera_gating || spec_.camera_whole_tags) && decode_box.empty()) ||
      (spec_.camera_gating && NothingNew(i, known))) {
    ++metrics_.frames_gated;
    if (timing) times_->render_s += std::chrono::duration<double>(Clock::now() - t0).count();
    return;
  }
  const bool exposed =
      spec_.camera_exposure_s > 0 || light_ || spec_.camera_shot_sigma > 0 || spec_.camera_defocus_px > 0;
  const render::PixelBox decoded =
      DecodedRegion(cam, decode_box).value_or(render::PixelBox{0, 0, cam.K.width, cam.K.height});
  if (exposed) {
    Expose(i, period, cam, state, twist, tag_box, decode_box);
  } else {
    renderer_->Render(state, cam, frame_, 1, decoded);
  }
  ++metrics_.frames_rendered;
  if (!exposed && spec_.camera_noise_sigma > 0) {
    std::vector<float>& grey = exposure_.grey;
    grey.assign(frame_.pixels.begin(), frame_.pixels.end());
    render::AddNoiseAndRound(grey, frame_.width, spec_.camera_noise_sigma, 0.0, NoiseSeed(i, period), decoded,
                             frame_.pixels.data());
  }
  const auto t1 = timing ? Clock::now() : Clock::time_point{};
  const vision::PinholeIntrinsics K{cam.K.fx(), cam.K.fx(), cam.K.cx(), cam.K.cy()};
  // The tag's black square is 8 of its image's 10 cells across (tag36h11).
  const std::vector<vision::Detection> found =
      masked_decode_
          ? tag_detector_->Detect(frame_.pixels.data(), frame_.width, frame_.height, frame_.width, K, 0.8 * spec_.tag.size_m,
                                  {decode_box.x0, decode_box.y0, decode_box.x1, decode_box.y1})
          : tag_detector_->Detect(frame_.pixels.data(), frame_.width, frame_.height, frame_.width, K, 0.8 * spec_.tag.size_m);
  for (const vision::Detection& d : found) {
    const Eigen::Vector3d p_C = render::R_CO() * d.p_OT;
    const Eigen::Vector3d p_W = X_WC * p_C;
    const int k = MatchTag(d.id, Vec2(p_W.x(), p_W.y()));
    // With whole tags only, a tag the image's edge cuts is not decoded (nor counted, nor
    // is a decode matching no tag wholly in view).
    if (spec_.camera_whole_tags && std::find(whole_.begin(), whole_.end(), k) == whole_.end()) continue;
    ++metrics_.tags_decoded;
    if (k < 0 || !world_.tags()[static_cast<std::size_t>(k)].available) {
      ++metrics_.decoded_unusable;  // a carried or delivered tag, or (never seen) a false positive
      continue;
    }
    // Where the robot measures it: through its camera's mount, never the ground truth.
    const Eigen::Vector3d p_R = plan_.X_RCamera * p_C;
    decoded_.push_back(k);
    measured_.push_back({k, Vec2(p_R.x(), p_R.y())});
  }
  if (timing) {
    const auto t2 = Clock::now();
    times_->render_s += std::chrono::duration<double>(t1 - t0).count();
    times_->detect_s += std::chrono::duration<double>(t2 - t1).count();
  }
}

void DeclareCameraKeys(PhysicsSchema& s) {
  s.Integer("sensing.camera.width", &PhysicsSpec::camera_width, "px", 2, 8192, "down camera image width");
  s.Integer("sensing.camera.height", &PhysicsSpec::camera_height, "px", 2, 8192, "down camera image height");
  s.Number("sensing.camera.hfov_deg", &PhysicsSpec::camera_hfov_rad, "deg", Interval::Closed(1, 170),
           "horizontal field of view of the down camera", kDegree);
  s.Number("sensing.camera.rate_hz", &PhysicsSpec::camera_rate_hz, "Hz", Interval::Closed(0.1, 1000),
           "camera frames per second (camera detector); must divide robot.control_rate_hz");
  s.Number("sensing.camera.decimate", &PhysicsSpec::camera_decimate, "", Interval::Closed(1, 8),
           "the tag detector's quad decimation (1 finds smaller tags, 2 is faster)");
  s.Number("sensing.camera.noise_sigma", &PhysicsSpec::camera_noise_sigma, "grey levels", Interval::Closed(0, 255),
           "sd of Gaussian noise added to each pixel of each frame");
  s.Number("sensing.camera.exposure_s", &PhysicsSpec::camera_exposure_s, "s", Interval::Closed(0, 0.5),
           "exposure time, ending at the frame's instant: the frame is blurred along the floor's image motion from the "
           "robot's true velocity (0: no blur)");
  s.Number("sensing.camera.defocus_px", &PhysicsSpec::camera_defocus_px, "px", Interval::Closed(0, 20),
           "defocus: the lens's Gaussian point spread (its sd) where tags lie in the image (0: sharp)");
  s.Number("sensing.camera.shot_sigma", &PhysicsSpec::camera_shot_sigma, "grey levels", Interval::Closed(0, 255),
           "shot noise: sd at white (255), growing as the square root of the grey level, with "
           "sensing.camera.noise_sigma added in quadrature");
  s.Number("sensing.camera.light_amplitude", &PhysicsSpec::camera_light_amplitude, "", Interval::Closed(0, 1),
           "sd of the relative gain of a smooth seeded brightness field over the floor (light falloff, exposure and "
           "gain; 0: uniform)");
  s.Number("sensing.camera.light_scale_m", &PhysicsSpec::camera_light_scale_m, "m", Interval::Closed(0.01, 1000),
           "length scale of the brightness field");
  s.Integer("sensing.camera.light_seed", &PhysicsSpec::camera_light_seed, "", 0, std::numeric_limits<long long>::max(),
            "seed of the brightness field (one field per world)");
  s.Boolean("sensing.camera.gating", &PhysicsSpec::camera_gating,
            "skip rendering and detection of frames in which no tag can be in view, or no tag not already sensed in its "
            "pass (results are identical but for the frame and decode counts)");
  s.Boolean("sensing.camera.whole_tags", &PhysicsSpec::camera_whole_tags,
            "decode a tag only when its black square lies wholly inside the image: frames with no such tag are skipped "
            "and the decoder reads only those tags' pixels (false: a decode of a tag the image's edge cuts counts too, "
            "the reference); needs sensing.detector: camera");
}

}  // namespace formica::physics
