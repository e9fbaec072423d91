// Node `localizer_cpp`: the localizer (mrs_executor.ros_localizer) in C++, for fleets.
//
//   rosrun mrs_executor localizer_cpp __ns:=/R1 __name:=localizer _initial_pose_x:=2.0 ...
//   run_mission ... --localizer cpp
//
// The same topics, service, parameters, frames and answers to bad data as the Python
// node (docs/navigation.md, "The C++ localizer"); the filter is mcl.h's, the C++ form of
// mrs_executor.navigation.mcl. What differs: the random draws; the map comes from the
// latched /map only (~map, a map file, is refused: run map_server, or the Python node);
// the note about an amcl parameter that is accepted but not implemented is one line
// naming it, where the Python node says what happens instead. What it saves: a rospy
// node pays about 50-70 us of CPU per /clock message and more per odometry message, at
// 100 and 50 a simulated second (docs/missions.md, "Mission speed").
//
// Subscribes: odom, scan, initialpose, /map (latched), /tf and /tf_static until the
//             laser's pose in the robot frame is known
// Publishes:  amcl_pose (latched), particlecloud (while someone listens), tf map -> odom
//             on every scan (and on ~robot_tf_topic)
// Services:   global_localization (std_srvs/Empty)
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Empty.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mcl/mcl.h"

namespace {

const char* const kNode = "localizer";
const double kOdomHistory = 4.0;  // [s] of odometry kept to look poses up at scan times
const double kOdomWait = 0.2;     // wall seconds a scan waits for the odometry of its time
const uint32_t kScanQueue = 10;   // scans waiting for the filter: 1 s at the bridge's 10 Hz

// A bad ~param: the node logs `localizer: ~name: problem` and exits 2.
struct ParamError {
  std::string text;
};

double yaw_of(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

void fill(geometry_msgs::Pose& out, const mrs_mcl::Pose& p) {
  out.position.x = p.x;
  out.position.y = p.y;
  out.position.z = 0.0;
  out.orientation.x = out.orientation.y = 0.0;
  out.orientation.z = std::sin(p.yaw / 2.0);
  out.orientation.w = std::cos(p.yaw / 2.0);
}

// -- parameters: node_edge.read_params' rules (numbers may be text, booleans
//    true/false or 0/1, integers integral, numbers finite) ------------------------------

std::string shown(const XmlRpc::XmlRpcValue& v) {
  XmlRpc::XmlRpcValue copy = v;
  switch (copy.getType()) {
    case XmlRpc::XmlRpcValue::TypeString: return "'" + std::string(copy) + "'";
    case XmlRpc::XmlRpcValue::TypeBoolean: return bool(copy) ? "True" : "False";
    case XmlRpc::XmlRpcValue::TypeInt: return std::to_string(int(copy));
    case XmlRpc::XmlRpcValue::TypeDouble: return mrs_mcl::python_repr(double(copy));
    default: return copy.toXml();
  }
}

bool number_of(XmlRpc::XmlRpcValue v, double& out) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeInt: out = int(v); break;
    case XmlRpc::XmlRpcValue::TypeDouble: out = double(v); break;
    case XmlRpc::XmlRpcValue::TypeString: {  // as Python's float(): spaces around, no hex
      std::string text = v;
      text.erase(0, text.find_first_not_of(" \t\n"));
      text.erase(text.find_last_not_of(" \t\n") + 1);
      if (text.empty() || text.find_first_of("xXpP") != std::string::npos) return false;
      char* end = nullptr;
      out = std::strtod(text.c_str(), &end);
      if (end == nullptr || *end != '\0') return false;
      break;
    }
    default: return false;
  }
  return std::isfinite(out);
}

double convert(const std::string& name, const XmlRpc::XmlRpcValue& raw, mrs_mcl::Kind kind) {
  XmlRpc::XmlRpcValue v = raw;
  double number = 0.0;
  const char* what = "a number";
  if (kind == mrs_mcl::Kind::Bool) {
    what = "true or false";
    if (v.getType() == XmlRpc::XmlRpcValue::TypeBoolean) return bool(v) ? 1.0 : 0.0;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
      std::string text = v;
      std::transform(text.begin(), text.end(), text.begin(), ::tolower);
      if (text == "true" || text == "false") return text == "true" ? 1.0 : 0.0;
    }
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt && (int(v) == 0 || int(v) == 1))
      return int(v);
  } else if (number_of(v, number)) {
    if (kind == mrs_mcl::Kind::Float) return number;
    what = "an integer";
    if (number == std::floor(number) && std::fabs(number) < 2e9) return number;
  } else if (kind == mrs_mcl::Kind::Int) {
    what = "an integer";
  }
  throw ParamError{std::string(kNode) + ": ~" + name + ": must be " + what + ", got " +
                   shown(raw)};
}

// The node's own parameters (ros_localizer.NodeConfig).
struct NodeConfig {
  std::string map;
  std::string global_frame_id = "map";
  std::string odom_frame_id, base_frame_id;  // "<ns>/odom", "<ns>/base_link"
  double transform_tolerance = 0.1;
  bool tf_broadcast = true;
  std::string robot_tf_topic;
  int seed = -1;
};

// difflib's SequenceMatcher(None, a, b).ratio() (no junk: the names are short): 2 M / T,
// M the characters of the longest common block, found again left and right of it.
size_t matching(const std::string& a, size_t alo, size_t ahi, const std::string& b, size_t blo,
                size_t bhi) {
  size_t best_i = alo, best_j = blo, best = 0;
  for (size_t i = alo; i < ahi; ++i)       // the longest block, the first in a, then in b
    for (size_t j = blo; j < bhi; ++j) {
      size_t k = 0;
      while (i + k < ahi && j + k < bhi && a[i + k] == b[j + k]) ++k;
      if (k > best) {
        best = k;
        best_i = i;
        best_j = j;
      }
    }
  if (best == 0) return 0;
  return best + matching(a, alo, best_i, b, blo, best_j) +
         matching(a, best_i + best, ahi, b, best_j + best, bhi);
}

// The known name nearest to `name`, as node_edge.nearest_name picks it (difflib's
// get_close_matches: the highest ratio, the greater name on a tie).
std::string nearest(const std::string& name, const std::set<std::string>& known) {
  std::string best;
  double best_ratio = -1.0;
  for (const auto& k : known) {
    double ratio = 2.0 * matching(k, 0, k.size(), name, 0, name.size()) /
                   double(k.size() + name.size());
    if (ratio > best_ratio || (ratio == best_ratio && k > best)) {
      best_ratio = ratio;
      best = k;
    }
  }
  return best;
}

void read_params(const ros::NodeHandle& pnh, NodeConfig& node, mrs_mcl::Config& mcl) {
  std::map<std::string, XmlRpc::XmlRpcValue> given;
  std::vector<std::string> all;
  ros::param::getParamNames(all);
  const std::string prefix = pnh.getNamespace() + "/";
  for (const auto& full : all) {
    if (full.compare(0, prefix.size(), prefix) != 0) continue;
    std::string name = full.substr(prefix.size());
    if (name.find('/') != std::string::npos) name = name.substr(0, name.find('/'));
    if (given.count(name)) continue;
    pnh.getParam(name, given[name]);
  }
  std::set<std::string> known = {"map", "global_frame_id", "odom_frame_id", "base_frame_id",
                                 "transform_tolerance", "tf_broadcast", "robot_tf_topic",
                                 "seed"};
  for (const auto& p : mrs_mcl::config_params()) known.insert(p.name);
  const auto& unimplemented = mrs_mcl::amcl_unimplemented();
  std::set<std::string> accepted(known);
  accepted.insert(unimplemented.begin(), unimplemented.end());
  // as node_edge.parameter_warnings: the unknown names, then amcl's unimplemented ones
  for (const auto& entry : given)
    if (!accepted.count(entry.first))
      ROS_WARN("%s: unknown parameter ~%s (ignored); the nearest known one is ~%s", kNode,
               entry.first.c_str(), nearest(entry.first, accepted).c_str());
  for (const auto& entry : given)
    if (accepted.count(entry.first) && !known.count(entry.first))
      ROS_WARN("%s: ~%s is accepted but not implemented (ignored): amcl's, see "
               "docs/navigation.md", kNode, entry.first.c_str());
  // in ros_localizer's order: the node's own parameters, then the filter's, then its check
  bool odom_given = false, base_given = false;
  auto text = [&](const char* name, std::string& out, bool* was_given = nullptr) {
    if (!given.count(name)) return;
    if (given[name].getType() != XmlRpc::XmlRpcValue::TypeString)
      throw ParamError{std::string(kNode) + ": ~" + name + ": must be a string, got " +
                       shown(given[name])};
    out = std::string(given[name]);
    if (was_given) *was_given = true;
  };
  text("map", node.map);
  text("global_frame_id", node.global_frame_id);
  text("odom_frame_id", node.odom_frame_id, &odom_given);
  text("base_frame_id", node.base_frame_id, &base_given);
  if (given.count("transform_tolerance"))
    node.transform_tolerance =
        convert("transform_tolerance", given["transform_tolerance"], mrs_mcl::Kind::Float);
  if (given.count("tf_broadcast"))
    node.tf_broadcast = convert("tf_broadcast", given["tf_broadcast"], mrs_mcl::Kind::Bool);
  text("robot_tf_topic", node.robot_tf_topic);
  if (given.count("seed")) node.seed = int(convert("seed", given["seed"], mrs_mcl::Kind::Int));
  for (const auto& p : mrs_mcl::config_params())
    if (given.count(p.name)) mrs_mcl::set(mcl, p.name, convert(p.name, given[p.name], p.kind));
  std::string problem = mcl.problem();
  if (!problem.empty()) {  // named by the parameter the message mentions first
    std::string first;
    size_t at = std::string::npos;
    for (const auto& p : mrs_mcl::config_params()) {
      size_t pos = problem.find(p.name);
      if (pos < at) {
        at = pos;
        first = p.name;
      }
    }
    throw ParamError{std::string(kNode) + ": ~" + first + ": " + problem};
  }
  if (!node.map.empty())
    throw ParamError{std::string(kNode) + ": ~map: the C++ localizer reads the map from the "
                     "latched /map only; publish it there (map_server) or run the Python "
                     "localizer for a map file"};
  std::string ns = ros::this_node::getNamespace();
  ns.erase(0, ns.find_first_not_of('/'));
  ns.erase(ns.find_last_not_of('/') + 1);
  const std::string frame = ns.empty() ? "" : ns + "/";
  if (!odom_given) node.odom_frame_id = frame + "odom";  // a given one, even "", is kept
  if (!base_given) node.base_frame_id = frame + "base_link";
}

// Recent odometry poses, looked up at a time by linear interpolation (ros_localizer's).
class OdometryHistory {
 public:
  void add(double t, const mrs_mcl::Pose& pose) {
    if (!times_.empty() && t < times_.back()) {  // time jumped back
      times_.clear();
      poses_.clear();
    }
    times_.push_back(t);
    poses_.push_back(pose);
    while (!times_.empty() && times_.front() < t - kOdomHistory) {
      times_.pop_front();
      poses_.pop_front();
    }
  }
  bool reached(double t) const { return !times_.empty() && times_.back() >= t; }
  double last() const { return times_.empty() ? NAN : times_.back(); }
  bool at(double t, mrs_mcl::Pose& out, double tolerance = 0.05) const {
    if (times_.empty() || t < times_.front() || t > times_.back() + tolerance) return false;
    size_t i = std::lower_bound(times_.begin(), times_.end(), t) - times_.begin();
    if (i >= times_.size()) {
      out = poses_.back();
    } else if (i == 0 || times_[i] == t) {
      out = poses_[i];
    } else {
      const mrs_mcl::Pose &a = poses_[i - 1], &b = poses_[i];
      double u = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
      out = {a.x + u * (b.x - a.x), a.y + u * (b.y - a.y),
             mrs_mcl::wrap(a.yaw + u * mrs_mcl::wrap(b.yaw - a.yaw))};
    }
    return true;
  }

 private:
  std::deque<double> times_;
  std::deque<mrs_mcl::Pose> poses_;
};

class Localizer {
 public:
  Localizer(ros::NodeHandle& nh, const NodeConfig& node, const mrs_mcl::Config& mcl,
            const mrs_mcl::Grid& grid)
      : nh_(nh), node_(node),
        filter_(grid, mcl, node.seed < 0 ? std::random_device{}() : uint64_t(node.seed)),
        rejected_{{"initialpose", 0}, {"odom", 0}, {"scan", 0}} {  // counted by two threads
    tf_listener_.reset(new tf2_ros::TransformListener(tf_buffer_));
    if (!node_.robot_tf_topic.empty())
      robot_tf_pub_ = nh_.advertise<tf2_msgs::TFMessage>(node_.robot_tf_topic, 100);
    pose_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("amcl_pose", 2, true);
    cloud_pub_ = nh_.advertise<geometry_msgs::PoseArray>("particlecloud", 2);
    // the odometry on a queue and a thread of its own: a scan waits for the odometry of
    // its time in its callback (on the node's queue, one thread), while odometry arrives
    ros::NodeHandle odom_nh(nh_);
    odom_nh.setCallbackQueue(&odom_queue_);
    odom_sub_ = odom_nh.subscribe<nav_msgs::Odometry>(
        "odom", 50, [this](const nav_msgs::Odometry::ConstPtr& m) {
          guarded("odom", [&] { onOdom(m); });
        });
    odom_spinner_.reset(new ros::AsyncSpinner(1, &odom_queue_));
    odom_spinner_->start();
    // every scan, as amcl's filter queue of 100 does: with room for one, a scan that came
    // while this thread waited for the last one's odometry replaced the one before it, and
    // on a busy machine two of three scans went unused (the position's uncertainty grew
    // from 0.08 to 0.4 m while the robot drove); a scan costs far less than its period
    scan_sub_ = nh_.subscribe<sensor_msgs::LaserScan>(
        "scan", kScanQueue, [this](const sensor_msgs::LaserScan::ConstPtr& m) {
          guarded("scan", [&] { onScan(m); });
        });
    initial_sub_ = nh_.subscribe<geometry_msgs::PoseWithCovarianceStamped>(
        "initialpose", 10, [this](const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& m) {
          guarded("initialpose", [&] { onInitialPose(m); });
        });
    service_ = nh_.advertiseService<std_srvs::Empty::Request, std_srvs::Empty::Response>(
        "global_localization", [this](std_srvs::Empty::Request& q, std_srvs::Empty::Response& r) {
          bool ok = false;
          guarded("global_localization", [&] { ok = onGlobal(q, r); });
          return ok;
        });
  }

 private:
  // A callback's error that is not the data's (a bug, or an exception of roscpp such as a
  // time out of range): logged, and the node serves on, as rospy does; roscpp would end
  // the process.
  template <typename F>
  void guarded(const char* what, F&& body) {
    try {
      body();
    } catch (const std::exception& exc) {
      if (due(std::string("error ") + what, 5.0))
        ROS_ERROR("localizer: %s: %s (the estimate is kept)", what, exc.what());
    }
  }

  // Count and warn about a message that was not used: each initial pose, the streams (odom,
  // scan) at most every 2 s of wall time each (one throttle per stream, not per call site).
  void reject(const std::string& topic, const std::string& why) {
    int n = ++rejected_.find(topic)->second;   // the keys exist: no insertion, two threads
    if (topic != "initialpose" && !due(topic, 2.0)) return;
    ROS_WARN("localizer: %s rejected (%d so far): %s; the estimate is kept", topic.c_str(), n,
             why.c_str());
  }

  // Whether a warning of `key` is due, at most every `period` s of wall time: rosconsole's
  // *_THROTTLE read ROS time, which here moves only with odometry (none: never again).
  bool due(const std::string& key, double period) {
    std::lock_guard<std::mutex> lock(warned_mutex_);
    double now = ros::WallTime::now().toSec();
    auto it = warned_.find(key);
    if (it != warned_.end() && now - it->second < period) return false;
    warned_[key] = now;
    return true;
  }

  void onOdom(const nav_msgs::Odometry::ConstPtr& msg) {
    const auto& p = msg->pose.pose;
    mrs_mcl::Pose pose{p.position.x, p.position.y, yaw_of(p.orientation)};
    if (!(std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.yaw))) {
      reject("odom", "the pose is not finite");
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      odometry_.add(msg->header.stamp.toSec(), pose);
    }
    // the node's simulated time is its odometry's (it does not read /clock: see main)
    if (ros::Time::isSimTime() && !msg->header.stamp.isZero()) ros::Time::setNow(msg->header.stamp);
    odom_arrived_.notify_all();
  }

  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
    std::string frame = msg->header.frame_id;
    frame.erase(0, frame.find_first_not_of('/'));
    if (!frame.empty() && frame != node_.global_frame_id) {
      ROS_WARN("initialpose in frame %s ignored: expected %s", frame.c_str(),
               node_.global_frame_id.c_str());
      return;
    }
    const auto& c = msg->pose.covariance;
    const double cov[9] = {c[0], c[1], 0.0, c[6], c[7], 0.0, 0.0, 0.0, c[35]};
    const auto& p = msg->pose.pose;
    mrs_mcl::Pose pose{p.position.x, p.position.y, yaw_of(p.orientation)};
    std::string problem = mrs_mcl::pose_problem(pose, cov);
    if (!problem.empty()) {
      reject("initialpose", problem);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      filter_.reset_gaussian(pose, cov);
      publishReset();
    }
    ROS_INFO("initial pose (%.2f, %.2f, %.2f)", pose.x, pose.y, pose.yaw);
  }

  bool onGlobal(std_srvs::Empty::Request&, std_srvs::Empty::Response&) {
    size_t n;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      try {
        filter_.reset_uniform();
      } catch (const std::invalid_argument& exc) {  // a map without free cells
        ROS_ERROR("localizer: global_localization refused: %s; the estimate is kept",
                  exc.what());
        return false;
      }
      publishReset();
      n = filter_.particles().size();
    }
    ROS_INFO("global localization: %zu particles over the free space", n);
    return true;
  }

  void onScan(const sensor_msgs::LaserScan::ConstPtr& msg) {
    if (!(std::isfinite(msg->angle_min) && std::isfinite(msg->angle_increment) &&
          std::isfinite(msg->range_min) && std::isfinite(msg->range_max))) {
      reject("scan", "its angles or range limits are not finite");
      return;
    }
    mrs_mcl::Pose laser;
    if (!laserPose(msg->header.frame_id, laser)) return;
    const double t = msg->header.stamp.toSec();
    mrs_mcl::Pose map_to_odom;
    bool have_transform;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      // odometry of the scan's time may still be on its way: up to kOdomWait of wall time
      odom_arrived_.wait_for(lock, std::chrono::duration<double>(kOdomWait),
                             [&] { return odometry_.reached(t); });
      mrs_mcl::Pose odom;
      if (!odometry_.at(t, odom)) {
        if (due("skipped", 5.0))
          ROS_WARN("scan at %.2f s skipped: odometry ends at %.2f s", t, odometry_.last());
        return;
      }
      mrs_mcl::Scan scan;
      scan.ranges.assign(msg->ranges.begin(), msg->ranges.end());
      scan.angle_min = msg->angle_min;
      scan.angle_increment = msg->angle_increment;
      scan.range_min = msg->range_min;
      scan.range_max = msg->range_max;
      scan.laser = laser;
      // under the lock: a reset's pose is never followed by the pose of an older belief
      try {
        if (filter_.update(odom, scan)) publishEstimate(msg->header.stamp);
      } catch (const std::invalid_argument& exc) {  // recovery particles, no free cell
        if (due("not used", 5.0))
          ROS_ERROR("localizer: scan at %.2f s not used: %s", t, exc.what());
        return;                                     // and no transform from it
      }
      have_transform = filter_.map_to_odom(map_to_odom);
    }
    if (node_.tf_broadcast && have_transform) {
      geometry_msgs::TransformStamped tf;
      tf.header.stamp = msg->header.stamp + ros::Duration(node_.transform_tolerance);
      tf.header.frame_id = node_.global_frame_id;
      tf.child_frame_id = node_.odom_frame_id;
      tf.transform.translation.x = map_to_odom.x;
      tf.transform.translation.y = map_to_odom.y;
      tf.transform.rotation.z = std::sin(map_to_odom.yaw / 2.0);
      tf.transform.rotation.w = std::cos(map_to_odom.yaw / 2.0);
      tf_broadcaster_.sendTransform(tf);
      if (robot_tf_pub_) {
        tf2_msgs::TFMessage out;
        out.transforms.push_back(tf);
        robot_tf_pub_.publish(out);
      }
    }
  }

  // The laser's pose in the robot frame, looked up once per frame; the tf listener is
  // dropped once it is known (nothing else here reads tf) and made again for a new frame.
  bool laserPose(const std::string& frame, mrs_mcl::Pose& out) {
    auto it = laser_poses_.find(frame);
    if (it != laser_poses_.end()) {
      out = it->second;
      return true;
    }
    if (!tf_listener_) tf_listener_.reset(new tf2_ros::TransformListener(tf_buffer_));
    geometry_msgs::TransformStamped tf;
    // up to 1 s of wall time for the static transform to arrive
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(1.0);
    while (!tf_buffer_.canTransform(node_.base_frame_id, frame, ros::Time(0)) &&
           ros::WallTime::now() < until && ros::ok())
      ros::WallDuration(0.01).sleep();
    try {
      tf = tf_buffer_.lookupTransform(node_.base_frame_id, frame, ros::Time(0));
    } catch (const tf2::TransformException& exc) {
      if (due("no transform", 5.0))
        ROS_WARN("no transform %s -> %s: %s", node_.base_frame_id.c_str(), frame.c_str(),
                 exc.what());
      return false;
    }
    out = {tf.transform.translation.x, tf.transform.translation.y, yaw_of(tf.transform.rotation)};
    laser_poses_[frame] = out;
    tf_listener_.reset();
    return true;
  }

  // The belief right after a reset, so listeners see it at once (amcl waits for a scan),
  // stamped now (the latest odometry's time), never before the last estimate's stamp.
  void publishReset() { publishEstimate(std::max(ros::Time::now(), last_stamp_)); }

  void publishEstimate(const ros::Time& stamp) {
    const mrs_mcl::Estimate& e = filter_.current();
    geometry_msgs::PoseWithCovarianceStamped msg;
    msg.header.stamp = stamp;
    last_stamp_ = std::max(last_stamp_, stamp);
    msg.header.frame_id = node_.global_frame_id;
    fill(msg.pose.pose, e.pose);
    msg.pose.covariance[0] = e.covariance[0];
    msg.pose.covariance[1] = e.covariance[1];
    msg.pose.covariance[6] = e.covariance[3];
    msg.pose.covariance[7] = e.covariance[4];
    msg.pose.covariance[35] = e.covariance[8];
    pose_pub_.publish(msg);
    if (cloud_pub_.getNumSubscribers() == 0) return;
    geometry_msgs::PoseArray cloud;
    cloud.header = msg.header;
    cloud.poses.resize(filter_.particles().size());
    for (size_t i = 0; i < cloud.poses.size(); ++i) fill(cloud.poses[i], filter_.particles()[i]);
    cloud_pub_.publish(cloud);
  }

  ros::NodeHandle& nh_;
  ros::CallbackQueue odom_queue_;
  std::unique_ptr<ros::AsyncSpinner> odom_spinner_;
  NodeConfig node_;
  std::mutex mutex_;  // guards the filter and the odometry
  std::condition_variable odom_arrived_;
  mrs_mcl::Filter filter_;
  OdometryHistory odometry_;
  std::map<std::string, mrs_mcl::Pose> laser_poses_;
  ros::Time last_stamp_;                  // of the last amcl_pose (under mutex_)
  std::map<std::string, int> rejected_;
  std::mutex warned_mutex_;
  std::map<std::string, double> warned_;  // wall time of each kind's last warning
  tf2_ros::Buffer tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::Publisher robot_tf_pub_, pose_pub_, cloud_pub_;
  ros::Subscriber odom_sub_, scan_sub_, initial_sub_;
  ros::ServiceServer service_;
};

// The first map on the latched /map, waiting up to 30 s of wall time.
bool wait_for_map(ros::NodeHandle& nh, mrs_mcl::Grid& grid) {
  ROS_INFO("waiting for a map on /map");
  nav_msgs::OccupancyGrid::ConstPtr map;
  ros::Subscriber sub = nh.subscribe<nav_msgs::OccupancyGrid>(
      "/map", 1, [&](const nav_msgs::OccupancyGrid::ConstPtr& m) { if (!map) map = m; });
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(30.0);
  while (!map && ros::ok() && ros::WallTime::now() < until) {
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }
  if (!map) return false;
  grid.width = int(map->info.width);
  grid.height = int(map->info.height);
  grid.resolution = map->info.resolution;
  grid.origin = {map->info.origin.position.x, map->info.origin.position.y,
                 yaw_of(map->info.origin.orientation)};
  grid.data.assign(map->data.begin(), map->data.end());
  char why[200] = "";
  if (grid.data.size() != size_t(grid.width) * grid.height)
    std::snprintf(why, sizeof why, "%zu cells for a %d x %d grid", grid.data.size(),
                  grid.width, grid.height);
  else if (!(grid.resolution > 0) || !std::isfinite(grid.resolution))
    std::snprintf(why, sizeof why, "the resolution %g is not a positive number",
                  grid.resolution);
  else if (!std::isfinite(grid.origin.x) || !std::isfinite(grid.origin.y) ||
           !std::isfinite(grid.origin.yaw))
    std::snprintf(why, sizeof why, "the origin is not finite");
  if (why[0]) throw ParamError{std::string(kNode) + ": /map: " + why};
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  // Under /use_sim_time the node keeps its time from its odometry's stamps (`onOdom`)
  // instead of /clock: every stamp it publishes comes from a scan or an odometry message
  // anyway, and /clock was 100 of its 170 messages a simulated second, each a wake-up of
  // the process (docs/navigation.md, "The C++ localizer"). So roscpp's /clock
  // subscription is remapped to a topic nothing publishes.
  std::vector<char*> args(argv, argv + argc);
  std::string no_clock = "/clock:=/clock_unused_by_localizer_cpp";
  args.push_back(&no_clock[0]);
  int count = int(args.size());
  ros::init(count, args.data(), kNode);
  ros::NodeHandle nh, pnh("~");
  NodeConfig node;
  mrs_mcl::Config mcl;
  try {
    read_params(pnh, node, mcl);
  } catch (const ParamError& exc) {
    ROS_FATAL("%s", exc.text.c_str());
    return 2;
  }
  mrs_mcl::Grid grid;
  bool have_map;
  try {
    have_map = wait_for_map(nh, grid);
  } catch (const ParamError& exc) {
    ROS_FATAL("%s", exc.text.c_str());
    return 2;
  }
  if (!have_map) {
    if (!ros::ok()) return 0;
    ROS_FATAL("%s: ~map: not given, and no map on /map within 30 s", kNode);
    return 2;
  }
  std::unique_ptr<Localizer> localizer;
  try {
    localizer.reset(new Localizer(nh, node, mcl, grid));
  } catch (const std::exception& exc) {  // a config or map the filter refuses, no memory
    ROS_FATAL("%s: %s", kNode, exc.what());
    return 2;
  }
  ROS_INFO("localizer: %d x %d map, %d particles at (%.2f, %.2f, %.2f)", grid.width,
           grid.height, mcl.max_particles, mcl.initial_pose_x, mcl.initial_pose_y,
           mcl.initial_pose_a);
  // one thread for the scans, the initial poses and the service: a second one would spin
  // on the scan callback while it waits for its odometry (roscpp retries a busy one)
  ros::spin();
  return 0;
}
