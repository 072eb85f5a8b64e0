/* ldpmp core: small vector and matrix helpers. */
#include <math.h>

#include "ldpmp/core.h"

double ldpmp_vec3_norm(const double a[3]) { return sqrt(ldpmp_vec3_dot(a, a)); }

double ldpmp_vec3_normalize(double a[3]) {
  double n = ldpmp_vec3_norm(a);
  if (n > 0) {
    a[0] /= n;
    a[1] /= n;
    a[2] /= n;
  }
  return n;
}

void ldpmp_vec3_frame(const double n[3], double m[3], double l[3]) {
  /* Pick the coordinate axis least aligned with n, project it out. */
  double ax[3] = {0.0, 0.0, 0.0};
  int k = 0;
  if (fabs(n[1]) < fabs(n[k])) {
    k = 1;
  }
  if (fabs(n[2]) < fabs(n[k])) {
    k = 2;
  }
  ax[k] = 1.0;
  double d = ldpmp_vec3_dot(ax, n);
  for (int i = 0; i < 3; i++) {
    m[i] = ax[i] - d * n[i];
  }
  ldpmp_vec3_normalize(m);
  ldpmp_vec3_cross(n, m, l);
}

double ldpmp_mat3_det(const double a[9]) {
  return a[0] * (a[4] * a[8] - a[5] * a[7]) -
         a[1] * (a[3] * a[8] - a[5] * a[6]) +
         a[2] * (a[3] * a[7] - a[4] * a[6]);
}
