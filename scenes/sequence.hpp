// RGB-D sequences in the TUM RGB-D benchmark's layout as scenes: every k-th frame a reference
// image, the trajectory a path, the other frames' photographs the truth of the path's frames.
#pragma once

#include <string>

#include "model/ibrw/camera.hpp"
#include "scenes/scene_file.hpp"

namespace we::scenes {

struct SequenceOptions {
  int every = 10;                              // every k-th associated frame is a reference image
  ibrw::Intrinsics k{525, 525, 319.5, 239.5};  // OpenCV's convention, TUM's recommended defaults
  double depth_factor = 5000;                  // depth PNG units a metre (TUM: 5000)
  double max_difference_s = 0.02;              // how far a depth or pose may be from its colour frame
};

// Whether `folder` holds a TUM sequence (rgb.txt, depth.txt and groundtruth.txt).
bool is_tum_sequence(const std::string& folder);

// The scene of a TUM sequence: `rgb.txt` and `depth.txt` ("timestamp file" a line), `groundtruth.txt`
// ("timestamp tx ty tz qx qy qz qw", camera to world, the camera OpenCV's: x right, y down, z
// forward); '#' lines are comments. Each colour frame takes the nearest depth frame and the pose
// interpolated at its time (linearly, and by slerp); a frame without a depth or a pose within
// `max_difference_s` is left out. Associated frame i is a reference image `f<i>` when i is a
// multiple of `every`; paths, their keyframes 1/30 s apart (frame k of the path at 30 Hz is
// keyframe k), each with its photograph: `typ` the frames that are not references (the held-out
// frames), `all` every frame. Throws SceneError "file:line: what; expected ..." for a malformed line.
SceneDesc read_tum_sequence(const std::string& folder, const SequenceOptions& options = {});

}  // namespace we::scenes
