#include <fmt/format.h>

#include <filesystem>

#include "eval/cli/verbs.h"
#include "eval/viz/truth_overlay.h"
#include "tracker/core/cameras_io.h"
#include "tracker/core/image_io.h"
#include "tracker/core/input_error.h"
#include "tracker/core/video_reader.h"

namespace lego::cli {
namespace {

// A rendered video's cameras.json beside it names its play: another play's
// truth is refused (two draws of one scene family share size and length).
void CheckSideFilesBesideVideo(const std::string& video, const Truth& truth) {
  const std::filesystem::path cameras = std::filesystem::path(video).parent_path() / "cameras.json";
  std::error_code ec;
  if (truth.play_id.empty() || !std::filesystem::is_regular_file(cameras, ec)) return;
  std::string play_id;
  ReadCamerasFile(cameras.string(), &play_id);
  if (!play_id.empty() && play_id != truth.play_id) {
    throw InputError(video, "was rendered as play " + play_id + " (" + cameras.string() +
                                ") but the truth is of play " + truth.play_id +
                                "; expected the truth of this video's play");
  }
}

}  // namespace

Action AddOverlayVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "overlay",
      "Draw the ground truth of one frame (skeletons, boxes, bat, glove, ball streak)\n"
      "over that frame of a rendered block video and save it as PNG.");
  auto truth = std::make_shared<std::string>();
  auto video = std::make_shared<std::string>();
  auto frame = std::make_shared<int>(0);
  auto out = std::make_shared<std::string>();
  cmd->add_option("--truth", *truth, "truth.json written by render")->required();
  cmd->add_option("--video", *video, "<block>.mp4; its file stem names the block")->required();
  cmd->add_option("--frame", *frame, "Frame index")->required();
  cmd->add_option("-o,--out", *out, "Output PNG")->required();
  return [=] {
    const Truth t = ReadTruthFile(*truth);
    const std::string name = std::filesystem::path(*video).stem().string();
    const BlockTruth* block = nullptr;
    for (const auto& b : t.blocks) {
      if (b.name == name) block = &b;
    }
    if (!block) throw InputError(*video, "no block \"" + name + "\" in " + *truth);
    const VideoInfo probe = ProbeVideo(*video);
    const bool size_differs =
        block->width_px > 0 && (probe.width != block->width_px || probe.height != block->height_px);
    const bool frames_differ =
        probe.declared_frame_count > 0 && probe.declared_frame_count != block->frame_count;
    if (size_differs || frames_differ) {
      throw InputError(
          *video, fmt::format("is {}x{} with {} frames, but block \"{}\" of {} is {}x{} with "
                              "{}; expected the video this truth was rendered with",
                              probe.width, probe.height, probe.declared_frame_count, name, *truth,
                              block->width_px, block->height_px, block->frame_count));
    }
    CheckSideFilesBesideVideo(*video, t);
    VideoInfo info;
    const std::vector<cv::Mat> frames = ReadVideoBgr(*video, &info);
    if (*frame < 0 || *frame >= static_cast<int>(frames.size())) {
      throw InputError("--frame", fmt::format("expected a frame in [0, {})", frames.size()));
    }
    cv::Mat image = frames[*frame].clone();
    DrawTruthOverlay(*block, *frame, &image);
    WriteBgrPng(*out, image);
    std::printf("wrote %s\n", out->c_str());
  };
}

}  // namespace lego::cli
