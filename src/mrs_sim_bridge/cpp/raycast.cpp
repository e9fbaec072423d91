// The laser's beams against the walls and the other robots, in C (libmrs_raycast.so, for
// mrs_sim_bridge.raycast through ctypes; ROS-free).
//
// Walls are the occupied cells of the occupancy grid, the same geometry as the bridge's
// PyBullet walls (world.py). A beam walks the grid cell by cell (Amanatides and Woo's
// traversal: at each step into the neighbour whose border the beam crosses first) from
// where it enters the grid, and its range is the exact distance to the border of the
// first occupied cell it enters: what a ray test against the cells' boxes gives, without
// the 0.5 mm by which the bridge grows each box (world.SEAM_OVERLAP). Robots are circles,
// as in laser.circle_distances.

#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace {

struct Grid {
  int width = 0, height = 0;
  double resolution = 0, ox = 0, oy = 0, cos_yaw = 1, sin_yaw = 0;
  std::vector<uint8_t> occupied;  // row-major from the origin, row 0 at the bottom

  bool at(int col, int row) const {
    return occupied[static_cast<size_t>(row) * width + col] != 0;
  }

  // The distance [cells] along the unit direction (dx, dy) from (px, py) [cells, grid
  // frame] to the first occupied cell, or `limit` [cells] when none is nearer.
  double cast(double px, double py, double dx, double dy, double limit) const {
    // the part of the beam inside the grid, [t0, t1]
    double t0 = 0.0, t1 = limit;
    const double p[2] = {px, py}, d[2] = {dx, dy};
    const int n[2] = {width, height};
    for (int a = 0; a < 2; ++a) {
      if (d[a] == 0.0) {
        if (p[a] < 0.0 || p[a] >= n[a]) return limit;
        continue;
      }
      double ta = (0.0 - p[a]) / d[a], tb = (n[a] - p[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      if (ta > t0) t0 = ta;
      if (tb < t1) t1 = tb;
    }
    if (t0 > t1) return limit;
    const double qx = px + t0 * dx, qy = py + t0 * dy;
    int col = static_cast<int>(std::floor(qx)), row = static_cast<int>(std::floor(qy));
    // entering at the far border (rounding): the last cell; leaving the near one backwards
    if (col >= width) col = width - 1;
    if (row >= height) row = height - 1;
    if (col < 0) col = 0;
    if (row < 0) row = 0;
    if (at(col, row)) return t0;
    const double inf = std::numeric_limits<double>::infinity();
    const int step_col = dx > 0 ? 1 : -1, step_row = dy > 0 ? 1 : -1;
    double next_col = dx != 0.0 ? (col + (dx > 0 ? 1 : 0) - px) / dx : inf;
    double next_row = dy != 0.0 ? (row + (dy > 0 ? 1 : 0) - py) / dy : inf;
    const double delta_col = dx != 0.0 ? 1.0 / std::fabs(dx) : inf;
    const double delta_row = dy != 0.0 ? 1.0 / std::fabs(dy) : inf;
    for (;;) {
      double t;
      if (next_col < next_row) {
        t = next_col;
        col += step_col;
        next_col += delta_col;
      } else {
        t = next_row;
        row += step_row;
        next_row += delta_row;
      }
      if (t > t1 || col < 0 || col >= width || row < 0 || row >= height) return limit;
      if (at(col, row)) return t;
    }
  }
};

}  // namespace

extern "C" {

// A grid of `width` x `height` cells (`data`: nonzero = a wall, row-major from the
// origin), `resolution` [m/cell], origin (x, y, yaw) [m, m, rad]. Free with mrs_grid_free.
void* mrs_grid_new(int width, int height, double resolution, const double* origin,
                   const uint8_t* data) {
  auto* g = new Grid;
  g->width = width;
  g->height = height;
  g->resolution = resolution;
  g->ox = origin[0];
  g->oy = origin[1];
  g->cos_yaw = std::cos(origin[2]);
  g->sin_yaw = std::sin(origin[2]);
  g->occupied.assign(data, data + static_cast<size_t>(width) * height);
  return g;
}

void mrs_grid_free(void* grid) { delete static_cast<Grid*>(grid); }

// out[i]: the distance [m] from (x, y) [m, map frame] along the map-frame angle
// angles[i] [rad] to the first wall of `grid` (none when it is null) or of the m circles
// (cx, cy, r) [m] in `circles` (the other robots), `limit` [m] when none is within it.
// A circle that contains (x, y) is not seen, as in laser.circle_distances.
void mrs_scan_distances(const void* grid, double x, double y, const double* angles, int n,
                        const double* circles, int m, double limit, double* out) {
  std::vector<double> cs(2 * static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    cs[2 * i] = std::cos(angles[i]);
    cs[2 * i + 1] = std::sin(angles[i]);
    out[i] = limit;
  }
  if (grid != nullptr) {
    const Grid& g = *static_cast<const Grid*>(grid);
    const double lx = x - g.ox, ly = y - g.oy;
    const double px = (g.cos_yaw * lx + g.sin_yaw * ly) / g.resolution;
    const double py = (-g.sin_yaw * lx + g.cos_yaw * ly) / g.resolution;
    const double cells = limit / g.resolution;
    for (int i = 0; i < n; ++i) {
      const double wx = cs[2 * i], wy = cs[2 * i + 1];   // map frame, then grid frame
      const double dx = g.cos_yaw * wx + g.sin_yaw * wy, dy = -g.sin_yaw * wx + g.cos_yaw * wy;
      const double t = g.cast(px, py, dx, dy, cells);
      if (t < cells) out[i] = t * g.resolution;
    }
  }
  for (int k = 0; k < m; ++k) {
    const double ox = circles[3 * k] - x, oy = circles[3 * k + 1] - y, r = circles[3 * k + 2];
    const double d2 = ox * ox + oy * oy;
    if (d2 <= r * r || std::sqrt(d2) - r >= limit) continue;
    for (int i = 0; i < n; ++i) {
      const double b = cs[2 * i] * ox + cs[2 * i + 1] * oy;
      const double disc = b * b - (d2 - r * r);
      if (b > 0 && disc >= 0) {
        const double t = b - std::sqrt(disc);
        if (t < out[i]) out[i] = t;
      }
    }
  }
}

}  // extern "C"
