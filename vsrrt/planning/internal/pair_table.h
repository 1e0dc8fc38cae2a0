#pragma once
// Internal: where a self-collision pair of two bodies of one chain, one or two revolute joints apart,
// cannot collide, as a table over those joints' values, for the batch kernel to skip the pair's sphere
// tests there. Conservative: a cell is marked clear only when, at its centre, every sphere pair's gap
// exceeds how far the far body's spheres can move within the cell (below), so that the pair's spheres
// are apart at every configuration of the cell.
//
// The bound: with the near body N fixed, turning the first joint a by |dq_a| moves a point of the far
// body F by at most |dq_a| times its distance to a's axis (a chord is shorter than its arc), which is at
// most |o_b - o_a| + |u - o_b| (o_a, o_b the joints' origins; both lengths are constant along the chain);
// then turning the second joint b (nearer F) by |dq_b| moves it by at most |dq_b| times its distance to
// b's axis, constant as F turns about that axis. So from a cell's centre every point of F stays within
// R_a h_a + R_b h_b of where it was (h the cell's half widths, R the largest of those distances over F's
// sphere centres).

#include <optional>
#include <vector>

#include "vsrrt/planning/internal/batch_kernel.h"
#include "vsrrt/planning/robot_collision_model.h"

namespace vsrrt::internal {

/// The table of the pair of bodies (a, b) when one is an ancestor of the other with one or two active
/// revolute joints between them (`active`: the checker's joints; the others keep their q_fixed values),
/// both with spheres; else nullopt. `margin` is added to every padded radius (as the kernel adds it).
/// Cells: a joint's cell is 2 * slack / R wide (slack 2 mm: the pair's sphere tests are skipped where the
/// spheres are more than ~4 mm apart), at most kMaxPairTableCells cells in all. Built once per process for
/// the same geometry, joints and fixed values (a table kept by its inputs; thread-safe).
std::optional<BatchPairTable> BuildPairTable(const RobotCollisionModel& model, const std::vector<int>& active,
                                             const VectorX& q_fixed, int body_a, int body_b, double margin);

constexpr int kMaxPairTableCells = 1 << 16;

}  // namespace vsrrt::internal
