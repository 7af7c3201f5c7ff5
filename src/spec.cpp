#include "cohort/spec.hpp"

#include "io/enum_names.hpp"

namespace cohort {
namespace io {
namespace {

constexpr EnumName<Role> kRoles[] = {
    {Role::kTarget, "target"}, {Role::kLeader, "leader"}, {Role::kFollower, "follower"}};
constexpr EnumName<ControlLaw> kControlLaws[] = {
    {ControlLaw::kFormation, "formation"}, {ControlLaw::kContainment, "containment"},
    {ControlLaw::kPath, "path"},           {ControlLaw::kGoal, "goal"},
    {ControlLaw::kNone, "none"},           {ControlLaw::kMission, "mission"},
    {ControlLaw::kCustom, "custom"}};
constexpr EnumName<Switching> kSwitchings[] = {
    {Switching::kSign, "sign"}, {Switching::kSaturation, "saturation"}, {Switching::kTanh, "tanh"}};
constexpr EnumName<DynamicsType> kDynamicsTypes[] = {
    {DynamicsType::kSingleIntegrator, "single_integrator"},
    {DynamicsType::kDoubleIntegrator, "double_integrator"},
    {DynamicsType::kUnicycle, "unicycle"}};
constexpr EnumName<PathType> kPathTypes[] = {{PathType::kStatic, "static"},
                                             {PathType::kSinusoid, "sinusoid"},
                                             {PathType::kWaypoints, "waypoints"},
                                             {PathType::kVelocity, "velocity"}};
constexpr EnumName<ObstacleShape> kShapes[] = {{ObstacleShape::kSphere, "sphere"},
                                               {ObstacleShape::kCylinder, "cylinder"},
                                               {ObstacleShape::kBox, "box"}};
constexpr EnumName<FaultMode> kFaultModes[] = {{FaultMode::kStop, "stop"},
                                               {FaultMode::kDrift, "drift"}};
constexpr EnumName<SafetyFilter> kSafetyFilters[] = {{SafetyFilter::kNone, "none"},
                                                     {SafetyFilter::kCbf, "cbf"}};
constexpr EnumName<SafetyInfeasible> kSafetyInfeasibles[] = {{SafetyInfeasible::kStop, "stop"},
                                                             {SafetyInfeasible::kRelax, "relax"}};

template <class E>
const char* name_of(E value) {
  for (const auto& entry : enum_names(E{})) {
    if (entry.value == value) return entry.name;
  }
  return "?";  // only reachable through a cast of an out-of-range integer
}

}  // namespace

std::span<const EnumName<Role>> enum_names(Role) { return kRoles; }
std::span<const EnumName<ControlLaw>> enum_names(ControlLaw) { return kControlLaws; }
std::span<const EnumName<Switching>> enum_names(Switching) { return kSwitchings; }
std::span<const EnumName<DynamicsType>> enum_names(DynamicsType) { return kDynamicsTypes; }
std::span<const EnumName<PathType>> enum_names(PathType) { return kPathTypes; }
std::span<const EnumName<ObstacleShape>> enum_names(ObstacleShape) { return kShapes; }
std::span<const EnumName<FaultMode>> enum_names(FaultMode) { return kFaultModes; }
std::span<const EnumName<SafetyFilter>> enum_names(SafetyFilter) { return kSafetyFilters; }
std::span<const EnumName<SafetyInfeasible>> enum_names(SafetyInfeasible) {
  return kSafetyInfeasibles;
}

}  // namespace io

const char* to_string(Role role) { return io::name_of(role); }
const char* to_string(ControlLaw law) { return io::name_of(law); }
const char* to_string(Switching switching) { return io::name_of(switching); }
const char* to_string(DynamicsType type) { return io::name_of(type); }
const char* to_string(PathType type) { return io::name_of(type); }
const char* to_string(ObstacleShape shape) { return io::name_of(shape); }
const char* to_string(FaultMode mode) { return io::name_of(mode); }
const char* to_string(SafetyFilter filter) { return io::name_of(filter); }
const char* to_string(SafetyInfeasible infeasible) { return io::name_of(infeasible); }

}  // namespace cohort
