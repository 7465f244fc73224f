// Helpers for render tests: draw one frame off-screen, compare frames, and
// sort a pixel into the colour class of what the scene draws there.
#pragma once

#include <map>
#include <string>

#include "engine/sim/simulation.hpp"
#include "render/camera.hpp"
#include "render/image.hpp"
#include "render/scene.hpp"

namespace wire::render {

// Scene options without the HUD (pictures compared pixel by pixel).
SceneOptions no_hud();

// The simulation's current state as `camera` sees it, width x height.
Image render_frame(const engine::Simulation& sim, const CameraSpec& camera, int width, int height,
                   const SceneOptions& opt);

struct FrameDiff {
  double psnr = 0;          // dB over RGB; infinity for identical frames
  double far_fraction = 0;  // pixels off by more than 48 in some channel
};
// Frames of different sizes compare as entirely different.
FrameDiff compare(const Image& a, const Image& b);

// ffprobe's view of a video's first stream (codec_name, width, height,
// pix_fmt, nb_read_frames counted by decoding, duration); "error" holds
// anything else it printed.
std::map<std::string, std::string> probe_video(const std::string& path);

enum class ColourClass { floor, shelf, responder, fire, other };
// By hue and brightness, wide enough for lighting and blending: grey floor,
// blue racking, green responders, red to yellow fire.
ColourClass colour_class(Rgb c);
int distance(Rgb a, Rgba b);  // sum of channel differences
std::string describe(Rgb c);

}  // namespace wire::render
