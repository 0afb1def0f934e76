#pragma once
// Robot description (optional runtime component): the few numbers object search needs from a
// URDF -- where the camera is, how big the base is, how far and how high the gripper reaches.
// It reads the URDF once at start-up with urdfdom and keeps plain values, so nothing in the
// search loop depends on urdfdom or on a kinematics library.
//
// All poses and lengths are in metres in the base_link frame (x forward, y left, z up). For
// robots whose base_link sits on the floor (the Stretch does: its caster sphere touches z = 0)
// heights are therefore heights above the floor.
#include <map>
#include <string>

#include <Eigen/Geometry>

namespace gnnav::runtime {

struct RobotDescriptionOptions {
  // The frame every output is expressed in; the planner's robot reference point.
  std::string base_link = "base_link";

  // The frame the RGB images are expressed in. The default is the RealSense D435's colour
  // optical frame on the Stretch head (z along the view direction, x right, y down), i.e. the
  // frame the image intrinsics refer to; camera_link itself is the housing, not the sensor.
  std::string camera_link = "camera_color_optical_frame";

  // The link whose origin is the grasp point; used for arm_reach_m and the gripper heights.
  // When the URDF has no such link, has_arm is false (a camera-only robot is valid).
  std::string gripper_link = "link_grasp_center";

  // The vertical prismatic joint that carries the arm; gives the lift range. When the URDF has
  // no such joint, has_lift is false.
  std::string lift_joint = "joint_lift";

  // Positions (rad or m) for revolute, continuous and prismatic joints when composing poses.
  // A joint that is not listed sits at 0 clamped into its limits: for the Stretch that is head
  // pan/tilt 0 (camera looking straight ahead, level) and the lift at its bottom stop. The
  // Stretch camera chain goes base -> mast -> head, so the lift never moves the camera.
  // For arm_reach_m the prismatic joints between base and gripper are always at their upper
  // limits, whatever is given here.
  std::map<std::string, double> joint_positions;

  // Clearance added on every side of the base footprint (length and width grow by twice this,
  // the radius by this). 0 because the planner usually inflates the grid itself; set it when
  // the consumer uses footprint_radius_m directly as its inflation radius.
  double footprint_margin_m = 0.0;

  // Used only when neither base_link's collision geometry nor its child links give a
  // footprint (see FootprintSource::kDefault). 0.34 x 0.33 m is the Stretch RE2 base from
  // Hello Robot's published specifications, centred on base_link.
  double default_footprint_length_m = 0.34;
  double default_footprint_width_m = 0.33;
};

enum class FootprintSource {
  // base_link has a box, cylinder or sphere collision element: exact.
  kCollisionPrimitive,
  // base_link's collision geometry is a mesh (meshes are not shipped with the runtime) or
  // missing, so the footprint is the xy bounding box of base_link's directly attached child
  // links: their origins, their primitive collision geometry, and for wheels (continuous
  // joints) the wheel disc, whose radius is the axle height above base_link. For the Stretch
  // that is the two drive wheels and the rear caster, which bound the base.
  kChildGeometry,
  // Nothing usable: the Options' default dimensions, centred on base_link.
  kDefault,
};

struct RobotDescription {
  std::string name;         // <robot name="...">
  std::string base_link;    // as requested in the options
  std::string camera_link;  // as requested in the options

  // Axis-aligned bounding box of the base in base_link xy, margin included. base_link is not
  // necessarily its centre (the Stretch's is on the drive-wheel axle, near the front).
  Eigen::Vector2d footprint_min_xy = Eigen::Vector2d::Zero();
  Eigen::Vector2d footprint_max_xy = Eigen::Vector2d::Zero();
  double footprint_length_m = 0.0;  // extent along base x
  double footprint_width_m = 0.0;   // extent along base y
  // Radius of the circle about the base_link origin that contains the footprint box: the
  // rotation-invariant radius for inflating an occupancy grid around the robot reference point.
  double footprint_radius_m = 0.0;
  FootprintSource footprint_source = FootprintSource::kDefault;
  std::string footprint_note;  // human-readable: which geometry the footprint came from

  // Pose of camera_link in base_link with the joints at the positions documented in
  // RobotDescriptionOptions::joint_positions. camera_height_m is its z.
  Eigen::Isometry3d camera_in_base = Eigen::Isometry3d::Identity();
  double camera_height_m = 0.0;

  // Horizontal (xy) distance from the base_link origin to the gripper_link origin with every
  // prismatic joint on the chain at its upper limit (telescoping arm fully out) and the other
  // joints at their documented positions. 0 when !has_arm.
  bool has_arm = false;
  double arm_reach_m = 0.0;
  // Height of the gripper_link origin with the lift at its lower / upper limit (arm extended).
  double gripper_height_min_m = 0.0;
  double gripper_height_max_m = 0.0;

  // Limits of the lift joint (joint coordinates, metres of travel). 0 when !has_lift.
  bool has_lift = false;
  double lift_range_min_m = 0.0;
  double lift_range_max_m = 0.0;
};

// Reads and parses the URDF file. Throws gnnav::Error naming the file when it cannot be read,
// is not a URDF, lacks the base or camera link, or has no rigid chain between them.
RobotDescription load_robot_description(const std::string& urdf_path, const RobotDescriptionOptions& options = {});

// Same from an XML string; name_for_errors (a path or "<inline>") prefixes every message.
RobotDescription parse_robot_description(const std::string& urdf_xml, const std::string& name_for_errors,
                                         const RobotDescriptionOptions& options = {});

}  // namespace gnnav::runtime
