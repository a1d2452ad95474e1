#pragma once
// Bounds on a URDF's text, checked before urdfdom sees it: urdfdom's XML parser (TinyXML)
// recurses once per nested element (100 000 levels overflow the stack, 30 000 take 44 s) and
// checks each new attribute against the element's others (quadratic), and loading cost grows
// with the number of links, joints and meshes. Internal to src/model/.
#include <cstdint>
#include <string>
#include <string_view>

namespace foresight::urdf_document {

/// Largest URDF file read, in bytes (16 MiB; the shipped e-puck is 5 KB).
inline constexpr std::uintmax_t kMaxUrdfBytes = std::uintmax_t{16} << 20;
/// Deepest element nesting accepted (the root element is level 1). A URDF is four or five
/// levels deep (robot, link, visual, geometry, mesh); a Xacro-expanded one a few more.
inline constexpr int kMaxUrdfDepth = 64;
/// Most elements in the whole file (each link carries a handful).
inline constexpr long kMaxUrdfElements = 100000;
/// Most attributes on one element (a URDF element has at most six or so).
inline constexpr int kMaxUrdfAttributes = 64;
/// Most <link> elements, and most <joint> elements (the e-puck has 11 and 10).
inline constexpr long kMaxUrdfLinks = 2000;
inline constexpr long kMaxUrdfJoints = 2000;
/// Most <visual> and <collision> elements together.
inline constexpr long kMaxUrdfGeometries = 4000;
/// Most <mesh> elements: each one is a mesh file read through assimp.
inline constexpr long kMaxUrdfMeshes = 256;

/// Scans `text`, the contents of the URDF file `path`, without recursion (xml_scan), and
/// throws InputError `path:line: what` at the first element that nests deeper than
/// kMaxUrdfDepth, has more than kMaxUrdfAttributes attributes or exceeds one of the counts
/// above, and for a document type declaration with an internal subset.
void check_urdf_limits(const std::string& path, std::string_view text);

}  // namespace foresight::urdf_document
