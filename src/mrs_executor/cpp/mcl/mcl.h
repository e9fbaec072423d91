// The particle filter of the C++ localizer (`localizer_cpp`), without ROS.
//
// It is the C++ form of mrs_executor.navigation.mcl, likelihood_field, motion_model and
// resampling (the Python localizer's core, docs/navigation.md): the same algorithm, the
// same parameters and defaults (amcl's names), the same arithmetic where it is
// deterministic (the likelihood field and its weights, the clusters and the estimate,
// the KLD bound); only the random draws differ. test/unit/test_mcl_cpp.py holds the two
// side by side through the C functions of mcl_c.cpp.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace mrs_mcl {

struct Pose {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

// The angle in [-pi, pi).
double wrap(double angle);
// `v` as Python's repr(float) writes it (the shortest text that reads back as `v`;
// "0.0", "1e-05", "1e+16", "nan", "inf"), for messages that must read as the Python
// node's.
std::string python_repr(double v);
// The pose b (given in frame a) in a's parent frame; the transform undoing a.
Pose compose(const Pose& a, const Pose& b);
Pose inverse(const Pose& a);

// An occupancy grid as nav_msgs/OccupancyGrid has it: row-major, row 0 at the lowest y.
struct Grid {
  int width = 0, height = 0;
  double resolution = 0.05;
  Pose origin;
  std::vector<int8_t> data;
};

// amcl's parameters (mrs_executor.navigation.mcl.MclConfig, the same defaults).
struct Config {
  int min_particles = 100;
  int max_particles = 5000;
  double kld_err = 0.01;
  double kld_z = 0.99;
  double odom_alpha1 = 0.2, odom_alpha2 = 0.2, odom_alpha3 = 0.2, odom_alpha4 = 0.2;
  double laser_z_hit = 0.95;
  double laser_z_rand = 0.05;
  double laser_sigma_hit = 0.2;
  double laser_likelihood_max_dist = 2.0;
  int laser_max_beams = 30;
  double laser_min_range = -1.0;
  double laser_max_range = -1.0;
  double update_min_d = 0.2;
  double update_min_a = 0.5235987755982988;  // pi / 6
  int resample_interval = 1;
  bool selective_resampling = true;
  double recovery_alpha_slow = 0.0;
  double recovery_alpha_fast = 0.0;
  double initial_pose_x = 0.0, initial_pose_y = 0.0, initial_pose_a = 0.0;
  double initial_cov_xx = 0.25, initial_cov_yy = 0.25;
  double initial_cov_aa = 0.06853891945200942;  // (pi / 12)^2

  // "" or why the parameters cannot go together (MclConfig.check's words).
  std::string problem() const;
};

// The parameters by name, for the node's ~params and the C functions: each is an
// integer, a number or a boolean; `set` gives one its value (false for an unknown name).
enum class Kind { Int, Float, Bool };
struct ParamInfo {
  const char* name;
  Kind kind;
};
const std::vector<ParamInfo>& config_params();
bool set(Config& config, const std::string& name, double value);
double get(const Config& config, const std::string& name);
// amcl's parameters that the localizer accepts but does not implement (the keys of
// mrs_executor.navigation.mcl.AMCL_UNIMPLEMENTED): ignored, with a warning.
const std::vector<std::string>& amcl_unimplemented();

// "" or why (x, y, yaw) `mean` with the 3 x 3 row-major `cov` cannot start a filter
// (mcl.pose_problem).
std::string pose_problem(const Pose& mean, const double cov[9], double tolerance = 1e-9);

// Indices of the beams amcl evaluates out of `count`.
std::vector<int> select_beams(int count, int max_beams);

// The likelihood field of one map (likelihood_field.LikelihoodField).
class LikelihoodField {
 public:
  LikelihoodField(const Grid& grid, double z_hit, double z_rand, double sigma_hit,
                  double max_dist);
  // Metres from cell (row, col) to the nearest occupied cell, capped at max_dist.
  double distance(int row, int col) const { return distance_[row * width_ + col]; }
  // The factor 1 + sum(pz^3) of each particle (x, y, yaw in the map frame); beams with a
  // range not finite or >= range_max are skipped.
  void weights(const std::vector<Pose>& particles, const std::vector<double>& ranges,
               const std::vector<double>& angles, const Pose& laser, double range_max,
               std::vector<double>& out) const;

 private:
  int width_, height_;
  double resolution_;
  Pose origin_;
  double z_rand_;
  std::vector<double> distance_;
  std::vector<float> table_;  // index 0: off the map, 1 + row * width + col: a cell
};

// The particles grouped by connected occupied histogram bins (0.5 m x 0.5 m x 10
// degrees, 26-neighbourhood, no wrap of the heading): a label per particle, numbered
// in the raster order of the bins (as scipy.ndimage.label numbers them); the count.
int cluster(const std::vector<Pose>& particles, std::vector<int>& labels);

// amcl's KLD bound on the sample count for k occupied bins (resampling.kld_limit).
int kld_limit(int k, int min_particles, int max_particles, double err, double z);

struct Estimate {
  Pose pose;
  double covariance[9] = {0};  // 3 x 3 over (x, y, yaw), row-major
  int particles = 0;
  int clusters = 0;
};

// The weighted mean of the heaviest cluster and the covariance of the whole set
// (MonteCarloLocalizer._estimate).
Estimate estimate(const std::vector<Pose>& particles, const std::vector<double>& weights);

// A scan: ranges [m], beam i at angle_min + i * angle_increment in the laser frame, the
// sensor's limits, the laser's pose in the robot frame.
struct Scan {
  std::vector<double> ranges;
  double angle_min = 0.0, angle_increment = 0.0, range_min = 0.0, range_max = 0.0;
  Pose laser;
};

class Filter {
 public:
  // Throws std::invalid_argument for a config with a problem or a map without free cells
  // to spread particles over when one is needed.
  Filter(const Grid& grid, const Config& config, uint64_t seed);

  // max_particles around `mean` with `cov` (3 x 3, row-major); the next scan updates the
  // filter. Throws std::invalid_argument (pose_problem) and changes nothing.
  void reset_gaussian(const Pose& mean, const double cov[9]);
  // max_particles spread over the free cells (the global_localization service).
  void reset_uniform();
  // One scan with the odometry pose of its time; whether the filter updated.
  bool update(const Pose& odom, const Scan& scan);
  // The map -> odom transform of the last update; false before the first one.
  bool map_to_odom(Pose& out) const;

  const Estimate& current() const { return estimate_; }
  const std::vector<Pose>& particles() const { return particles_; }
  const std::vector<double>& weights() const { return weights_; }
  int updates() const { return updates_; }

 private:
  std::vector<Pose> uniform(int n);
  void reset_weights();
  void sample_motion(const Pose& old_pose, const Pose& new_pose);
  void weigh(const Scan& scan);
  void resample();
  std::vector<int> low_variance(int n);
  int kld_count();

  Grid grid_;
  Config config_;
  LikelihoodField field_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
  std::vector<std::pair<int, int>> free_cells_;  // (row, col)
  std::vector<Pose> particles_;
  std::vector<double> weights_;
  Estimate estimate_;
  double w_slow_ = 0.0, w_fast_ = 0.0;
  bool have_odom_ = false, force_update_ = true;
  Pose odom_at_update_;
  int resample_count_ = 0, updates_ = 0;
};

}  // namespace mrs_mcl
