// ScenarioSpec -> YAML with every value written out. Hand-written rather than YAML::Emitter so
// the layout is stable and numbers use the shortest text that reads back as the same double.

#include <cstdio>
#include <sstream>

#include "cohort/io/scenario_loader.hpp"
#include "io/yaml_reader.hpp"

namespace cohort {
namespace {

using io::format_number;
using io::format_vec3;

// Double-quoted YAML string: safe for any text, including ones that look like numbers or bools.
std::string quote(std::string_view text) {
  std::string out = "\"";
  for (unsigned char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (c < 0x20 || c == 0x7f) {
          char escape[8];
          std::snprintf(escape, sizeof escape, "\\x%02x", c);
          out += escape;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

const char* boolean(bool b) { return b ? "true" : "false"; }

class Writer {
 public:
  // `key: value` at the current indent.
  void line(std::string_view key, const std::string& value) {
    out_ << std::string(indent_, ' ') << key << ": " << value << '\n';
  }
  void line(std::string_view key, double value) { line(key, format_number(value)); }
  void line(std::string_view key, const Vec3& value) { line(key, format_vec3(value)); }
  void line(std::string_view key, const char* value) { line(key, std::string(value)); }
  void flag(std::string_view key, bool value) { line(key, boolean(value)); }
  // `key:` opening a nested block.
  void open(std::string_view key) {
    out_ << std::string(indent_, ' ') << key << ":\n";
    indent_ += 2;
  }
  void close() { indent_ -= 2; }
  // `- ` starting a list element whose first key follows on the same line.
  void item() {
    out_ << std::string(indent_, ' ') << "- ";
    pending_item_ = true;
  }
  // `- value`: a list element that is a single value.
  void entry(const std::string& value) {
    out_ << std::string(indent_, ' ') << "- " << value << '\n';
  }
  void raw(const std::string& text) { out_ << text; }
  std::string str() const { return out_.str(); }

  // Used by item(): the first line of an element shares the "- " prefix.
  void element_line(std::string_view key, const std::string& value) {
    if (pending_item_) {
      out_ << key << ": " << value << '\n';
      pending_item_ = false;
    } else {
      line(key, value);
    }
  }
  int indent() const { return indent_; }
  void set_indent(int indent) { indent_ = indent; }

 private:
  std::ostringstream out_;
  int indent_ = 0;
  bool pending_item_ = false;
};

void write_dynamics(Writer& w, const DynamicsSpec& d) {
  w.open("dynamics");
  w.line("type", to_string(d.type));
  w.line("accel_max", d.accel_max);
  w.line("velocity_gain", d.velocity_gain);
  w.line("lookahead", d.lookahead);
  w.line("omega_max", d.omega_max);
  w.close();
}

template <class Body>
void write_body(Writer& w, const Body& b) {
  w.line("radius", b.radius);
  w.line("u_max", b.u_max);
  w.line("sensor_range", b.sensor_range);
  w.flag("senses_obstacles", b.senses_obstacles);
  w.flag("senses_agents", b.senses_agents);
  w.line("comm_range", b.comm_range);
  w.flag("planar", b.planar);
  write_dynamics(w, b.dynamics);
}

// Only the keys that apply to the motion type: the loader rejects the others.
void write_motion(Writer& w, const PathSpec& m) {
  w.open("motion");
  w.line("type", to_string(m.type));
  switch (m.type) {
    case PathType::kStatic:
      break;
    case PathType::kSinusoid:
      w.line("speed", m.speed);
      w.line("amplitude", m.amplitude);
      w.line("frequency", m.frequency);
      w.line("phase", m.phase);
      break;
    case PathType::kWaypoints: {
      w.line("speed", m.speed);
      std::string points = "[";
      for (std::size_t i = 0; i < m.waypoints.size(); ++i) {
        points += (i ? ", " : "") + format_vec3(m.waypoints[i]);
      }
      w.line("waypoints", points + "]");
      w.flag("loop", m.loop);
      break;
    }
    case PathType::kVelocity:
      w.line("velocity", m.velocity);
      break;
  }
  w.close();
}

std::string id_list(const std::vector<std::string>& ids) {
  std::string out = "[";
  for (std::size_t i = 0; i < ids.size(); ++i) out += (i ? ", " : "") + quote(ids[i]);
  return out + "]";
}

// `control`: a built-in law's name, or a registered law with its parameters.
std::string control_value(ControlLaw control, const LawSpec& law) {
  if (control != ControlLaw::kCustom) return to_string(control);
  std::string out = "{law: " + law.name;
  if (!law.params.empty()) {
    out += ", params: {";
    for (std::size_t i = 0; i < law.params.size(); ++i) {
      out += (i ? ", " : "") + law.params[i] + ": " + format_number(law.values[i]);
    }
    out += "}";
  }
  return out + "}";
}

void write_agent(Writer& w, const AgentSpec& a) {
  const int base = w.indent();
  w.item();
  w.set_indent(base + 2);
  w.element_line("id", quote(a.id));
  w.line("role", to_string(a.role));
  if (!a.kind.empty()) w.line("kind", quote(a.kind));
  w.line("control", control_value(a.control, a.law));
  write_body(w, a);
  if (a.start) w.line("start", *a.start);
  if (a.start_region) {
    w.line("start_region", "{min: " + format_vec3(a.start_region->min) +
                               ", max: " + format_vec3(a.start_region->max) + "}");
  }
  w.line("heading", a.heading);
  w.line("offset", a.offset);
  if (!a.reference.empty()) w.line("reference", quote(a.reference));
  if (a.goal) w.line("goal", *a.goal);
  w.line("goal_tolerance", a.goal_tolerance);
  write_motion(w, a.motion);
  w.line("hears", id_list(a.hears));
  w.flag("hears_only_listed", a.hears_only_listed);
  w.line("comm_nearest_leaders", std::to_string(a.comm_nearest_leaders));
  if (a.external) w.flag("external", true);  // only when set: older records stay as they were
  w.set_indent(base);
}

void write_obstacle(Writer& w, const ObstacleSpec& o) {
  const int base = w.indent();
  w.item();
  w.set_indent(base + 2);
  w.element_line("id", quote(o.id));
  w.line("shape", to_string(o.shape));
  w.line("center", o.center);
  switch (o.shape) {
    case ObstacleShape::kSphere:
      w.line("radius", o.radius);
      break;
    case ObstacleShape::kCylinder:
      w.line("radius", o.radius);
      w.line("height", o.height);
      break;
    case ObstacleShape::kBox:
      w.line("half_extents", o.half_extents);
      w.line("yaw", o.yaw);
      break;
  }
  write_motion(w, o.motion);
  w.set_indent(base);
}

// drift_velocity only with mode drift: the loader rejects it with mode stop.
void write_fault(Writer& w, const FaultSpec& f) {
  const int base = w.indent();
  w.item();
  w.set_indent(base + 2);
  w.element_line("agent", quote(f.agent));
  w.line("at", f.at);
  w.line("mode", to_string(f.mode));
  if (f.mode == FaultMode::kDrift) w.line("drift_velocity", f.drift_velocity);
  w.set_indent(base);
}

std::string point_list(const std::vector<Vec3>& points) {
  std::string out = "[";
  for (std::size_t i = 0; i < points.size(); ++i) out += (i ? ", " : "") + format_vec3(points[i]);
  return out + "]";
}

// Every key; `area` is left out only when it was not given (search known, degenerate default),
// since the loader rejects an empty area.
void write_mission(Writer& w, const MissionSpec& m) {
  w.open("mission");
  w.line("explorers", id_list(m.explorers));
  w.line("rescuers", id_list(m.rescuers));
  w.line("lost", id_list(m.lost));
  w.line("allocation", m.automatic_allocation ? "auto" : "fixed");
  w.line("formation_radius", m.formation_radius);
  w.line("search", m.sweep ? "sweep" : "known");
  if (m.sweep || (m.area.min.x < m.area.max.x && m.area.min.y < m.area.max.y)) {
    w.line("area", "{min: " + format_vec3(m.area.min) + ", max: " + format_vec3(m.area.max) + "}");
  }
  w.line("lane_spacing", m.lane_spacing);
  w.line("safe_zone", m.safe_zone);
  w.line("safe_radius", m.safe_radius);
  w.line("settle_error", m.settle_error);
  w.line("rescued_hold", m.rescued_hold);
  w.close();
}

}  // namespace

std::string to_resolved_yaml(const ScenarioSpec& spec) {
  Writer w;
  w.raw("# Resolved scenario: every value written out, defaults included.\n");
  w.line("name", quote(spec.name));
  w.line("description", quote(spec.description));
  w.line("seed", std::to_string(spec.seed));
  w.line("dt", spec.dt);
  w.line("duration", spec.duration);
  if (spec.allow_initial_overlap) w.flag("allow_initial_overlap", true);  // only when set
  w.open("stop");
  w.flag("goals_reached", spec.stop.goals_reached);
  w.flag("mission_done", spec.stop.mission_done);
  w.close();

  const ControllerSpec& c = spec.controller;
  w.open("controller");
  w.line("k_f", c.k_f);
  w.line("gamma", c.gamma);
  w.line("k_c", c.k_c);
  w.line("mu", c.mu);
  w.line("switching", to_string(c.switching));
  w.line("boundary_layer", c.boundary_layer);
  w.line("k_att", c.k_att);
  w.flag("adaptive", c.adaptive);
  w.line("adaptation_rate", c.adaptation_rate);
  w.line("adaptation_leak", c.adaptation_leak);
  w.line("k_max", c.k_max);
  w.close();

  w.open("apf");
  w.flag("enabled", spec.apf.enabled);
  w.line("k_rep", spec.apf.k_rep);
  w.line("d_safe", spec.apf.d_safe);
  w.line("d_max", spec.apf.d_max);
  w.line("d_min", spec.apf.d_min);
  w.flag("escape", spec.apf.escape);
  w.line("stall_speed", spec.apf.stall_speed);
  w.line("stall_time", spec.apf.stall_time);
  w.line("stall_pull", spec.apf.stall_pull);
  w.line("escape_gain", spec.apf.escape_gain);
  w.close();

  w.open("safety");
  w.line("filter", to_string(spec.safety.filter));
  w.line("gamma", spec.safety.gamma);
  w.close();

  if (spec.kinds.empty()) {
    w.line("kinds", "{}");
  } else {
    w.open("kinds");
    for (const KindSpec& kind : spec.kinds) {
      w.open(quote(kind.name));
      write_body(w, kind);
      if (kind.control) w.line("control", control_value(*kind.control, kind.law));
      w.close();
    }
    w.close();
  }

  if (spec.agents.empty()) {
    w.line("agents", "[]");
  } else {
    w.open("agents");
    for (const AgentSpec& agent : spec.agents) write_agent(w, agent);
    w.close();
  }

  if (spec.obstacles.empty()) {
    w.line("obstacles", "[]");
  } else {
    w.open("obstacles");
    for (const ObstacleSpec& obstacle : spec.obstacles) write_obstacle(w, obstacle);
    w.close();
  }

  const GenerateSpec& g = spec.generate;
  w.open("generate");
  w.line("swarms", std::to_string(g.swarms));
  w.line("leaders", std::to_string(g.leaders));
  w.line("followers", std::to_string(g.followers));
  w.line("spacing", g.spacing);
  w.line("formation_radius", g.formation_radius);
  w.line("obstacle_radius", g.obstacle_radius);
  w.line("speed", g.speed);
  w.line("amplitude", g.amplitude);
  w.line("frequency", g.frequency);
  w.line("kind", quote(g.kind));
  w.close();

  const NetworkSpec& net = spec.network;
  w.open("network");
  w.line("delay", net.delay);
  w.line("drop", net.drop);
  if (net.outages.empty()) {
    w.line("outages", "[]");
  } else {
    std::string list = "[";
    for (const OutageSpec& o : net.outages) {
      if (list.size() > 1) list += ", ";
      list += "{from: " + quote(o.from) + ", to: " + quote(o.to) +
              ", start: " + io::format_number(o.start) + ", end: " + io::format_number(o.end) + "}";
    }
    w.line("outages", list + "]");
  }
  w.close();

  const ScalingSpec& s = spec.scaling;
  w.open("scaling");
  w.flag("enabled", s.enabled);
  w.line("look_ahead", s.look_ahead);
  w.line("stations", std::to_string(s.stations));
  w.line("margin", s.margin);
  w.line("min_factor", s.min_factor);
  w.line("rate", s.rate);
  w.close();

  if (spec.faults.empty()) {
    w.line("faults", "[]");
  } else {
    w.open("faults");
    for (const FaultSpec& fault : spec.faults) write_fault(w, fault);
    w.close();
  }

  const ResilienceSpec& r = spec.resilience;
  w.open("resilience");
  w.line("heartbeat_timeout", r.heartbeat_timeout);
  w.flag("reconfigure", r.reconfigure);
  w.flag("elect_leader", r.elect_leader);
  if (r.formations.empty()) {
    w.line("formations", "[]");
  } else {
    w.open("formations");
    for (const std::vector<Vec3>& formation : r.formations) w.entry(point_list(formation));
    w.close();
  }
  w.close();
  if (spec.mission) write_mission(w, *spec.mission);

  w.open("graph");
  w.line("allow", id_list(spec.graph.allow));
  w.close();
  w.open("metrics");
  w.line("settling_tolerance", spec.metrics.settling_tolerance);
  w.close();
  w.open("output");
  w.line("trajectory_every", std::to_string(spec.output.trajectory_every));
  w.flag("replay", spec.output.replay);
  w.line("replay_samples", std::to_string(spec.output.replay_samples));
  w.close();

  if (spec.expect.empty()) {
    w.line("expect", "{}");
  } else {
    w.open("expect");
    for (const ExpectCheck& check : spec.expect) {
      w.open(quote(check.path));
      if (check.min) w.line("min", *check.min);
      if (check.max) w.line("max", *check.max);
      if (check.equals) w.line("equals", quote(*check.equals));
      w.close();
    }
    w.close();
  }
  return w.str();
}

}  // namespace cohort
