// URDF reading through urdfdom (see urdf_document.hpp).
#include "model/urdf_document.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "foresight/core/error.hpp"
#include "io/file_checks.hpp"
#include "io/input_file.hpp"
#include "model/urdf_limits.hpp"

namespace foresight::urdf_document {
namespace {

/// Captures urdfdom's console_bridge errors so that they become one InputError line.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty())
      first_error = text;
  }
  std::string first_error;
};

/// Whether following parents from some link of `model` never reaches a root: its joints loop.
/// urdfdom does not check (ros/urdfdom#154): a joint whose child is its own parent or an
/// ancestor still gives a model when some other link is left without a parent.
bool joints_loop(const urdf::ModelInterface& model) {
  for (const auto& [name, link] : model.links_) {
    urdf::LinkConstSharedPtr l = link;
    for (std::size_t up = 0; l && up <= model.links_.size(); ++up) l = l->getParent();
    if (l) return true;
  }
  return false;
}

/// Drops a model whose links may hold each other in a loop of shared pointers (children hold
/// their children; a loop would never be freed).
void release(urdf::ModelInterfaceSharedPtr& model) {
  if (model)
    for (auto& [name, link] : model->links_) {
      link->child_links.clear();
      link->child_joints.clear();
    }
  model.reset();
}

/// The whole file, refused when it is not a regular file or holds more than kMaxUrdfBytes.
std::string read_bounded(const std::string& path) {
  return io::read_whole_file(path, kMaxUrdfBytes, "the most a URDF may hold");
}

}  // namespace

urdf::ModelInterfaceSharedPtr parse_urdf_file(const std::string& path) {
  const std::string text = read_bounded(path);
  // TinyXML recurses once per nested element and urdfdom's cost grows with the counts:
  // bounded first, by a scan that does not recurse.
  check_urdf_limits(path, text);
  // urdfdom passes some text from the file to console_bridge as a printf format string, so a
  // '%' in an attribute would be interpreted (a "%n" crashes). It also logs an error and drops
  // the element for some malformed elements (a visual with a bad origin) yet returns a model.
  // So the file is first parsed with every '%' replaced, only to capture urdfdom's first error,
  // and then, without an output handler (console_bridge then formats nothing), for the model.
  std::string safe = text;
  std::replace(safe.begin(), safe.end(), '%', '?');
  CapturingHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr check = urdf::parseURDF(safe);
  console_bridge::restorePreviousOutputHandler();
  const bool parsed = check != nullptr, loops = parsed && joints_loop(*check);
  release(check);
  if (loops) throw InputError::in_file(path, "malformed URDF: its joints form a loop");
  if (!parsed || !handler.first_error.empty()) {
    std::string why = handler.first_error.empty() ? "not a valid URDF" : handler.first_error;
    std::replace(why.begin(), why.end(), '\n', ' ');
    throw InputError::in_file(path, "malformed URDF: " + why);
  }
  console_bridge::noOutputHandler();
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text);
  console_bridge::restorePreviousOutputHandler();
  // No loop check again: the first parse refused duplicate link names, so replacing '%' kept
  // the names apart and both parses have the same joint graph.
  if (!model) throw InputError::in_file(path, "malformed URDF: not a valid URDF");
  return model;
}

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(Eigen::Vector3d(p.position.x, p.position.y, p.position.z));
  t.rotate(Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z));
  return t;
}

Eigen::Isometry3d pose_in_root(const urdf::LinkConstSharedPtr& link) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (urdf::LinkConstSharedPtr l = link; l && l->parent_joint; l = l->getParent())
    t = to_eigen(l->parent_joint->parent_to_joint_origin_transform) * t;
  return t;
}

std::string resolve_mesh_path(const std::string& urdf_path, const std::string& filename) {
  std::string f = filename;
  const std::string file_scheme = "file://";
  const std::string package_scheme = "package://";
  if (f.rfind(file_scheme, 0) == 0) return f.substr(file_scheme.size());
  const std::filesystem::path dir = std::filesystem::path(urdf_path).parent_path();
  if (f.rfind(package_scheme, 0) == 0) {
    // package://NAME/rest: NAME is taken to be a directory at or above the URDF's directory.
    const std::string rest = f.substr(package_scheme.size());
    const std::string package = rest.substr(0, rest.find('/'));
    const std::string inside =
        rest.find('/') == std::string::npos ? "" : rest.substr(rest.find('/') + 1);
    for (std::filesystem::path p = std::filesystem::absolute(dir); !p.empty();
         p = p.parent_path()) {
      if (p.filename() == package) return (p / inside).string();
      if (p == p.parent_path()) break;
    }
    throw InputError::in_file(urdf_path, "cannot resolve mesh '" + filename + "'");
  }
  const std::filesystem::path p(f);
  return p.is_absolute() ? f : (dir / p).string();
}

/// The collision mesh of `link` (or its visual mesh when it has no collision), in the root frame.
TriangleMesh link_mesh(const std::string& urdf_path, const urdf::LinkConstSharedPtr& link) {
  urdf::GeometrySharedPtr geometry;
  urdf::Pose origin;
  if (link->collision && link->collision->geometry) {
    geometry = link->collision->geometry;
    origin = link->collision->origin;
  } else if (link->visual && link->visual->geometry) {
    geometry = link->visual->geometry;
    origin = link->visual->origin;
  }
  if (!geometry || geometry->type != urdf::Geometry::MESH)
    throw InputError::in_file(urdf_path, "link '" + link->name + "' has no mesh geometry");
  const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
  if (mesh.filename.empty())
    throw InputError::in_file(urdf_path, "link '" + link->name + "' names an empty mesh file");
  return placed_mesh(urdf_path, "link '" + link->name + "'", mesh.filename, mesh.scale,
                     pose_in_root(link) * to_eigen(origin));
}

TriangleMesh placed_mesh(const std::string& urdf_path, const std::string& owner,
                         const std::string& filename, const urdf::Vector3& scale,
                         const Eigen::Isometry3d& X_RM) {
  require_mesh_scale(urdf_path, owner, {scale.x, scale.y, scale.z});
  TriangleMesh out = load_mesh(resolve_mesh_path(urdf_path, filename), {scale.x, scale.y, scale.z});
  for (auto& v : out.vertices_m) {
    const Eigen::Vector3d p = X_RM * Eigen::Vector3d(v[0], v[1], v[2]);
    if (!(p.array().abs() <= io::kMaxAbsCoordinateM).all()) {
      throw InputError::in_file(urdf_path, owner + ": a vertex of its mesh is " +
                                               (p.allFinite() ? "farther than 1 km from the root"
                                                              : std::string("not finite")) +
                                               " once placed by its origin");
    }
    v = {p.x(), p.y(), p.z()};
  }
  return out;
}

void require_in_range(const std::string& path, const std::string& what, double value_m, double lo_m,
                      double hi_m) {
  if (!(value_m >= lo_m && value_m <= hi_m)) {
    std::ostringstream s;
    s << what << " " << value_m << " m is outside the plausible range [" << lo_m << ", " << hi_m
      << "] m (units must be metres)";
    throw InputError::in_file(path, s.str());
  }
}

}  // namespace foresight::urdf_document
