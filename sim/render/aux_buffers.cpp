#include "sim/render/aux_buffers.h"

#include <OpenImageIO/imageio.h>

#include <cmath>
#include <vector>

#include "tracker/core/input_error.h"

namespace lego {

void WriteAuxExr(const std::string& path, const AuxFrame& aux, const std::string& block,
                 int frame) {
  const int w = aux.depth_m.cols, h = aux.depth_m.rows;
  if (aux.depth_m.type() != CV_32FC1 || aux.instance_id.type() != CV_32SC1 ||
      aux.coverage.type() != CV_32FC1 || aux.instance_id.size() != aux.depth_m.size() ||
      aux.coverage.size() != aux.depth_m.size() || w == 0 || h == 0) {
    throw InputError(path,
                     "expected depth (32F), instance_id (32S) and coverage (32F) of one size");
  }
  std::vector<float> pixels(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y) {
    const float* d = aux.depth_m.ptr<float>(y);
    const int* id = aux.instance_id.ptr<int>(y);
    const float* c = aux.coverage.ptr<float>(y);
    for (int x = 0; x < w; ++x) {
      float* p = &pixels[(static_cast<size_t>(y) * w + x) * 3];
      p[0] = d[x];
      p[1] = static_cast<float>(id[x]);
      p[2] = c[x];
    }
  }
  auto out = OIIO::ImageOutput::create("exr");
  if (!out) throw InputError(path, "cannot create an OpenEXR writer: " + OIIO::geterror());
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::FLOAT);
  spec.channelnames = {"depth", "instance_id", "ball_coverage"};
  spec.attribute("compression", "zip");
  spec.attribute("legotracker:block", block);
  spec.attribute("legotracker:frame", frame);
  // A fixed capture date: OpenImageIO would stamp the current time otherwise,
  // and the same scene must give the same bytes.
  spec.attribute("DateTime", "2000:01:01 00:00:00");
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeDesc::FLOAT, pixels.data())) {
    throw InputError(path, "cannot write OpenEXR: " + out->geterror());
  }
  if (!out->close()) throw InputError(path, "cannot write OpenEXR: " + out->geterror());
}

AuxFrame ReadAuxExr(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw InputError(path, "cannot open OpenEXR: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  const int w = spec.width, h = spec.height, n = spec.nchannels;
  int idx[3] = {-1, -1, -1};
  const char* names[3] = {"depth", "instance_id", "ball_coverage"};
  for (int c = 0; c < n; ++c) {
    for (int k = 0; k < 3; ++k) {
      if (spec.channelnames[c] == names[k]) idx[k] = c;
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (idx[k] < 0) throw InputError(path, std::string("expected a channel \"") + names[k] + "\"");
  }
  std::vector<float> pixels(static_cast<size_t>(w) * h * n);
  if (!in->read_image(0, 0, 0, n, OIIO::TypeDesc::FLOAT, pixels.data())) {
    throw InputError(path, "cannot read OpenEXR: " + in->geterror());
  }
  AuxFrame aux;
  aux.depth_m.create(h, w, CV_32FC1);
  aux.instance_id.create(h, w, CV_32SC1);
  aux.coverage.create(h, w, CV_32FC1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float* p = &pixels[(static_cast<size_t>(y) * w + x) * n];
      aux.depth_m.at<float>(y, x) = p[idx[0]];
      aux.instance_id.at<int>(y, x) = static_cast<int>(std::lround(p[idx[1]]));
      aux.coverage.at<float>(y, x) = p[idx[2]];
    }
  }
  return aux;
}

}  // namespace lego
