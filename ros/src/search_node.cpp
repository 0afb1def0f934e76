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

// The label is the marker's text; ns "stationary" marks furniture; the key is "ns:id".
std::vector<SeenObject> objects_of(const visualization_msgs::MarkerArray& msg) {
  std::vector<SeenObject> out;
  for (const auto& m : msg.markers) {
    if (m.action != visualization_msgs::Marker::ADD || m.text.empty()) continue;
    out.push_back({m.text,
                   {m.pose.position.x, m.pose.position.y, m.pose.position.z},
                   m.ns == "stationary",
                   m.ns + ":" + std::to_string(m.id)});
  }
  return out;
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
  p.param("max_steps", o.core.max_steps, o.core.max_steps);
  p.param("inflate_m", o.core.inflate_m, o.core.inflate_m);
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
  if (core_.observe(objects_of(*msg))) return finish("found");
  publish_areas();
  publish_status("searching");
}

bool SearchNode::on_start(gnnav_ros::StartSearch::Request& req, gnnav_ros::StartSearch::Response& res) {
  std::optional<Goal> first;
  try {
    res.message = core_.start(req.target, req.max_steps, ros::Time::now().toSec() / 86400.0);
    first = core_.advance(robot_pose());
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
  advance();
  res.success = true;
  res.message = state_ == "searching" ? "next: " + core_.area_label() : state_;
  return true;
}

void SearchNode::advance() {
  std::optional<Goal> goal;
  try {
    goal = core_.advance(robot_pose());
  } catch (const std::exception& e) {
    ROS_ERROR("gnnav: %s; the search ends", e.what());
    core_.cancel();
  }
  send(goal);
}

void SearchNode::send(const std::optional<Goal>& goal) {
  if (!goal) return finish(core_.found() ? "found" : "done");
  publish_goal(*goal);
  publish_areas();
  publish_status("searching");
}

void SearchNode::finish(const std::string& state) {
  const std::string warning = core_.save_memory();
  if (!warning.empty()) ROS_ERROR("gnnav: %s", warning.c_str());
  publish_areas();
  publish_status(state);
}

Goal SearchNode::robot_pose() const {
  geometry_msgs::TransformStamped t;
  try {
    t = tf_.lookupTransform(options_.map_frame, options_.base_frame, ros::Time(0), ros::Duration(1.0));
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

void SearchNode::publish_status(const std::string& state) {
  state_ = state;
  std_msgs::String s;
  s.data = "{\"state\":" + json_string(state) + ",\"target\":" + json_string(target_) +
           ",\"steps\":" + std::to_string(core_.steps()) + ",\"found\":" + (core_.found() ? "true" : "false") +
           ",\"area\":" + json_string(core_.area_label()) +
           ",\"memory\":" + (core_.memory_used() ? "\"used\"" : "\"none\"") +
           ",\"detection_messages\":" + std::to_string(detection_messages_) + "}";
  status_pub_.publish(s);
}

}  // namespace gnnav::ros_node
