#include <filesystem>

#include "eval/cli/verbs.h"
#include "eval/truth_overlay.h"
#include "tracker/core/image_io.h"
#include "tracker/core/input_error.h"
#include "tracker/core/video_reader.h"

namespace lego::cli {

Action AddOverlayVerb(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "overlay", "Draw the ground truth of one frame (skeletons, boxes, bat, glove, ball streak)\n"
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
    VideoInfo info;
    const std::vector<cv::Mat> frames = ReadVideoBgr(*video, &info);
    if (*frame < 0 || *frame >= static_cast<int>(frames.size())) {
      throw InputError("--frame", "expected a frame in [0, " + std::to_string(frames.size()) + ")");
    }
    cv::Mat image = frames[*frame].clone();
    DrawTruthOverlay(*block, *frame, &image);
    WriteBgrPng(*out, image);
    std::printf("wrote %s\n", out->c_str());
  };
}

}  // namespace lego::cli
