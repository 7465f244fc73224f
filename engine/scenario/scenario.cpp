#include "engine/scenario/scenario.hpp"

namespace wire::engine {

const char* to_string(StationKind kind) {
  switch (kind) {
    case StationKind::inbound: return "inbound";
    case StationKind::outbound: return "outbound";
    case StationKind::depot: return "depot";
    case StationKind::charger: return "charger";
    case StationKind::drop_zone: return "drop_zone";
  }
  return "?";
}

const char* to_string(IncidentType type) {
  switch (type) {
    case IncidentType::device_failure: return "device_failure";
    case IncidentType::shelf_anomaly: return "shelf_anomaly";
    case IncidentType::fire: return "fire";
  }
  return "?";
}

SeverityModel default_severity(IncidentType type) {
  switch (type) {
    case IncidentType::device_failure:
      return {{0.0, -0.4, -1.2}, {{{0, 0, 0}, {0.3, 0.1, 0.2}, {0.5, 0.2, 0.4}}}};
    case IncidentType::shelf_anomaly:
      return {{0.0, -0.2, -1.0}, {{{0, 0, 0}, {0.1, 0.4, 0.2}, {0.2, 0.6, 0.3}}}};
    case IncidentType::fire:
      return {{0.0, 0.2, -0.5}, {{{0, 0, 0}, {0.2, 0.2, 0.5}, {0.4, 0.3, 0.8}}}};
  }
  return {};
}

int Scenario::total_goods() const {
  int n = 0;
  for (const Shelf& s : shelves) n += type_of(s).goods();
  return n;
}

Scenario::FacePlace Scenario::shelf_face(int shelf, Face f) const {
  const Shelf& sh = shelves[shelf];
  const Vec3 size = type_of(sh).size;
  const Vec2 n = local_normal(f);
  const double yaw = deg_to_rad(sh.yaw);
  return {sh.pos + rotate(Vec2{n.x * 0.5 * size.x, n.y * 0.5 * size.y}, yaw), rotate(n, yaw)};
}

}  // namespace wire::engine
