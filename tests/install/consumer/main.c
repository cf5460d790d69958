/* A C99 program that links only the hjtab runtime: prints V(x) of situation 0 at the given state. */
#include <hjtab/hjtab.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char** argv) {
  hjt_status status;
  hjt_table* table;
  double x[8], v = 0.0;
  int k;
  if (argc < 3) return 2;
  table = hjt_open(argv[1], &status);
  if (!table) {
    fprintf(stderr, "%s\n", hjt_status_message(status));
    return 1;
  }
  for (k = 0; k < argc - 2 && k < 8; ++k) x[k] = atof(argv[k + 2]);
  status = hjt_value(table, 0, x, &v);
  if (status < 0) return 1;
  printf("%.17g\n", v);
  hjt_close(table);
  return 0;
}
