/* Tests of the VTK XML writer (src/io/vtk.c): a small tetra grid with
 * point and cell data of every element type, a triangle grid with implicit
 * connectivity, a .pvd series; atomic writes (no temporary left behind);
 * bad descriptions rejected without creating a file. The files are left in
 * DIR (argv[1], default "test_geometry_vtk.out") for tests/test_vtk_mesh.py,
 * which reads them back with VTK's own reader and checks every value. TAP. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <math.h>
#include "ldpmp/vtk.h"
#include "mesh_util.h"
#include "tap.h"

static int exists(const char *p) {
  struct stat s;
  return stat(p, &s) == 0;
}

static size_t count_tmp(const char *dir) {
  DIR *d = opendir(dir);
  size_t n = 0;
  struct dirent *e;
  if (!d) {
    return 0;
  }
  while ((e = readdir(d)) != NULL) {
    n += strstr(e->d_name, ".tmp.") != NULL;
  }
  closedir(d);
  return n;
}

static char *slurp(const char *p) {
  FILE *f = fopen(p, "rb");
  if (!f) {
    return NULL;
  }
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)n + 1);
  if (b && fread(b, 1, (size_t)n, f) != (size_t)n) {
    free(b);
    b = NULL;
  }
  if (b) {
    b[n] = '\0';
  }
  fclose(f);
  return b;
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "test_geometry_vtk.out";
  char path[1024];
  tap_plan(15);
  if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
    tap_diag("cannot create %s", dir);
    return 1;
  }
  /* two tetrahedra sharing a face: 5 points */
  const double pts[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1};
  const size_t conn[8] = {0, 1, 2, 3, 1, 2, 3, 4};
  const double pscal[5] = {0.5, 1.5, 2.5, 3.5, 4.5};
  const double pvec[15] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
  const int32_t pint[5] = {-2, -1, 0, 1, 2};
  const double cvol[2] = {1.0 / 6.0, 1.0 / 3.0};
  const int64_t cid[2] = {INT64_C(10000000000), -7};
  const size_t csz[4] = {3, 4, 5, 6}; /* 2 components */
  const unsigned char ck[2] = {0, 1};
  ldpmp_vtk_array pd[] = {{"scalar", LDPMP_VTK_FLOAT64, 1, pscal},
                          {"vector", LDPMP_VTK_FLOAT64, 3, pvec},
                          {"int32 & <id>", LDPMP_VTK_INT32, 1, pint}};
  ldpmp_vtk_array cd[] = {{"volume", LDPMP_VTK_FLOAT64, 1, cvol},
                          {"id64", LDPMP_VTK_INT64, 1, cid},
                          {"pair", LDPMP_VTK_SIZE, 2, csz},
                          {"kind", LDPMP_VTK_UINT8, 1, ck}};
  ldpmp_vtu_desc d = {.point_count = 5, .points = pts, .cell_count = 2,
                      .cell_type = LDPMP_VTK_TETRA, .connectivity = conn,
                      .point_data = pd, .point_data_count = 3,
                      .cell_data = cd, .cell_data_count = 4};
  snprintf(path, sizeof path, "%s/tets.vtu", dir);
  int rc = ldpmp_vtk_write_vtu(path, &d);
  tap_ok(rc == LDPMP_SUCCESS && exists(path), "tets.vtu written (%s)",
         rc ? ldpmp_error_message() : path);
  char *text = slurp(path);
  tap_ok(text && strstr(text, "<VTKFile type=\"UnstructuredGrid\"") &&
             strstr(text, "header_type=\"UInt64\"") &&
             strstr(text, "Name=\"int32 &amp; &lt;id&gt;\"") &&
             strstr(text, "<AppendedData encoding=\"raw\">"),
         "tets.vtu: XML header, appended raw data, escaped array names");
  free(text);
  /* triangles with implicit connectivity (facets: 3 points each) */
  const double tri[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1};
  const double area[2] = {0.5, 0.5};
  ldpmp_vtk_array td[] = {{"area", LDPMP_VTK_FLOAT64, 1, area}};
  ldpmp_vtu_desc t = {.point_count = 6, .points = tri, .cell_count = 2,
                      .cell_type = LDPMP_VTK_TRIANGLE, .cell_data = td,
                      .cell_data_count = 1};
  snprintf(path, sizeof path, "%s/tris.vtu", dir);
  rc = ldpmp_vtk_write_vtu(path, &t);
  tap_ok(rc == LDPMP_SUCCESS, "tris.vtu (implicit connectivity) written");
  /* vertex cells without connectivity */
  ldpmp_vtu_desc v = {.point_count = 5, .points = pts, .cell_count = 5,
                      .cell_type = LDPMP_VTK_VERTEX, .point_data = pd,
                      .point_data_count = 1};
  snprintf(path, sizeof path, "%s/verts.vtu", dir);
  rc = ldpmp_vtk_write_vtu(path, &v);
  tap_ok(rc == LDPMP_SUCCESS, "verts.vtu written");
  /* bad descriptions: nothing created */
  const size_t badconn[4] = {0, 1, 2, 9};
  ldpmp_vtu_desc b = d;
  b.connectivity = badconn;
  b.cell_count = 1;
  snprintf(path, sizeof path, "%s/bad.vtu", dir);
  rc = ldpmp_vtk_write_vtu(path, &b);
  tap_ok(rc == LDPMP_EINVAL && !exists(path),
         "connectivity out of range rejected, no file: %s",
         ldpmp_error_message());
  b = d;
  b.cell_type = 42;
  rc = ldpmp_vtk_write_vtu(path, &b);
  tap_ok(rc == LDPMP_EINVAL && !exists(path), "unknown cell type rejected");
  snprintf(path, sizeof path, "%s/no/such/dir/x.vtu", dir);
  rc = ldpmp_vtk_write_vtu(path, &d);
  tap_ok(rc == LDPMP_EIO, "unwritable path gives LDPMP_EIO: %s",
         ldpmp_error_message());
  /* pvd: rewritten after each add */
  ldpmp_pvd *p = NULL;
  snprintf(path, sizeof path, "%s/series.pvd", dir);
  rc = ldpmp_pvd_create(path, &p);
  rc = rc ? rc : ldpmp_pvd_add(p, 0.0, 0, "tets.vtu");
  text = slurp(path);
  int one = text && strstr(text, "file=\"tets.vtu\"") &&
            !strstr(text, "tris.vtu");
  free(text);
  rc = rc ? rc : ldpmp_pvd_add(p, 2.5, 0, "tris.vtu");
  rc = rc ? rc : ldpmp_pvd_add(p, 2.5, 1, "verts.vtu");
  ldpmp_pvd_destroy(&p);
  text = slurp(path);
  tap_ok(rc == LDPMP_SUCCESS && one && text &&
             strstr(text, "timestep=\"2.5\" group=\"\" part=\"1\" "
                          "file=\"verts.vtu\""),
         "series.pvd rewritten after each add (3 datasets, 2 times)");
  free(text);
  tap_ok(p == NULL, "pvd_destroy sets the handle to NULL");
  tap_ok(count_tmp(dir) == 0, "no temporary file left behind");

  /* facet surface on shared points: a rigid motion u = u0 + theta x of
   * every node moves every point by exactly u0 + theta x (the closed form
   * of a rigid body), corners keep their positions, points are shared */
  ldpmp_mesh *m = test_box_mesh(0.01, 0.01, 0.01, 3.0e-3, 3);
  ldpmp_facet_surface *fs = NULL;
  rc = m ? ldpmp_facet_surface_create(m, 0.0, &fs) : LDPMP_EINVAL;
  tap_ok(rc == LDPMP_SUCCESS && fs && fs->facet_count == m->facet_count &&
             fs->point_count < m->facet_count,
         "facet surface: %zu shared points for %zu facets (%zu corners)",
         fs ? fs->point_count : 0, m ? m->facet_count : 0,
         m ? 3 * m->facet_count : 0);
  double corner_err = 0.0;
  for (size_t k = 0; fs && k < 3 * fs->facet_count; k++) {
    for (int c = 0; c < 3; c++) {
      corner_err = fmax(corner_err, fabs(fs->points[3 * fs->triangles[k] + c] -
                                         m->facet_vertices[3 * k + c]));
    }
  }
  tap_ok(fs && corner_err < 1e-10, "every corner within 1e-10 m of its "
         "facet vertex (%.3g m)", corner_err);
  int shared_pair = 0;
  for (size_t q = 0; fs && q < fs->point_count; q++) {
    size_t a = fs->corner_start[q], e = fs->corner_start[q + 1];
    for (size_t r = a; r < e && !shared_pair; r++) {
      size_t k0 = fs->corner_facet[a], k = fs->corner_facet[r];
      shared_pair = m->facet_nodes[2 * k0] != m->facet_nodes[2 * k] ||
                    m->facet_nodes[2 * k0 + 1] != m->facet_nodes[2 * k + 1];
    }
  }
  tap_ok(shared_pair, "points are shared between facets of different "
                      "particle pairs");
  double u0[3] = {1e-5, -2e-5, 3e-5}, th[3] = {2e-3, -1e-3, 5e-4};
  double *u = m ? malloc(6 * m->node_count * sizeof *u) : NULL;
  double *dsp = fs ? malloc(3 * fs->point_count * sizeof *dsp) : NULL;
  double err = 1.0;
  if (u && dsp) {
    for (size_t i = 0; i < m->node_count; i++) {
      const double *x = &m->node_x[3 * i];
      u[6 * i + 0] = u0[0] + th[1] * x[2] - th[2] * x[1];
      u[6 * i + 1] = u0[1] + th[2] * x[0] - th[0] * x[2];
      u[6 * i + 2] = u0[2] + th[0] * x[1] - th[1] * x[0];
      memcpy(&u[6 * i + 3], th, sizeof th);
    }
    ldpmp_facet_surface_displacement(fs, m, u, dsp);
    err = 0.0;
    for (size_t q = 0; q < fs->point_count; q++) {
      const double *x = &fs->points[3 * q];
      double ex[3] = {u0[0] + th[1] * x[2] - th[2] * x[1],
                      u0[1] + th[2] * x[0] - th[0] * x[2],
                      u0[2] + th[0] * x[1] - th[1] * x[0]};
      for (int c = 0; c < 3; c++) {
        err = fmax(err, fabs(dsp[3 * q + c] - ex[c]));
      }
    }
  }
  tap_ok(err < 1e-15, "rigid motion: point displacements = u0 + theta x "
                      "(max error %.3g m)", err);
  free(u);
  free(dsp);
  ldpmp_facet_surface_destroy(&fs);
  ldpmp_mesh_destroy(&m);
  tap_ok(fs == NULL, "facet_surface_destroy sets the handle to NULL");
  return tap_done();
}
