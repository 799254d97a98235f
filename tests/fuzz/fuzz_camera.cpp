// Camera files: the io/camera.h camera (abstract's strokes, lod-chain
// --camera) with its frame, a projection and a pixel ray, and gestalt-group's
// --camera.
#include "fuzz.h"
#include "gestalt/settings.h"
#include "io/camera.h"
#include "io/json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gf;
  return fuzz::run([&] {
    const nlohmann::json doc = io::parse_json(fuzz::text(data, size), "camera.json");
    gestalt::VisibilityOptions visibility;
    fuzz::run([&] { gestalt::apply_camera(doc, "camera.json", visibility); });
    const io::Camera camera = io::parse_camera(doc, "camera.json");
    double x = 0, y = 0, depth = 0;
    io::project(camera, {1, 2, 3}, x, y, depth);
    io::CameraVec3 origin, direction;
    io::pixel_ray(camera, 0.5 * camera.width, 0.5 * camera.height, origin, direction);
  });
}
