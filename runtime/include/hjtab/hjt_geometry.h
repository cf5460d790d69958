/* Obstacle geometry for the onboard automaton (seed paper, section V): the smallest circle enclosing
 * range-finder detections (Welzl) and the safe-passage test between two circular obstacles (Fig. 4). */
#ifndef HJTAB_HJT_GEOMETRY_H
#define HJTAB_HJT_GEOMETRY_H

#include <stddef.h>

#include "hjtab/hjtab.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct hjt_circle {
  double x, y, r;
} hjt_circle;

/* Smallest circle enclosing n >= 1 points xy[2i], xy[2i+1]. Welzl's algorithm in its iterative
 * move-to-front form after a deterministic shuffle: expected O(n), no allocation. The points are
 * reordered in place (the caller's buffer is the workspace). */
hjt_status hjt_enclosing_circle(double* xy, size_t n, hjt_circle* out);

/* The safe-passage test of the seed's Fig. 4 between obstacle 1 (the one being circumvented) and
 * obstacle 2, for a vehicle at pv heading through the passage toward pl:
 *   A  = intersection of segments C1C2 and PV PL,
 *   L1 = |A - PV| + sqrt((R1 + ds)^2 - R1^2),  L2 = |PL - A|,  Hi = sqrt(Ri^2 + Li^2),
 *   margin = H1 + H2 - R1 - R2 - 2 ds;  the seed's criterion is margin > 0.
 * The criterion alone ignores how far apart the circles are, so `safe` also requires the physical
 * gap |C1C2| - R1 - R2 - 2 ds > 0 (docs/architecture.md). When the segments do not cross, `crosses`
 * is 0 and `safe` is 0: the path does not go between the two obstacles. */
typedef struct hjt_passage {
  int crosses;
  int safe;
  double a[2];
  double l1, l2, h1, h2;
  double margin; /* H1 + H2 - R1 - R2 - 2 ds */
  double gap;    /* |C1C2| - R1 - R2 - 2 ds */
} hjt_passage;

hjt_status hjt_safe_passage(const hjt_circle* c1, const hjt_circle* c2, const double pv[2],
                            const double pl[2], double ds, hjt_passage* out);

#ifdef __cplusplus
}
#endif

#endif /* HJTAB_HJT_GEOMETRY_H */
