// The particle filter of the C++ localizer; see mcl.h. Each part names the Python
// function it follows.
#include "mcl.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unordered_map>

namespace mrs_mcl {

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kBin[3] = {0.5, 0.5, 10.0 * kPi / 180.0};  // resampling.BIN_SIZE

// Exact squared Euclidean distance transform of one line (Felzenszwalb and Huttenlocher,
// "Distance Transforms of Sampled Functions", 2012): f holds 0 at sites, a large value
// elsewhere; d gets min_q (p - q)^2 + f(q).
void edt_line(const std::vector<double>& f, std::vector<double>& d, int n,
              std::vector<int>& v, std::vector<double>& z) {
  const double inf = std::numeric_limits<double>::infinity();
  int k = 0;
  v[0] = 0;
  z[0] = -inf;
  z[1] = inf;
  for (int q = 1; q < n; ++q) {
    double s;
    for (;;) {
      int p = v[k];
      s = ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
      if (s <= z[k] && k > 0) {
        --k;
        continue;
      }
      break;
    }
    if (s <= z[k]) {  // k == 0 and the new parabola hides the first: replace it
      v[0] = q;
      z[0] = -inf;
      z[1] = inf;
      continue;
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

struct Key {
  int64_t x, y, a;
  bool operator==(const Key& o) const { return x == o.x && y == o.y && a == o.a; }
};
struct KeyHash {
  size_t operator()(const Key& k) const {
    uint64_t h = uint64_t(k.x) * 0x9E3779B97F4A7C15ULL;
    h ^= uint64_t(k.y) + 0x7F4A7C159E3779B9ULL + (h << 6) + (h >> 2);
    h ^= uint64_t(k.a) + 0x94D049BB133111EBULL + (h << 6) + (h >> 2);
    return size_t(h);
  }
};

int64_t bin_index(double v) {  // clamped: a cast of a double out of int64's range is UB
  return int64_t(std::max(-1e15, std::min(1e15, std::floor(v))));
}

Key bin_of(const Pose& p) {
  return {bin_index(p.x / kBin[0]), bin_index(p.y / kBin[1]), bin_index(p.yaw / kBin[2])};
}

int find(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

bool symmetric_eigen(const double a_in[9], double values[3], double vectors[9]) {
  // Jacobi rotations on a symmetric 3 x 3 matrix; vectors: columns
  double a[9];
  std::copy(a_in, a_in + 9, a);
  for (int i = 0; i < 9; ++i) vectors[i] = (i % 4 == 0) ? 1.0 : 0.0;
  for (int sweep = 0; sweep < 50; ++sweep) {
    double off = std::fabs(a[1]) + std::fabs(a[2]) + std::fabs(a[5]);
    if (off < 1e-300) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        double apq = a[p * 3 + q];
        if (std::fabs(apq) < 1e-300) continue;
        double theta = (a[q * 3 + q] - a[p * 3 + p]) / (2.0 * apq);
        double t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < 3; ++k) {  // A <- A J
          double akp = a[k * 3 + p], akq = a[k * 3 + q];
          a[k * 3 + p] = c * akp - s * akq;
          a[k * 3 + q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // A <- J^T A
          double apk = a[p * 3 + k], aqk = a[q * 3 + k];
          a[p * 3 + k] = c * apk - s * aqk;
          a[q * 3 + k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {
          double vkp = vectors[k * 3 + p], vkq = vectors[k * 3 + q];
          vectors[k * 3 + p] = c * vkp - s * vkq;
          vectors[k * 3 + q] = s * vkp + c * vkq;
        }
      }
    }
  }
  for (int i = 0; i < 3; ++i) values[i] = a[i * 4];
  return true;
}

}  // namespace

std::string python_repr(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (v == 0.0) return std::signbit(v) ? "-0.0" : "0.0";
  char buf[64];
  int precision = 1;
  for (; precision < 17; ++precision) {  // the fewest significant digits that read back
    std::snprintf(buf, sizeof buf, "%.*e", precision - 1, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::snprintf(buf, sizeof buf, "%.*e", precision - 1, v);
  std::string text(buf);
  const bool negative = text[0] == '-';
  if (negative) text.erase(0, 1);
  const size_t e = text.find('e');
  const int exponent = std::atoi(text.c_str() + e + 1);
  std::string digits = text.substr(0, e);
  digits.erase(std::remove(digits.begin(), digits.end(), '.'), digits.end());
  while (digits.size() > 1 && digits.back() == '0') digits.pop_back();
  std::string out;
  if (exponent >= -4 && exponent < 16) {  // positional, as repr writes it
    if (exponent >= 0) {
      std::string whole = digits.substr(0, std::min<size_t>(digits.size(), exponent + 1));
      whole.append(exponent + 1 - whole.size(), '0');
      std::string fraction = digits.size() > size_t(exponent + 1) ? digits.substr(exponent + 1) : "0";
      out = whole + "." + fraction;
    } else {
      out = "0." + std::string(-exponent - 1, '0') + digits;
    }
  } else {
    out = digits.substr(0, 1) + (digits.size() > 1 ? "." + digits.substr(1) : "");
    char exp[16];
    std::snprintf(exp, sizeof exp, "e%c%02d", exponent < 0 ? '-' : '+', std::abs(exponent));
    out += exp;
  }
  return (negative ? "-" : "") + out;
}

double wrap(double angle) {
  double r = std::fmod(angle + kPi, 2.0 * kPi);
  if (r < 0) r += 2.0 * kPi;
  return r - kPi;
}

Pose compose(const Pose& a, const Pose& b) {
  double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y, wrap(a.yaw + b.yaw)};
}

Pose inverse(const Pose& a) {
  double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {-c * a.x - s * a.y, s * a.x - c * a.y, wrap(-a.yaw)};
}

namespace {

// A number as Python's f"{v:g}" writes it: "nan" whatever the sign bit, which printf shows.
std::string num(double v) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::string Config::problem() const {
  if (!(1 <= min_particles && min_particles <= max_particles))
    return "need 1 <= min_particles <= max_particles, got " + std::to_string(min_particles) +
           " and " + std::to_string(max_particles);
  const std::pair<const char*, double> positive[] = {
      {"laser_sigma_hit", laser_sigma_hit},
      {"laser_likelihood_max_dist", laser_likelihood_max_dist},
      {"kld_err", kld_err}};
  for (const auto& p : positive)  // MclConfig.check writes the float as str() does
    if (!(p.second > 0))
      return std::string(p.first) + " must be positive, got " + python_repr(p.second);
  if (laser_max_beams < 2 || resample_interval < 1)
    return "laser_max_beams must be >= 2 and resample_interval >= 1";
  return "";
}

namespace {

struct Field {
  ParamInfo info;
  int Config::*as_int;
  double Config::*as_float;
  bool Config::*as_bool;
};

#define MRS_INT(n) Field{{#n, Kind::Int}, &Config::n, nullptr, nullptr}
#define MRS_FLOAT(n) Field{{#n, Kind::Float}, nullptr, &Config::n, nullptr}
#define MRS_BOOL(n) Field{{#n, Kind::Bool}, nullptr, nullptr, &Config::n}

const std::vector<Field>& fields() {
  static const std::vector<Field> all = {
      MRS_INT(min_particles), MRS_INT(max_particles), MRS_FLOAT(kld_err), MRS_FLOAT(kld_z),
      MRS_FLOAT(odom_alpha1), MRS_FLOAT(odom_alpha2), MRS_FLOAT(odom_alpha3),
      MRS_FLOAT(odom_alpha4), MRS_FLOAT(laser_z_hit), MRS_FLOAT(laser_z_rand),
      MRS_FLOAT(laser_sigma_hit), MRS_FLOAT(laser_likelihood_max_dist),
      MRS_INT(laser_max_beams), MRS_FLOAT(laser_min_range), MRS_FLOAT(laser_max_range),
      MRS_FLOAT(update_min_d), MRS_FLOAT(update_min_a), MRS_INT(resample_interval),
      MRS_BOOL(selective_resampling), MRS_FLOAT(recovery_alpha_slow),
      MRS_FLOAT(recovery_alpha_fast), MRS_FLOAT(initial_pose_x), MRS_FLOAT(initial_pose_y),
      MRS_FLOAT(initial_pose_a), MRS_FLOAT(initial_cov_xx), MRS_FLOAT(initial_cov_yy),
      MRS_FLOAT(initial_cov_aa)};
  return all;
}

#undef MRS_INT
#undef MRS_FLOAT
#undef MRS_BOOL

}  // namespace

const std::vector<ParamInfo>& config_params() {
  static const std::vector<ParamInfo> infos = [] {
    std::vector<ParamInfo> out;
    for (const auto& f : fields()) out.push_back(f.info);
    return out;
  }();
  return infos;
}

bool set(Config& config, const std::string& name, double value) {
  for (const auto& f : fields()) {
    if (name != f.info.name) continue;
    if (f.as_int) config.*f.as_int = int(value);
    if (f.as_float) config.*f.as_float = value;
    if (f.as_bool) config.*f.as_bool = value != 0.0;
    return true;
  }
  return false;
}

double get(const Config& config, const std::string& name) {
  for (const auto& f : fields()) {
    if (name != f.info.name) continue;
    if (f.as_int) return config.*f.as_int;
    if (f.as_float) return config.*f.as_float;
    return config.*f.as_bool ? 1.0 : 0.0;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

const std::vector<std::string>& amcl_unimplemented() {
  static const std::vector<std::string> names = {
      "use_map_topic", "first_map_only", "gui_publish_rate", "save_pose_rate",
      "laser_model_type", "laser_z_short", "laser_z_max", "laser_lambda_short",
      "do_beamskip", "beam_skip_distance", "beam_skip_threshold", "beam_skip_error_threshold",
      "odom_model_type", "odom_alpha5", "force_update_after_initialpose",
      "force_update_after_set_map"};
  return names;
}

std::string pose_problem(const Pose& mean, const double cov[9], double tolerance) {
  if (!(std::isfinite(mean.x) && std::isfinite(mean.y) && std::isfinite(mean.yaw)))
    return "the pose (" + num(mean.x) + ", " + num(mean.y) + ", " + num(mean.yaw) +
           ") is not finite";
  for (int i = 0; i < 9; ++i)
    if (!std::isfinite(cov[i])) return "the covariance is not finite";
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)  // numpy.allclose(cov, cov.T, atol=tolerance), rtol 1e-5
      if (std::fabs(cov[i * 3 + j] - cov[j * 3 + i]) > tolerance + 1e-5 * std::fabs(cov[j * 3 + i]))
        return "the covariance is not symmetric";
  double values[3], vectors[9];
  symmetric_eigen(cov, values, vectors);
  if (*std::min_element(values, values + 3) < -tolerance)
    return "the covariance is not positive semi-definite";
  return "";
}

std::vector<int> select_beams(int count, int max_beams) {
  if (max_beams <= 1) return {0};
  int step = std::max((count - 1) / (max_beams - 1), 1);
  std::vector<int> out;
  for (int i = 0; i < count; i += step) out.push_back(i);
  return out;
}

// -- likelihood_field.LikelihoodField ------------------------------------------------------

LikelihoodField::LikelihoodField(const Grid& grid, double z_hit, double z_rand,
                                 double sigma_hit, double max_dist)
    : width_(grid.width), height_(grid.height), resolution_(grid.resolution),
      origin_(grid.origin), z_rand_(z_rand) {
  const size_t cells = size_t(width_) * height_;
  distance_.assign(cells, max_dist);
  bool any = false;
  for (size_t i = 0; i < cells; ++i) any = any || grid.data[i] > 50;
  if (any) {
    // squared cell distances to the nearest occupied cell: columns, then rows
    const double big = 1e20;
    std::vector<double> sq(cells);
    for (size_t i = 0; i < cells; ++i) sq[i] = grid.data[i] > 50 ? 0.0 : big;
    int n = std::max(width_, height_);
    std::vector<double> f(n), d(n), z(n + 1);
    std::vector<int> v(n);
    for (int col = 0; col < width_; ++col) {
      for (int row = 0; row < height_; ++row) f[row] = sq[size_t(row) * width_ + col];
      edt_line(f, d, height_, v, z);
      for (int row = 0; row < height_; ++row) sq[size_t(row) * width_ + col] = d[row];
    }
    for (int row = 0; row < height_; ++row) {
      for (int col = 0; col < width_; ++col) f[col] = sq[size_t(row) * width_ + col];
      edt_line(f, d, width_, v, z);
      for (int col = 0; col < width_; ++col)
        distance_[size_t(row) * width_ + col] =
            std::min(std::sqrt(d[col]) * resolution_, max_dist);
    }
  }
  const double denom = 2.0 * sigma_hit * sigma_hit;
  table_.resize(cells + 1);
  table_[0] = float(z_hit * std::exp(-max_dist * max_dist / denom));
  for (size_t i = 0; i < cells; ++i)
    table_[i + 1] = float(z_hit * std::exp(-distance_[i] * distance_[i] / denom));
}

void LikelihoodField::weights(const std::vector<Pose>& particles,
                              const std::vector<double>& ranges,
                              const std::vector<double>& angles, const Pose& laser,
                              double range_max, std::vector<double>& out) const {
  out.assign(particles.size(), 1.0);
  std::vector<double> rc, rs;
  for (size_t i = 0; i < ranges.size(); ++i) {
    if (!std::isfinite(ranges[i]) || !(ranges[i] < range_max)) continue;
    double a = angles[i] + laser.yaw;
    rc.push_back(ranges[i] * std::cos(a));
    rs.push_back(ranges[i] * std::sin(a));
  }
  if (rc.empty()) return;
  const float rand_term = float(z_rand_ / range_max);
  const double inv = 1.0 / resolution_;
  const bool rotated = origin_.yaw != 0.0;
  const double oc = std::cos(-origin_.yaw), os = std::sin(-origin_.yaw);
  for (size_t p = 0; p < particles.size(); ++p) {
    double x = particles[p].x - origin_.x, y = particles[p].y - origin_.y;
    double yaw = particles[p].yaw;
    if (rotated) {
      double gx = oc * x - os * y, gy = os * x + oc * y;
      x = gx;
      y = gy;
      yaw -= origin_.yaw;
    }
    double c = std::cos(yaw), s = std::sin(yaw);
    double lx = x + c * laser.x - s * laser.y;
    double ly = y + s * laser.x + c * laser.y;
    double sum = 0.0;
    for (size_t b = 0; b < rc.size(); ++b) {
      double hx = lx + c * rc[b] - s * rs[b];
      double hy = ly + s * rc[b] + c * rs[b];
      int64_t col = int64_t(std::floor(hx * inv)), row = int64_t(std::floor(hy * inv));
      size_t at = (row >= 0 && row < height_ && col >= 0 && col < width_)
                      ? size_t(row * width_ + col + 1) : 0;
      float pz = table_[at] + rand_term;
      sum += double(pz * pz * pz);
    }
    out[p] = 1.0 + sum;
  }
}

// -- mcl.cluster, weighted_pose, weighted_covariance ---------------------------------------

int cluster(const std::vector<Pose>& particles, std::vector<int>& labels) {
  const size_t n = particles.size();
  labels.assign(n, 0);
  if (n == 0) return 0;
  std::vector<Key> keys(n);
  std::unordered_map<Key, int, KeyHash> index;
  std::vector<Key> bins;
  for (size_t i = 0; i < n; ++i) {
    keys[i] = bin_of(particles[i]);
    if (index.emplace(keys[i], int(bins.size())).second) bins.push_back(keys[i]);
  }
  std::vector<int> parent(bins.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (size_t b = 0; b < bins.size(); ++b) {
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int da = -1; da <= 1; ++da) {
          auto it = index.find({bins[b].x + dx, bins[b].y + dy, bins[b].a + da});
          if (it == index.end()) continue;
          int r1 = find(parent, int(b)), r2 = find(parent, it->second);
          if (r1 != r2) parent[std::max(r1, r2)] = std::min(r1, r2);
        }
  }
  // number the clusters as scipy.ndimage.label does: by the raster (C) order of the
  // first bin of each, x slowest, heading fastest
  std::vector<int> order(bins.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    const Key &a = bins[i], &b = bins[j];
    if (a.x != b.x) return a.x < b.x;
    if (a.y != b.y) return a.y < b.y;
    return a.a < b.a;
  });
  std::unordered_map<int, int> number;  // root -> label
  for (int b : order) number.emplace(find(parent, b), int(number.size()));
  for (size_t i = 0; i < n; ++i) labels[i] = number[find(parent, index[keys[i]])];
  return int(number.size());
}

Estimate estimate(const std::vector<Pose>& particles, const std::vector<double>& weights) {
  Estimate e;
  std::vector<int> labels;
  e.clusters = cluster(particles, labels);
  e.particles = int(particles.size());
  std::vector<double> mass(e.clusters, 0.0);
  for (size_t i = 0; i < particles.size(); ++i) mass[labels[i]] += weights[i];
  int best = int(std::max_element(mass.begin(), mass.end()) - mass.begin());
  double total = 0, x = 0, y = 0, s = 0, c = 0;
  for (size_t i = 0; i < particles.size(); ++i) {
    if (labels[i] != best) continue;
    double w = weights[i];
    total += w;
    x += w * particles[i].x;
    y += w * particles[i].y;
    s += w * std::sin(particles[i].yaw);
    c += w * std::cos(particles[i].yaw);
  }
  e.pose = {x / total, y / total, std::atan2(s, c)};
  double all = std::accumulate(weights.begin(), weights.end(), 0.0);
  double mx = 0, my = 0, ms = 0, mc = 0;
  for (size_t i = 0; i < particles.size(); ++i) {
    double w = weights[i] / all;
    mx += w * particles[i].x;
    my += w * particles[i].y;
    mc += w * std::cos(particles[i].yaw);
    ms += w * std::sin(particles[i].yaw);
  }
  double sxx = 0, sxy = 0, syy = 0;
  for (size_t i = 0; i < particles.size(); ++i) {
    double w = weights[i] / all, dx = particles[i].x - mx, dy = particles[i].y - my;
    sxx += w * dx * dx;
    sxy += w * dx * dy;
    syy += w * dy * dy;
  }
  double r = std::hypot(mc, ms);
  e.covariance[0] = sxx;
  e.covariance[1] = e.covariance[3] = sxy;
  e.covariance[4] = syy;
  e.covariance[8] = -2.0 * std::log(std::max(r, 1e-12));
  return e;
}

int kld_limit(int k, int min_particles, int max_particles, double err, double z) {
  if (k <= 1) return min_particles;
  double km1 = k - 1.0;
  double b = 2.0 / (9.0 * km1);
  double x = 1.0 - b + std::sqrt(b) * z;
  double n = std::ceil(km1 / (2.0 * err) * x * x * x);
  return int(std::min<double>(std::max<double>(n, min_particles), max_particles));
}

// -- mcl.MonteCarloLocalizer -------------------------------------------------------------

Filter::Filter(const Grid& grid, const Config& config, uint64_t seed)
    : grid_(grid), config_(config),
      field_(grid, config.laser_z_hit, config.laser_z_rand, config.laser_sigma_hit,
             config.laser_likelihood_max_dist),
      rng_(seed) {
  std::string why = config.problem();
  if (!why.empty()) throw std::invalid_argument(why);
  for (int row = 0; row < grid.height; ++row)
    for (int col = 0; col < grid.width; ++col)
      if (grid.data[size_t(row) * grid.width + col] == 0) free_cells_.emplace_back(row, col);
  const double cov[9] = {config.initial_cov_xx, 0, 0, 0, config.initial_cov_yy, 0,
                         0, 0, config.initial_cov_aa};
  reset_gaussian({config.initial_pose_x, config.initial_pose_y, config.initial_pose_a}, cov);
}

void Filter::reset_gaussian(const Pose& mean, const double cov[9]) {
  std::string why = pose_problem(mean, cov);
  if (!why.empty()) throw std::invalid_argument(why);
  double values[3], vectors[9];
  symmetric_eigen(cov, values, vectors);
  double scale[3];
  for (int i = 0; i < 3; ++i) scale[i] = std::sqrt(std::max(values[i], 0.0));
  particles_.resize(config_.max_particles);
  for (auto& p : particles_) {
    double z[3] = {normal_(rng_) * scale[0], normal_(rng_) * scale[1], normal_(rng_) * scale[2]};
    p.x = mean.x + vectors[0] * z[0] + vectors[1] * z[1] + vectors[2] * z[2];
    p.y = mean.y + vectors[3] * z[0] + vectors[4] * z[1] + vectors[5] * z[2];
    p.yaw = wrap(mean.yaw + vectors[6] * z[0] + vectors[7] * z[1] + vectors[8] * z[2]);
  }
  reset_weights();
}

void Filter::reset_uniform() {
  particles_ = uniform(config_.max_particles);
  reset_weights();
}

std::vector<Pose> Filter::uniform(int n) {
  if (free_cells_.empty())
    throw std::invalid_argument("the map has no free cell to spread particles over");
  std::uniform_int_distribution<size_t> pick(0, free_cells_.size() - 1);
  std::uniform_real_distribution<double> heading(-kPi, kPi);
  const double c = std::cos(grid_.origin.yaw), s = std::sin(grid_.origin.yaw);
  std::vector<Pose> out(n);
  for (auto& p : out) {
    const auto& cell = free_cells_[pick(rng_)];
    double dx = (cell.second + unit_(rng_)) * grid_.resolution;
    double dy = (cell.first + unit_(rng_)) * grid_.resolution;
    p = {grid_.origin.x + c * dx - s * dy, grid_.origin.y + s * dx + c * dy, heading(rng_)};
  }
  return out;
}

void Filter::reset_weights() {
  weights_.assign(particles_.size(), 1.0 / double(particles_.size()));
  force_update_ = true;
  resample_count_ = 0;
  estimate_ = estimate(particles_, weights_);
}

bool Filter::update(const Pose& odom, const Scan& scan) {
  const Config& c = config_;
  if (have_odom_ && !force_update_) {
    double dx = odom.x - odom_at_update_.x, dy = odom.y - odom_at_update_.y;
    double da = std::fabs(wrap(odom.yaw - odom_at_update_.yaw));
    if (std::hypot(dx, dy) < c.update_min_d && da < c.update_min_a) return false;
    sample_motion(odom_at_update_, odom);
  }
  force_update_ = false;
  have_odom_ = true;
  odom_at_update_ = odom;
  weigh(scan);
  ++resample_count_;
  if (resample_count_ % c.resample_interval == 0) {
    double sq = 0;
    for (double w : weights_) sq += w * w;
    if (!c.selective_resampling || 1.0 / sq < 0.5 * double(weights_.size())) resample();
  }
  estimate_ = estimate(particles_, weights_);
  ++updates_;
  return true;
}

bool Filter::map_to_odom(Pose& out) const {
  if (!have_odom_) return false;
  out = compose(estimate_.pose, inverse(odom_at_update_));
  return true;
}

// motion_model.sample_odometry
void Filter::sample_motion(const Pose& old_pose, const Pose& new_pose) {
  auto angle_diff = [](double a, double b) { return wrap(a - b); };
  double dx = new_pose.x - old_pose.x, dy = new_pose.y - old_pose.y;
  double trans = std::hypot(dx, dy);
  double rot1 = trans < 0.01 ? 0.0 : angle_diff(std::atan2(dy, dx), old_pose.yaw);
  double rot2 = angle_diff(angle_diff(new_pose.yaw, old_pose.yaw), rot1);
  double rot1_noise = std::min(std::fabs(rot1), std::fabs(angle_diff(rot1, kPi)));
  double rot2_noise = std::min(std::fabs(rot2), std::fabs(angle_diff(rot2, kPi)));
  const Config& c = config_;
  double sd_rot1 = std::sqrt(c.odom_alpha1 * rot1_noise * rot1_noise + c.odom_alpha2 * trans * trans);
  double sd_trans = std::sqrt(c.odom_alpha3 * trans * trans + c.odom_alpha4 * rot1_noise * rot1_noise +
                              c.odom_alpha4 * rot2_noise * rot2_noise);
  double sd_rot2 = std::sqrt(c.odom_alpha1 * rot2_noise * rot2_noise + c.odom_alpha2 * trans * trans);
  for (auto& p : particles_) {
    double rot1_hat = rot1 - normal_(rng_) * sd_rot1;
    double trans_hat = trans - normal_(rng_) * sd_trans;
    double rot2_hat = rot2 - normal_(rng_) * sd_rot2;
    double heading = p.yaw + rot1_hat;
    p.x += trans_hat * std::cos(heading);
    p.y += trans_hat * std::sin(heading);
    p.yaw = wrap(heading + rot2_hat);
  }
}

// MonteCarloLocalizer._weigh
void Filter::weigh(const Scan& scan) {
  const Config& c = config_;
  std::vector<int> beams = select_beams(int(scan.ranges.size()), c.laser_max_beams);
  double range_max = c.laser_max_range > 0 ? c.laser_max_range : scan.range_max;
  double range_min = c.laser_min_range > 0 ? c.laser_min_range : scan.range_min;
  std::vector<double> r, a;
  for (int b : beams) {
    if (b >= int(scan.ranges.size())) break;
    double v = scan.ranges[b];
    r.push_back(v < range_min ? range_max : v);  // below range_min: no reading
    a.push_back(scan.angle_min + scan.angle_increment * b);
  }
  std::vector<double> factors;
  field_.weights(particles_, r, a, scan.laser, range_max, factors);
  double total = 0;
  for (size_t i = 0; i < weights_.size(); ++i) {
    weights_[i] *= factors[i];
    total += weights_[i];
  }
  if (!(total > 0) || !std::isfinite(total)) {
    std::fill(weights_.begin(), weights_.end(), 1.0);
    total = double(weights_.size());
  }
  double w_avg = total / double(weights_.size());
  if (w_slow_ == 0.0) {
    w_slow_ = w_fast_ = w_avg;
  } else {
    w_slow_ += c.recovery_alpha_slow * (w_avg - w_slow_);
    w_fast_ += c.recovery_alpha_fast * (w_avg - w_fast_);
  }
  for (double& w : weights_) w /= total;
}

// resampling.low_variance
std::vector<int> Filter::low_variance(int n) {
  std::vector<int> out(n);
  double start = unit_(rng_);
  size_t i = 0;
  double cumulative = weights_.empty() ? 1.0 : weights_[0];
  const size_t last = weights_.size() - 1;
  for (int k = 0; k < n; ++k) {
    double position = (start + k) / n;
    // the first index whose cumulative weight exceeds position (the last one ends at 1)
    while (i < last && cumulative <= position) cumulative += weights_[++i];
    out[k] = int(i);
  }
  return out;
}

// resampling.kld_count
int Filter::kld_count() {
  const Config& c = config_;
  std::vector<int> stream = low_variance(c.max_particles);
  std::shuffle(stream.begin(), stream.end(), rng_);
  std::unordered_map<Key, char, KeyHash> seen;
  int occupied = 0;
  for (int count = 1; count <= c.max_particles; ++count) {
    if (seen.emplace(bin_of(particles_[stream[count - 1]]), 1).second) ++occupied;
    if (count > kld_limit(occupied, c.min_particles, c.max_particles, c.kld_err, c.kld_z))
      return count;
  }
  return c.max_particles;
}

// MonteCarloLocalizer._resample
void Filter::resample() {
  const Config& c = config_;
  int n = kld_count();
  std::vector<Pose> next;
  next.reserve(n);
  for (int i : low_variance(n)) next.push_back(particles_[i]);
  if (c.recovery_alpha_slow > 0 && c.recovery_alpha_fast > 0 && w_slow_ > 0) {
    double p_random = std::max(0.0, 1.0 - w_fast_ / w_slow_);
    std::vector<size_t> replace;
    for (size_t i = 0; i < next.size(); ++i)
      if (unit_(rng_) < p_random) replace.push_back(i);
    if (!replace.empty()) {
      std::vector<Pose> fresh = uniform(int(replace.size()));
      for (size_t j = 0; j < replace.size(); ++j) next[replace[j]] = fresh[j];
      w_slow_ = w_fast_ = 0.0;  // amcl resets them after injecting
    }
  }
  particles_ = std::move(next);
  weights_.assign(particles_.size(), 1.0 / double(particles_.size()));
}

}  // namespace mrs_mcl
