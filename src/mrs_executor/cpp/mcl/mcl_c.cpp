// C functions over the C++ particle filter (mcl.h), so that Python can hold it beside
// mrs_executor.navigation.mcl (test/unit/test_mcl_cpp.py loads libmrs_mcl.so with
// ctypes). Arrays are row-major doubles: a pose is (x, y, yaw), a covariance 3 x 3.
#include <cstring>
#include <exception>
#include <string>

#include "mcl.h"

using mrs_mcl::Config;
using mrs_mcl::Filter;
using mrs_mcl::Grid;
using mrs_mcl::Pose;

namespace {

Grid make_grid(int width, int height, double resolution, const double* origin,
               const int8_t* data) {
  Grid g;
  g.width = width;
  g.height = height;
  g.resolution = resolution;
  g.origin = {origin[0], origin[1], origin[2]};
  g.data.assign(data, data + size_t(width) * height);
  return g;
}

std::vector<Pose> poses(int n, const double* xyz) {
  std::vector<Pose> out(n);
  for (int i = 0; i < n; ++i) out[i] = {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]};
  return out;
}

void copy_text(const std::string& text, char* out, int size) {
  if (size <= 0) return;
  std::strncpy(out, text.c_str(), size - 1);
  out[size - 1] = '\0';
}

}  // namespace

extern "C" {

// The field's distances (height x width) and the factor 1 + sum(pz^3) of n particles.
void mrs_mcl_field(int width, int height, double resolution, const double* origin,
                   const int8_t* data, double z_hit, double z_rand, double sigma_hit,
                   double max_dist, int n, const double* particles, int beams,
                   const double* ranges, const double* angles, const double* laser,
                   double range_max, double* distance, double* factors) {
  mrs_mcl::LikelihoodField field(make_grid(width, height, resolution, origin, data), z_hit,
                                 z_rand, sigma_hit, max_dist);
  for (int row = 0; row < height; ++row)
    for (int col = 0; col < width; ++col)
      distance[size_t(row) * width + col] = field.distance(row, col);
  std::vector<double> out;
  field.weights(poses(n, particles), std::vector<double>(ranges, ranges + beams),
                std::vector<double>(angles, angles + beams), {laser[0], laser[1], laser[2]},
                range_max, out);
  std::copy(out.begin(), out.end(), factors);
}

// Cluster labels and the estimate of n weighted particles; returns the cluster count.
int mrs_mcl_estimate(int n, const double* particles, const double* weights, int* labels,
                     double* pose, double* covariance) {
  std::vector<Pose> p = poses(n, particles);
  std::vector<int> l;
  mrs_mcl::cluster(p, l);
  std::copy(l.begin(), l.end(), labels);
  mrs_mcl::Estimate e = mrs_mcl::estimate(p, std::vector<double>(weights, weights + n));
  pose[0] = e.pose.x;
  pose[1] = e.pose.y;
  pose[2] = e.pose.yaw;
  std::copy(e.covariance, e.covariance + 9, covariance);
  return e.clusters;
}

// The name and kind (0 integer, 1 number, 2 boolean) of parameter i of the filter, and
// its default; NULL past the last. mrs_mcl_unimplemented: amcl's accepted names.
const char* mrs_mcl_param(int i, int* kind, double* value) {
  const auto& all = mrs_mcl::config_params();
  if (i < 0 || i >= int(all.size())) return nullptr;
  *kind = int(all[i].kind);
  *value = mrs_mcl::get(Config(), all[i].name);
  return all[i].name;
}

const char* mrs_mcl_unimplemented(int i) {
  const auto& all = mrs_mcl::amcl_unimplemented();
  return i >= 0 && i < int(all.size()) ? all[i].c_str() : nullptr;
}

// python_repr(v) into `out`.
void mrs_mcl_python_repr(double v, char* out, int size) {
  copy_text(mrs_mcl::python_repr(v), out, size);
}

int mrs_mcl_kld_limit(int k, int min_particles, int max_particles, double err, double z) {
  return mrs_mcl::kld_limit(k, min_particles, max_particles, err, z);
}

// Why the pose and covariance cannot start a filter ("" when they can).
void mrs_mcl_pose_problem(const double* mean, const double* covariance, char* out, int size) {
  copy_text(mrs_mcl::pose_problem({mean[0], mean[1], mean[2]}, covariance), out, size);
}

// A filter with the default config changed by `count` (name, value) pairs; NULL and the
// reason in `error` when a name is unknown, the config inconsistent or the map unusable.
void* mrs_mcl_filter_new(int width, int height, double resolution, const double* origin,
                         const int8_t* data, int count, const char** names,
                         const double* values, unsigned long long seed, char* error,
                         int size) {
  Config config;
  for (int i = 0; i < count; ++i) {
    if (!mrs_mcl::set(config, names[i], values[i])) {
      copy_text(std::string("unknown parameter ") + names[i], error, size);
      return nullptr;
    }
  }
  try {
    return new Filter(make_grid(width, height, resolution, origin, data), config, seed);
  } catch (const std::exception& exc) {
    copy_text(exc.what(), error, size);
    return nullptr;
  }
}

void mrs_mcl_filter_free(void* filter) { delete static_cast<Filter*>(filter); }

// One scan with the odometry pose of its time; 1 when the filter updated.
int mrs_mcl_filter_update(void* filter, const double* odom, int count, const double* ranges,
                          double angle_min, double angle_increment, double range_min,
                          double range_max, const double* laser) {
  mrs_mcl::Scan scan;
  scan.ranges.assign(ranges, ranges + count);
  scan.angle_min = angle_min;
  scan.angle_increment = angle_increment;
  scan.range_min = range_min;
  scan.range_max = range_max;
  scan.laser = {laser[0], laser[1], laser[2]};
  return static_cast<Filter*>(filter)->update({odom[0], odom[1], odom[2]}, scan) ? 1 : 0;
}

// 0 after a reset, -1 (and the reason in `error`) when refused.
int mrs_mcl_filter_reset(void* filter, const double* mean, const double* covariance,
                         char* error, int size) {
  try {
    if (mean == nullptr)
      static_cast<Filter*>(filter)->reset_uniform();
    else
      static_cast<Filter*>(filter)->reset_gaussian({mean[0], mean[1], mean[2]}, covariance);
  } catch (const std::exception& exc) {
    copy_text(exc.what(), error, size);
    return -1;
  }
  return 0;
}

// The estimate (pose, covariance) and the particle count; `particles` (3 per particle,
// room for `room`) gets as many as fit.
int mrs_mcl_filter_state(void* filter, double* pose, double* covariance, double* particles,
                         int room) {
  const Filter& f = *static_cast<Filter*>(filter);
  const mrs_mcl::Estimate& e = f.current();
  pose[0] = e.pose.x;
  pose[1] = e.pose.y;
  pose[2] = e.pose.yaw;
  std::copy(e.covariance, e.covariance + 9, covariance);
  const auto& p = f.particles();
  for (int i = 0; i < room && i < int(p.size()); ++i) {
    particles[3 * i] = p[i].x;
    particles[3 * i + 1] = p[i].y;
    particles[3 * i + 2] = p[i].yaw;
  }
  return int(p.size());
}

// The map -> odom transform of the last update; 0 before the first.
int mrs_mcl_filter_map_to_odom(void* filter, double* out) {
  Pose p;
  if (!static_cast<Filter*>(filter)->map_to_odom(p)) return 0;
  out[0] = p.x;
  out[1] = p.y;
  out[2] = p.yaw;
  return 1;
}

}  // extern "C"
