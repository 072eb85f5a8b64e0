/* ldpmp io: VTK XML UnstructuredGrid (.vtu, appended raw binary) and .pvd
 * collection writers, .vtm multiblock groups, the facet surface on shared
 * points. Atomic: written to a temporary name, then renamed. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ldpmp/vtk.h"

int ldpmp_vtk_cell_size(int cell_type) {
  switch (cell_type) {
  case LDPMP_VTK_VERTEX:
    return 1;
  case LDPMP_VTK_LINE:
    return 2;
  case LDPMP_VTK_TRIANGLE:
    return 3;
  case LDPMP_VTK_TETRA:
    return 4;
  default:
    return 0;
  }
}

static size_t type_size(ldpmp_vtk_type t) {
  switch (t) {
  case LDPMP_VTK_FLOAT64:
  case LDPMP_VTK_INT64:
  case LDPMP_VTK_SIZE:
    return 8;
  case LDPMP_VTK_INT32:
    return 4;
  case LDPMP_VTK_UINT8:
    return 1;
  }
  return 0;
}

static const char *type_name(ldpmp_vtk_type t) {
  switch (t) {
  case LDPMP_VTK_FLOAT64:
    return "Float64";
  case LDPMP_VTK_INT64:
  case LDPMP_VTK_SIZE:
    return "Int64";
  case LDPMP_VTK_INT32:
    return "Int32";
  case LDPMP_VTK_UINT8:
    return "UInt8";
  }
  return "?";
}

static int little_endian(void) {
  const uint16_t one = 1;
  unsigned char c;
  memcpy(&c, &one, 1);
  return c == 1;
}

/* xml-escape a name into buf */
static const char *xml_name(const char *s, char *buf, size_t size) {
  size_t n = 0;
  for (; *s && n + 7 < size; s++) {
    const char *r = NULL;
    switch (*s) {
    case '&':
      r = "&amp;";
      break;
    case '<':
      r = "&lt;";
      break;
    case '>':
      r = "&gt;";
      break;
    case '"':
      r = "&quot;";
      break;
    default:
      buf[n++] = *s;
      continue;
    }
    size_t l = strlen(r);
    memcpy(buf + n, r, l);
    n += l;
  }
  buf[n] = '\0';
  return buf;
}

typedef struct {
  FILE *f;
  int failed;
} out_file;

static void wr(out_file *o, const void *p, size_t n) {
  if (!o->failed && n && fwrite(p, 1, n, o->f) != n) {
    o->failed = 1;
  }
}

static void wr_header(out_file *o, uint64_t nbytes) { wr(o, &nbytes, 8); }

static int check_arrays(const ldpmp_vtk_array *a, size_t n, const char *what) {
  for (size_t k = 0; k < n; k++) {
    if (!a[k].name || !a[k].data || a[k].components < 1 ||
        type_size(a[k].type) == 0) {
      return LDPMP_ERROR(LDPMP_EINVAL,
                         "vtk: %s array %zu (%s) has no name, no data, a bad "
                         "type or < 1 component",
                         what, k, a[k].name ? a[k].name : "(null)");
    }
  }
  return LDPMP_SUCCESS;
}

/* write an array's payload, converting size_t to int64 */
static void wr_array(out_file *o, const ldpmp_vtk_array *a, size_t count) {
  size_t n = count * (size_t)a->components;
  size_t es = type_size(a->type);
  wr_header(o, (uint64_t)(n * es));
  if (a->type == LDPMP_VTK_SIZE) {
    int64_t buf[1024];
    const size_t *s = a->data;
    for (size_t i = 0; i < n; i += 1024) {
      size_t m = n - i < 1024 ? n - i : 1024;
      for (size_t j = 0; j < m; j++) {
        buf[j] = (int64_t)s[i + j];
      }
      wr(o, buf, m * 8);
    }
  } else {
    wr(o, a->data, n * es);
  }
}

static void data_array_tag(FILE *f, const ldpmp_vtk_array *a,
                           uint64_t offset) {
  char nm[512];
  fprintf(f,
          "        <DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" "
          "format=\"appended\" offset=\"%llu\"/>\n",
          type_name(a->type), xml_name(a->name, nm, sizeof nm), a->components,
          (unsigned long long)offset);
}

static int finish_atomic(FILE *f, int failed, const char *tmp,
                         const char *path) {
  if (fflush(f) != 0) {
    failed = 1;
  }
  if (fclose(f) != 0) {
    failed = 1;
  }
  if (failed) {
    int e = errno;
    remove(tmp);
    return LDPMP_ERROR(LDPMP_EIO, "vtk: cannot write '%s': %s", path,
                       strerror(e));
  }
  if (rename(tmp, path) != 0) {
    int e = errno;
    remove(tmp);
    return LDPMP_ERROR(LDPMP_EIO, "vtk: cannot rename '%s' to '%s': %s", tmp,
                       path, strerror(e));
  }
  return LDPMP_SUCCESS;
}

int ldpmp_vtk_write_vtu(const char *path, const ldpmp_vtu_desc *d) {
  if (!path || !d || (d->point_count && !d->points)) {
    return LDPMP_ERROR(LDPMP_EINVAL, "vtk: NULL path, description or points");
  }
  int npc = ldpmp_vtk_cell_size(d->cell_type);
  if (npc == 0 && d->cell_count) {
    return LDPMP_ERROR(LDPMP_EINVAL, "vtk: unknown cell type %d",
                       d->cell_type);
  }
  LDPMP_CHECK(check_arrays(d->point_data, d->point_data_count, "point"));
  LDPMP_CHECK(check_arrays(d->cell_data, d->cell_data_count, "cell"));
  LDPMP_CHECK(check_arrays(d->field_data, d->field_data_count, "field"));
  if (!d->connectivity &&
      (size_t)npc * d->cell_count > d->point_count) {
    return LDPMP_ERROR(LDPMP_EINVAL,
                       "vtk: implicit connectivity needs %zu points, have %zu",
                       (size_t)npc * d->cell_count, d->point_count);
  }
  if (d->connectivity) {
    for (size_t k = 0; k < (size_t)npc * d->cell_count; k++) {
      if (d->connectivity[k] >= d->point_count) {
        return LDPMP_ERROR(LDPMP_EINVAL,
                           "vtk: cell %zu refers to point %zu of %zu",
                           k / (size_t)npc, d->connectivity[k],
                           d->point_count);
      }
    }
  }
  char tmp[4096];
  int n = snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
  if (n < 0 || (size_t)n >= sizeof tmp) {
    return LDPMP_ERROR(LDPMP_EINVAL, "vtk: path too long");
  }
  FILE *f = fopen(tmp, "wb");
  if (!f) {
    return LDPMP_ERROR(LDPMP_EIO, "vtk: cannot create '%s': %s", tmp,
                       strerror(errno));
  }
  out_file o = {f, 0};
  const size_t np = d->point_count, nc = d->cell_count;
  uint64_t off = 0;
  fprintf(f,
          "<?xml version=\"1.0\"?>\n"
          "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
          "byte_order=\"%s\" header_type=\"UInt64\">\n"
          "  <UnstructuredGrid>\n",
          little_endian() ? "LittleEndian" : "BigEndian");
  if (d->field_data_count) {
    fprintf(f, "    <FieldData>\n");
    for (size_t k = 0; k < d->field_data_count; k++) {
      const ldpmp_vtk_array *a = &d->field_data[k];
      char nm[512];
      fprintf(f,
              "      <DataArray type=\"%s\" Name=\"%s\" "
              "NumberOfComponents=\"%d\" NumberOfTuples=\"1\" "
              "format=\"appended\" offset=\"%llu\"/>\n",
              type_name(a->type), xml_name(a->name, nm, sizeof nm),
              a->components, (unsigned long long)off);
      off += 8 + (size_t)a->components * type_size(a->type);
    }
    fprintf(f, "    </FieldData>\n");
  }
  fprintf(f, "    <Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n",
          np, nc);
  fprintf(f, "      <PointData>\n");
  for (size_t k = 0; k < d->point_data_count; k++) {
    const ldpmp_vtk_array *a = &d->point_data[k];
    data_array_tag(f, a, off);
    off += 8 + np * (size_t)a->components * type_size(a->type);
  }
  fprintf(f, "      </PointData>\n      <CellData>\n");
  for (size_t k = 0; k < d->cell_data_count; k++) {
    const ldpmp_vtk_array *a = &d->cell_data[k];
    data_array_tag(f, a, off);
    off += 8 + nc * (size_t)a->components * type_size(a->type);
  }
  fprintf(f, "      </CellData>\n      <Points>\n");
  fprintf(f,
          "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" "
          "format=\"appended\" offset=\"%llu\"/>\n",
          (unsigned long long)off);
  off += 8 + 3 * np * 8;
  fprintf(f, "      </Points>\n      <Cells>\n");
  fprintf(f,
          "        <DataArray type=\"Int64\" Name=\"connectivity\" "
          "format=\"appended\" offset=\"%llu\"/>\n",
          (unsigned long long)off);
  off += 8 + (size_t)npc * nc * 8;
  fprintf(f,
          "        <DataArray type=\"Int64\" Name=\"offsets\" "
          "format=\"appended\" offset=\"%llu\"/>\n",
          (unsigned long long)off);
  off += 8 + nc * 8;
  fprintf(f,
          "        <DataArray type=\"UInt8\" Name=\"types\" "
          "format=\"appended\" offset=\"%llu\"/>\n",
          (unsigned long long)off);
  fprintf(f, "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n"
             "  <AppendedData encoding=\"raw\">\n   _");
  for (size_t k = 0; k < d->field_data_count; k++) {
    wr_array(&o, &d->field_data[k], 1);
  }
  for (size_t k = 0; k < d->point_data_count; k++) {
    wr_array(&o, &d->point_data[k], np);
  }
  for (size_t k = 0; k < d->cell_data_count; k++) {
    wr_array(&o, &d->cell_data[k], nc);
  }
  wr_header(&o, (uint64_t)(3 * np * 8));
  wr(&o, d->points, 3 * np * 8);
  {
    int64_t buf[1024];
    size_t total = (size_t)npc * nc;
    wr_header(&o, (uint64_t)(total * 8));
    for (size_t i = 0; i < total; i += 1024) {
      size_t m = total - i < 1024 ? total - i : 1024;
      for (size_t j = 0; j < m; j++) {
        buf[j] = d->connectivity ? (int64_t)d->connectivity[i + j]
                                 : (int64_t)(i + j);
      }
      wr(&o, buf, m * 8);
    }
    wr_header(&o, (uint64_t)(nc * 8));
    for (size_t i = 0; i < nc; i += 1024) {
      size_t m = nc - i < 1024 ? nc - i : 1024;
      for (size_t j = 0; j < m; j++) {
        buf[j] = (int64_t)((i + j + 1) * (size_t)npc);
      }
      wr(&o, buf, m * 8);
    }
    unsigned char tb[1024];
    memset(tb, (unsigned char)d->cell_type, sizeof tb);
    wr_header(&o, (uint64_t)nc);
    for (size_t i = 0; i < nc; i += 1024) {
      size_t m = nc - i < 1024 ? nc - i : 1024;
      wr(&o, tb, m);
    }
  }
  fprintf(f, "\n  </AppendedData>\n</VTKFile>\n");
  if (ferror(f)) {
    o.failed = 1;
  }
  return finish_atomic(f, o.failed, tmp, path);
}

/* ------------------------------------------------------------------ pvd */

typedef struct {
  double time;
  int part;
  char *file;
} pvd_entry;

struct ldpmp_pvd {
  char *path;
  pvd_entry *e;
  size_t n, cap;
};

static char *dup_str(const char *s) {
  size_t l = strlen(s) + 1;
  char *r = malloc(l);
  if (r) {
    memcpy(r, s, l);
  }
  return r;
}

int ldpmp_pvd_create(const char *path, ldpmp_pvd **out) {
  if (!path || !out) {
    return LDPMP_ERROR(LDPMP_EINVAL, "pvd: NULL path or out");
  }
  *out = NULL;
  ldpmp_pvd *p = calloc(1, sizeof *p);
  if (!p || !(p->path = dup_str(path))) {
    free(p);
    return LDPMP_ERROR(LDPMP_ENOMEM, "pvd: out of memory");
  }
  *out = p;
  return LDPMP_SUCCESS;
}

int ldpmp_pvd_add(ldpmp_pvd *p, double time, int part, const char *file) {
  if (!p || !file) {
    return LDPMP_ERROR(LDPMP_EINVAL, "pvd: NULL collection or file");
  }
  if (p->n == p->cap) {
    size_t nc = p->cap ? 2 * p->cap : 16;
    pvd_entry *ne = realloc(p->e, nc * sizeof *ne);
    if (!ne) {
      return LDPMP_ERROR(LDPMP_ENOMEM, "pvd: out of memory");
    }
    p->e = ne;
    p->cap = nc;
  }
  char *fcopy = dup_str(file);
  if (!fcopy) {
    return LDPMP_ERROR(LDPMP_ENOMEM, "pvd: out of memory");
  }
  p->e[p->n].time = time;
  p->e[p->n].part = part;
  p->e[p->n].file = fcopy;
  p->n++;
  char tmp[4096];
  int n = snprintf(tmp, sizeof tmp, "%s.tmp.%ld", p->path, (long)getpid());
  if (n < 0 || (size_t)n >= sizeof tmp) {
    return LDPMP_ERROR(LDPMP_EINVAL, "pvd: path too long");
  }
  FILE *f = fopen(tmp, "w");
  if (!f) {
    return LDPMP_ERROR(LDPMP_EIO, "pvd: cannot create '%s': %s", tmp,
                       strerror(errno));
  }
  fprintf(f,
          "<?xml version=\"1.0\"?>\n"
          "<VTKFile type=\"Collection\" version=\"0.1\" "
          "byte_order=\"%s\">\n  <Collection>\n",
          little_endian() ? "LittleEndian" : "BigEndian");
  for (size_t k = 0; k < p->n; k++) {
    char nm[4096];
    fprintf(f,
            "    <DataSet timestep=\"%.17g\" group=\"\" part=\"%d\" "
            "file=\"%s\"/>\n",
            p->e[k].time, p->e[k].part,
            xml_name(p->e[k].file, nm, sizeof nm));
  }
  fprintf(f, "  </Collection>\n</VTKFile>\n");
  return finish_atomic(f, ferror(f) != 0, tmp, p->path);
}

void ldpmp_pvd_destroy(ldpmp_pvd **p) {
  if (!p || !*p) {
    return;
  }
  for (size_t k = 0; k < (*p)->n; k++) {
    free((*p)->e[k].file);
  }
  free((*p)->e);
  free((*p)->path);
  free(*p);
  *p = NULL;
}

/* ------------------------------------------------------------------ vtm */

int ldpmp_vtk_write_vtm(const char *path, const char *const *names,
                        const char *const *files, size_t count) {
  if (!path || (count && (!names || !files))) {
    return LDPMP_ERROR(LDPMP_EINVAL, "vtk: NULL path or block list");
  }
  char tmp[4096];
  int n = snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
  if (n < 0 || (size_t)n >= sizeof tmp) {
    return LDPMP_ERROR(LDPMP_EINVAL, "vtk: path too long");
  }
  FILE *f = fopen(tmp, "w");
  if (!f) {
    return LDPMP_ERROR(LDPMP_EIO, "vtk: cannot create '%s': %s", tmp,
                       strerror(errno));
  }
  fprintf(f, "<?xml version=\"1.0\"?>\n"
             "<VTKFile type=\"vtkMultiBlockDataSet\" version=\"1.0\">\n"
             "  <vtkMultiBlockDataSet>\n");
  for (size_t k = 0; k < count; k++) {
    char nm[512], fl[2048];
    fprintf(f, "    <DataSet index=\"%zu\" name=\"%s\" file=\"%s\"/>\n", k,
            xml_name(names[k], nm, sizeof nm),
            xml_name(files[k], fl, sizeof fl));
  }
  fprintf(f, "  </vtkMultiBlockDataSet>\n</VTKFile>\n");
  return finish_atomic(f, ferror(f) != 0, tmp, path);
}

/* ------------------------------------------------ shared-point facets */

typedef struct {
  int64_t q[3];
  size_t corner;
} corner_key;

static int cmp_corner(const void *a, const void *b) {
  const corner_key *x = a, *y = b;
  for (int c = 0; c < 3; c++) {
    if (x->q[c] != y->q[c]) {
      return x->q[c] < y->q[c] ? -1 : 1;
    }
  }
  return x->corner < y->corner ? -1 : (x->corner > y->corner);
}

static int same_point(const corner_key *a, const corner_key *b) {
  return a->q[0] == b->q[0] && a->q[1] == b->q[1] && a->q[2] == b->q[2];
}

void ldpmp_facet_surface_destroy(ldpmp_facet_surface **s) {
  if (s && *s) {
    free((*s)->points);
    free((*s)->triangles);
    free((*s)->corner_start);
    free((*s)->corner_facet);
    free(*s);
    *s = NULL;
  }
}

int ldpmp_facet_surface_create(const ldpmp_mesh *m, double tol,
                               ldpmp_facet_surface **out) {
  if (!m || !out) {
    return LDPMP_ERROR(LDPMP_EINVAL, "facet surface: NULL argument");
  }
  size_t nf = m->facet_count, nc = 3 * nf;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (size_t k = 0; k < nc; k++) {
    for (int c = 0; c < 3; c++) {
      double x = m->facet_vertices[3 * k + c];
      if (k == 0 || x < lo[c]) {
        lo[c] = x;
      }
      if (k == 0 || x > hi[c]) {
        hi[c] = x;
      }
    }
  }
  if (!(tol > 0)) {
    double ext = 0;
    for (int c = 0; c < 3; c++) {
      ext = fmax(ext, hi[c] - lo[c]);
    }
    tol = 1e-9 * (ext > 0 ? ext : 1.0);
  }
  ldpmp_facet_surface *s = calloc(1, sizeof *s);
  corner_key *key = malloc((nc ? nc : 1) * sizeof *key);
  if (s) {
    s->facet_count = nf;
    s->triangles = malloc((nc ? nc : 1) * sizeof *s->triangles);
    s->corner_facet = malloc((nc ? nc : 1) * sizeof *s->corner_facet);
    s->points = malloc((nc ? 3 * nc : 1) * sizeof *s->points);
    s->corner_start = malloc((nc + 1) * sizeof *s->corner_start);
  }
  if (!s || !key || !s->triangles || !s->corner_facet || !s->points ||
      !s->corner_start) {
    free(key);
    ldpmp_facet_surface_destroy(&s);
    return LDPMP_ERROR(LDPMP_ENOMEM, "facet surface: out of memory");
  }
  for (size_t k = 0; k < nc; k++) {
    for (int c = 0; c < 3; c++) {
      key[k].q[c] =
          (int64_t)llround((m->facet_vertices[3 * k + c] - lo[c]) / tol);
    }
    key[k].corner = k;
  }
  qsort(key, nc, sizeof *key, cmp_corner);
  size_t np = 0;
  for (size_t r = 0; r < nc; r++) {
    if (r == 0 || !same_point(&key[r], &key[r - 1])) {
      memcpy(&s->points[3 * np], &m->facet_vertices[3 * key[r].corner],
             3 * sizeof(double));
      s->corner_start[np] = r;
      np++;
    }
    s->triangles[key[r].corner] = np - 1;
    s->corner_facet[r] = key[r].corner / 3;
  }
  s->corner_start[np] = nc;
  s->point_count = np;
  free(key);
  *out = s;
  return LDPMP_SUCCESS;
}

void ldpmp_facet_surface_displacement(const ldpmp_facet_surface *s,
                                      const ldpmp_mesh *m, const double *u,
                                      double *disp) {
  for (size_t p = 0; p < s->point_count; p++) {
    const double *x = &s->points[3 * p];
    double acc[3] = {0, 0, 0};
    size_t a = s->corner_start[p], b = s->corner_start[p + 1];
    for (size_t r = a; r < b; r++) {
      size_t k = s->corner_facet[r];
      for (int side = 0; side < 2; side++) {
        size_t i = m->facet_nodes[2 * k + side];
        const double *ui = &u[6 * i], *th = &u[6 * i + 3];
        double d[3] = {x[0] - m->node_x[3 * i], x[1] - m->node_x[3 * i + 1],
                       x[2] - m->node_x[3 * i + 2]};
        acc[0] += ui[0] + th[1] * d[2] - th[2] * d[1];
        acc[1] += ui[1] + th[2] * d[0] - th[0] * d[2];
        acc[2] += ui[2] + th[0] * d[1] - th[1] * d[0];
      }
    }
    double w = b > a ? 0.5 / (double)(b - a) : 0.0;
    for (int c = 0; c < 3; c++) {
      disp[3 * p + c] = w * acc[c];
    }
  }
}
