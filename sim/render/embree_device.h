#pragma once

#include <embree3/rtcore.h>

#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace lego {

// An error reported by Embree (invalid argument, out of memory, ...). The
// message holds Embree's error code, its text and the wrapper call that found it.
class EmbreeError : public std::runtime_error {
 public:
  explicit EmbreeError(const std::string& what) : std::runtime_error(what) {}
};

namespace internal {
// First Embree error seen on a device since the last check; shared by the
// device and every scene or geometry made from it so the error callback's user
// pointer stays valid however the wrappers are moved or destroyed.
struct EmbreeErrorState {
  std::mutex mutex;
  RTCError code = RTC_ERROR_NONE;
  std::string message;
};
}  // namespace internal

// Owns one RTCDevice (move-only). Embree's error callback records every error
// on the device; the wrappers below check after each call they make and throw
// EmbreeError, so an Embree failure never passes silently. (The callback itself
// does not throw: it runs inside Embree's C API.)
class EmbreeDevice {
 public:
  // Creates a device with Embree's configuration string (e.g. "threads=2");
  // throws EmbreeError when Embree cannot create it.
  explicit EmbreeDevice(const std::string& config = "");
  ~EmbreeDevice();
  EmbreeDevice(EmbreeDevice&& other) noexcept;
  EmbreeDevice& operator=(EmbreeDevice&& other) noexcept;
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;

  // The raw handle (not retained; valid while this object or a scene made
  // from it lives). Null only after being moved from.
  RTCDevice get() const { return device_; }

  // Throws EmbreeError naming `where` if Embree reported an error since the
  // last check (through the callback or rtcGetDeviceError), and clears it.
  void ThrowIfError(const std::string& where) const;

  // The shared error record; used by EmbreeScene and EmbreeGeometry.
  const std::shared_ptr<internal::EmbreeErrorState>& error_state() const { return errors_; }

 private:
  RTCDevice device_ = nullptr;
  std::shared_ptr<internal::EmbreeErrorState> errors_;
};

// Owns one RTCGeometry (move-only); retains its device while it lives.
class EmbreeGeometry {
 public:
  // Creates a geometry of `type` on `device`; throws EmbreeError on failure.
  EmbreeGeometry(const EmbreeDevice& device, RTCGeometryType type);
  ~EmbreeGeometry();
  EmbreeGeometry(EmbreeGeometry&& other) noexcept;
  EmbreeGeometry& operator=(EmbreeGeometry&& other) noexcept;
  EmbreeGeometry(const EmbreeGeometry&) = delete;
  EmbreeGeometry& operator=(const EmbreeGeometry&) = delete;

  // The raw handle (not retained). Null only after being moved from.
  RTCGeometry get() const { return geometry_; }

  // rtcCommitGeometry, then throws EmbreeError if Embree reported an error.
  void Commit();
  // Throws EmbreeError naming `where` if the device reported an error.
  void ThrowIfError(const std::string& where) const;

 private:
  RTCDevice device_ = nullptr;  // retained
  RTCGeometry geometry_ = nullptr;
  std::shared_ptr<internal::EmbreeErrorState> errors_;
};

// Owns one RTCScene (move-only); retains its device while it lives.
class EmbreeScene {
 public:
  // Creates an empty scene on `device`; throws EmbreeError on failure.
  explicit EmbreeScene(const EmbreeDevice& device);
  ~EmbreeScene();
  EmbreeScene(EmbreeScene&& other) noexcept;
  EmbreeScene& operator=(EmbreeScene&& other) noexcept;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // The raw handle for ray queries (not retained). Null only after a move.
  RTCScene get() const { return scene_; }

  // Attaches a committed geometry (the scene keeps its own reference) and
  // returns its geometry ID; throws EmbreeError on failure.
  unsigned int Attach(const EmbreeGeometry& geometry);
  // Builds the BVH; throws EmbreeError on failure. Call before any query.
  void Commit();

 private:
  RTCDevice device_ = nullptr;  // retained
  RTCScene scene_ = nullptr;
  std::shared_ptr<internal::EmbreeErrorState> errors_;
};

}  // namespace lego
