// The bounds on a URDF's text (see urdf_limits.hpp).
#include "model/urdf_limits.hpp"

#include "foresight/core/error.hpp"
#include "model/xml_scan.hpp"

namespace foresight::urdf_document {
namespace {

/// Counts elements of each kind and refuses the first one beyond its maximum.
struct UrdfElementCounts {
  long elements = 0, links = 0, joints = 0, geometries = 0, meshes = 0;

  void add(const std::string& path, long line, std::string_view name) {
    const auto over = [&](long& count, long max, const std::string& what) {
      if (++count > max) {
        throw InputError::at_line(
            path, line,
            "more than " + std::to_string(max) + " " + what + " (the most a URDF may hold)");
      }
    };
    over(elements, kMaxUrdfElements, "XML elements");
    if (name == "link") over(links, kMaxUrdfLinks, "<link> elements");
    if (name == "joint") over(joints, kMaxUrdfJoints, "<joint> elements");
    if (name == "visual" || name == "collision")
      over(geometries, kMaxUrdfGeometries, "<visual> and <collision> elements");
    if (name == "mesh") over(meshes, kMaxUrdfMeshes, "<mesh> elements");
  }
};

}  // namespace

void check_urdf_limits(const std::string& path, std::string_view text) {
  UrdfElementCounts counts;
  xml_scan::scan_elements(path, text, kMaxUrdfDepth, kMaxUrdfAttributes,
                          [&](std::string_view name, long line) { counts.add(path, line, name); });
}

}  // namespace foresight::urdf_document
