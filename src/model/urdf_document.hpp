#pragma once
// Reading URDF files through urdfdom, for the robot and the arena loaders: the only header that
// shows urdfdom's types (and Eigen's), internal to src/model/.
#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include <Eigen/Geometry>
#include <string>

#include "foresight/model/mesh.hpp"

namespace foresight::urdf_document {

/// Parses a URDF file. Throws InputError `file: what` for a missing file, malformed XML or
/// URDF (urdfdom's first error), and joints that form a loop, and `file:line: what` for a file
/// beyond the bounds of urdf_limits.hpp (size, nesting, counts), checked before urdfdom.
urdf::ModelInterfaceSharedPtr parse_urdf_file(const std::string& path);

/// A urdfdom pose as an Eigen transform.
Eigen::Isometry3d to_eigen(const urdf::Pose& p);

/// Pose of `link` in the frame of the root link, composed along its chain of parent joints.
Eigen::Isometry3d pose_in_root(const urdf::LinkConstSharedPtr& link);

/// The file a URDF's mesh `filename` names: `file://` paths as they are, `package://NAME/...`
/// from the directory NAME at or above the URDF's directory, relative paths from the URDF's
/// directory. Throws InputError for a package it cannot find.
std::string resolve_mesh_path(const std::string& urdf_path, const std::string& filename);

/// The collision mesh of `link` (or its visual mesh when it has no collision), in the root
/// frame. Throws InputError when the link has no mesh or the mesh cannot be read.
TriangleMesh link_mesh(const std::string& urdf_path, const urdf::LinkConstSharedPtr& link);

/// The mesh `filename` of a URDF's <mesh> with its `scale`, loaded (load_mesh) and placed by
/// `X_RM` (the mesh's pose in the root frame). Throws InputError naming the URDF, `owner` (e.g.
/// "link 'base_link'") and the problem when the scale is not finite and positive or a placed
/// vertex is not finite or farther than 1 km from the root, and what load_mesh throws.
TriangleMesh placed_mesh(const std::string& urdf_path, const std::string& owner,
                         const std::string& filename, const urdf::Vector3& scale,
                         const Eigen::Isometry3d& X_RM);

/// Throws InputError naming `path` unless lo_m <= value_m <= hi_m (`what` names the quantity).
void require_in_range(const std::string& path, const std::string& what, double value_m, double lo_m,
                      double hi_m);

}  // namespace foresight::urdf_document
