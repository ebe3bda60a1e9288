#include "world_svg.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace wisp::sim {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

}  // namespace

std::string world_svg(const World& world, const std::vector<Pose2>& path,
                      const std::vector<Eigen::Vector2d>& beacons) {
  // The view: walls and path (far APs would shrink the building to a dot; they are clamped
  // to the border instead).
  Box2 b = world.bounds();
  if (world.walls.empty() && !path.empty()) b = {{path[0].x, path[0].y}, {path[0].x, path[0].y}};
  for (const Pose2& p : path) {
    b.lo = b.lo.cwiseMin(Eigen::Vector2d(p.x, p.y));
    b.hi = b.hi.cwiseMax(Eigen::Vector2d(p.x, p.y));
  }
  b.lo.array() -= 3;
  b.hi.array() += 3;
  const double scale = 900.0 / std::max(1.0, std::max(b.hi.x() - b.lo.x(), b.hi.y() - b.lo.y()));
  const double w = (b.hi.x() - b.lo.x()) * scale, h = (b.hi.y() - b.lo.y()) * scale;
  auto X = [&](double x) { return num((std::clamp(x, b.lo.x(), b.hi.x()) - b.lo.x()) * scale); };
  auto Y = [&](double y) { return num((b.hi.y() - std::clamp(y, b.lo.y(), b.hi.y())) * scale); };
  auto rect = [&](const Box2& r, const char* fill, const char* title) {
    std::ostringstream o;
    o << "<rect x=\"" << X(r.lo.x()) << "\" y=\"" << Y(r.hi.y()) << "\" width=\""
      << num((r.hi.x() - r.lo.x()) * scale) << "\" height=\"" << num((r.hi.y() - r.lo.y()) * scale)
      << "\" fill=\"" << fill << "\"><title>" << title << "</title></rect>\n";
    return o.str();
  };
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(w) << "\" height=\"" << num(h + 40)
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const LightRegion& l : world.lights) s << rect(l.box, "#00000055", "dark region");
  for (const Box2& f : world.featureless) s << rect(f, "#f0c04066", "featureless");
  for (const Decal& d : world.decals) s << rect(d.box, "#c040f055", "look-alike decal");
  for (const Wall& wall : world.walls)
    s << "<line x1=\"" << X(wall.a.x()) << "\" y1=\"" << Y(wall.a.y()) << "\" x2=\"" << X(wall.b.x())
      << "\" y2=\"" << Y(wall.b.y()) << "\" stroke=\"#333\" stroke-width=\"2\"/>\n";
  for (const Occluder& o : world.occluders) {
    if (o.robot_frame) continue;  // moves with the robot: nothing fixed to draw
    s << "<polyline fill=\"none\" stroke=\"#d02020\" stroke-width=\"3\" points=\"";
    for (const auto& p : o.path) s << X(p.x()) << "," << Y(p.y()) << " ";
    s << "\"><title>occluder</title></polyline>\n";
  }
  if (!path.empty()) {
    s << "<polyline fill=\"none\" stroke=\"#2060d0\" stroke-width=\"1.5\" points=\"";
    for (size_t i = 0; i < path.size(); i += std::max<size_t>(1, path.size() / 2000))
      s << X(path[i].x) << "," << Y(path[i].y) << " ";
    s << "\"/>\n";
  }
  for (const AccessPoint& ap : world.aps) {
    const double r = std::clamp((ap.p0_dbm + 60) / 6.0, 1.5, 5.0);
    s << "<circle cx=\"" << X(ap.position.x()) << "\" cy=\"" << Y(ap.position.y()) << "\" r=\""
      << num(r) << "\" fill=\"" << (ap.frequency_mhz > 4000 ? "#20a040" : "#e08020")
      << "\" fill-opacity=\"0.7\"><title>" << ap.bssid << " " << num(ap.p0_dbm) << " dBm</title></circle>\n";
  }
  for (const auto& p : beacons)
    s << "<rect x=\"" << X(p.x() - 0.3) << "\" y=\"" << Y(p.y() + 0.3) << "\" width=\""
      << num(0.6 * scale) << "\" height=\"" << num(0.6 * scale) << "\" fill=\"#8020c0\"/>\n";
  s << "<text x=\"8\" y=\"" << num(h + 25) << "\">walls (black), path (blue), APs 2.4 GHz "
    << "(orange) / 5 GHz (green), beacons (purple), dark (grey), featureless (yellow), "
    << "look-alike (violet), occluder (red); " << world.aps.size() << " APs</text>\n</svg>\n";
  return s.str();
}

}  // namespace wisp::sim
