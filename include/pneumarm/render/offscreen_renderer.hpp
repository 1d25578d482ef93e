#pragma once
// Off-screen rendering of a MuJoCo model from one of its named cameras into RGB
// images, with MuJoCo's own overlay text in the top-left corner.

#include <mujoco/mujoco.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pneumarm/render/osmesa_context.hpp"

namespace pneumarm::render {

// largest accepted image side [px] (llvmpipe's framebuffers go to 16384)
inline constexpr int kMaxImageSide = 8192;

// what to draw and how
struct RendererSettings {
  int width_px = 640;
  int height_px = 480;
  std::string camera = "overview";  // a <camera> of the model
  bool shadows = true;              // mjRND_SHADOW
  bool reflections = true;          // mjRND_REFLECTION
};

// an 8-bit RGB image, rows from top to bottom (width_px * height_px * 3 bytes)
struct Image {
  int width_px = 0;
  int height_px = 0;
  std::vector<std::uint8_t> rgb;
};

// the overlay's two columns, lines separated by '\n' (labels left, values right)
struct OverlayText {
  std::string labels;
  std::string values;
};

// the names of the model's cameras, in model order
std::vector<std::string> CameraNames(const mjModel* m);

// the id of camera `name`, or InputError naming `origin` and listing the model's cameras
int RequireCamera(const mjModel* m, const std::string& name, const std::string& origin);

// throws InputError unless 0 < width, height <= kMaxImageSide
void CheckImageSize(int width_px, int height_px);

// edits the abstract scene after mjv_updateScene, before it is drawn
using SceneEdit = std::function<void(mjvScene& scene)>;

// an OSMesa context, a MuJoCo scene and rendering context sized to the image, and a
// fixed camera; renders on the thread that created it
class OffscreenRenderer {
 public:
  // `m` must outlive the renderer; `origin` (the model file) names it in errors.
  // Throws InputError for an unknown camera or a bad size, before any GL work.
  OffscreenRenderer(const mjModel* m, const RendererSettings& settings, const std::string& origin);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // draws `d` as it stands (its geoms, cameras and lights must be current: after
  // mj_forward, or mj_kinematics + mj_comPos + mj_camlight),
  // applies `edit` to the scene, draws `overlay` (if not empty) and reads the image back
  const Image& Render(mjData* d, const OverlayText& overlay, const SceneEdit& edit = {});

  // what the renderer was built with
  const RendererSettings& settings() const { return settings_; }
  // the GL renderer in use (llvmpipe when in software)
  std::string GlRenderer() { return context_.Renderer(); }

 private:
  const mjModel* model_;
  RendererSettings settings_;
  int camera_id_;  // checked before the context is created
  OsmesaContext context_;
  mjvScene scene_;
  mjrContext gl_;
  mjvCamera camera_;
  mjvOption options_;
  mjvPerturb perturb_;
  std::vector<std::uint8_t> bottom_up_;  // what mjr_readPixels returns
  Image image_;
};

}  // namespace pneumarm::render
