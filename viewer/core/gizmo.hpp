// The light direction as a point on a disc (the small sphere the side panel draws): the
// unit vector toward the light seen from the front, x right, y up, z toward the viewer.
#pragma once

#include "sketch/polygon.hpp"
#include "sketch/shading/sfs.hpp"

namespace sketch::viewer {

// The disc point (unit disc, x right, y up) of a light direction (normalized; z > 0).
Vec2 light_to_disc(const Light& l);
// The light direction of a disc point; points outside the disc go to its edge, and z
// stays ≥ 0.05 so the light is never behind the drawing plane.
Light disc_to_light(Vec2 p);

}  // namespace sketch::viewer
