#include "gnnav/runtime/robot_description.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <vector>

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "gnnav/common/error.h"
#include "gnnav/common/utf8.h"

namespace gnnav::runtime {
namespace {

// urdfdom reports why a document is rejected only through console_bridge (stderr) and returns
// null. To put that reason into the exception, errors are captured for the duration of the
// parse. console_bridge's handler is process-global, hence the mutex; warnings still go to
// whatever handler the application had installed.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  explicit CapturingHandler(console_bridge::OutputHandler* previous) : previous_(previous) {}
  void log(const std::string& text, console_bridge::LogLevel level, const char* filename, int line) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors_.empty()) errors_ += "; ";
      errors_ += text;
    } else if (previous_ != nullptr) {
      previous_->log(text, level, filename, line);
    }
  }
  const std::string& errors() const { return errors_; }

 private:
  console_bridge::OutputHandler* previous_;
  std::string errors_;
};

urdf::ModelInterfaceSharedPtr parse_urdf_capturing(const std::string& xml, std::string* errors) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CapturingHandler handler(console_bridge::getOutputHandler());
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {  // some malformed numbers throw instead of logging
    handler.log(e.what(), console_bridge::CONSOLE_BRIDGE_LOG_ERROR, __FILE__, __LINE__);
    model.reset();
  }
  console_bridge::restorePreviousOutputHandler();
  *errors = handler.errors();
  return model;
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

const char* joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

Eigen::Isometry3d to_eigen(const urdf::Pose& p) {
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  if (!(q.norm() > 0.0)) q = Eigen::Quaterniond::Identity();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = q.normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

// Joint position policy: who decides where each movable joint sits while composing a pose.
using PositionFn = std::function<double(const urdf::Joint&)>;

class Kinematics {
 public:
  Kinematics(const urdf::ModelInterface& model, std::string name) : model_(model), name_(std::move(name)) {}

  urdf::LinkConstSharedPtr link(const std::string& link_name, const char* role) const {
    urdf::LinkConstSharedPtr l = model_.getLink(link_name);
    if (!l) {
      throw Error(name_ + ": robot '" + model_.getName() + "' has no " + role + " link '" + link_name +
                  "' (set RobotDescriptionOptions to the frame name used in this URDF)");
    }
    return l;
  }

  // Joints from `l` up to the root, nearest first. urdfdom accepts some malformed trees whose
  // parent links form a cycle (found by the urdf fuzz target): a walk longer than the number of
  // links is one, and is refused rather than followed forever.
  std::vector<urdf::JointConstSharedPtr> joints_to_root(urdf::LinkConstSharedPtr l) const {
    std::vector<urdf::JointConstSharedPtr> joints;
    const std::string start = l ? l->name : "";
    while (l && l->parent_joint) {
      if (joints.size() > model_.links_.size()) {
        throw Error(name_ + ": the links above '" + start + "' form a cycle (joint '" + l->parent_joint->name +
                    "' leads back down the tree); a URDF must be a tree");
      }
      joints.push_back(l->parent_joint);
      l = l->getParent();
    }
    return joints;
  }

  // Pose of `target` in `base`: up from both to their deepest common ancestor, then composed
  // from the joint origins and motions. Floating and planar joints have no meaningful "zero"
  // (they are a free body, e.g. a world-fixed camera next to a mobile base), so a path through
  // one means the two links are not rigidly chained.
  Eigen::Isometry3d pose_in(const urdf::Link& base, const urdf::Link& target, const PositionFn& position) const {
    const auto base_up = joints_to_root(model_.getLink(base.name));
    const auto target_up = joints_to_root(model_.getLink(target.name));
    // Common suffix (the shared path to the root) is irrelevant; trim it.
    size_t nb = base_up.size(), nt = target_up.size();
    while (nb > 0 && nt > 0 && base_up[nb - 1] == target_up[nt - 1]) {
      --nb;
      --nt;
    }
    Eigen::Isometry3d ancestor_to_base = Eigen::Isometry3d::Identity();
    for (size_t i = nb; i-- > 0;) ancestor_to_base = ancestor_to_base * transform(*base_up[i], base, target, position);
    Eigen::Isometry3d ancestor_to_target = Eigen::Isometry3d::Identity();
    for (size_t i = nt; i-- > 0;)
      ancestor_to_target = ancestor_to_target * transform(*target_up[i], base, target, position);
    return ancestor_to_base.inverse() * ancestor_to_target;
  }

  const std::string& name() const { return name_; }
  const urdf::ModelInterface& model() const { return model_; }

 private:
  Eigen::Isometry3d transform(const urdf::Joint& j, const urdf::Link& base, const urdf::Link& target,
                              const PositionFn& position) const {
    const Eigen::Isometry3d origin = to_eigen(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::FIXED) return origin;
    if (j.type != urdf::Joint::REVOLUTE && j.type != urdf::Joint::CONTINUOUS && j.type != urdf::Joint::PRISMATIC) {
      throw Error(name_ + ": no rigid kinematic chain between '" + base.name + "' and '" + target.name +
                  "': the path crosses " + joint_type_name(j.type) + " joint '" + j.name + "'");
    }
    Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    if (!(axis.norm() > 1e-9) || !axis.allFinite()) {
      throw Error(name_ + ": joint '" + j.name + "' has a zero or invalid axis");
    }
    axis.normalize();
    const double q = position(j);
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (j.type == urdf::Joint::PRISMATIC) {
      motion.translation() = q * axis;
    } else {
      motion.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
    }
    return origin * motion;
  }

  const urdf::ModelInterface& model_;
  std::string name_;
};

bool has_limits(const urdf::Joint& j) {
  return j.limits && (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::PRISMATIC);
}

// Nominal position: options.joint_positions[name] (validated against the limits) or 0 clamped
// into the limits.
PositionFn nominal_positions(const RobotDescriptionOptions& options) {
  return [&options](const urdf::Joint& j) {
    auto it = options.joint_positions.find(j.name);
    if (it != options.joint_positions.end()) return it->second;
    if (has_limits(j)) return std::clamp(0.0, j.limits->lower, j.limits->upper);
    return 0.0;
  };
}

void validate_joint_positions(const urdf::ModelInterface& model, const RobotDescriptionOptions& options,
                              const std::string& name) {
  for (const auto& [joint_name, q] : options.joint_positions) {
    urdf::JointConstSharedPtr j = model.getJoint(joint_name);
    if (!j) throw Error(name + ": joint_positions names joint '" + joint_name + "', which is not in the URDF");
    if (!std::isfinite(q)) throw Error(name + ": joint_positions['" + joint_name + "'] is not finite");
    if (has_limits(*j) && (q < j->limits->lower || q > j->limits->upper)) {
      throw Error(name + ": joint_positions['" + joint_name + "'] = " + fmt(q) + " is outside its limits [" +
                  fmt(j->limits->lower) + ", " + fmt(j->limits->upper) + "]");
    }
  }
}

void check_limits(const urdf::ModelInterface& model, const std::string& name) {
  for (const auto& [joint_name, j] : model.joints_) {
    if (!has_limits(*j)) continue;
    if (!std::isfinite(j->limits->lower) || !std::isfinite(j->limits->upper) || j->limits->lower > j->limits->upper) {
      throw Error(name + ": joint '" + joint_name + "' has invalid limits [" + fmt(j->limits->lower) + ", " +
                  fmt(j->limits->upper) + "]");
    }
  }
}

// Accumulates an xy bounding box and an upper bound on the distance from the base origin.
struct Extent {
  Eigen::Vector2d min = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d max = -Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  double radius = 0.0;  // max over contributors of their own exact bound
  int contributors = 0;

  void add_point(const Eigen::Vector3d& p, double r = 0.0) {
    min = min.cwiseMin(p.head<2>() - Eigen::Vector2d::Constant(r));
    max = max.cwiseMax(p.head<2>() + Eigen::Vector2d::Constant(r));
    radius = std::max(radius, p.head<2>().norm() + r);
    ++contributors;
  }
  void add_box(const Eigen::Isometry3d& pose, const Eigen::Vector3d& half) {
    double r = 0.0;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d corner((i & 1) ? half.x() : -half.x(), (i & 2) ? half.y() : -half.y(),
                                   (i & 4) ? half.z() : -half.z());
      const Eigen::Vector3d p = pose * corner;
      min = min.cwiseMin(p.head<2>());
      max = max.cwiseMax(p.head<2>());
      r = std::max(r, p.head<2>().norm());
    }
    radius = std::max(radius, r);
    ++contributors;
  }
  // Returns false for meshes (no extent without the mesh file).
  bool add_primitive(const Eigen::Isometry3d& pose, const urdf::Geometry& g) {
    switch (g.type) {
      case urdf::Geometry::SPHERE:
        add_point(pose.translation(), static_cast<const urdf::Sphere&>(g).radius);
        return true;
      case urdf::Geometry::BOX: {
        const auto& d = static_cast<const urdf::Box&>(g).dim;
        add_box(pose, Eigen::Vector3d(d.x, d.y, d.z) / 2.0);
        return true;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(g);
        const double saved = radius;
        add_box(pose, Eigen::Vector3d(c.radius, c.radius, c.length / 2.0));
        // A vertical cylinder (e.g. a round base) is bounded by its radius, not its square.
        const Eigen::Vector3d axis = pose.linear().col(2);
        const double half_len_xy = axis.head<2>().norm() * c.length / 2.0;
        radius = std::max(saved, pose.translation().head<2>().norm() + c.radius + half_len_xy);
        return true;
      }
      default: return false;
    }
  }
  bool usable() const { return contributors > 0 && (max - min).minCoeff() > 1e-6 && (max - min).allFinite(); }
};

std::vector<urdf::CollisionSharedPtr> collisions_of(const urdf::Link& l) {
  if (!l.collision_array.empty()) return l.collision_array;
  if (l.collision) return {l.collision};
  return {};
}

void compute_footprint(const Kinematics& kin, const urdf::Link& base, const RobotDescriptionOptions& options,
                       const PositionFn& position, RobotDescription& out) {
  Extent extent;
  const auto base_collisions = collisions_of(base);
  bool all_primitive = !base_collisions.empty();
  for (const auto& c : base_collisions) {
    if (!c || !c->geometry || c->geometry->type == urdf::Geometry::MESH) all_primitive = false;
  }
  if (all_primitive) {
    for (const auto& c : base_collisions) extent.add_primitive(to_eigen(c->origin), *c->geometry);
    out.footprint_source = FootprintSource::kCollisionPrimitive;
    out.footprint_note = "base_link collision geometry (" + std::to_string(base_collisions.size()) + " primitive(s))";
  }

  if (!extent.usable()) {
    extent = Extent{};
    std::vector<std::string> used;
    for (const auto& child : base.child_links) {
      const urdf::Joint& j = *child->parent_joint;
      if (j.type == urdf::Joint::FLOATING || j.type == urdf::Joint::PLANAR) continue;
      const Eigen::Isometry3d child_pose = kin.pose_in(base, *child, position);
      bool primitive = false;
      for (const auto& c : collisions_of(*child)) {
        if (c && c->geometry)
          primitive = extent.add_primitive(child_pose * to_eigen(c->origin), *c->geometry) || primitive;
      }
      if (!primitive && j.type == urdf::Joint::CONTINUOUS && child_pose.translation().z() > 0.0) {
        // A wheel: its disc spans the horizontal direction perpendicular to its axle, and on a
        // base that stands on the floor its radius is the axle height.
        const Eigen::Vector3d axle = child_pose.linear() * Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
        Eigen::Vector3d along = axle.cross(Eigen::Vector3d::UnitZ());
        const double r = child_pose.translation().z();
        if (along.norm() > 1e-9) {
          along.normalize();
          extent.add_point(child_pose.translation() + r * along);
          extent.add_point(child_pose.translation() - r * along);
        }
        extent.add_point(child_pose.translation());
        primitive = true;
      }
      if (!primitive) extent.add_point(child_pose.translation());
      used.push_back(child->name);
    }
    std::string mesh_note;
    if (!base_collisions.empty() && base_collisions.front()->geometry &&
        base_collisions.front()->geometry->type == urdf::Geometry::MESH) {
      mesh_note = "mesh " + static_cast<const urdf::Mesh&>(*base_collisions.front()->geometry).filename;
    } else {
      mesh_note = "no primitive collision geometry";
    }
    if (extent.usable()) {
      out.footprint_source = FootprintSource::kChildGeometry;
      out.footprint_note = "estimated from base_link's " + std::to_string(used.size()) +
                           " attached links (base_link collision is " + mesh_note + ")";
      // The children only sample the body; bound the circle by the box, not by the samples.
      extent.radius = std::numeric_limits<double>::infinity();
    }
  }

  if (!extent.usable()) {
    extent = Extent{};
    extent.add_box(Eigen::Isometry3d::Identity(), Eigen::Vector3d(options.default_footprint_length_m / 2.0,
                                                                  options.default_footprint_width_m / 2.0, 0.0));
    out.footprint_source = FootprintSource::kDefault;
    out.footprint_note = "default dimensions from RobotDescriptionOptions (nothing usable in the URDF)";
  }

  const double m = options.footprint_margin_m;
  out.footprint_min_xy = extent.min - Eigen::Vector2d::Constant(m);
  out.footprint_max_xy = extent.max + Eigen::Vector2d::Constant(m);
  out.footprint_length_m = out.footprint_max_xy.x() - out.footprint_min_xy.x();
  out.footprint_width_m = out.footprint_max_xy.y() - out.footprint_min_xy.y();
  const Eigen::Vector2d far(std::max(-extent.min.x(), extent.max.x()), std::max(-extent.min.y(), extent.max.y()));
  out.footprint_radius_m = std::min(extent.radius, far.norm()) + m;
}

}  // namespace

RobotDescription parse_robot_description(const std::string& urdf_xml, const std::string& name_for_errors,
                                         const RobotDescriptionOptions& options) {
  const std::string& name = name_for_errors;
  if (urdf_xml.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw Error(name + ": not a URDF: the document is empty");
  }
  // Before urdfdom sees it: TinyXML reads past the end of text that is not valid UTF-8.
  if (const size_t bad = first_invalid_utf8(urdf_xml); bad != std::string::npos) {
    throw Error(name + ": byte " + std::to_string(bad) + ": not valid UTF-8 (a URDF is UTF-8 XML)");
  }
  if (!std::isfinite(options.footprint_margin_m) || options.footprint_margin_m < 0.0) {
    throw Error(name + ": footprint_margin_m must be finite and >= 0, got " + fmt(options.footprint_margin_m));
  }
  std::string parse_errors;
  const urdf::ModelInterfaceSharedPtr model = parse_urdf_capturing(urdf_xml, &parse_errors);
  if (!model) {
    throw Error(name + ": not a URDF (urdfdom rejected it" +
                (parse_errors.empty() ? std::string(")") : "): " + parse_errors));
  }
  check_limits(*model, name);
  validate_joint_positions(*model, options, name);

  const Kinematics kin(*model, name);
  const urdf::LinkConstSharedPtr base = kin.link(options.base_link, "base");
  const urdf::LinkConstSharedPtr camera = kin.link(options.camera_link, "camera");
  const PositionFn nominal = nominal_positions(options);

  RobotDescription out;
  out.name = model->getName();
  out.base_link = options.base_link;
  out.camera_link = options.camera_link;

  out.camera_in_base = kin.pose_in(*base, *camera, nominal);
  out.camera_height_m = out.camera_in_base.translation().z();

  compute_footprint(kin, *base, options, nominal, out);

  // Lift: its joint limits, and (below) the gripper height at both ends.
  const urdf::JointConstSharedPtr lift = options.lift_joint.empty() ? nullptr : model->getJoint(options.lift_joint);
  if (lift && has_limits(*lift)) {
    out.has_lift = true;
    out.lift_range_min_m = lift->limits->lower;
    out.lift_range_max_m = lift->limits->upper;
  }

  const urdf::LinkConstSharedPtr gripper =
      options.gripper_link.empty() ? nullptr : model->getLink(options.gripper_link);
  if (gripper) {
    out.has_arm = true;
    auto extended = [&](std::function<double(const urdf::Joint&)> lift_pos) -> PositionFn {
      return [&, lift_pos](const urdf::Joint& j) {
        if (lift && j.name == lift->name) return lift_pos(j);
        if (j.type == urdf::Joint::PRISMATIC && has_limits(j)) return j.limits->upper;
        return nominal(j);
      };
    };
    const auto at_upper = [](const urdf::Joint& j) { return has_limits(j) ? j.limits->upper : 0.0; };
    const auto at_lower = [](const urdf::Joint& j) { return has_limits(j) ? j.limits->lower : 0.0; };
    const Eigen::Isometry3d g_high = kin.pose_in(*base, *gripper, extended(at_upper));
    out.arm_reach_m = g_high.translation().head<2>().norm();
    out.gripper_height_max_m = g_high.translation().z();
    out.gripper_height_min_m = kin.pose_in(*base, *gripper, extended(at_lower)).translation().z();
  }

  if (!out.camera_in_base.matrix().allFinite() || !std::isfinite(out.arm_reach_m) ||
      !std::isfinite(out.footprint_radius_m)) {
    throw Error(name + ": the URDF's origins produce non-finite poses");
  }
  return out;
}

RobotDescription load_robot_description(const std::string& urdf_path, const RobotDescriptionOptions& options) {
  std::error_code ec;
  if (std::filesystem::is_directory(urdf_path, ec)) {
    throw Error(urdf_path + ": cannot read URDF: is a directory");
  }
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) throw Error(urdf_path + ": cannot read URDF: " + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw Error(urdf_path + ": cannot read URDF: read error");
  return parse_robot_description(buffer.str(), urdf_path, options);
}

}  // namespace gnnav::runtime
