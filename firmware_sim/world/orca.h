// ORCA (optimal reciprocal collision avoidance; van den Berg, Guy, Lin and
// Manocha, "Reciprocal n-body collision avoidance", ISRR 2011) for 2-D agents,
// as the RVO2 library (2.0.3) computes it in Agent::computeNewVelocity, without
// static obstacles. Used by the world simulator for the "other UAVs".
//
// Contract
// --------
// * Numbers are float32, as in RVO2: the arithmetic is written in RVO2's order
//   (dot = x*x' + y*y', v / s = v * (1/s), normalize = v * (1/|v|)), so that a
//   build without contraction (-ffp-contract=off, no -ffast-math) reproduces
//   RVO2's results to the last bit or nearly (tests/data/orca checks it).
// * orca_step() computes, for every controlled agent, the velocity that RVO2's
//   doStep() would assign it, from the state given (positions, current
//   velocities, preferred velocities and parameters of all n agents). It does
//   not move anything: integrating positions is the caller's job (RVO2 does
//   pos += new_vel * dt).
// * Every agent, controlled or not, is a neighbour candidate of every
//   controlled agent. An uncontrolled agent (the typical UAV, flown by its own
//   policy) enters the neighbours' ORCA with its true position, velocity and
//   radius exactly as an ordinary RVO2 agent would: the controlled agents
//   assume reciprocity (each takes half of the avoidance) although it does not
//   reciprocate. Its pref_vel, max_speed, time_horizon, neighbor_dist and
//   max_neighbors are not read.
// * Neighbours of agent i: the agents j != i with |p_i - p_j|^2 < neighbor_dist^2
//   (strict), the nearest max_neighbors of them, sorted by squared distance
//   ascending; ORCA lines are built in that order. This is the set and order
//   RVO2's kd-tree query returns, except for agents at exactly equal squared
//   distance, which RVO2 orders by its kd-tree traversal (history dependent)
//   and which are taken here in index order.
// * Deviation from RVO2, only where RVO2 divides by zero and returns NaN: two
//   agents in collision (distance <= combined radius) whose relative velocity
//   equals relative position / dt exactly (e.g. coincident agents at equal
//   velocity). There, the collision line pushes the agent straight away from
//   the other (or along +x / -x by index order when the positions coincide).
// * No heap allocation, no exceptions; each agent's work is bounded by
//   O(n * ORCA_MAX_NEIGHBORS + ORCA_MAX_NEIGHBORS^3). Per-agent scratch is on the stack and sized
//   by ORCA_MAX_NEIGHBORS (a compile-time limit, overridable with -D).
// * Bad input (null pointers, n < 0, dt not finite or <= 0, a non-finite
//   field, radius/max_speed/neighbor_dist < 0, time_horizon <= 0,
//   max_neighbors outside [0, ORCA_MAX_NEIGHBORS]; for an uncontrolled agent
//   only pos, vel and radius are checked) is refused with ORCA_EINVAL; new_vel
//   (if not null) is then all zeros (hover). Magnitudes are assumed physical
//   (|values| far below 1e18, so that squares stay finite in float32).
#ifndef UAVJAM_FIRMWARE_SIM_WORLD_ORCA_H_
#define UAVJAM_FIRMWARE_SIM_WORLD_ORCA_H_

#include <Eigen/Core>

#ifndef ORCA_MAX_NEIGHBORS
#define ORCA_MAX_NEIGHBORS 16
#endif
static_assert(ORCA_MAX_NEIGHBORS >= 1 && ORCA_MAX_NEIGHBORS <= 256,
              "ORCA_MAX_NEIGHBORS must be in [1, 256]");

namespace uj {

using Vec2 = Eigen::Vector2f;

constexpr int kOrcaMaxNeighbors = ORCA_MAX_NEIGHBORS;

enum OrcaStatus : int {
  ORCA_OK = 0,
  ORCA_EINVAL = -1,
};

struct OrcaAgent {
  Vec2 pos;             // m
  Vec2 vel;             // current velocity, m/s
  Vec2 pref_vel;        // preferred velocity, m/s
  float radius;         // m
  float max_speed;      // m/s
  float time_horizon;   // s, > 0
  float neighbor_dist;  // m
  int max_neighbors;    // 0 .. ORCA_MAX_NEIGHBORS
};

// An ORCA half-plane: the permitted velocities lie to the left of the
// directed line through `point` along the unit vector `direction` (RVO2::Line).
struct OrcaLine {
  Vec2 point;
  Vec2 direction;
};

struct OrcaNeighbor {
  float dist_sq;
  int index;
};

// How each agent ORCA line was built (the branches of computeNewVelocity).
enum OrcaLineKind : int {
  ORCA_LINE_CUTOFF = 0,      // no collision, projected on the cut-off circle
  ORCA_LINE_LEFT_LEG = 1,    // no collision, projected on the left leg
  ORCA_LINE_RIGHT_LEG = 2,   // no collision, projected on the right leg
  ORCA_LINE_COLLISION = 3,   // collision: cut-off circle of time dt
};

// Optional per-agent trace, for tests and debugging.
struct OrcaTrace {
  int num_neighbors;
  OrcaNeighbor neighbors[ORCA_MAX_NEIGHBORS];
  int num_lines;  // == num_neighbors (no obstacles)
  OrcaLine lines[ORCA_MAX_NEIGHBORS];
  int line_kind[ORCA_MAX_NEIGHBORS];
  int lp2_fail_line;  // -1 if linearProgram2 succeeded, else the failing line
                      // (linearProgram3 then ran from it)
};

// Checks the arguments as orca_step() does (for an uncontrolled agent only
// pos, vel and radius). Returns ORCA_OK or ORCA_EINVAL.
int orca_validate(const OrcaAgent* agents, int n, float dt, const bool* controlled);

// The neighbours of agent `self` (RVO2's Agent::computeNeighbors without
// obstacles), sorted by squared distance. `out` holds ORCA_MAX_NEIGHBORS
// entries. Returns the count (0 .. max_neighbors). Arguments are not checked.
int orca_find_neighbors(const OrcaAgent* agents, int n, int self,
                        OrcaNeighbor* out);

// The new velocity of agent `self` (RVO2's Agent::computeNewVelocity),
// with its neighbours chosen by orca_find_neighbors(). `trace` may be null.
// Arguments are not checked: call orca_validate() first.
Vec2 orca_agent_new_velocity(const OrcaAgent* agents, int n, int self,
                             float dt, OrcaTrace* trace);

// One ORCA step. `controlled` may be null (all agents controlled). For a
// controlled agent i, new_vel[i] is its ORCA velocity; for an uncontrolled one
// new_vel[i] = agents[i].vel. `agents` and `new_vel` must not overlap.
// Returns ORCA_OK, or ORCA_EINVAL (new_vel then zeroed, if not null).
int orca_step(const OrcaAgent* agents, int n, float dt, const bool* controlled,
              Vec2* new_vel);

}  // namespace uj

#endif  // UAVJAM_FIRMWARE_SIM_WORLD_ORCA_H_
