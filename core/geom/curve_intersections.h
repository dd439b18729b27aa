// Planarisation of a curve network in the XY plane: every crossing becomes a node.
#pragma once
#include <cstdint>

#include "geom/curve_network.h"

namespace tg::geom {

struct IntersectionStats {
  int64_t nodesInserted = 0;      // new nodes, one per crossing point
  int64_t edgesSplit = 0;         // edges (as given) that were cut into pieces
  int64_t tJunctions = 0;         // (edge, existing node) splits: T-junctions and overlaps
  int64_t duplicatesRemoved = 0;  // edges dropped as copies of another (overlaps)
};

// Splits the network's edges where they meet, seen from above: z is ignored by every
// test, and an inserted node's z (and its properties) are the mean of the two edges'
// linear interpolations at the crossing. Returns the number of nodes inserted.
//
// The cases, decided with the exact orient2d (geom/predicates.h) when tolerance == 0:
//  - proper crossing (each edge has the other's endpoints strictly on opposite sides):
//    one new node at the crossing point, splitting both edges. Crossings whose computed
//    points are equal (three or more edges through one point) share one node.
//  - T-junction (an endpoint of one edge lies on the open interior of the other): the
//    other edge is split at that existing node; no node is inserted.
//  - collinear overlap: each edge is split at the other's endpoints that lie inside it,
//    so the overlap becomes pieces joining the same two nodes; the later copy of such a
//    piece is removed (copies that were already in the network are removed too). Edge
//    ids are therefore not stable: piece 0 of edge e keeps id e, the other pieces are
//    appended in order of e and position along e, then copies are compacted away.
//  - endpoints that merely touch (same XY, different nodes) and edges sharing a node are
//    left alone: distinct nodes are never merged.
// tolerance > 0 widens the tests: an endpoint within `tolerance` of another edge (and
// farther than that from its endpoints) is a T-junction there; a crossing within
// `tolerance` of an endpoint of either edge is not inserted (it is that T-junction or an
// endpoint contact); crossing points within `tolerance` of each other share one node (the
// first one's, in order of edge pairs). Value error for a tolerance < 0 or not finite.
//
// One pass: the crossing points are rounded to doubles, so in near-degenerate inputs the
// new pieces can meet again; running it once more resolves those.
//
// Sub-quadratic: candidate pairs come from a uniform grid over the edges' XY bounding boxes
// (about 4 cells per edge); each pair is tested once, in the cell holding the lower-left
// corner of the boxes' overlap. Results are independent of the grid (every decision is a
// function of the pair), and new nodes are numbered in order of their first (edge, edge)
// pair.
int64_t splitIntersections(CurveNetwork& network, double tolerance = 0.0, IntersectionStats* stats = nullptr);

}  // namespace tg::geom
