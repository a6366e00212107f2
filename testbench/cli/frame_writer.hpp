// A run's frame files (PNG and EXR) written on a thread of their own, off the frames' critical path.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>

#include "model/ibrw/camera.hpp"
#include "model/ibrw/image.hpp"

namespace we::cli {

// Writes each frame given as a PNG and an EXR, in the order given, each file atomically (the
// scenes' writers write a temporary name, then rename it). At most kQueued frames wait, so a slow
// disk holds the run back rather than filling memory. The first error is kept: add() and finish()
// rethrow it, and nothing is written after it. The destructor writes nothing more and joins.
class FrameWriter {
 public:
  static constexpr std::size_t kQueued = 2;

  FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;
  ~FrameWriter();

  // Queues `image` (copied) for `png` and `exr` (the EXR's header camera: `camera`).
  void add(std::string png, std::string exr, const ibrw::Camera& camera, const ibrw::Image& image);
  // Waits until every frame given is written; rethrows the first error.
  void finish();

 private:
  struct Frame {
    std::string png, exr;
    ibrw::Camera camera;
    ibrw::Image image;
  };
  void loop();

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Frame> queue_;  // under mutex_, as the flags and the error
  bool writing_ = false, closing_ = false;
  std::exception_ptr failure_;
  std::thread thread_;  // last: starts when the rest is made
};

}  // namespace we::cli
