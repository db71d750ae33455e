#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace lego {

// Writes an 8-bit BGR image as PNG through OpenImageIO. Throws InputError
// naming the path when it cannot be written.
void WriteBgrPng(const std::string& path, const cv::Mat& bgr);

}  // namespace lego
