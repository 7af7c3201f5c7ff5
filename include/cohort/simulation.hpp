#pragma once
// The simulator: one step is sense -> communicate -> decide -> act. Every agent decides from the
// snapshot at t (its observation built from the state at t), then all commands are applied, so
// the result cannot depend on the order agents are visited in, nor on the number of threads.

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cohort/agent.hpp"
#include "cohort/export.hpp"
#include "cohort/graph/digraph.hpp"
#include "cohort/metrics/metrics.hpp"
#include "cohort/metrics/run_record.hpp"
#include "cohort/model.hpp"
#include "cohort/network/asynchrony.hpp"
#include "cohort/network/simulated_network.hpp"
#include "cohort/spatial/obstacle_grid.hpp"
#include "cohort/spatial/point_grid.hpp"
#include "cohort/state.hpp"

namespace cohort {

enum class NeighbourSearch : std::uint8_t {
  kGrid,   // cell lists rebuilt every step: O(N) at constant density
  kBrute,  // all pairs: O(N^2), for checks and for the benchmark's ratio
  // All pairs for a small scene (at most 32 agents and 32 obstacles: visiting everyone costs
  // less than building and querying the grids), the grid otherwise. Both give the same bits.
  kAuto,
};

struct SimulationOptions {
  int threads = 0;  // worker threads for the step; 0 = every core
  NeighbourSearch search = NeighbourSearch::kAuto;
  // The decisions come from outside (the distributed runtime's world): the step senses but does
  // not decide; supply() gives each live agent's decision at state().t and commit_supplied()
  // measures, before the next step() applies them.
  bool external_decisions = false;
};

// Wall time spent in each phase, summed over steps, s. A scene of at most 64 agents times one
// step in eight and counts it eight times (its clock reads would otherwise cost several percent
// of a step of a few microseconds), so its figures are estimates from that sample.
struct StepProfile {
  double index = 0;    // rebuilding the spatial grids and the range links
  double decide = 0;   // sense + communicate + decide, per agent, in parallel
  double act = 0;      // integrating the dynamics
  double measure = 0;  // the objectives and safety margins
  std::int64_t steps = 0;
};

class COHORT_API Simulation {
 public:
  // The model must outlive the simulation.
  explicit Simulation(const Model& model, SimulationOptions options = {});
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Advances one dt: applies the decisions taken at t, then observes, decides and measures at
  // t + dt. Does nothing once finished().
  void step();

  // Runs until the duration is reached, the stop condition holds, or the state turns non-finite.
  void run();

  bool finished() const;
  // True when the run stopped because a state became non-finite; error() says where.
  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }

  const Model& model() const { return model_; }
  const State& state() const { return state_; }
  // What the step keeps of agent i's decision at state().t: the command and the squared error
  // norms for the metrics (one cache line; the full Decision is decide()'s). The next memory
  // goes to a buffer of its own that act swaps in.
  struct Commitment {
    Vec3 u;                // m/s
    double xi_sq = 0.0;    // |xi_i|^2, m^2
    double zeta_sq = 0.0;  // |zeta_i|^2, m^2
    std::int32_t apf_clamped = 0;
    FilterOutcome filter = FilterOutcome::kUnchanged;
  };
  // The size docs/ARCHITECTURE.md quotes ("Memory").
  static_assert(sizeof(Commitment) == 48,
                "Commitment changed size: update docs/ARCHITECTURE.md (Memory) and this check");
  const std::vector<Commitment>& commitments() const { return decisions_; }
  // Each agent's memory as decided at state().t (what it carries into the next step). The
  // memory is decided in place: this is state().memory, which after a step holds the decided
  // memories (with external decisions: the supplied ones, and until then the memory at t).
  const std::vector<AgentMemory>& next_memory() const { return memory_next_; }
  const StepMetrics& metrics() const { return metrics_; }  // measured at state().t
  const RunRecord& record() const { return record_; }
  const StepProfile& profile() const { return profile_; }
  const Digraph& links() const;  // the links in use at state().t
  int threads() const { return threads_; }
  bool goals_reached() const;

  // What agent i observes at state().t, in the caller's buffers (the same inputs the step gives
  // decide; for the distributed runtime and tests). `inbox` may end up longer than the
  // observation's span over it.
  Observation observe_agent(int i, std::vector<Message>& inbox,
                            std::vector<SensedObstacle>& obstacles,
                            std::vector<SensedAgent>& agents) const;

  // With options.external_decisions: agent i's decision at state().t, taken elsewhere (its
  // command and error norms, and the memory it carries into the next step, for the metrics and
  // the sensors that read it). Failed agents need none.
  void supply(int i, const Commitment& decision, const AgentMemory& next);
  // Measures at state().t with the supplied decisions (what step() does after deciding).
  void commit_supplied();
  // Agent i has failed from now on (a fault seen from outside, e.g. its process died): it is
  // silent and stops, as a scheduled `stop` fault.
  void fail(int i);

 private:
  struct Scratch;  // per-thread observation and measurement buffers
  struct ChunkTotals;

  // What agent j's messages carry of its memory (make_message reads these fields), as it was at
  // state_.t: a snapshot taken in act, so an agent that decides earlier in the step (or on
  // another thread) and writes its next memory in place cannot change what the others hear.
  // 56 bytes per agent instead of a second 176-byte memory buffer.
  struct Published {
    Vec3 offset;                            // m
    double scale = 1.0;                     // (10)-(11)
    double scale_heading = 0.0;             // rad
    double scale_stamp = -1.0;              // s
    ControlLaw acting = ControlLaw::kNone;  // the law in use
  };

  // Safety events found while sensing (the metrics' share of the neighbour query).
  struct SafetyTally {
    double min_agent = 1e300;     // min (6) margin over the pairs (i, j > i) seen
    double min_obstacle = 1e300;  // min (5) margin over the obstacles seen
    std::vector<std::pair<int, int>> agent_violations, obstacle_violations, collisions;
    void clear() {
      min_agent = 1e300;
      min_obstacle = 1e300;
      agent_violations.clear();
      obstacle_violations.clear();
      collisions.clear();
    }
  };

  // What a step does after act, at state_.t (and the constructor at t = 0): index(), then
  // decide_all() (sense, communicate, decide per agent), then measure().
  void decide_and_measure();
  void index();             // the grids and the range links
  void decide_all();        // per agent, in parallel, from the snapshot at t
  void lap(double& phase);  // adds the time since mark_ to the phase; mark_ = now
  // Agent i's observation at t in the caller's buffers; with a tally, its share of (5)-(6).
  Observation observe_into(int i, std::vector<Message>& inbox,
                           std::vector<SensedObstacle>& obstacles, std::vector<SensedAgent>& agents,
                           std::vector<int>& candidates, std::vector<std::uint64_t>& hits,
                           SafetyTally* tally) const;
  void sense_obstacles(int i, std::vector<SensedObstacle>& obstacles, std::vector<int>& candidates,
                       SafetyTally* safety) const;
  void sense_agents(int i, std::vector<SensedAgent>& agents, std::vector<std::uint64_t>& hits,
                    SafetyTally* safety) const;
  std::size_t communicate(int i, std::vector<Message>& inbox) const;  // messages received
  CorridorReading sense_corridor(int i, std::span<const SensedObstacle> obstacles) const;
  // The objectives at t: per block, the blocks' sums, the margins, then the run's record.
  void measure();
  void measure_block(int c, Scratch& s);
  StepMetrics sum_blocks();
  void measure_margins(StepMetrics& row);
  double exact_min_agent_margin(double at_most) const;
  double exact_min_obstacle_margin(double at_most) const;
  void publish_memory(std::size_t i);  // published_[i] from state_.memory[i]
  // The run stops where the safety filter found no command that keeps (5)-(6).
  void stop_if_infeasible();

  const Model& model_;
  SimulationOptions options_;
  int threads_ = 1;
  bool parallel_ = false;  // threads_ > 1 and enough agents to share
  bool brute_ = false;     // all-pairs search (kBrute, or kAuto on a small scene)
  State state_;
  std::vector<Commitment> decisions_;  // [agents]
  StepMetrics metrics_;
  RunRecord record_;
  StepProfile profile_;
  std::int64_t mark_ = 0;    // steady_clock ticks at the last phase boundary (lap())
  int profile_every_ = 1;    // the profile times one step in this many (a small scene: several)
  double lap_weight_ = 1.0;  // what lap() counts a phase as: profile_every_, or 0 (not timed)
  std::string error_;
  Digraph range_links_;  // fixed + range links at state_.t (used when the model has range links)

  PointGrid agent_grid_;        // every agent, cells >= the widest query of the step
  ObstacleGrid obstacle_grid_;  // rebuilt each step only when obstacles move
  double cell_ = 1.0;           // m, the agent grid's minimum cell size

  std::vector<Scratch> scratch_;         // [threads]
  std::vector<ChunkTotals> chunks_;      // [ceil(agents / kChunk)] partial sums of measure()
  std::vector<std::uint8_t> bad_state_;  // [agents] act(): 1 where the state turned non-finite
  std::vector<double> heartbeat_next_;   // [agents * heartbeat_width] tables decided at t
  std::vector<Published> published_;     // [agents] the message fields of the memory at t
  std::vector<Message> outbox_;  // [agents] of a small scene: each agent's message at t, or empty
  bool outbox_ready_ = false;    // outbox_ holds the messages of the state as it is now
  // A small all-pairs scene's body positions (model.physical's order): x, then y, then z; or
  // empty. index() fills them.
  std::vector<double> bodies_;
  bool bodies_ready_ = false;  // bodies_ holds the positions as they are now
  // The memories decided at t: decide writes them in place, so this is state_.memory itself.
  std::vector<AgentMemory>& memory_next_ = state_.memory;
  SimulatedNetwork network_;      // the scenario's `network:`, if any
  Asynchrony async_;              // the scenario's `asynchrony:`, if any
  CommandHold<Commitment> held_;  // with it: the commands decided, not yet acting
};

}  // namespace cohort
