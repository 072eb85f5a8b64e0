/* ldpmp tests: replay the fuzz corpus through the fuzz entry point (TAP).
 * Run under the sanitizer build in CI, this is the no-crash/no-leak check on
 * every corpus file. */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../tap.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int main(int argc, char **argv) {
  const char *top = getenv("top_srcdir");
  char dir[4096];
  snprintf(dir, sizeof dir, "%s/tests/fuzz/corpus",
           argc > 1 ? argv[1] : (top ? top : "."));
  DIR *d = opendir(dir);
  if (!d) {
    printf("1..1\nnot ok 1 - corpus directory %s exists\n", dir);
    return 1;
  }
  struct dirent *e;
  int files = 0;
  while ((e = readdir(d)) != NULL) {
    if (e->d_name[0] == '.') {
      continue;
    }
    char path[8192];
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    FILE *f = fopen(path, "rb");
    if (!f) {
      continue;
    }
    static uint8_t buf[1 << 20];
    size_t n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    LLVMFuzzerTestOneInput(buf, n);
    files++;
  }
  closedir(d);
  tap_ok(files >= 10, "replayed %d corpus files without a crash", files);
  return tap_done();
}
