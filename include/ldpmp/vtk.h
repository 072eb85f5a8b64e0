/**
 * @file vtk.h
 * @brief VTK XML writers: .vtu UnstructuredGrid (appended raw binary) and
 *        .pvd time-series collections.
 *
 * Files are written to "<path>.tmp.<pid>" and renamed over @p path, so a
 * killed run never leaves a torn file. Coordinates in m; the data arrays
 * carry whatever SI quantity their name says.
 *
 * Typical use:
 * @code
 *   ldpmp_vtk_array cd[] = {
 *     { "area", LDPMP_VTK_FLOAT64, 1, mesh->facet_area },
 *     { "tet",  LDPMP_VTK_INT64,   1, tet_ids },
 *   };
 *   ldpmp_vtu_desc d = { .point_count = 3 * nf, .points = mesh->facet_vertices,
 *                        .cell_count = nf, .cell_type = LDPMP_VTK_TRIANGLE,
 *                        .connectivity = NULL,  (cell k = points 3k..3k+2)
 *                        .cell_data = cd, .cell_data_count = 2 };
 *   LDPMP_CHECK(ldpmp_vtk_write_vtu("facets.vtu", &d));
 * @endcode
 */
#ifndef LDPMP_VTK_H
#define LDPMP_VTK_H

#include <stddef.h>
#include <stdint.h>
#include "ldpmp/core.h"
#include "ldpmp/mesh.h"

LDPMP_BEGIN_DECLS

/** VTK cell types used by ldpmp (values are VTK's). */
enum {
  LDPMP_VTK_VERTEX = 1,
  LDPMP_VTK_LINE = 3,
  LDPMP_VTK_TRIANGLE = 5,
  LDPMP_VTK_TETRA = 10
};

/** Element type of a data array. */
typedef enum {
  LDPMP_VTK_FLOAT64 = 0, /**< data is const double * */
  LDPMP_VTK_INT32 = 1,   /**< data is const int32_t * */
  LDPMP_VTK_INT64 = 2,   /**< data is const int64_t * */
  LDPMP_VTK_SIZE = 3,    /**< data is const size_t *, written as Int64 */
  LDPMP_VTK_UINT8 = 4    /**< data is const unsigned char *, written UInt8 */
} ldpmp_vtk_type;

/** One named data array: components values per point (or cell),
 *  interleaved (x0 y0 z0 x1 ...). */
typedef struct {
  const char *name;     /**< array name shown in ParaView */
  ldpmp_vtk_type type;  /**< element type */
  int components;       /**< 1 (scalar) or 3 (vector); any >= 1 accepted */
  const void *data;     /**< components * (point or cell) count values */
} ldpmp_vtk_array;

/** Description of one unstructured grid (nothing is copied). */
typedef struct {
  size_t point_count;
  const double *points;        /**< 3 * point_count coordinates (m) */
  size_t cell_count;
  int cell_type;               /**< one LDPMP_VTK_* type for all cells */
  const size_t *connectivity;  /**< nodes_per_cell * cell_count point
                                    indices; NULL: cell c uses points
                                    c*npc .. c*npc + npc-1 */
  const ldpmp_vtk_array *point_data;
  size_t point_data_count;
  const ldpmp_vtk_array *cell_data;
  size_t cell_data_count;
  /** field data: arrays of one tuple of @c components values each (time,
   *  step, applied loads of a frame); may be NULL */
  const ldpmp_vtk_array *field_data;
  size_t field_data_count;
} ldpmp_vtu_desc;

/** Number of nodes per cell of a LDPMP_VTK_* type (0 if unknown). */
int ldpmp_vtk_cell_size(int cell_type);

/**
 * Write @p desc as a VTK XML UnstructuredGrid (.vtu, appended raw binary,
 * little endian, header UInt64) atomically to @p path.
 * @return LDPMP_SUCCESS, LDPMP_EINVAL (bad description), LDPMP_EIO.
 */
int ldpmp_vtk_write_vtu(const char *path, const ldpmp_vtu_desc *desc);

/** A .pvd collection (time series of datasets), opaque. */
typedef struct ldpmp_pvd ldpmp_pvd;

/** Start a collection at @p path (nothing is written until the first add). */
int ldpmp_pvd_create(const char *path, ldpmp_pvd **out);
/**
 * Add a dataset at @p time (s) and rewrite the .pvd atomically.
 * @param part  part number (0 for a single dataset per time; use 0, 1, ...
 *              to group e.g. particles and facets of the same step)
 * @param file  dataset file name as it should appear in the .pvd (normally
 *              relative to the .pvd's directory)
 */
int ldpmp_pvd_add(ldpmp_pvd *pvd, double time, int part, const char *file);
/** Free (the file stays); NULL-safe, sets *pvd to NULL. */
void ldpmp_pvd_destroy(ldpmp_pvd **pvd);

/**
 * Write a VTK XML multiblock file (.vtm) grouping @p count datasets, block
 * k named @p names[k] and read from @p files[k] (relative to the .vtm),
 * atomically to @p path.
 */
int ldpmp_vtk_write_vtm(const char *path, const char *const *names,
                        const char *const *files, size_t count);

/**
 * The facet triangles of a mesh on shared points: corners that coincide
 * (within @p tol m; 0: 1e-9 of the mesh's extent) become one point, so the
 * facets of one particle pair form one connected polygon and neighbouring
 * polygons share their edges (ParaView's Connectivity then finds one region
 * per crack).
 */
typedef struct {
  size_t point_count;
  double *points;      /**< 3*point_count reference positions (m) */
  size_t facet_count;
  size_t *triangles;   /**< 3*facet_count point indices, facet order */
  size_t *corner_start;/**< point_count+1: corners of point p are
                            corner_facet[corner_start[p] .. [p+1]-1] */
  size_t *corner_facet;/**< 3*facet_count facet of each corner */
} ldpmp_facet_surface;

/** Build the shared-point facet surface of @p mesh. */
int ldpmp_facet_surface_create(const ldpmp_mesh *mesh, double tol,
                               ldpmp_facet_surface **out);
/**
 * Displacement (3 per point, m) of the surface's points from the nodes'
 * 6 DOFs @p u (ux uy uz rx ry rz per node, small rotations): each facet
 * corner moves with the mean of the rigid motions of the facet's two
 * particles, and a point with the mean over its corners. Feed it to
 * ParaView's Warp By Vector.
 */
void ldpmp_facet_surface_displacement(const ldpmp_facet_surface *s,
                                      const ldpmp_mesh *mesh, const double *u,
                                      double *disp);
/** Free; NULL-safe, sets *s to NULL. */
void ldpmp_facet_surface_destroy(ldpmp_facet_surface **s);

LDPMP_END_DECLS
#endif /* LDPMP_VTK_H */
