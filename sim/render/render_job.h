#pragma once

#include <string>
#include <vector>

#include "sim/people/crowd.h"
#include "sim/render/renderer.h"
#include "sim/scene/play.h"
#include "sim/scene/scene.h"
#include "sim/truth/truth.h"

namespace lego {

struct RenderJobResult {
  Truth truth;
  std::vector<std::string> video_files;  // one MP4 per block, final paths
  std::string truth_file;
  std::string cameras_file;
  // With people in the play, per block (same order as video_files): the
  // simulated pose estimator's and object detector's output and the start hint
  // ("" for a block that never sees pitcher or batter).
  std::vector<std::string> openpose_files, detection_files, hint_files;
  int frames_rendered = 0;
  double render_seconds = 0;  // rendering alone, without encoding
  double total_seconds = 0;
};

// The ball (and the catcher's glove) as spheres and the people and the bat as
// capsule bodies, for the renderer. They refer to `play`, which must outlive them.
std::vector<MovingSphere> PlaySpheres(const Play& play, double ball_radius_m);
std::vector<MovingBody> PlayBodies(const Play& play);
// What one block renders as bodies: `play_bodies` plus, as one more body, the
// moving spectators of `crowd` that `camera` may see.
std::vector<MovingBody> BlockBodies(const std::vector<MovingBody>& play_bodies,
                                    const std::vector<MovingSpectator>& crowd,
                                    const Camera& camera);

// Renders every block of the scene into `out_dir`: <block>.mp4 (and
// <block>/frame_NNNNNN.png when the scene asks for PNG frames), truth.json and
// cameras.json; with people in the play also <block>.openpose.json and
// <block>.detections.json (the simulated detectors, scene "detectors") and
// <block>.hint.json (pitcher and batter boxes from truth). All files are staged and appear together
// only when the whole job succeeds. With `brute_force` every frame is rendered by
// StadiumRenderer::RenderFrameReference (every pixel, every sample; ~50x
// slower), e.g. to check the fast path on a whole play.
RenderJobResult RunRenderJob(const Scene& scene, const std::string& out_dir,
                             bool brute_force = false);

}  // namespace lego
