#include "gnnav/runtime/robot_description.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <urdf_parser/urdf_parser.h>
#include "test_data.h"

#include "gnnav/common/error.h"

namespace gnnav::runtime {
namespace {

namespace fs = std::filesystem;

// <repo>/../shared/data unless GNNAV_SHARED_DATA says otherwise. The repo root comes from the
// build (GNNAV_SOURCE_DIR) or, for a direct compiler invocation, from this file's location.

std::string stretch_path() { return (::gnnav::testing::shared_data() / "robot" / "stretch_re2_gripper.urdf").string(); }

// Expects parse_robot_description to throw gnnav::Error whose message contains every needle.
void expect_error(const std::string& xml, const std::vector<std::string>& needles,
                  const RobotDescriptionOptions& options = {}) {
  try {
    parse_robot_description(xml, "test.urdf", options);
    ADD_FAILURE() << "no exception for:\n" << xml;
  } catch (const gnnav::Error& e) {
    const std::string what = e.what();
    for (const auto& n : needles) EXPECT_NE(what.find(n), std::string::npos) << "'" << n << "' not in: " << what;
  }
}

// ---- The real Stretch RE2 description -----------------------------------------------------

class StretchTest : public ::testing::Test {
 protected:
  void SetUp() override {
    GNNAV_REQUIRE_FILE(stretch_path());
    d_ = load_robot_description(stretch_path());
  }
  RobotDescription d_;
};

TEST_F(StretchTest, CameraIsTheHeadColourFrameLookingForwardAtHeadHeight) {
  EXPECT_EQ(d_.name, "stretch");
  EXPECT_EQ(d_.camera_link, "camera_color_optical_frame");
  EXPECT_GT(d_.camera_height_m, 0.5);
  EXPECT_LT(d_.camera_height_m, 1.6);
  EXPECT_DOUBLE_EQ(d_.camera_height_m, d_.camera_in_base.translation().z());
  // With head pan/tilt at 0 the optical axis (z) points forward (+x) and is level.
  const Eigen::Vector3d view = d_.camera_in_base.linear().col(2);
  EXPECT_GT(view.x(), 0.999);
  EXPECT_NEAR(view.z(), 0.0, 1e-3);
  EXPECT_NEAR(d_.camera_in_base.linear().determinant(), 1.0, 1e-9);
  // The camera is over the base, not outside it.
  EXPECT_LT(d_.camera_in_base.translation().head<2>().norm(), d_.footprint_radius_m);
}

TEST_F(StretchTest, TiltingTheHeadDownPointsTheCameraDown) {
  RobotDescriptionOptions o;
  o.joint_positions["joint_head_tilt"] = -0.5;  // Stretch convention: negative tilt looks down
  const RobotDescription tilted = load_robot_description(stretch_path(), o);
  const Eigen::Vector3d view = tilted.camera_in_base.linear().col(2);
  EXPECT_NEAR(view.z(), -std::sin(0.5), 1e-3);
  EXPECT_NEAR(tilted.camera_height_m, d_.camera_height_m, 0.1);  // the tilt axis is near the camera
}

TEST_F(StretchTest, ArmReachAndLiftMatchTheJointLimits) {
  // Independent reading of the limits with urdfdom: the four telescoping segments.
  const auto model = urdf::parseURDFFile(stretch_path());
  ASSERT_TRUE(model);
  double telescoping = 0.0;
  for (const char* j : {"joint_arm_l0", "joint_arm_l1", "joint_arm_l2", "joint_arm_l3"}) {
    ASSERT_TRUE(model->getJoint(j)) << j;
    telescoping += model->getJoint(j)->limits->upper;
  }
  EXPECT_NEAR(telescoping, 0.52, 1e-9);
  ASSERT_TRUE(d_.has_arm);
  EXPECT_GT(d_.arm_reach_m, 0.3);
  EXPECT_LT(d_.arm_reach_m, 1.2);
  EXPECT_GT(d_.arm_reach_m, telescoping);  // the extension plus the retracted arm's offset

  ASSERT_TRUE(d_.has_lift);
  const auto lift = model->getJoint("joint_lift");
  EXPECT_DOUBLE_EQ(d_.lift_range_min_m, lift->limits->lower);
  EXPECT_DOUBLE_EQ(d_.lift_range_max_m, lift->limits->upper);
  // The lift is vertical, so the gripper travels exactly the lift range.
  EXPECT_NEAR(d_.gripper_height_max_m - d_.gripper_height_min_m, d_.lift_range_max_m - d_.lift_range_min_m, 1e-6);
  EXPECT_GE(d_.gripper_height_min_m, -0.05);  // can reach down to the floor, not through it
}

TEST_F(StretchTest, FootprintIsEstimatedBecauseTheBaseCollisionIsAMesh) {
  EXPECT_EQ(d_.footprint_source, FootprintSource::kChildGeometry);
  EXPECT_NE(d_.footprint_note.find("mesh"), std::string::npos) << d_.footprint_note;
  EXPECT_GT(d_.footprint_radius_m, 0.15);
  EXPECT_LT(d_.footprint_radius_m, 0.5);
  // Independent: at least as wide as the drive-wheel track, at least as long as the caster is
  // behind the axle (plus its radius).
  const auto model = urdf::parseURDFFile(stretch_path());
  ASSERT_TRUE(model);
  const double track = model->getJoint("joint_left_wheel")->parent_to_joint_origin_transform.position.y -
                       model->getJoint("joint_right_wheel")->parent_to_joint_origin_transform.position.y;
  EXPECT_GE(d_.footprint_width_m, track - 1e-9);
  EXPECT_LT(d_.footprint_width_m, 0.5);
  const double caster_x = model->getJoint("caster_joint")->parent_to_joint_origin_transform.position.x;
  EXPECT_LE(d_.footprint_min_xy.x(), caster_x - 0.032 + 1e-9);
  EXPECT_GT(d_.footprint_length_m, 0.2);
  EXPECT_LT(d_.footprint_length_m, 0.5);
  // The radius contains the box corners.
  for (double x : {d_.footprint_min_xy.x(), d_.footprint_max_xy.x()})
    for (double y : {d_.footprint_min_xy.y(), d_.footprint_max_xy.y()})
      EXPECT_LE(std::hypot(x, y), d_.footprint_radius_m + 1e-9);
}

TEST_F(StretchTest, MarginGrowsTheFootprint) {
  RobotDescriptionOptions o;
  o.footprint_margin_m = 0.05;
  const RobotDescription m = load_robot_description(stretch_path(), o);
  EXPECT_NEAR(m.footprint_length_m, d_.footprint_length_m + 0.1, 1e-9);
  EXPECT_NEAR(m.footprint_width_m, d_.footprint_width_m + 0.1, 1e-9);
  EXPECT_NEAR(m.footprint_radius_m, d_.footprint_radius_m + 0.05, 1e-9);
}

// ---- Small hand-written robots ---------------------------------------------------------------

constexpr const char* kTwoLink = R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base_link">
    <collision><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><box size="0.4 0.2 0.1"/></geometry></collision>
  </link>
  <link name="cam"/>
  <joint name="cam_joint" type="fixed">
    <parent link="base_link"/><child link="cam"/>
    <origin xyz="0.1 0.2 1.0" rpy="0 0 1.5707963267948966"/>
  </joint>
</robot>)";

RobotDescriptionOptions cam_options() {
  RobotDescriptionOptions o;
  o.camera_link = "cam";
  return o;
}

TEST(RobotDescription, FixedJointOffsetGivesTheExactCameraPose) {
  const RobotDescription d = parse_robot_description(kTwoLink, "two.urdf", cam_options());
  EXPECT_EQ(d.name, "two");
  EXPECT_TRUE(d.camera_in_base.translation().isApprox(Eigen::Vector3d(0.1, 0.2, 1.0), 1e-12));
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(d.camera_in_base.linear().isApprox(expected, 1e-12)) << d.camera_in_base.linear();
  EXPECT_DOUBLE_EQ(d.camera_height_m, 1.0);
  EXPECT_FALSE(d.has_arm);
  EXPECT_FALSE(d.has_lift);
  EXPECT_EQ(d.arm_reach_m, 0.0);
}

TEST(RobotDescription, BoxCollisionGivesTheExactFootprint) {
  RobotDescriptionOptions o = cam_options();
  const RobotDescription d = parse_robot_description(kTwoLink, "two.urdf", o);
  EXPECT_EQ(d.footprint_source, FootprintSource::kCollisionPrimitive);
  EXPECT_NEAR(d.footprint_length_m, 0.4, 1e-12);
  EXPECT_NEAR(d.footprint_width_m, 0.2, 1e-12);
  EXPECT_NEAR(d.footprint_radius_m, std::hypot(0.2, 0.1), 1e-12);
  o.footprint_margin_m = 0.05;
  const RobotDescription m = parse_robot_description(kTwoLink, "two.urdf", o);
  EXPECT_NEAR(m.footprint_length_m, 0.5, 1e-12);
  EXPECT_NEAR(m.footprint_radius_m, std::hypot(0.2, 0.1) + 0.05, 1e-12);
}

TEST(RobotDescription, NoBaseGeometryFallsBackToTheDefaultFootprint) {
  const std::string xml = R"(<robot name="bare"><link name="base_link"/><link name="cam"/>
    <joint name="j" type="fixed"><parent link="base_link"/><child link="cam"/><origin xyz="0 0 1"/></joint></robot>)";
  const RobotDescription d = parse_robot_description(xml, "bare.urdf", cam_options());
  EXPECT_EQ(d.footprint_source, FootprintSource::kDefault);
  EXPECT_NEAR(d.footprint_length_m, 0.34, 1e-12);
  EXPECT_NEAR(d.footprint_width_m, 0.33, 1e-12);
  EXPECT_NEAR(d.footprint_radius_m, std::hypot(0.17, 0.165), 1e-12);
}

// A round base with a lift, a one-stage telescoping arm and a camera on the lift.
constexpr const char* kArm = R"(<robot name="arm">
  <link name="base_link">
    <collision><geometry><cylinder radius="0.25" length="0.3"/></geometry></collision>
  </link>
  <link name="lift"/><link name="arm"/><link name="link_grasp_center"/><link name="cam"/>
  <joint name="joint_lift" type="prismatic">
    <parent link="base_link"/><child link="lift"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="0.1" upper="1.0" effort="1" velocity="1"/>
  </joint>
  <joint name="joint_arm" type="prismatic">
    <parent link="lift"/><child link="arm"/><origin xyz="0.1 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="1" velocity="1"/>
  </joint>
  <joint name="grasp" type="fixed"><parent link="arm"/><child link="link_grasp_center"/><origin xyz="0.05 0 0"/></joint>
  <joint name="pan" type="revolute">
    <parent link="lift"/><child link="cam"/><origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
</robot>)";

TEST(RobotDescription, ReachAndLiftComeFromTheJointLimits) {
  const RobotDescription d = parse_robot_description(kArm, "arm.urdf", cam_options());
  ASSERT_TRUE(d.has_arm);
  EXPECT_NEAR(d.arm_reach_m, 0.1 + 0.5 + 0.05, 1e-12);
  ASSERT_TRUE(d.has_lift);
  EXPECT_DOUBLE_EQ(d.lift_range_min_m, 0.1);
  EXPECT_DOUBLE_EQ(d.lift_range_max_m, 1.0);
  EXPECT_NEAR(d.gripper_height_min_m, 0.3, 1e-12);
  EXPECT_NEAR(d.gripper_height_max_m, 1.2, 1e-12);
  // Unlisted joints sit at 0 clamped into their limits: the lift at 0.1.
  EXPECT_NEAR(d.camera_height_m, 0.2 + 0.1 + 0.5, 1e-12);
  // A vertical cylinder: square bounding box, but the circle is just its radius.
  EXPECT_EQ(d.footprint_source, FootprintSource::kCollisionPrimitive);
  EXPECT_NEAR(d.footprint_length_m, 0.5, 1e-12);
  EXPECT_NEAR(d.footprint_radius_m, 0.25, 1e-12);
}

TEST(RobotDescription, JointPositionsMoveTheCamera) {
  RobotDescriptionOptions o = cam_options();
  o.joint_positions = {{"joint_lift", 0.6}, {"pan", std::numbers::pi / 2}};
  const RobotDescription d = parse_robot_description(kArm, "arm.urdf", o);
  EXPECT_NEAR(d.camera_height_m, 0.2 + 0.6 + 0.5, 1e-12);
  EXPECT_TRUE(d.camera_in_base.linear().col(0).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
}

TEST(RobotDescription, BadJointPositionsAreRejected) {
  RobotDescriptionOptions o = cam_options();
  o.joint_positions = {{"joint_lifft", 0.5}};
  expect_error(kArm, {"test.urdf", "joint_lifft", "not in the URDF"}, o);
  o.joint_positions = {{"joint_lift", 2.0}};
  expect_error(kArm, {"test.urdf", "joint_lift", "outside its limits"}, o);
}

// ---- Errors ----------------------------------------------------------------------------------

TEST(RobotDescription, MissingCameraLinkNamesTheLink) {
  expect_error(kTwoLink, {"test.urdf", "camera", "camera_color_optical_frame", "two"});
}

TEST(RobotDescription, MissingBaseLinkNamesTheLink) {
  RobotDescriptionOptions o = cam_options();
  o.base_link = "base_footprint";
  expect_error(kTwoLink, {"test.urdf", "base", "base_footprint"}, o);
}

TEST(RobotDescription, MalformedXmlIsNotAUrdf) {
  expect_error("<robot name=\"x\"><link name=\"base_link\">", {"test.urdf", "not a URDF", "Error reading"});
  expect_error(
      "<robot name=\"x\"><link name=\"base_link\"/><joint name=\"j\" type=\"fixed\">"
      "<parent link=\"base_link\"/><child link=\"nowhere\"/></joint></robot>",
      {"test.urdf", "not a URDF", "nowhere"});
  expect_error("<html><body>hello</body></html>", {"test.urdf", "not a URDF", "robot"});
  expect_error(
      "<robot name=\"x\"><link name=\"base_link\"/><link name=\"c\"/><joint name=\"j\" type=\"fixed\">"
      "<parent link=\"base_link\"/><child link=\"c\"/><origin xyz=\"nan 0 0\"/></joint></robot>",
      {"test.urdf", "not a URDF", "nan"});
}

// TinyXML stepped over a lead byte cut off at the end of the text and read past the buffer
// (found by the URDF fuzzer): text that is not UTF-8 is refused first, naming the byte.
TEST(RobotDescription, TextThatIsNotUtf8IsRefusedNamingTheByte) {
  const std::string good = "<robot name=\"r\"><link name=\"base_link\"/></robot>\n";
  expect_error(good + "\xe7", {"test.urdf", "byte " + std::to_string(good.size()), "UTF-8"});
  expect_error("<robot name=\"\xc0\xaf\"/>", {"byte 13", "UTF-8"});      // an overlong '/'
  expect_error("<robot name=\"\xed\xa0\x80\"/>", {"byte 13", "UTF-8"});  // a surrogate
  expect_error("<robot name=\"caf\xc3\xa9\"/>", {"test.urdf"});          // valid: urdfdom's own error
}

TEST(RobotDescription, EmptyStringIsNotAUrdf) {
  expect_error("", {"test.urdf", "not a URDF", "empty"});
  expect_error("  \n", {"test.urdf", "empty"});
}

TEST(RobotDescription, FloatingJointMeansNoChain) {
  const std::string xml = R"(<robot name="f"><link name="world"/><link name="base_link"/><link name="cam"/>
    <joint name="odom" type="floating"><parent link="world"/><child link="base_link"/></joint>
    <joint name="mount" type="fixed"><parent link="world"/><child link="cam"/><origin xyz="1 0 2"/></joint></robot>)";
  expect_error(xml, {"test.urdf", "no rigid kinematic chain", "base_link", "cam", "odom"}, cam_options());
}

TEST(RobotDescription, CameraAboveBaseInTheTreeStillComposes) {
  // base_link need not be the root: the chain goes up from base_link and down to the camera.
  const std::string xml = R"(<robot name="r"><link name="root"/><link name="base_link"/><link name="cam"/>
    <joint name="a" type="fixed"><parent link="root"/><child link="base_link"/><origin xyz="0 0 0.5"/></joint>
    <joint name="b" type="fixed"><parent link="root"/><child link="cam"/><origin xyz="0.3 0 1.5"/></joint></robot>)";
  const RobotDescription d = parse_robot_description(xml, "r.urdf", cam_options());
  EXPECT_TRUE(d.camera_in_base.translation().isApprox(Eigen::Vector3d(0.3, 0, 1.0), 1e-12));
}

// Found by the urdf fuzz target: urdfdom accepts a URDF whose parent links form a cycle
// (b -> c -> b above the camera) as long as it has one root, and the walk up from the camera
// never ended. It is refused now, with the link it started from.
TEST(RobotDescription, ACycleAboveTheCameraIsRefusedNotFollowedForever) {
  const std::string xml = R"(<robot name="loop">
    <link name="base_link"/><link name="camera_color_optical_frame"/><link name="b"/><link name="c"/>
    <joint name="to_camera" type="fixed"><parent link="b"/><child link="camera_color_optical_frame"/></joint>
    <joint name="b_to_c" type="fixed"><parent link="b"/><child link="c"/></joint>
    <joint name="c_to_b" type="fixed"><parent link="c"/><child link="b"/></joint>
  </robot>)";
  try {
    parse_robot_description(xml, "loop.urdf");
    FAIL() << "no exception";
  } catch (const gnnav::Error& e) {
    EXPECT_NE(std::string(e.what()).find("loop.urdf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cycle"), std::string::npos) << e.what();
  }
}

TEST(RobotDescription, UnreadableFileNamesThePath) {
  const std::string missing = "/nonexistent/dir/robot.urdf";
  try {
    load_robot_description(missing);
    FAIL() << "no exception";
  } catch (const gnnav::Error& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot read"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_robot_description(fs::temp_directory_path().string()), gnnav::Error);
}

}  // namespace
}  // namespace gnnav::runtime
