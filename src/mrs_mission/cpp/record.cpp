// record: `rosbag record -O BAG TOPIC...` for a mission, on one thread.
//
// rosbag record hands every message from one of ten spinner threads to a writer thread
// through a locked queue: two thread wake-ups and a contended callback queue per message,
// which made it the third costliest process of an uncapped mission (docs/missions.md,
// "The recorder"). This node subscribes to the same topics (any type, as rosbag's
// ShapeShifter does), wakes at most every ~batch_ms of wall time and writes whatever
// arrived with rosbag's own Bag class, so the bag is the one rosbag record writes:
// BAG.active while recording, renamed to BAG once closed (on SIGINT or shutdown), the
// publishers' connection headers (type, md5sum, definition, latching) kept.
//
// Each message is recorded at its receipt time (the simulated time when roscpp read it
// off the socket), not at the time the writer got to it; a message received before the
// clock started is recorded at the first valid time, as rosbag record does.
//
// Usage: rosrun mrs_mission record [__name:=recorder] -O BAG [--batch-ms N] TOPIC...
// Exit: 0 once the bag is closed; 1 when the bag cannot be written; 2 on bad arguments.

#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <topic_tools/shape_shifter.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

struct Args {
  std::string bag;
  std::vector<std::string> topics;
  double batch_ms = 5.0;
};

const char* const USAGE = "usage: record -O BAG [--batch-ms N] TOPIC...";

bool parse(int argc, char** argv, Args* out, std::string* problem) {
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "-O" || a == "--output-name" || a == "--batch-ms") {
      if (i + 1 >= argc) {
        *problem = a + " needs a value";
        return false;
      }
      std::string v = argv[++i];
      if (a == "--batch-ms") {
        char* end = nullptr;
        out->batch_ms = std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != '\0' || !(out->batch_ms >= 0.0 && out->batch_ms <= 1000.0)) {
          *problem = "--batch-ms must be a number of milliseconds in [0, 1000], got '" + v + "'";
          return false;
        }
      } else {
        out->bag = v;
      }
    } else if (!a.empty() && a[0] == '-') {
      *problem = "unknown option '" + a + "'";
      return false;
    } else {
      out->topics.push_back(a);
    }
  }
  if (out->bag.empty()) {
    *problem = "no bag given (-O BAG)";
    return false;
  }
  if (out->topics.empty()) {
    *problem = "no topics given";
    return false;
  }
  return true;
}

class Recorder {
 public:
  Recorder(const Args& args, rosbag::Bag* bag) : args_(args), bag_(bag) {}

  void subscribe(ros::NodeHandle& nh) {
    for (const std::string& topic : args_.topics) {
      // subscribed to in the node's namespace, recorded under the name as given (a
      // relative name stays relative), as rosbag record does
      ros::SubscribeOptions ops;
      ops.template initByFullCallbackType<const ros::MessageEvent<topic_tools::ShapeShifter const>&>(
          topic, 10000,   // messages wait here between two batches
          [this, topic](const ros::MessageEvent<topic_tools::ShapeShifter const>& e) { write(topic, e); });
      subs_.push_back(nh.subscribe(ops));
    }
  }

  bool failed() const { return failed_; }

 private:
  void write(const std::string& topic, const ros::MessageEvent<topic_tools::ShapeShifter const>& e) {
    if (failed_) return;
    ros::Time t = e.getReceiptTime();
    if (t < ros::TIME_MIN) t = ros::Time::now();   // received before the clock started
    if (t < ros::TIME_MIN) t = ros::TIME_MIN;
    try {
      bag_->write(topic, t, *e.getConstMessage(), e.getConnectionHeaderPtr());
    } catch (const rosbag::BagException& exc) {
      std::fprintf(stderr, "record: error: cannot write %s.active: %s\n", args_.bag.c_str(), exc.what());
      failed_ = true;
      ros::requestShutdown();
    }
  }

  const Args& args_;
  rosbag::Bag* bag_;
  std::vector<ros::Subscriber> subs_;
  bool failed_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "record", ros::init_options::AnonymousName);
  Args args;
  std::string problem;
  if (!parse(argc, argv, &args, &problem)) {
    std::fprintf(stderr, "record: error: %s\n%s\n", problem.c_str(), USAGE);
    return 2;
  }
  const std::string active = args.bag + ".active";
  rosbag::Bag bag;
  try {
    bag.open(active, rosbag::bagmode::Write);
  } catch (const rosbag::BagException& exc) {
    std::fprintf(stderr, "record: error: cannot open %s: %s\n", active.c_str(), exc.what());
    return 1;
  }
  ros::NodeHandle nh;
  Recorder recorder(args, &bag);
  recorder.subscribe(nh);
  ROS_INFO("recording %zu topics to %s", args.topics.size(), active.c_str());

  // Messages wait in their subscription queues until time is valid, so that none is
  // recorded at time 0; the connections (which start the bridge's clock) are roscpp's.
  while (ros::ok() && !ros::Time::isValid()) ros::WallDuration(0.01).sleep();
  ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
  const ros::WallDuration batch(args.batch_ms / 1000.0);
  while (ros::ok()) {
    queue->callAvailable(ros::WallDuration(0.1));
    if (!batch.isZero()) batch.sleep();
  }
  queue->callAvailable();   // what arrived before the shutdown
  bool ok = !recorder.failed();
  try {
    bag.close();
  } catch (const rosbag::BagException& exc) {
    std::fprintf(stderr, "record: error: cannot close %s: %s\n", active.c_str(), exc.what());
    ok = false;
  }
  if (ok && std::rename(active.c_str(), args.bag.c_str()) != 0) {
    std::perror(("record: error: cannot rename " + active).c_str());
    ok = false;
  }
  return ok ? 0 : 1;
}
