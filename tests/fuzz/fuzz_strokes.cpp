// Strokes files (abstract --strokes): the camera and strokes, how each
// stroke is classified and how they form sets.
#include <cmath>

#include "abstraction/sketch.h"
#include "fuzz.h"
#include "io/json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gf;
  return fuzz::run([&] {
    const abstraction::Sketch sketch =
        abstraction::parse_sketch(io::parse_json(fuzz::text(data, size), "strokes.json"), "strokes.json");
    const double diagonal = std::hypot(sketch.camera.width, sketch.camera.height);
    for (const abstraction::Stroke& s : sketch.strokes) abstraction::classify_stroke(s, diagonal);
    abstraction::stroke_sets(sketch);
  });
}
