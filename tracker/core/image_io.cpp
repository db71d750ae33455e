#include "tracker/core/image_io.h"

#include <OpenImageIO/imageio.h>

#include <opencv2/imgproc.hpp>

#include "tracker/core/input_error.h"

namespace lego {

void WriteBgrPng(const std::string& path, const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3) throw InputError(path, "expected an 8-bit 3-channel image");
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

}  // namespace lego
