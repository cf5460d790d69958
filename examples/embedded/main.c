/* A C99 program that links only the hjtab runtime: opens a table with a CLOUD section and flies
 * a closed loop with the AS-MPC step. The plant is the planar integrator x' = s (cos h, sin h)
 * of `hjtab sample` tables; a vehicle would read its sensors here instead.
 * usage: embedded_asmpc TABLE.hjt X Y [MAX_STEPS] */
#include <hjtab/hjtab.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int main(int argc, char** argv) {
  hjt_status status;
  hjt_table* table;
  hjt_controller* ctrl;
  hjt_controller_options options;
  hjt_cloud_info cloud;
  double x[2], elapsed = 0.0, value = 0.0;
  int step, max_steps = argc > 4 ? atoi(argv[4]) : 1000;
  if (argc < 4) {
    fprintf(stderr, "usage: %s TABLE.hjt X Y [MAX_STEPS]\n", argv[0]);
    return 2;
  }
  table = hjt_open(argv[1], &status);
  if (!table) {
    fprintf(stderr, "%s: %s\n", argv[1], hjt_status_message(status));
    return 1;
  }
  hjt_controller_default_options(&options);
  ctrl = hjt_controller_create(table, &options, &status); /* all memory is taken here */
  if (!ctrl) {
    fprintf(stderr, "%s: no usable cloud: %s\n", argv[1], hjt_status_message(status));
    hjt_close(table);
    return 1;
  }
  status = hjt_controller_cloud(ctrl, &cloud);
  if (status != HJT_OK || cloud.state_dim != 2) {
    /* The controller exists here: a status of "ok" with the wrong cloud is no reason to print. */
    if (status != HJT_OK)
      fprintf(stderr, "%s: %s\n", argv[1], hjt_status_message(status));
    else
      fprintf(stderr, "%s: the cloud has %u states, this example flies the 2-state integrator\n",
              argv[1], (unsigned)cloud.state_dim);
    hjt_controller_destroy(ctrl);
    hjt_close(table);
    return 1;
  }
  x[0] = atof(argv[2]);
  x[1] = atof(argv[3]);
  status = HJT_OK;
  for (step = 0; step < max_steps; ++step) {
    hjt_asmpc_out out;
    status = hjt_controller_value(ctrl, x, &value);
    if (status < 0) break;
    if (value <= 1e-9) break; /* inside the target */
    status = hjt_asmpc_step(ctrl, x, &out);
    if (status < 0) break;
    x[0] += out.control[0] * cos(out.control[1]) * cloud.horizon;
    x[1] += out.control[0] * sin(out.control[1]) * cloud.horizon;
    elapsed += cloud.horizon;
  }
  hjt_controller_destroy(ctrl);
  hjt_close(table);
  if (status < 0) { /* a refused state: say why instead of a trajectory */
    fprintf(stderr, "step %d at (%g, %g): %s\n", step, x[0], x[1], hjt_status_message(status));
    return 1;
  }
  printf("reached %d steps %d time %.3f final %.6f %.6f\n", value <= 1e-9, step, elapsed, x[0],
         x[1]);
  return value <= 1e-9 ? 0 : 3;
}
