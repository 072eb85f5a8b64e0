/* ldpmp tests: small random box meshes for the lattice and solver tests
 * (header only). d_min = 2 mm, filler fraction 0.25 with shortfall allowed,
 * so a test meshes in well under a second and fails only on real errors. */
#ifndef LDPMP_TESTS_MESH_UTIL_H
#define LDPMP_TESTS_MESH_UTIL_H

#include <stdio.h>
#include <string.h>

#include "ldpmp/geometry.h"

/* Box [0,lx]x[0,ly]x[0,lz] (m), particles 2 mm .. d_max (m), given seed.
 * Returns NULL (after a "# geometry:" diagnostic) on failure. */
static inline ldpmp_mesh *test_box_mesh(double lx, double ly, double lz,
                                        double d_max, unsigned seed) {
  ldpmp_specimen sp;
  memset(&sp, 0, sizeof sp);
  sp.shape = LDPMP_SPECIMEN_BOX;
  sp.size[0] = lx;
  sp.size[1] = ly;
  sp.size[2] = lz;
  ldpmp_particles_options po;
  ldpmp_particles_options_defaults(&po);
  po.d_min = 2.0e-3;
  po.d_max = d_max;
  po.volume_fraction = 0.25;
  po.allow_shortfall = 1;
  po.seed = seed;
  ldpmp_mesh *m = NULL;
  if (ldpmp_geometry_generate(&sp, &po, &m, NULL)) {
    printf("# geometry: %s\n", ldpmp_error_message());
    return NULL;
  }
  return m;
}

#endif
