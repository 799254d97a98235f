// Openings: LoD3 walls are cut around their windows and doors (CityGML
// polygons with interior rings), so removing or moving such a part would
// leave a see-through hole. Here the holes a part sits in are found and
// filled, so that the host stays closed where the part was.
//
// A hole is a boundary loop of a host element (edges of one triangle,
// vertices joined by position to 1e-6 m) that is not the host's largest
// loop (its outline), lies inside the outline in the outline's plane and
// runs against it (a loop that does not is another panel of the element). A part sits in a hole when, in the loop's
// best-fit plane, the 2D boxes of the loop and of the part's vertices overlap with IoU >= 0.5, and the part's centroid
// lies within max(0.3 m, half the loop's diagonal) of that plane. Filling a hole of a host that is one plane polygon
// with holes (every vertex within 1 mm of the outline's plane, triangles
// covering exactly the outline minus the holes, within 1 %) triangulates the
// host again from its outline and the holes still open (constrained
// Delaunay, geometry.h), wound as before: a wall of 40 window holes becomes
// two triangles once its windows are gone. Other hosts get the hole's own
// triangulation added, wound against the host's edges along the loop. Both
// use the host's existing vertices. Each hole is filled at most once.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "abstraction/members.h"
#include "mesh/model.h"

namespace gf::abstraction {

using Vec3 = mesh::Vec3;

struct Hole {
  std::uint32_t host = 0;                   // element id
  std::vector<std::uint32_t> loop;          // vertex indices into the host, in the host's edge direction
  Vec3 centroid{0, 0, 0}, normal{0, 0, 1};  // loop plane; normal to the outside
  Vec3 e1{1, 0, 0}, e2{0, 1, 0};            // in-plane axes
  std::array<double, 4> box{0, 0, 0, 0};    // the loop's 2D box in (e1, e2) about the centroid: x0, y0, x1, y1
  double diagonal = 0;                      // of that box, metres
};

class OpeningIndex {
 public:
  // Holes of every element of `model`; `front` turns their normals outside.
  OpeningIndex(const mesh::Model& model, const FrontOf& front);
  OpeningIndex() = default;  // no holes

  // The unfilled holes `part` sits in (indices into holes()), hosts other
  // than the ids in `exclude` (the part's own group).
  std::vector<std::size_t> holes_of(const mesh::Element& part, const std::vector<std::uint32_t>& exclude) const;

  // Fills hole `h` in `host` (the element the hole was found in, possibly
  // changed by earlier fills of this index only) and marks it filled.
  void fill(std::size_t h, mesh::Element& host);

  const std::vector<Hole>& holes() const { return holes_; }
  bool filled(std::size_t h) const { return filled_[h]; }

 private:
  struct Outline {
    std::vector<std::uint32_t> loop;  // the host's outline, vertex indices
    bool polygon = false;             // the host is that outline minus its holes, on one plane
  };
  std::vector<Hole> holes_;
  std::vector<bool> filled_;
  std::map<std::uint32_t, Outline> outlines_;  // by host id
};

}  // namespace gf::abstraction
