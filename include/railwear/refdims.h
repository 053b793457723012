/* railwear — reference dimensions of wheel profiles (PHYSICS §2).
 *
 * Railway wheels (EN 15313), measured from the tape circle 70 mm from the inner face:
 *   Sh  flange height: vertical distance tape circle -> flange vertex (lowest point);
 *   Sd  flange thickness: horizontal distance inner face -> front flank point 10 mm
 *       above the tape circle (i.e. 10 mm towards the flange vertex, z = z_tape - 10 mm);
 *   qR  flange slope quota: horizontal distance between the Sd point and the front
 *       flank point 2 mm above the vertex (z = z_vertex + 2 mm).
 *   S1002 nominal: Sh 28.0, Sd 32.5, qR 10.8 mm.
 * Tram wheels (004 §5, Fig. 15), reference point C 44 mm from the internal face:
 *   Hb  vertical distance C -> flange vertex;
 *   Lbe horizontal distance internal face -> front flank point 10 mm above C;
 *   Qr  horizontal distance between that point and the front flank point 2 mm above
 *       the vertex ("2 mm below the vertex" in the paper's wheel-up drawing).
 * "Above" means towards the flange vertex (radially outwards).  Both sets are
 * computed for every wheel profile whose geometry allows them, from the inner-face
 * position stored in the profile (rw_profile_inner_face); NaN where a definition
 * does not apply (rail profile; no flange, i.e. the lowest point at a profile end or
 * less than 2 mm below the reference point; profile not reaching the reference
 * point; flank never reaching the level).  Values in metres. */
#ifndef RAILWEAR_REFDIMS_H
#define RAILWEAR_REFDIMS_H

#include "railwear/profile.h"

typedef struct rw_refdims {
    double Sh, Sd, qR;     /* EN 15313, m; NaN where not applicable */
    double Hb, Lbe, Qr;    /* tram, m; NaN where not applicable */
    double vertex_y, vertex_z; /* flange vertex in the profile frame, m (NaN if none) */
} rw_refdims;

#define RW_REFDIMS_TAPE_OFFSET 0.070  /* tape circle from the inner face */
#define RW_REFDIMS_C_OFFSET 0.044     /* tram point C from the internal face */

/* All six dimensions.  Returns 0 (NaN fields mark what does not apply), or RW_EINPUT
 * when p is not a wheel or has no inner-face position. */
int rw_refdims_compute(rw_refdims *out, const rw_profile *p);

/* Same with an explicit inner-face distance (m, from y = 0), overriding the metadata. */
int rw_refdims_compute_at(rw_refdims *out, const rw_profile *p, double inner_face);

/* Zones of a wheel profile, as the campaign's outputs number them. */
enum {
    RW_REFDIMS_ZONE_TREAD = 0,
    RW_REFDIMS_ZONE_FLANGE_ROOT = 1,
    RW_REFDIMS_ZONE_FLANGE = 2,
    RW_REFDIMS_ZONE_FLANGE_TIP = 3,
    RW_REFDIMS_NZONES = 4
};

/* "tread", "flange_root", "flange", "flange_tip"; "none" for any other value. */
const char *rw_refdims_zone_name(int zone);

/* Zone of the wheel profile point at arc length s, given the flange vertex y
 * (rw_refdims.vertex_y, NaN: none): flange tip within 3 mm (lateral) of the vertex,
 * flange where the surface is steeper than 45 degrees, flange root between 10 and
 * 45 degrees on the flange side of the tape circle (y < 0), tread elsewhere. */
int rw_refdims_wheel_zone(const rw_profile *wheel, double vertex_y, double s);

#endif
