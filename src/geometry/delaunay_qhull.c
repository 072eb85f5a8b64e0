/* ldpmp geometry: Delaunay tetrahedralisation through Qhull (reentrant API).
 * The ONLY file of ldpmp that includes Qhull headers; Qhull exit codes are
 * mapped to ldpmp status codes and its messages captured into ours.
 * Units: m. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libqhull_r/qhull_ra.h>

#include "geometry_impl.h"

/* 6 * signed volume of (a, b, c, d) */
static double tet_6vol(const double *a, const double *b, const double *c,
                       const double *d) {
  double u[3], v[3], w[3], x[3];
  ldpmp_vec3_sub(b, a, u);
  ldpmp_vec3_sub(c, a, v);
  ldpmp_vec3_sub(d, a, w);
  ldpmp_vec3_cross(v, w, x);
  return ldpmp_vec3_dot(u, x);
}

static double dist2(const double *a, const double *b) {
  double d[3];
  ldpmp_vec3_sub(a, b, d);
  return ldpmp_vec3_dot(d, d);
}

int ldpmp_geometry_delaunay(const double *points, size_t count, size_t **tets,
                            size_t *tet_count, size_t *flat_removed) {
  *tets = NULL;
  *tet_count = 0;
  if (flat_removed) {
    *flat_removed = 0;
  }
  if (count < 4 || count > (size_t)INT32_MAX) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "delaunay: need 4 .. 2^31 points (got %zu)", count);
  }
  coordT *pts = malloc(3 * count * sizeof *pts);
  qhT *qh = calloc(1, sizeof *qh);
  char *msg = NULL;
  size_t msg_len = 0;
  FILE *err = open_memstream(&msg, &msg_len);
  if (!pts || !qh || !err) {
    free(pts);
    free(qh);
    if (err) {
      fclose(err);
    }
    free(msg);
    return LDPMP_ERROR(LDPMP_ENOMEM, "delaunay: out of memory");
  }
  memcpy(pts, points, 3 * count * sizeof *pts);
  /* d: Delaunay; QJ: joggled input, so every facet is a simplex and Qhull
   * never merges facets (the coplanar, cocircular surface nodes made
   * 'Qt Qc Qz' quadratic: 82 s instead of 4.6 s on a 63k-node notched
   * beam); the tetrahedra are then checked in the ORIGINAL coordinates and
   * exactly flat ones (4 nodes on one face plane) dropped. Qbb: scale the
   * paraboloid. QR-3: fixed joggle seed, so the output is deterministic. */
  char cmd[64] = "qhull d QJ Qbb QR-3";
  QHULL_LIB_CHECK
  qh_zero(qh, err);
  int exitcode = qh_new_qhull(qh, 3, (int)count, pts, False, cmd, NULL, err);
  int rc = LDPMP_SUCCESS;
  size_t *out = NULL;
  size_t n = 0, flat = 0;
  if (exitcode != qh_ERRnone) {
    fflush(err);
    rc = LDPMP_ERROR(exitcode == qh_ERRmem ? LDPMP_ENOMEM : LDPMP_ENUMERIC,
                     "delaunay: Qhull failed (exit code %d) on %zu points: "
                     "%.400s",
                     exitcode, count, msg ? msg : "");
  } else {
    size_t cap = 0;
    facetT *facet;
    FORALLfacets {
      if (!facet->upperdelaunay) {
        cap++;
      }
    }
    out = malloc((cap ? 4 * cap : 4) * sizeof *out);
    if (!out) {
      rc = LDPMP_ERROR(LDPMP_ENOMEM, "delaunay: out of memory for %zu tets",
                       cap);
    } else {
      FORALLfacets {
        if (facet->upperdelaunay) {
          continue;
        }
        size_t v[4];
        int k = 0, okv = 1;
        vertexT *vertex, **vertexp;
        FOREACHvertex_(facet->vertices) {
          int id = qh_pointid(qh, vertex->point);
          if (k >= 4 || id < 0 || (size_t)id >= count) {
            okv = 0;
            break;
          }
          v[k++] = (size_t)id;
        }
        if (!okv || k != 4) {
          rc = LDPMP_ERROR(LDPMP_ENUMERIC,
                           "delaunay: Qhull returned a non-tetrahedral or "
                           "unknown-vertex facet f%u",
                           facet->id);
          break;
        }
        const double *a = points + 3 * v[0], *b = points + 3 * v[1],
                     *c = points + 3 * v[2], *d = points + 3 * v[3];
        double vol6 = tet_6vol(a, b, c, d);
        double l2 = fmax(fmax(fmax(dist2(a, b), dist2(a, c)),
                              fmax(dist2(a, d), dist2(b, c))),
                         fmax(dist2(b, d), dist2(c, d)));
        double lmax = sqrt(l2);
        if (!(fabs(vol6) > 1e-10 * lmax * lmax * lmax)) {
          flat++;
          continue;
        }
        if (vol6 < 0) {
          size_t t = v[2];
          v[2] = v[3];
          v[3] = t;
        }
        memcpy(out + 4 * n, v, sizeof v);
        n++;
      }
    }
  }
  int curlong = 0, totlong = 0;
  qh_freeqhull(qh, !qh_ALL);
  qh_memfreeshort(qh, &curlong, &totlong);
  fclose(err);
  free(msg);
  free(qh);
  free(pts);
  if (rc != LDPMP_SUCCESS) {
    free(out);
    return rc;
  }
  *tets = out;
  *tet_count = n;
  if (flat_removed) {
    *flat_removed = flat;
  }
  return LDPMP_SUCCESS;
}

int ldpmp_geometry_qhull_only(const double *points, size_t count,
                              double *seconds) {
  *seconds = 0;
  if (count < 4 || count > (size_t)INT32_MAX) {
    return LDPMP_ERROR(LDPMP_EINVAL, "qhull_only: bad point count %zu", count);
  }
  coordT *pts = malloc(3 * count * sizeof *pts);
  qhT *qh = calloc(1, sizeof *qh);
  if (!pts || !qh) {
    free(pts);
    free(qh);
    return LDPMP_ERROR(LDPMP_ENOMEM, "qhull_only: out of memory");
  }
  memcpy(pts, points, 3 * count * sizeof *pts);
  char cmd[] = "qhull d QJ Qbb QR-3";
  qh_zero(qh, stderr);
  double t0 = ldpmp_geometry_now();
  int exitcode = qh_new_qhull(qh, 3, (int)count, pts, False, cmd, NULL, stderr);
  *seconds = ldpmp_geometry_now() - t0;
  int curlong = 0, totlong = 0;
  qh_freeqhull(qh, !qh_ALL);
  qh_memfreeshort(qh, &curlong, &totlong);
  free(qh);
  free(pts);
  return exitcode == qh_ERRnone
             ? LDPMP_SUCCESS
             : LDPMP_ERROR(LDPMP_ENUMERIC, "qhull_only: exit code %d",
                           exitcode);
}
