#include "search_node.h"

#include <std_msgs/String.h>
#include <tf2/exceptions.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gnnav::ros_node {
namespace {

double yaw_of(const geometry_msgs::Quaternion& q) {
  return std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

geometry_msgs::Quaternion quaternion_of(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(yaw / 2), q.w = std::cos(yaw / 2);
  return q;
}

// The label is the marker's text; ns "stationary" marks furniture; the key is "ns:id"; a CUBE
// with a scale is the object's box (axis-aligned in the map frame).
std::vector<SeenObject> objects_of(const visualization_msgs::MarkerArray& msg) {
  std::vector<SeenObject> out;
  for (const auto& m : msg.markers) {
    if (m.action != visualization_msgs::Marker::ADD || m.text.empty()) continue;
    const auto& p = m.pose.position;
    SeenObject o{m.text, {p.x, p.y, p.z}, m.ns == "stationary", m.ns + ":" + std::to_string(m.id), std::nullopt};
    if (m.type == visualization_msgs::Marker::CUBE && m.scale.x > 0 && m.scale.y > 0 && m.scale.z > 0)
      o.box = std::make_pair(Point3{p.x - m.scale.x / 2, p.y - m.scale.y / 2, p.z - m.scale.z / 2},
                             Point3{p.x + m.scale.x / 2, p.y + m.scale.y / 2, p.z + m.scale.z / 2});
    out.push_back(std::move(o));
  }
  return out;
}

// The stamp of a message's markers (the frame they were seen in); zero: "the latest".
ros::Time stamp_of(const visualization_msgs::MarkerArray& msg) {
  for (const auto& m : msg.markers)
    if (!m.header.stamp.isZero()) return m.header.stamp;
  return ros::Time(0);
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) out += c;
  }
  return out + "\"";
}

}  // namespace

NodeOptions NodeOptions::from_parameters(const ros::NodeHandle& p) {
  NodeOptions o;
  if (!p.getParam("model", o.core.model) || o.core.model.empty())
    throw std::runtime_error(p.getNamespace() + "/model: required (the .safetensors link model the search ranks with)");
  p.param("vectors", o.core.vectors, o.core.vectors);
  p.param("memory", o.core.memory, o.core.memory);
  p.param("inflate_m", o.core.inflate_m, o.core.inflate_m);
  p.param("detector_profile", o.core.detector_profile, o.core.detector_profile);
  p.param("room_type", o.core.room_type, o.core.room_type);
  int max_steps = 0;
  if (p.getParam("max_steps", max_steps)) o.core.searcher.emplace_back("max_steps", max_steps);
  for (const std::string& name : SearchCore::option_names()) {
    double v = 0;
    if (p.getParam("searcher/" + name, v)) {
      o.core.searcher.emplace_back(name, v);
    } else {
      int i = 0;
      bool b = false;
      if (p.getParam("searcher/" + name, i))
        o.core.searcher.emplace_back(name, i);
      else if (p.getParam("searcher/" + name, b))
        o.core.searcher.emplace_back(name, b ? 1 : 0);
      else if (p.hasParam("searcher/" + name))
        throw std::runtime_error(p.getNamespace() + "/searcher/" + name + ": expected a number");
    }
  }
  p.param("map_frame", o.map_frame, o.map_frame);
  p.param("base_frame", o.base_frame, o.base_frame);
  return o;
}

SearchNode::SearchNode(ros::NodeHandle& nh, ros::NodeHandle& pnh, const NodeOptions& options)
    : options_(options), core_(options.core), tf_listener_(tf_) {
  map_sub_ = nh.subscribe("map", 1, &SearchNode::on_map, this);
  known_sub_ = pnh.subscribe("known_objects", 1, &SearchNode::on_known_objects, this);
  detections_sub_ = pnh.subscribe("detections", 20, &SearchNode::on_detections, this);
  goal_pub_ = pnh.advertise<geometry_msgs::PoseStamped>("goal", 1, true);
  areas_pub_ = pnh.advertise<visualization_msgs::MarkerArray>("areas", 1, true);
  status_pub_ = pnh.advertise<std_msgs::String>("status", 20, true);
  start_srv_ = pnh.advertiseService("start_search", &SearchNode::on_start, this);
  arrived_srv_ = pnh.advertiseService("arrived", &SearchNode::on_arrived, this);
  publish_status("idle");
}

void SearchNode::on_map(const nav_msgs::OccupancyGrid::ConstPtr& msg) {
  const auto& i = msg->info;
  GridMessage g{i.origin.position.x,
                i.origin.position.y,
                yaw_of(i.origin.orientation),
                i.resolution,
                static_cast<int>(i.width),
                static_cast<int>(i.height),
                msg->data};
  try {
    core_.set_map(g);
    ROS_INFO("gnnav: map of %u x %u cells, %.3f m each", i.width, i.height, i.resolution);
  } catch (const std::exception& e) {
    ROS_ERROR("gnnav: %s; the previous map stays", e.what());
  }
}

void SearchNode::on_known_objects(const visualization_msgs::MarkerArray::ConstPtr& msg) {
  core_.set_known(objects_of(*msg));
  ROS_INFO("gnnav: %d known objects%s", core_.known_count(), core_.searching() ? " (for the next search)" : "");
}

void SearchNode::on_detections(const visualization_msgs::MarkerArray::ConstPtr& msg) {
  ++detection_messages_;
  // What the robot sees on its last leg still counts once the budget is spent, until it
  // reports arrival there.
  if (!core_.searching()) return publish_status(state_);
  frame(objects_of(*msg), stamp_of(*msg));
}

bool SearchNode::on_start(gnnav_ros::StartSearch::Request& req, gnnav_ros::StartSearch::Response& res) {
  std::optional<Goal> first;
  try {
    res.message = core_.start(req.target, req.max_steps, ros::Time::now().toSec() / 86400.0);
    last_goal_.reset();
    first = core_.step(robot_pose(), {});
  } catch (const std::exception& e) {
    core_.cancel();
    res.ok = false;
    res.message = e.what();
    return true;
  }
  res.ok = true;
  target_ = req.target;
  if (!core_.memory_warning().empty()) ROS_WARN("gnnav: %s", core_.memory_warning().c_str());
  send(first);
  return true;
}

bool SearchNode::on_arrived(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  if (state_ != "searching") {
    res.success = false;
    res.message = state_ == "idle" ? "no search started (call ~start_search first)" : "the search has ended: " + state_;
    return true;
  }
  frame({}, ros::Time(0));
  res.success = true;
  res.message = state_ == "searching" ? "next: " + core_.area_label() : state_;
  return true;
}

void SearchNode::frame(const std::vector<SeenObject>& seen, const ros::Time& stamp) {
  std::optional<Goal> goal;
  try {
    goal = core_.step(robot_pose(stamp), seen);
  } catch (const std::exception& e) {
    ROS_ERROR("gnnav: %s; the search ends", e.what());
    core_.cancel();
  }
  send(goal);
}

void SearchNode::send(const std::optional<Goal>& goal) {
  if (!goal) return finish(core_.found() ? "found" : "done");
  const bool same = last_goal_ && std::abs(last_goal_->x - goal->x) < 1e-6 &&
                    std::abs(last_goal_->y - goal->y) < 1e-6 && std::abs(last_goal_->yaw - goal->yaw) < 1e-6;
  if (!same) publish_goal(*goal);
  last_goal_ = goal;
  publish_areas();
  publish_status("searching");
}

void SearchNode::finish(const std::string& state) {
  const std::string warning = core_.save_memory();
  if (!warning.empty()) ROS_ERROR("gnnav: %s", warning.c_str());
  publish_areas();
  publish_status(state);
}

Goal SearchNode::robot_pose(const ros::Time& stamp) const {
  geometry_msgs::TransformStamped t;
  try {
    t = tf_.lookupTransform(options_.map_frame, options_.base_frame, stamp, ros::Duration(1.0));
  } catch (const tf2::TransformException& e) {
    throw std::runtime_error("no robot pose (tf " + options_.map_frame + " -> " + options_.base_frame +
                             "): " + e.what());
  }
  return {t.transform.translation.x, t.transform.translation.y, yaw_of(t.transform.rotation)};
}

void SearchNode::publish_goal(const Goal& goal) {
  geometry_msgs::PoseStamped g;
  g.header.frame_id = options_.map_frame;
  g.header.stamp = ros::Time::now();
  g.pose.position.x = goal.x, g.pose.position.y = goal.y;
  g.pose.orientation = quaternion_of(goal.yaw);
  goal_pub_.publish(g);
}

// One sphere per ranked area, green for the likeliest and red for the least (by its share of
// the target), and above it the rank, the label, the share and the neighbours that weighed most.
void SearchNode::publish_areas() {
  visualization_msgs::MarkerArray out;
  visualization_msgs::Marker clear;
  clear.header.frame_id = options_.map_frame;
  clear.action = visualization_msgs::Marker::DELETEALL;
  out.markers.push_back(clear);
  const std::vector<AreaView> areas = core_.areas();
  double best = 1e-9;
  for (const auto& a : areas) best = std::max(best, a.share);
  for (size_t i = 0; i < areas.size(); ++i) {
    const double t = areas[i].share / best;
    visualization_msgs::Marker m;
    m.header.frame_id = options_.map_frame;
    m.header.stamp = ros::Time::now();
    m.ns = "gnnav_areas", m.id = static_cast<int>(i), m.type = visualization_msgs::Marker::SPHERE;
    m.pose.position.x = areas[i].position.x, m.pose.position.y = areas[i].position.y,
    m.pose.position.z = areas[i].position.z;
    m.pose.orientation.w = 1;
    m.scale.x = m.scale.y = m.scale.z = 0.15 + 0.35 * t;
    m.color.r = static_cast<float>(1 - t), m.color.g = static_cast<float>(t), m.color.b = 0.2f, m.color.a = 0.8f;
    out.markers.push_back(m);
    char line[128];
    std::snprintf(line, sizeof line, "%zu. %s %.2f", i + 1, areas[i].label.c_str(), areas[i].share);
    m.ns = "gnnav_explanations", m.type = visualization_msgs::Marker::TEXT_VIEW_FACING, m.text = line;
    for (const auto& [label, weight] : areas[i].because) {
      std::snprintf(line, sizeof line, "\n  %s %.2f", label.c_str(), weight);
      m.text += line;
    }
    m.pose.position.z += 0.4;
    m.scale.x = m.scale.y = 0, m.scale.z = 0.12;
    m.color.r = m.color.g = m.color.b = m.color.a = 1;
    out.markers.push_back(m);
  }
  areas_pub_.publish(out);
}

// The latest goal sent, [x, y, yaw], or null.
std::string SearchNode::goal_json() const {
  if (!last_goal_) return "null";
  char b[96];
  std::snprintf(b, sizeof b, "[%.17g,%.17g,%.17g]", last_goal_->x, last_goal_->y, last_goal_->yaw);
  return b;
}

void SearchNode::publish_status(const std::string& state) {
  state_ = state;
  std_msgs::String s;
  s.data = "{\"state\":" + json_string(state) + ",\"target\":" + json_string(target_) +
           ",\"steps\":" + std::to_string(core_.steps()) + ",\"found\":" + (core_.found() ? "true" : "false") +
           ",\"area\":" + json_string(core_.area_label()) + ",\"phase\":" + json_string(core_.decision().phase) +
           ",\"action\":" + json_string(core_.decision().action) +
           ",\"confidence\":" + std::to_string(core_.decision().confidence) + ",\"goal\":" + goal_json() +
           ",\"memory\":" + (core_.memory_used() ? "\"used\"" : "\"none\"") +
           ",\"detection_messages\":" + std::to_string(detection_messages_) + "}";
  status_pub_.publish(s);
}

}  // namespace gnnav::ros_node
