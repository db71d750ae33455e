#include "sim/render/embree_device.h"

#include <utility>

namespace lego {
namespace {

const char* ErrorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE:
      return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN:
      return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT:
      return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION:
      return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY:
      return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU:
      return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED:
      return "RTC_ERROR_CANCELLED";
  }
  return "RTC_ERROR_?";
}

// Embree's error callback: records the first error until the next check.
void RecordError(void* user_ptr, RTCError code, const char* str) {
  auto* state = static_cast<internal::EmbreeErrorState*>(user_ptr);
  std::lock_guard<std::mutex> lock(state->mutex);
  if (state->code != RTC_ERROR_NONE) return;
  state->code = code;
  state->message = str != nullptr ? str : "";
}

void CheckState(RTCDevice device, internal::EmbreeErrorState* state, const std::string& where) {
  RTCError code = RTC_ERROR_NONE;
  std::string message;
  {
    std::lock_guard<std::mutex> lock(state->mutex);
    code = state->code;
    message = state->message;
    state->code = RTC_ERROR_NONE;
    state->message.clear();
  }
  // The thread-local code of rtcGetDeviceError is set by the same failures;
  // read it too so it is cleared and so no error escapes a missing callback.
  const RTCError thread_code = device != nullptr ? rtcGetDeviceError(device) : RTC_ERROR_NONE;
  if (code == RTC_ERROR_NONE) code = thread_code;
  if (code != RTC_ERROR_NONE) {
    throw EmbreeError("Embree error in " + where + ": " + ErrorName(code) +
                      (message.empty() ? "" : " (" + message + ")"));
  }
}

}  // namespace

EmbreeDevice::EmbreeDevice(const std::string& config)
    : errors_(std::make_shared<internal::EmbreeErrorState>()) {
#ifdef LEGO_PARALLEL_STD_THREADS
  // The ThreadSanitizer build: Embree builds its BVHs on the calling thread,
  // so no uninstrumented TBB worker touches the memory the project hands it
  // (tests/tsan.supp). Hits do not depend on the build's thread count.
  const std::string effective = config.empty() ? "threads=1" : config + ",threads=1";
#else
  const std::string& effective = config;
#endif
  device_ = rtcNewDevice(effective.empty() ? nullptr : effective.c_str());
  if (device_ == nullptr) {
    throw EmbreeError("Embree error in rtcNewDevice(\"" + config +
                      "\"): " + ErrorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(device_, &RecordError, errors_.get());
  ThrowIfError("rtcNewDevice");
}

EmbreeDevice::~EmbreeDevice() {
  if (device_ != nullptr) rtcReleaseDevice(device_);
}

EmbreeDevice::EmbreeDevice(EmbreeDevice&& other) noexcept
    : device_(std::exchange(other.device_, nullptr)), errors_(std::move(other.errors_)) {}

EmbreeDevice& EmbreeDevice::operator=(EmbreeDevice&& other) noexcept {
  if (this != &other) {
    if (device_ != nullptr) rtcReleaseDevice(device_);
    device_ = std::exchange(other.device_, nullptr);
    errors_ = std::move(other.errors_);
  }
  return *this;
}

void EmbreeDevice::ThrowIfError(const std::string& where) const {
  if (errors_ != nullptr) CheckState(device_, errors_.get(), where);
}

EmbreeGeometry::EmbreeGeometry(const EmbreeDevice& device, RTCGeometryType type)
    : device_(device.get()), errors_(device.error_state()) {
  if (device_ == nullptr) throw EmbreeError("EmbreeGeometry: device was moved from");
  rtcRetainDevice(device_);
  geometry_ = rtcNewGeometry(device_, type);
  if (geometry_ == nullptr) {
    CheckState(device_, errors_.get(), "rtcNewGeometry");
    throw EmbreeError("Embree error in rtcNewGeometry: null geometry");
  }
  ThrowIfError("rtcNewGeometry");
}

EmbreeGeometry::~EmbreeGeometry() {
  if (geometry_ != nullptr) rtcReleaseGeometry(geometry_);
  if (device_ != nullptr) rtcReleaseDevice(device_);
}

EmbreeGeometry::EmbreeGeometry(EmbreeGeometry&& other) noexcept
    : device_(std::exchange(other.device_, nullptr)),
      geometry_(std::exchange(other.geometry_, nullptr)),
      errors_(std::move(other.errors_)) {}

EmbreeGeometry& EmbreeGeometry::operator=(EmbreeGeometry&& other) noexcept {
  if (this != &other) {
    if (geometry_ != nullptr) rtcReleaseGeometry(geometry_);
    if (device_ != nullptr) rtcReleaseDevice(device_);
    device_ = std::exchange(other.device_, nullptr);
    geometry_ = std::exchange(other.geometry_, nullptr);
    errors_ = std::move(other.errors_);
  }
  return *this;
}

void EmbreeGeometry::Commit() {
  rtcCommitGeometry(geometry_);
  ThrowIfError("rtcCommitGeometry");
}

void EmbreeGeometry::ThrowIfError(const std::string& where) const {
  if (errors_ != nullptr) CheckState(device_, errors_.get(), where);
}

EmbreeScene::EmbreeScene(const EmbreeDevice& device)
    : device_(device.get()), errors_(device.error_state()) {
  if (device_ == nullptr) throw EmbreeError("EmbreeScene: device was moved from");
  rtcRetainDevice(device_);
  scene_ = rtcNewScene(device_);
  if (scene_ == nullptr) {
    CheckState(device_, errors_.get(), "rtcNewScene");
    throw EmbreeError("Embree error in rtcNewScene: null scene");
  }
  CheckState(device_, errors_.get(), "rtcNewScene");
}

EmbreeScene::~EmbreeScene() {
  if (scene_ != nullptr) rtcReleaseScene(scene_);
  if (device_ != nullptr) rtcReleaseDevice(device_);
}

EmbreeScene::EmbreeScene(EmbreeScene&& other) noexcept
    : device_(std::exchange(other.device_, nullptr)),
      scene_(std::exchange(other.scene_, nullptr)),
      errors_(std::move(other.errors_)) {}

EmbreeScene& EmbreeScene::operator=(EmbreeScene&& other) noexcept {
  if (this != &other) {
    if (scene_ != nullptr) rtcReleaseScene(scene_);
    if (device_ != nullptr) rtcReleaseDevice(device_);
    device_ = std::exchange(other.device_, nullptr);
    scene_ = std::exchange(other.scene_, nullptr);
    errors_ = std::move(other.errors_);
  }
  return *this;
}

unsigned int EmbreeScene::Attach(const EmbreeGeometry& geometry) {
  const unsigned int id = rtcAttachGeometry(scene_, geometry.get());
  CheckState(device_, errors_.get(), "rtcAttachGeometry");
  return id;
}

void EmbreeScene::Commit() {
  rtcCommitScene(scene_);
  CheckState(device_, errors_.get(), "rtcCommitScene");
}

}  // namespace lego
