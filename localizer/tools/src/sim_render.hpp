#pragma once
// The simulator's camera: casts a ray per pixel into the scene (ground, solids, the skyline), then
// does to the picture what a real camera does: auto-exposure that lags behind the light, vignetting,
// motion blur along the optical flow, lens blur, shot and read noise, 8-bit clipping.
#include "sim_scene.hpp"

#include "lanemap/localizer/camera_model.hpp"
#include "lanemap/localizer/image_io.hpp"

#include <cstdint>
#include <vector>

namespace lanemap::loc::sim {

struct FramePose {
    int index = 0;
    double t = 0;            ///< seconds
    Point2 p;                ///< vehicle origin, world frame, metres
    double heading = 0, roll = 0, pitch = 0; ///< radians
    double speed = 0;        ///< m/s
    std::vector<Solid> movers; ///< vehicles moving with the traffic, this frame
};

class Camera {
public:
    Camera(const Scene& scene, const CameraModel& model, std::uint64_t seed);
    /// Renders one frame (BGR). Frames must come in order: the exposure follows the light with a lag.
    void render(const FramePose& pose, RasterImage& out);
    /// Of the last frame's pixels that would see the ground within kRoadRange metres, the share a
    /// mover (a vehicle of the traffic) hid: the `occlusion` fault steers its vehicles by it.
    double hidden_share() const { return hidden_share_; }
    static constexpr double kRoadRange = 40.0;

private:
    const Scene& scene_;
    CameraModel cam_;
    std::uint64_t seed_;
    double gain_ = 1.0;      ///< auto-exposure gain, carried from frame to frame
    double hidden_share_ = 0;
    std::vector<float> radiance_, depth_, work_;
};

} // namespace lanemap::loc::sim
