#pragma once
// Contacts: the first order of discontinuity meshing (Heckbert 1992; Lischinski, Tampieri and
// Greenberg 1992). Where another patch touches a patch, or crosses or nearly touches its plane,
// within the tolerance, radiosity is discontinuous: under a block on the floor there is no light
// at all, beside it there is. An element straddling such an outline averages the two, and
// pushes light it gathers on its visible part out of its hidden part, which is how a closed box
// with blocks loses power. So each patch is cut along those outlines, and the pieces that no
// light can reach are not modelled: no elements, no links.

#include "scene.h"

namespace hrad {

// Cuts scene's patches in place and fills scene.contacts; totals (area, power, bounds,
// emitters) are recomputed. A patch nothing touches is kept exactly as it was.
//
// The cuts: every other patch's trace in a patch's plane (the segment where it crosses the slab
// of half-width tolerance about the plane, or its whole outline if it lies in the slab) cuts the
// convex pieces it crosses along its line, a 2D BSP; cuts that would leave a piece thinner than
// the tolerance are not made. Pieces of more than four corners become quads and a triangle.
//
// Hidden, tested for every piece and every uncut patch (a patch inside another solid touches
// nothing): seen from its centroid and from three quarters of the way to each corner, all but
// 2 of 64 cosine-distributed directions end within the slab or on the back of a one-sided patch
// (inside a solid), and none on an emitter's front. An emitter is never hidden.
void cut_at_contacts(Scene& scene, const ContactOptions& options);

}  // namespace hrad
