// Node `action_switch`: the robot side of an executor action bound to a service, in C++.
//
//   rosrun mrs_executor action_switch __ns:=/R1 __name:=pick _duration:=0.2
//   rosrun mrs_executor executor _robot:=R1 _automaton:=R1.automaton.json \
//       _actions:='{Pick: {service: /R1/pick/set}}'
//
// It stands for an actuator (a gripper, a siren): the executor calls ~set (std_srvs/SetBool)
// with the action's new value whenever it changes; the switch takes ~duration seconds to
// act, publishes its state on ~state (std_msgs/Bool, latched) and answers success. It
// answers success=false, without switching, while ~enabled is false (an actuator that
// refuses); the executor then halts with the message. A team whose robot code is C++ puts
// its driver call where `act()` is.
//
// Services: ~set (std_srvs/SetBool)
// Topics:   ~state (std_msgs/Bool, latched), ~calls (std_msgs/UInt32, latched: calls served)
// Params:   ~duration (double, 0.0) [s], ~enabled (bool, true)

#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/UInt32.h>
#include <std_srvs/SetBool.h>

#include <string>

namespace {

class ActionSwitch {
 public:
  explicit ActionSwitch(ros::NodeHandle& nh) : nh_(nh) {
    nh_.param("duration", duration_, 0.0);
    nh_.param("enabled", enabled_, true);
    if (duration_ < 0.0) {
      ROS_WARN("~duration %.3f < 0; using 0", duration_);
      duration_ = 0.0;
    }
    state_pub_ = nh_.advertise<std_msgs::Bool>("state", 1, true);
    calls_pub_ = nh_.advertise<std_msgs::UInt32>("calls", 1, true);
    publish();
    server_ = nh_.advertiseService("set", &ActionSwitch::onSet, this);
    ROS_INFO("action_switch %s ready (duration %.3f s)", nh_.getNamespace().c_str(), duration_);
  }

 private:
  bool onSet(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    if (!enabled_) {
      res.success = false;
      res.message = nh_.getNamespace() + " is disabled (~enabled is false)";
      return true;
    }
    act(req.data);
    ++calls_;
    publish();
    res.success = true;
    res.message = std::string(req.data ? "on" : "off");
    return true;
  }

  // Where a real driver would switch the actuator; here it takes ~duration seconds.
  void act(bool on) {
    if (duration_ > 0.0) ros::Duration(duration_).sleep();
    on_ = on;
  }

  void publish() {
    std_msgs::Bool state;
    state.data = on_;
    state_pub_.publish(state);
    std_msgs::UInt32 calls;
    calls.data = calls_;
    calls_pub_.publish(calls);
  }

  ros::NodeHandle& nh_;
  ros::Publisher state_pub_;
  ros::Publisher calls_pub_;
  ros::ServiceServer server_;
  double duration_ = 0.0;
  bool enabled_ = true;
  bool on_ = false;
  unsigned calls_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "action_switch");
  ros::NodeHandle nh("~");
  ActionSwitch node(nh);
  ros::spin();
  return 0;
}
