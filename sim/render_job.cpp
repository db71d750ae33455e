#include "sim/render_job.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <OpenImageIO/imageio.h>
#include <opencv2/imgproc.hpp>

#include "sim/renderer.h"
#include "sim/video_writer.h"
#include "tracker/core/cameras_io.h"
#include "tracker/core/input_error.h"
#include "tracker/core/json_reader.h"
#include "tracker/core/output_stage.h"

namespace lego {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void WritePng(const std::string& path, const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw InputError(path, "cannot create a PNG writer");
  const OIIO::ImageSpec spec(rgb.cols, rgb.rows, 3, OIIO::TypeDesc::UINT8);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::UINT8, rgb.data)) {
    throw InputError(path, "cannot write PNG: " + out->geterror());
  }
  out->close();
}

}  // namespace

RenderJobResult RunRenderJob(const Scene& scene, const std::string& out_dir) {
  const auto job_start = Clock::now();
  RenderJobResult result;
  OutputStage stage(out_dir);

  const double air_density = AirDensityKgPerM3(scene.weather);
  const BallFlight flight = SimulatePitch(scene.pitch, air_density, scene.flight);
  result.truth = ComputeTruth(scene, flight);

  StadiumRenderer renderer(scene.stadium, scene.render, scene.seed);
  MovingSphere ball;
  ball.position_m = [&flight](double t) { return flight.PositionAt(t); };
  ball.radius_m = scene.flight.ball_radius_m;
  ball.instance_id = 1;
  const std::vector<MovingSphere> movers = {ball};

  for (size_t b = 0; b < scene.blocks.size(); ++b) {
    const Camera& cam = scene.blocks[b];
    const int frames = scene.FrameCount(b);
    const std::string video_name = cam.name + ".mp4";
    VideoFileWriter writer(stage.Path(video_name), cam.fps, cv::Size(cam.width, cam.height),
                           scene.video);
    spdlog::info("render {}: {} frames {}x{} at {} fps", cam.name, frames, cam.width,
                 cam.height, cam.fps);
    for (int i = 0; i < frames; ++i) {
      const auto t0 = Clock::now();
      const cv::Mat image = renderer.RenderFrame(cam, i, movers);
      result.render_seconds += SecondsSince(t0);
      writer.Write(image);
      if (scene.png_frames) {
        char name[64];
        std::snprintf(name, sizeof(name), "/frame_%06d.png", i);
        WritePng(stage.Path(cam.name + name), image);
      }
      ++result.frames_rendered;
      if ((i + 1) % 50 == 0 || i + 1 == frames) {
        spdlog::info("render {}: frame {}/{}", cam.name, i + 1, frames);
      }
    }
    writer.Close();
    result.video_files.push_back(stage.FinalPath(video_name));
  }

  WriteJsonFileAtomic(stage.Path("truth.json"), TruthToJson(result.truth));
  WriteJsonFileAtomic(stage.Path("cameras.json"), CamerasToJson(scene.blocks));
  result.truth_file = stage.FinalPath("truth.json");
  result.cameras_file = stage.FinalPath("cameras.json");
  stage.Commit();
  result.total_seconds = SecondsSince(job_start);
  return result;
}

}  // namespace lego
