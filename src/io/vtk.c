/* ldpmp io: VTK XML UnstructuredGrid (.vtu, appended raw binary) and .pvd
 * collection writers. Atomic: written to a temporary name, then renamed. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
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
          "  <UnstructuredGrid>\n"
          "    <Piece NumberOfPoints=\"%zu\" NumberOfCells=\"%zu\">\n",
          little_endian() ? "LittleEndian" : "BigEndian", np, nc);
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
