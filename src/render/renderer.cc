#include "render/renderer.h"

#include "core/error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "render/gl.h"
#include "render/shaders.h"
#include "vision/tag_family.h"

namespace formica::render {
namespace {

constexpr int kModes = 4;
constexpr const char* kModeDefines[kModes] = {"MODE_PLAIN", "MODE_TAG", "MODE_TEXTURE", "MODE_FLOOR_TEXTURE"};

// One instance: its model matrix (column-major) and a tag layer.
struct Instance {
  float m[16];
  std::int32_t layer;
};
static_assert(sizeof(Instance) == 68);

void ToInstance(const Eigen::Isometry3d& X, int layer, Instance& out) {
  const Eigen::Matrix4f M = X.matrix().cast<float>();
  std::memcpy(out.m, M.data(), sizeof out.m);
  out.layer = layer;
}

struct GpuMesh {
  GLuint vao = 0, vbo = 0, ibo = 0;
  GLsizei count = 0;
  Eigen::Vector3f centre{0, 0, 0};
  float radius = 0;  // bounding sphere about `centre`, mesh frame
};

// Parts are rigid placements without scale (meshes carry their own scale), so a
// mesh's bounding sphere keeps its radius; a little slack for rounding.
constexpr float kPartScale = 1.001f;

struct Target {
  GLuint fbo = 0, colour = 0, depth = 0;          // the drawn (maybe multisampled) buffer
  GLuint resolve_fbo = 0, resolve_colour = 0;     // single-sampled copy for read-back
};

// A sphere test against the six planes of a view-projection matrix (Gribb & Hartmann).
struct Frustum {
  std::array<Eigen::Vector4f, 6> planes;
  explicit Frustum(const Eigen::Matrix4f& vp) {
    for (int i = 0; i < 3; ++i) {
      planes[2 * i] = vp.row(3).transpose() + vp.row(i).transpose();
      planes[2 * i + 1] = vp.row(3).transpose() - vp.row(i).transpose();
    }
    for (auto& p : planes) p /= p.head<3>().norm();
  }
  bool Sees(const Eigen::Vector3f& c, float r) const {
    for (const auto& p : planes) {
      if (p.head<3>().dot(c) + p.w() < -r) return false;
    }
    return true;
  }
};

}  // namespace

struct Renderer::Impl {
  const SceneDesc& scene;
  RenderOptions options;
  GlContext& context;
  const GlFunctions& gl;
  std::thread::id thread;

  struct Program {
    GLuint id = 0;
    GLint u_view_proj = -1, u_colour = -1, u_tags = -1, u_texture = -1, u_tile = -1, u_light = -1;
  };
  Program programs[kModes];
  std::vector<GpuMesh> meshes;      // the scene's meshes
  GpuMesh tag_box, floor_box, fence_x, fence_y, nest_disc;
  GLuint tag_array = 0;             // tag36h11 images, one layer per id
  int tag_ids = 0;
  std::vector<GLuint> textures;     // the scene's textures
  GLuint floor_texture = 0;
  GLuint instance_vbo = 0;
  std::size_t instance_capacity = 0;
  std::map<std::tuple<int, int, int>, Target> targets;
  std::vector<std::uint8_t> rgba;   // read-back buffer
  std::vector<Instance> instances;  // this frame's instances


  // One draw of this frame: a mesh's instances [first, first + count), colour, mode, texture.
  struct Draw {
    const GpuMesh* mesh;
    std::size_t first, count;
    Eigen::Vector4f rgba;
    int mode;
    GLuint texture;
  };

  // The frame buffer of a size (made at its first frame, kept for the next ones).
  Target& FrameBuffer(int w, int h) {
    const int samples = options.samples;
    Target& t = targets[{w, h, samples}];
    if (t.fbo != 0) return t;
    gl.GenFramebuffers(1, &t.fbo);
    gl.BindFramebuffer(GL_FRAMEBUFFER, t.fbo);
    gl.GenRenderbuffers(1, &t.colour);
    gl.BindRenderbuffer(GL_RENDERBUFFER, t.colour);
    if (samples > 1) gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, w, h);
    else gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.colour);
    gl.GenRenderbuffers(1, &t.depth);
    gl.BindRenderbuffer(GL_RENDERBUFFER, t.depth);
    if (samples > 1) gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, w, h);
    else gl.RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth);
    if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("incomplete frame buffer " + std::to_string(w) + "x" + std::to_string(h));
    }
    if (samples > 1) {
      gl.GenFramebuffers(1, &t.resolve_fbo);
      gl.BindFramebuffer(GL_FRAMEBUFFER, t.resolve_fbo);
      gl.GenRenderbuffers(1, &t.resolve_colour);
      gl.BindRenderbuffer(GL_RENDERBUFFER, t.resolve_colour);
      gl.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
      gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.resolve_colour);
    }
    return t;
  }

  // Binds the frame buffer, scissors a region, clears, and sets every program's uniforms;
  // returns the view-projection matrix.
  Eigen::Matrix4f BeginFrame(const Target& t, const CameraView& camera, const PixelBox& box, bool whole) {
    const int w = camera.K.width, h = camera.K.height;
    gl.BindFramebuffer(GL_FRAMEBUFFER, t.fbo);
    gl.Viewport(0, 0, w, h);
    // A region is drawn through the scissor (GL's rows count from the bottom): the clear
    // and every fragment outside it are skipped, those inside are rasterised as in the
    // whole frame.
    if (whole) {
      gl.Disable(GL_SCISSOR_TEST);
    } else {
      gl.Enable(GL_SCISSOR_TEST);
      gl.Scissor(box.x0, h - box.y1, box.x1 - box.x0, box.y1 - box.y0);
    }
    const Eigen::Vector3f& bg = scene.background_rgb;
    gl.ClearColor(bg.x(), bg.y(), bg.z(), 1.0f);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl.Enable(GL_DEPTH_TEST);
    gl.DepthFunc(GL_LESS);
    gl.Enable(GL_CULL_FACE);
    gl.CullFace(GL_BACK);

    const Eigen::Matrix4f view_proj = ProjectionMatrix(camera.K) * ViewMatrix(camera.X_WC);
    const Eigen::Vector3f light = Eigen::Vector3f(0.25f, 0.35f, 1.0f).normalized();
    for (const Impl::Program& p : programs) {
      gl.UseProgram(p.id);
      gl.UniformMatrix4fv(p.u_view_proj, 1, GL_FALSE, view_proj.data());
      gl.Uniform3f(p.u_light, light.x(), light.y(), light.z());
      if (p.u_tags >= 0) gl.Uniform1i(p.u_tags, 0);
      if (p.u_texture >= 0) gl.Uniform1i(p.u_texture, 1);
      if (p.u_tile >= 0) gl.Uniform1f(p.u_tile, static_cast<float>(scene.floor.texture_tile_m));
    }
    return view_proj;
  }

  // This frame's instances and draws: floor, nest, fence, the tags in view, and each part of
  // each robot in view (culled part by part).
  std::vector<Draw> Gather(const SceneState& state, const Frustum& frustum, FrameStats& stats) {
    std::vector<Draw> draws;
    instances.clear();
    auto add = [&](const Eigen::Isometry3d& X, int layer) {
      Instance in;
      ToInstance(X, layer, in);
      instances.push_back(in);
    };
    const SceneDesc& s = scene;
    const Eigen::Vector4f white(1, 1, 1, 1);
    {  // Floor (its top at z = 0), nest, fence.
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = Eigen::Vector3d(0, 0, -0.005);
      const std::size_t first = instances.size();
      add(X, 0);
      draws.push_back({&floor_box, first, 1, Eigen::Vector4f(s.floor.rgb.x(), s.floor.rgb.y(), s.floor.rgb.z(), 1),
                       s.floor.texture ? 3 : 0, floor_texture});
      X.translation() = Eigen::Vector3d(s.nest.x(), s.nest.y(), 0.001);
      const std::size_t nest_first = instances.size();
      add(X, 0);
      draws.push_back({&nest_disc, nest_first, 1, Eigen::Vector4f(s.nest_rgb.x(), s.nest_rgb.y(), s.nest_rgb.z(), 1), 0, 0});
      const double half = 0.5 * s.arena_size_m, ft = 0.5 * s.fence_thickness_m, fh = 0.5 * s.fence_height_m;
      const Eigen::Vector4f fence(s.fence_rgb.x(), s.fence_rgb.y(), s.fence_rgb.z(), 1);
      for (int side = 0; side < 2; ++side) {
        const std::size_t fx = instances.size();
        for (double sign : {-1.0, 1.0}) {
          X.translation() = side == 0 ? Eigen::Vector3d(0, sign * (half + ft), fh) : Eigen::Vector3d(sign * (half + ft), 0, fh);
          add(X, 0);
        }
        draws.push_back({side == 0 ? &fence_x : &fence_y, fx, 2, fence, 0, 0});
      }
    }
    {  // Tags: one instanced draw of the ones in view.
      const std::size_t first = instances.size();
      const float tag_r = static_cast<float>(0.5 * std::sqrt(2 * s.tag_size_m * s.tag_size_m + s.tag_thickness_m * s.tag_thickness_m));
      for (const TagPose& tag : state.tags) {
        if (!frustum.Sees(tag.X_WT.translation().cast<float>(), tag_r)) continue;
        add(tag.X_WT, ((tag.id % tag_ids) + tag_ids) % tag_ids);
      }
      stats.tags_drawn = static_cast<int>(instances.size() - first);
      if (stats.tags_drawn > 0) draws.push_back({&tag_box, first, static_cast<std::size_t>(stats.tags_drawn), white, 1, 0});
    }
    {  // Robots: those in view, one instanced draw per part.
      std::vector<std::size_t> seen;
      for (std::size_t i = 0; i < state.robots.size(); ++i) {
        if (state.robots[i].empty()) continue;
        if (frustum.Sees(state.robots[i][0].translation().cast<float>(), static_cast<float>(s.robot_bound_radius_m))) seen.push_back(i);
      }
      stats.robots_drawn = static_cast<int>(seen.size());
      if (!seen.empty()) {
        for (std::size_t b = 0; b < s.robot.size(); ++b) {
          for (const Part& part : s.robot[b].parts) {
            // A part names a mesh and a texture of the scene, a body a pose of each robot: loud if not.
            FORMICA_THROW_UNLESS(part.mesh >= 0 && part.mesh < static_cast<int>(meshes.size()), b, part.mesh, meshes.size());
            FORMICA_THROW_UNLESS(part.texture < static_cast<int>(textures.size()), b, part.texture, textures.size());
            const GpuMesh& mesh = meshes[static_cast<std::size_t>(part.mesh)];
            const std::size_t first = instances.size();
            for (std::size_t i : seen) {
              FORMICA_THROW_UNLESS(b < state.robots[i].size(), i, b, state.robots[i].size());
              // Each part is culled on its own: a robot's camera sees little of its robot.
              const Eigen::Isometry3d X_WP = state.robots[i][b] * part.X_BP;
              if (!frustum.Sees((X_WP * mesh.centre.cast<double>()).cast<float>(), mesh.radius * kPartScale)) continue;
              add(X_WP, 0);
            }
            if (instances.size() == first) continue;
            const int mode = part.texture >= 0 ? 2 : 0;
            const GLuint tex = part.texture >= 0 ? textures[static_cast<std::size_t>(part.texture)] : 0;
            draws.push_back({&meshes[static_cast<std::size_t>(part.mesh)], first, instances.size() - first, part.rgba, mode, tex});
          }
        }
      }
    }

    return draws;
  }

  // Uploads the instances once, then draws, nearest first.
  void Submit(const std::vector<Draw>& draws, FrameStats& stats) {
    int current = -1;
    // Upload the instances once, then draw.
    gl.BindBuffer(GL_ARRAY_BUFFER, instance_vbo);
    const std::size_t bytes = instances.size() * sizeof(Instance);
    if (bytes > instance_capacity) {
      instance_capacity = std::max<std::size_t>(bytes, 2 * instance_capacity);
      gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(instance_capacity), nullptr, GL_STREAM_DRAW);
    }
    gl.BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), instances.data());
    gl.ActiveTexture(GL_TEXTURE0);
    gl.BindTexture(GL_TEXTURE_2D_ARRAY, tag_array);
    // Nearest first (robots, tags, fence, nest, floor): the depth test then rejects hidden
    // floor before it is shaded.
    for (auto it = draws.rbegin(); it != draws.rend(); ++it) {
      const Draw& d = *it;
      if (d.count == 0 || d.mesh->count == 0) continue;
      gl.BindVertexArray(d.mesh->vao);
      const std::size_t base = d.first * sizeof(Instance);
      for (GLuint c = 0; c < 4; ++c) {
        gl.VertexAttribPointer(3 + c, 4, GL_FLOAT, GL_FALSE, sizeof(Instance), reinterpret_cast<void*>(base + c * 4 * sizeof(float)));
      }
      gl.VertexAttribIPointer(7, 1, GL_INT, sizeof(Instance), reinterpret_cast<void*>(base + offsetof(Instance, layer)));
      const Impl::Program& p = programs[d.mode];
      if (d.mode != current) {
        gl.UseProgram(p.id);
        current = d.mode;
      }
      gl.Uniform4f(p.u_colour, d.rgba.x(), d.rgba.y(), d.rgba.z(), d.rgba.w());
      if (d.mode >= 2) {
        gl.ActiveTexture(GL_TEXTURE1);
        gl.BindTexture(GL_TEXTURE_2D, d.texture);
        gl.ActiveTexture(GL_TEXTURE0);
      }
      gl.DrawElementsInstanced(GL_TRIANGLES, d.mesh->count, GL_UNSIGNED_INT, nullptr, static_cast<GLsizei>(d.count));
      ++stats.draw_calls;
    }
    gl.BindVertexArray(0);

  }

  // Reads the region back (resolving multisampling first) into `out`, flipped to rows
  // from the top, as `channels` channels.
  void ReadBack(const Target& t, const PixelBox& box, bool whole, Image& out, int channels) {
    const int samples = options.samples;
    const int w = out.width, h = out.height;
    // Read back (resolving multisampling first), bottom row first, then flip.
    if (samples > 1) {
      gl.BindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo);
      gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, t.resolve_fbo);
      gl.BlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
      gl.BindFramebuffer(GL_READ_FRAMEBUFFER, t.resolve_fbo);
    } else {
      gl.BindFramebuffer(GL_READ_FRAMEBUFFER, t.fbo);
    }
    const int bw = box.x1 - box.x0, bh = box.y1 - box.y0;
    rgba.resize(static_cast<std::size_t>(bw) * bh * 4);
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.ReadPixels(box.x0, h - box.y1, bw, bh, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    if (!whole) gl.Disable(GL_SCISSOR_TEST);
    CheckGl(gl, "rendering a frame");

    for (int y = box.y0; y < box.y1; ++y) {
      const std::uint8_t* src = rgba.data() + static_cast<std::size_t>(box.y1 - 1 - y) * bw * 4;
      std::uint8_t* dst = out.row(y) + static_cast<std::size_t>(box.x0) * channels;
      if (channels == 4) {
        std::memcpy(dst, src, static_cast<std::size_t>(bw) * 4);
      } else if (channels == 3) {
        for (int x = 0; x < bw; ++x) {
          dst[3 * x] = src[4 * x];
          dst[3 * x + 1] = src[4 * x + 1];
          dst[3 * x + 2] = src[4 * x + 2];
        }
      } else {
        // Luma (ITU-R BT.601 weights in 8-bit fixed point), as a grey camera would see.
        for (int x = 0; x < bw; ++x) {
          dst[x] = static_cast<std::uint8_t>((77 * src[4 * x] + 150 * src[4 * x + 1] + 29 * src[4 * x + 2] + 128) >> 8);
        }
      }
    }
  }

  Impl(const SceneDesc& s, const RenderOptions& o)
      : scene(s), options(o), context(ThreadContext()), gl(context.gl()), thread(std::this_thread::get_id()) {}
};

namespace {

GLuint Compile(const GlFunctions& gl, GLenum type, const std::string& source) {
  const GLuint s = gl.CreateShader(type);
  const char* text = source.c_str();
  gl.ShaderSource(s, 1, &text, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
    gl.DeleteShader(s);
    throw std::runtime_error(std::string("shader compilation failed: ") + log);
  }
  return s;
}

GLuint Link(const GlFunctions& gl, const char* mode_define) {
  const std::string head = std::string("#version 330 core\n#define ") + mode_define + "\n";
  const GLuint vs = Compile(gl, GL_VERTEX_SHADER, head + kVertexShader);
  const GLuint fs = Compile(gl, GL_FRAGMENT_SHADER, head + kFragmentShader);
  const GLuint program = gl.CreateProgram();
  gl.AttachShader(program, vs);
  gl.AttachShader(program, fs);
  gl.LinkProgram(program);
  gl.DeleteShader(vs);
  gl.DeleteShader(fs);
  GLint ok = 0;
  gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    gl.GetProgramInfoLog(program, sizeof log, nullptr, log);
    gl.DeleteProgram(program);
    throw std::runtime_error(std::string("shader link failed: ") + log);
  }
  return program;
}

GpuMesh Upload(const GlFunctions& gl, const MeshData& mesh, GLuint instance_vbo) {
  GpuMesh g;
  const std::size_t n = mesh.vertex_count();
  std::vector<float> interleaved(n * 8);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) interleaved[i * 8 + static_cast<std::size_t>(k)] = mesh.positions[i * 3 + static_cast<std::size_t>(k)];
    for (int k = 0; k < 3; ++k) {
      interleaved[i * 8 + 3 + static_cast<std::size_t>(k)] = i * 3 + 2 < mesh.normals.size() ? mesh.normals[i * 3 + static_cast<std::size_t>(k)] : 0.0f;
    }
    for (int k = 0; k < 2; ++k) {
      interleaved[i * 8 + 6 + static_cast<std::size_t>(k)] = i * 2 + 1 < mesh.uvs.size() ? mesh.uvs[i * 2 + static_cast<std::size_t>(k)] : 0.0f;
    }
  }
  gl.GenVertexArrays(1, &g.vao);
  gl.BindVertexArray(g.vao);
  gl.GenBuffers(1, &g.vbo);
  gl.BindBuffer(GL_ARRAY_BUFFER, g.vbo);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)), interleaved.data(), GL_STATIC_DRAW);
  const GLsizei stride = 8 * sizeof(float);
  gl.EnableVertexAttribArray(0);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(0));
  gl.EnableVertexAttribArray(1);
  gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(3 * sizeof(float)));
  gl.EnableVertexAttribArray(2);
  gl.VertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(6 * sizeof(float)));
  gl.GenBuffers(1, &g.ibo);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
  gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
                mesh.indices.data(), GL_STATIC_DRAW);
  // Instance attributes come from the shared instance buffer; offsets are set per draw.
  gl.BindBuffer(GL_ARRAY_BUFFER, instance_vbo);
  for (GLuint loc = 3; loc <= 7; ++loc) {
    gl.EnableVertexAttribArray(loc);
    gl.VertexAttribDivisor(loc, 1);
  }
  gl.BindVertexArray(0);
  g.count = static_cast<GLsizei>(mesh.indices.size());
  if (n > 0) {
    g.centre = 0.5f * (mesh.min() + mesh.max());
    g.radius = 0.5f * (mesh.max() - mesh.min()).norm();
  }
  return g;
}

void FreeMesh(const GlFunctions& gl, GpuMesh& m) {
  if (m.vao) gl.DeleteVertexArrays(1, &m.vao);
  if (m.vbo) gl.DeleteBuffers(1, &m.vbo);
  if (m.ibo) gl.DeleteBuffers(1, &m.ibo);
  m = GpuMesh{};
}

GLuint UploadTexture(const GlFunctions& gl, const Image& image, bool repeat) {
  // Rows go up bottom first, so texture v = 0 is the image's bottom row and v = 1 its top.
  std::vector<std::uint8_t> rgb(static_cast<std::size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y) {
    const std::uint8_t* src = image.row(image.height - 1 - y);
    for (int x = 0; x < image.width; ++x) {
      for (int c = 0; c < 3; ++c) {
        rgb[(static_cast<std::size_t>(y) * image.width + x) * 3 + static_cast<std::size_t>(c)] =
            src[x * image.channels + std::min(c, image.channels == 1 ? 0 : c)];
      }
    }
  }
  GLuint t = 0;
  gl.GenTextures(1, &t);
  gl.BindTexture(GL_TEXTURE_2D, t);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, image.width, image.height, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  gl.GenerateMipmap(GL_TEXTURE_2D);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  const GLint wrap = repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap);
  return t;
}

}  // namespace

Renderer::Renderer(const SceneDesc& scene, const RenderOptions& options)
    : impl_(std::make_unique<Impl>(scene, options)) {
  Impl& r = *impl_;
  const GlFunctions& gl = r.gl;
  if (options.samples < 1) throw std::invalid_argument("RenderOptions::samples must be >= 1");

  for (int m = 0; m < kModes; ++m) {
    Impl::Program& p = r.programs[m];
    p.id = Link(gl, kModeDefines[m]);
    p.u_view_proj = gl.GetUniformLocation(p.id, "u_view_proj");
    p.u_colour = gl.GetUniformLocation(p.id, "u_colour");
    p.u_tags = gl.GetUniformLocation(p.id, "u_tags");
    p.u_texture = gl.GetUniformLocation(p.id, "u_texture");
    p.u_tile = gl.GetUniformLocation(p.id, "u_tile");
    p.u_light = gl.GetUniformLocation(p.id, "u_light");
  }

  gl.GenBuffers(1, &r.instance_vbo);
  for (const MeshData& m : scene.meshes) r.meshes.push_back(Upload(gl, m, r.instance_vbo));
  r.tag_box = Upload(gl, MakeBox({scene.tag_size_m, scene.tag_size_m, scene.tag_thickness_m}), r.instance_vbo);
  const double floor_side = scene.arena_size_m + 2 * scene.fence_thickness_m + 20.0;
  r.floor_box = Upload(gl, MakeBox({floor_side, floor_side, 0.01}), r.instance_vbo);
  const double fence_long = scene.arena_size_m + 2 * scene.fence_thickness_m;
  r.fence_x = Upload(gl, MakeBox({fence_long, scene.fence_thickness_m, scene.fence_height_m}), r.instance_vbo);
  r.fence_y = Upload(gl, MakeBox({scene.fence_thickness_m, fence_long, scene.fence_height_m}), r.instance_vbo);
  r.nest_disc = Upload(gl, MakeDisc(scene.nest_radius_m), r.instance_vbo);

  // Tag images: one layer per id, nearest for magnification (printed edges are sharp),
  // mipmaps for distant tags.
  const std::vector<vision::TagImage> images = vision::Tag36h11Images();
  r.tag_ids = static_cast<int>(images.size());
  const int size = images.front().size;
  std::vector<std::uint8_t> layers(static_cast<std::size_t>(size * size) * images.size());
  for (std::size_t id = 0; id < images.size(); ++id) {
    for (int y = 0; y < size; ++y) {
      for (int x = 0; x < size; ++x) {
        layers[id * static_cast<std::size_t>(size * size) + static_cast<std::size_t>(y * size + x)] =
            images[id].at(x, size - 1 - y);  // bottom row first: v = 1 is the printed top
      }
    }
  }
  gl.GenTextures(1, &r.tag_array);
  gl.BindTexture(GL_TEXTURE_2D_ARRAY, r.tag_array);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage3D(GL_TEXTURE_2D_ARRAY, 0, GL_R8, size, size, r.tag_ids, 0, GL_RED, GL_UNSIGNED_BYTE, layers.data());
  gl.GenerateMipmap(GL_TEXTURE_2D_ARRAY);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);

  for (const Image& t : scene.textures) r.textures.push_back(UploadTexture(gl, t, false));
  if (scene.floor.texture) r.floor_texture = UploadTexture(gl, *scene.floor.texture, true);
  CheckGl(gl, "uploading the scene");
}

Renderer::~Renderer() {
  if (!impl_) return;
  Impl& r = *impl_;
  const GlFunctions& gl = r.gl;
  for (GpuMesh& m : r.meshes) FreeMesh(gl, m);
  for (GpuMesh* m : {&r.tag_box, &r.floor_box, &r.fence_x, &r.fence_y, &r.nest_disc}) FreeMesh(gl, *m);
  if (r.tag_array) gl.DeleteTextures(1, &r.tag_array);
  if (!r.textures.empty()) gl.DeleteTextures(static_cast<GLsizei>(r.textures.size()), r.textures.data());
  if (r.floor_texture) gl.DeleteTextures(1, &r.floor_texture);
  if (r.instance_vbo) gl.DeleteBuffers(1, &r.instance_vbo);
  for (auto& [key, t] : r.targets) {
    gl.DeleteFramebuffers(1, &t.fbo);
    gl.DeleteRenderbuffers(1, &t.colour);
    gl.DeleteRenderbuffers(1, &t.depth);
    if (t.resolve_fbo) gl.DeleteFramebuffers(1, &t.resolve_fbo);
    if (t.resolve_colour) gl.DeleteRenderbuffers(1, &t.resolve_colour);
  }
  for (const Impl::Program& p : r.programs) {
    if (p.id) gl.DeleteProgram(p.id);
  }
}

Image Renderer::Render(const SceneState& state, const CameraView& camera, int channels) {
  Image out;
  Render(state, camera, out, channels);
  return out;
}

void Renderer::Render(const SceneState& state, const CameraView& camera, Image& out, int channels) {
  Render(state, camera, out, channels, PixelBox{0, 0, camera.K.width, camera.K.height});
}

void Renderer::Render(const SceneState& state, const CameraView& camera, Image& out, int channels,
                      const PixelBox& region) {
  Impl& r = *impl_;
  if (std::this_thread::get_id() != r.thread) throw std::logic_error("a Renderer is used on another thread than its own");
  if (channels != 1 && channels != 3 && channels != 4) throw std::invalid_argument("channels must be 1, 3 or 4");
  const int w = camera.K.width, h = camera.K.height;
  if (w < 1 || h < 1 || w > 16384 || h > 16384) throw std::invalid_argument("image size out of range");
  r.context.MakeCurrent();
  stats_ = FrameStats{};
  if (out.width != w || out.height != h || out.channels != channels) out = Image(w, h, channels);
  const PixelBox box = Clipped(region, w, h);
  if (box.empty()) return;
  const bool whole = box == PixelBox{0, 0, w, h};
  const Target& t = r.FrameBuffer(w, h);
  const Frustum frustum(r.BeginFrame(t, camera, box, whole));
  r.Submit(r.Gather(state, frustum, stats_), stats_);
  r.ReadBack(t, box, whole, out, channels);
}

}  // namespace formica::render
