#include "physics/render_scene.h"

#include <filesystem>
#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.h"
#include "render/image.h"
#include "render/mesh.h"
#include "physics/physics_keys.h"

namespace formica::physics {
namespace {

render::MeshData MeshOf(const Shape& shape) {
  switch (shape.kind) {
    case Shape::Kind::kBox: return render::MakeBox(shape.box_size);
    case Shape::Kind::kCylinder: return render::MakeCylinder(shape.radius, shape.length);
    case Shape::Kind::kSphere: return render::MakeSphere(shape.radius);
    case Shape::Kind::kMesh: return render::LoadMesh(shape.mesh_file, shape.mesh_scale);
  }
  return {};
}

// A smooth tileable value noise in [0, 1]: a hash at lattice points, interpolated.
double Lattice(int x, int y, int period, std::uint32_t salt) {
  x = ((x % period) + period) % period;
  y = ((y % period) + period) % period;
  std::uint32_t h = static_cast<std::uint32_t>(x) * 73856093u ^ static_cast<std::uint32_t>(y) * 19349663u ^ salt * 83492791u;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return (h & 0xffffu) / 65535.0;
}

double ValueNoise(double x, double y, int period, std::uint32_t salt) {
  const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
  const double fx = x - x0, fy = y - y0;
  const double sx = fx * fx * (3 - 2 * fx), sy = fy * fy * (3 - 2 * fy);
  const double a = Lattice(x0, y0, period, salt), b = Lattice(x0 + 1, y0, period, salt);
  const double c = Lattice(x0, y0 + 1, period, salt), d = Lattice(x0 + 1, y0 + 1, period, salt);
  return (a + (b - a) * sx) + ((c + (d - c) * sx) - (a + (b - a) * sx)) * sy;
}

}  // namespace

int TagId(int k) { return k % kTag36h11Ids; }

render::Image ConcreteTexture(int size) {
  render::Image image(size, size, 3);
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      double v = 0, amp = 0.5, total = 0;
      for (int octave = 0; octave < 5; ++octave) {
        const int period = 4 << octave;
        const double scale = static_cast<double>(period) / size;
        v += amp * ValueNoise(x * scale, y * scale, period, static_cast<std::uint32_t>(octave + 1));
        total += amp;
        amp *= 0.55;
      }
      v /= total;
      const double grey = 0.78 + 0.35 * (v - 0.5);  // multiplies the floor colour
      const auto g = static_cast<std::uint8_t>(std::clamp(grey, 0.0, 1.0) * 255.0 + 0.5);
      std::uint8_t* p = image.row(y) + 3 * x;
      p[0] = p[1] = p[2] = g;
    }
  }
  return image;
}

std::shared_ptr<const render::SceneDesc> MakeRenderScene(const WorldSpec& world, const PhysicsSpec& spec,
                                                         const RobotModel& model, const RobotPlan& plan) {
  auto scene = std::make_shared<render::SceneDesc>();
  scene->arena_size_m = world.arena.size_m;
  scene->fence_height_m = spec.fence_height_m;
  scene->fence_thickness_m = 0.1;  // as the physics world's fence
  scene->nest = world.arena.CellToWorld(world.arena.nest);
  scene->nest_radius_m = spec.nest_radius_m;
  scene->tag_size_m = spec.tag.size_m;
  scene->tag_thickness_m = spec.tag.thickness_m;
  scene->floor.texture_tile_m = spec.floor_tile_m;
  if (spec.textured_floor) {
    if (spec.floor_texture.empty()) {
      scene->floor.texture = ConcreteTexture();
    } else {
      try {
        scene->floor.texture = render::ReadPng(spec.floor_texture);
      } catch (const ConfigError& e) {
        throw ConfigError(spec.floor_texture_location, "render.floor_texture", e.what());
      }
    }
  }

  // Each visual in the frame of its Bullet body: X_BP = (X_RG X_GB)^-1 X_RL X_LS.
  double bound = 0;
  std::map<std::string, const Link*> link_of;
  for (const Link& l : model.links) link_of.emplace(l.name, &l);
  const std::map<std::string, Eigen::Isometry3d> X_R = model.LinkPoses();
  for (const BodyPlan& body : plan.bodies) {
    const Eigen::Isometry3d X_RB = body.X_RG * body.X_GB;
    const Eigen::Isometry3d X_BR = X_RB.inverse();
    render::BodyVisual visual;
    for (const std::string& name : body.merged) {
      const auto found = link_of.find(name);
      if (found == link_of.end()) continue;
      const Link* link = found->second;
      const Eigen::Isometry3d X_RL = X_R.at(name);
      for (std::size_t k = 0; k < link->visuals.size(); ++k) {
        const Visual& v = link->visuals[k];
        render::MeshData mesh;
        try {
          mesh = MeshOf(v.shape);
        } catch (const ConfigError& e) {
          // Named by the URDF's element, with the mesh file's own problem.
          throw ConfigError(model.file + ":" + std::to_string(v.shape.line),
                            "link[" + name + "]/visual[" + std::to_string(k) + "]/geometry/mesh",
                            "mesh '" + v.shape.mesh_file + "': " + e.message());
        }
        render::Part part;
        part.X_BP = X_BR * X_RL * v.shape.X_LS;
        part.rgba = v.rgba.cast<float>();
        if (v.material.empty() && mesh.has_colour) part.rgba = mesh.colour;
        if (!v.texture_file.empty()) {
          scene->textures.push_back(render::ReadPng(v.texture_file));
          part.texture = static_cast<int>(scene->textures.size()) - 1;
        }
        // The robot's bound: about the root body's origin, with every body at rest.
        const Eigen::Isometry3d X_B0P = (plan.bodies[0].X_RG * plan.bodies[0].X_GB).inverse() * X_RB * part.X_BP;
        const Eigen::Vector3f lo = mesh.min(), hi = mesh.max();
        const Eigen::Vector3d centre = X_B0P * (0.5 * (lo + hi)).cast<double>();
        bound = std::max(bound, centre.norm() + 0.5 * static_cast<double>((hi - lo).norm()));
        scene->meshes.push_back(std::move(mesh));
        part.mesh = static_cast<int>(scene->meshes.size()) - 1;
        visual.parts.push_back(part);
      }
    }
    scene->robot.push_back(std::move(visual));
  }
  scene->robot_bound_radius_m = bound + 0.05;  // margin for wheel and caster motion
  return scene;
}

void DeclareRenderKeys(PhysicsSchema& s) {
  s.Choice("render.floor", &PhysicsSpec::textured_floor, {{"plain", false}, {"textured", true}},
           "plain (one colour) or textured (much costlier to render and to detect on)");
  s.Custom({"render.floor_texture", KeyType::kPath, "", {}, {}, "built-in", {},
            "PNG tiled over a textured floor, relative to the world file (default: a generated concrete-like texture); "
            "sets render.floor: textured"},
           [](const ConfigNode& n, PhysicsSpec& p) {
             std::filesystem::path path = n.AsString();
             if (path.is_relative()) path = std::filesystem::path(n.file()).parent_path() / path;
             p.floor_texture = path.lexically_normal().string();
             p.floor_texture_location = n.Location();
             if (!std::filesystem::is_regular_file(p.floor_texture)) {
               n.Fail("floor texture '" + p.floor_texture + "' does not exist");
             }
             p.textured_floor = true;
           });
  s.Number("render.floor_tile_m", &PhysicsSpec::floor_tile_m, "m", Interval::Closed(0.01, 1000),
           "floor length one copy of the floor texture covers");
}

}  // namespace formica::physics
