#include "sim/render/video_writer.h"

#include <fmt/format.h>

#include <cstring>
#include <filesystem>
#include <stdexcept>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/cpu.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include "tracker/core/input_error.h"

namespace lego {
namespace {

std::string AvErrorText(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, text, sizeof(text));
  return text;
}

}  // namespace

// Owns every libav object of one open file; the destructor frees them in the
// reverse order of creation whether or not the file was finished.
struct VideoFileWriter::Encoder {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* to_yuv = nullptr;  // null when the codec takes BGR directly
  int64_t next_pts = 0;
  bool file_open = false;

  ~Encoder() {
    sws_freeContext(to_yuv);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr) {
      if (file_open) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }

  // Sends `input` (null flushes) and writes every packet the encoder returns.
  void Encode(const AVFrame* input, const std::string& path) {
    int rc = avcodec_send_frame(codec, input);
    if (rc < 0) throw InputError(path, "the H.264 encoder refused a frame: " + AvErrorText(rc));
    while (true) {
      rc = avcodec_receive_packet(codec, packet);
      if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF) return;
      if (rc < 0) throw InputError(path, "H.264 encoding failed: " + AvErrorText(rc));
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      rc = av_interleaved_write_frame(format, packet);  // takes the packet's data
      if (rc < 0) throw InputError(path, "cannot write to the file: " + AvErrorText(rc));
    }
  }
};

namespace {

// Refuses a frame rate or size the encoder cannot take, and creates the
// file's folder.
void CheckWriterArguments(const std::string& path, double fps, cv::Size size, bool lossless) {
  if (!(fps > 0)) throw InputError(path, "expected a frame rate > 0");
  if (size.width <= 0 || size.height <= 0) throw InputError(path, "expected a frame size > 0");
  if (!lossless && (size.width % 2 != 0 || size.height % 2 != 0)) {
    throw InputError(path,
                     fmt::format("expected an even width and height for H.264 4:2:0 (got {}x{}); "
                                 "use crf 0 for odd sizes",
                                 size.width, size.height));
  }
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw InputError(path, "cannot create its folder: " + ec.message());
  }
}

// The encoder's frame geometry, rate, pixel format and colour tags: one
// thread and bit-exact output, so the bytes depend on the frames only.
void ConfigureCodec(AVCodecContext* codec, AVRational frame_rate, cv::Size size, bool lossless,
                    bool global_header) {
  codec->width = size.width;
  codec->height = size.height;
  codec->framerate = frame_rate;
  codec->time_base = av_inv_q(frame_rate);
  codec->pix_fmt = lossless ? AV_PIX_FMT_BGR24 : AV_PIX_FMT_YUV420P;
  codec->thread_count = 1;  // x264's output depends on its thread count
  codec->flags |= AV_CODEC_FLAG_BITEXACT;
  if (!lossless) {
    codec->color_range = AVCOL_RANGE_MPEG;
    codec->colorspace = AVCOL_SPC_SMPTE170M;
    codec->color_primaries = AVCOL_PRI_SMPTE170M;
    codec->color_trc = AVCOL_TRC_SMPTE170M;
  }
  if (global_header) {
    codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  }
}

// x264's options: the CRF, and on AVX-512 CPUs the instruction sets it may use.
AVDictionary* X264Options(int crf) {
  AVDictionary* codec_options = nullptr;
  av_dict_set_int(&codec_options, "crf", crf, 0);
  if (av_get_cpu_flags() & AV_CPU_FLAG_AVX512) {
    // x264's AVX-512 code reads heap memory it never wrote: with the default
    // macroblock-tree rate control (Debian 12's libx264 0.164.3095, measured:
    // MALLOC_PERTURB_=165 and =77 give different files from the same frames,
    // asm without AVX512 or mbtree=0 the same), so the bytes depended on what
    // the heap held before, e.g. the render threads' earlier allocations: the
    // second block of a -j 2 render differed from run to run. Every other
    // instruction set x264 detects on such a CPU stays on (all AVX-512 CPUs
    // have these).
    av_dict_set(&codec_options, "x264-params",
                "asm=MMX2,SSE,SSE2,SSE2Fast,SSE3,SSSE3,SSE4.1,SSE4.2,LZCNT,AVX,FMA3,BMI1,BMI2,AVX2",
                0);
  }
  return codec_options;
}

}  // namespace

VideoFileWriter::VideoFileWriter(const std::string& path, double fps, cv::Size size,
                                 const VideoEncodingOptions& options)
    : path_(path), size_(size), encoder_(std::make_unique<Encoder>()) {
  options.Check();
  const bool lossless = options.crf == 0;
  CheckWriterArguments(path, fps, size, lossless);

  // x264 reports its settings and statistics at info level on stderr; keep
  // only warnings and errors there (our own log says what is being written).
  if (av_log_get_level() > AV_LOG_WARNING) av_log_set_level(AV_LOG_WARNING);
  Encoder& e = *encoder_;
  int rc = avformat_alloc_output_context2(&e.format, nullptr, "mp4", path.c_str());
  if (rc < 0 || e.format == nullptr) {
    throw InputError(path, "cannot set up an MP4 muxer: " + AvErrorText(rc));
  }
  // No library version strings in the file: the bytes depend on the frames only.
  e.format->flags |= AVFMT_FLAG_BITEXACT;
  const char* codec_name = lossless ? "libx264rgb" : "libx264";
  const AVCodec* codec = avcodec_find_encoder_by_name(codec_name);
  if (codec == nullptr) {
    throw InputError(path, std::string("FFmpeg has no ") + codec_name +
                               " encoder (install libavcodec with libx264)");
  }
  e.stream = avformat_new_stream(e.format, nullptr);
  e.codec = avcodec_alloc_context3(codec);
  e.frame = av_frame_alloc();
  e.packet = av_packet_alloc();
  if (e.stream == nullptr || e.codec == nullptr || e.frame == nullptr || e.packet == nullptr) {
    throw std::bad_alloc();
  }
  const AVRational frame_rate = av_d2q(fps, 1000000);
  ConfigureCodec(e.codec, frame_rate, size, lossless,
                 (e.format->oformat->flags & AVFMT_GLOBALHEADER) != 0);
  AVDictionary* codec_options = X264Options(options.crf);
  rc = avcodec_open2(e.codec, codec, &codec_options);
  av_dict_free(&codec_options);
  if (rc < 0)
    throw InputError(path, std::string("cannot open ") + codec_name + ": " + AvErrorText(rc));
  rc = avcodec_parameters_from_context(e.stream->codecpar, e.codec);
  if (rc < 0) throw InputError(path, "cannot set the stream parameters: " + AvErrorText(rc));
  e.stream->time_base = e.codec->time_base;
  e.stream->avg_frame_rate = frame_rate;

  e.frame->format = e.codec->pix_fmt;
  e.frame->width = size.width;
  e.frame->height = size.height;
  rc = av_frame_get_buffer(e.frame, 0);
  if (rc < 0) throw std::bad_alloc();
  if (!lossless) {
    // BT.601 limited range, as the stream is tagged and as decoders assume.
    e.to_yuv = sws_getContext(size.width, size.height, AV_PIX_FMT_BGR24, size.width, size.height,
                              AV_PIX_FMT_YUV420P, SWS_BICUBIC | SWS_ACCURATE_RND | SWS_BITEXACT,
                              nullptr, nullptr, nullptr);
    if (e.to_yuv == nullptr) throw InputError(path, "cannot set up the BGR to YUV conversion");
  }

  rc = avio_open(&e.format->pb, path.c_str(), AVIO_FLAG_WRITE);
  if (rc < 0) throw InputError(path, "cannot create the file: " + AvErrorText(rc));
  e.file_open = true;
  rc = avformat_write_header(e.format, nullptr);
  if (rc < 0) throw InputError(path, "cannot write the MP4 header: " + AvErrorText(rc));
}

VideoFileWriter::~VideoFileWriter() {
  if (!closed_) {
    encoder_.reset();
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
}

void VideoFileWriter::Write(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || bgr.size() != size_) {
    throw std::logic_error("VideoFileWriter::Write: frame must be CV_8UC3 of the opened size");
  }
  if (closed_) throw std::logic_error("VideoFileWriter::Write after Close");
  Encoder& e = *encoder_;
  // The encoder may still hold references to the previous frame's buffer.
  if (av_frame_make_writable(e.frame) < 0) throw std::bad_alloc();
  if (e.to_yuv != nullptr) {
    const uint8_t* src[1] = {bgr.data};
    const int src_stride[1] = {static_cast<int>(bgr.step[0])};
    sws_scale(e.to_yuv, src, src_stride, 0, size_.height, e.frame->data, e.frame->linesize);
  } else {
    for (int y = 0; y < size_.height; ++y) {
      std::memcpy(e.frame->data[0] + static_cast<ptrdiff_t>(y) * e.frame->linesize[0],
                  bgr.ptr<uint8_t>(y), static_cast<size_t>(size_.width) * 3);
    }
  }
  e.frame->pts = e.next_pts++;
  e.Encode(e.frame, path_);
}

void VideoFileWriter::Close() {
  if (closed_) return;
  Encoder& e = *encoder_;
  e.Encode(nullptr, path_);
  const int rc = av_write_trailer(e.format);
  if (rc < 0) throw InputError(path_, "cannot finish the MP4: " + AvErrorText(rc));
  encoder_.reset();  // closes the file
  closed_ = true;
}

}  // namespace lego
