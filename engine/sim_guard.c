/* The guard around ODE calls and the end of a run: what every stage of the
 * sim (build, step, restore) shares, below them all. */
#include <setjmp.h>
#include <stdio.h>

#include "sim_world.h"

jmp_buf *nms_ode_jmp;
char nms_ode_msg[NMS_ODE_MSG_LEN];

void nms_sim_end_run(nms_sim *s, int status, const char *why) {
  s->st.status = status;
  s->st.fall_step = s->st.step;
  snprintf(s->st.fall_reason, sizeof s->st.fall_reason, "%s", why);
}
