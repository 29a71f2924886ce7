// The grid of `lobatto sweep`: --grid flags (key=v1,v2,... or key=start:stop:count), their
// Cartesian product, a stable readable id per point, and the nearest converged neighbour of a
// point (for continuation). Pure functions of their arguments; every failure is an InputError.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lobatto {

struct GridAxis {
  std::string key;
  std::vector<std::string> values;  // as written, or formatted with %.12g for a range
};

struct GridPoint {
  std::vector<size_t> index;                                  // one per axis
  std::vector<std::pair<std::string, std::string>> settings;  // key=value, in axis order
  std::string id;                                             // point_id(settings)
};

// The largest grid accepted (its points are validated and listed before anything runs).
constexpr size_t kMaxGridValues = 10000;   // per axis
constexpr size_t kMaxGridPoints = 100000;  // in the product

// One --grid value: "key=v1,v2,..." or "key=start:stop:count" (count values, evenly spaced,
// both ends included; count 1 gives start).
GridAxis parse_grid_axis(const std::string& spec);
// Every --grid value; refuses none, a repeated key and a product above kMaxGridPoints.
std::vector<GridAxis> parse_grid(const std::vector<std::string>& specs);
// The Cartesian product, the first axis varying slowest.
std::vector<GridPoint> grid_points(const std::vector<GridAxis>& axes);
// "isp=5000,final_radius=2": usable as a file name; a point whose text had to be changed for
// that (characters other than letters, digits and . _ + - = , or a name too long) gets a hash
// of the original text appended, so different settings never share an id.
std::string point_id(const std::vector<std::pair<std::string, std::string>>& settings);

// The point nearest to `target` (squared Euclidean distance of grid indices) among those for
// which `usable(i)` holds; ties go to the earlier point. None when no point is usable.
std::optional<size_t> nearest_point(const std::vector<GridPoint>& points, size_t target,
                                    const std::function<bool(size_t)>& usable);

}  // namespace lobatto
