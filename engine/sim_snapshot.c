/* The snapshot: save, restore and hash of a run (state.h); the bodies' copy
 * in and out of ODE that they share with the located switches is in
 * sim_kin.c. */
#include <ode/ode.h>
#include <setjmp.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "sim.h"
#include "sim_world.h"

void nms_sim_save(const nms_sim *s, nms_snapshot *out, double *tail) {
  memset(out, 0, sizeof *out);
  out->state = s->st;
  nms_sim_save_bodies(s, out->body);
  out->perturb = s->pt;
  out->adapt = s->adapt;
  if (s->ntail) memcpy(tail, s->tail, (size_t)s->ntail * sizeof *tail);
}

int nms_sim_restore(nms_sim *s, const nms_snapshot *in, const double *tail, int ntail) {
  if (ntail != s->ntail) return -1;
  s->st = in->state;
  s->pt = in->perturb;
  s->adapt = in->adapt;
  if (ntail) memcpy(s->tail, tail, (size_t)ntail * sizeof *tail);
  s->ground = s->pt.ground_changed ? s->pt.ground : s->m.ground;
  s->ground.belt_speed = s->pt.belt_changed ? s->pt.belt_speed : s->m.ground.belt_speed;
  jmp_buf jb;
  nms_ode_jmp = &jb;
  if (setjmp(jb)) {
    /* a snapshot ODE cannot take (a non-finite pose): the run is over */
    char why[sizeof s->st.fall_reason];
    snprintf(why, sizeof why, "ODE error on restore: %.70s", nms_ode_msg);
    s->broken = 1;
    s->st.status = NMS_RUNNING;
    nms_sim_end_run(s, NMS_DIVERGED, why);
    return 0;
  }
  nms_sim_restore_bodies(s, in->body);
  nms_ode_jmp = NULL;
  nms_sim_update_kin(s);
  return 0;
}

/* the perturbation block only once used: unperturbed runs hash as if it
 * did not exist */
static int hashed(const nms_sim *s, const nms_state_field *f) {
  if (f->offset == offsetof(nms_snapshot, adapt)) return s->m.numerics.adaptive.on;
  return s->pt.used || f->offset != offsetof(nms_snapshot, perturb);
}

static uint64_t fnv(uint64_t h, const unsigned char *p, size_t n) {
  for (size_t i = 0; i < n; i++) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

/* FNV-1a of the snapshot's fields (padding left out), then of the tail */
uint64_t nms_sim_hash(const nms_sim *s) {
  static nms_snapshot snap; /* hashing is not re-entrant anyway */
  memset(&snap, 0, sizeof snap); /* the bodies past nseg */
  snap.state = s->st;
  nms_sim_save_bodies(s, snap.body);
  snap.perturb = s->pt;
  snap.adapt = s->adapt;
  const unsigned char *p = (const unsigned char *)&snap;
  uint64_t h = 1469598103934665603ull;
  for (const nms_state_field *f = nms_state_fields; f->name; f++)
    if (hashed(s, f)) h = fnv(h, p + f->offset, f->size);
  return fnv(h, (const unsigned char *)s->tail, (size_t)s->ntail * sizeof *s->tail);
}

size_t nms_sim_hashed_bytes(const nms_sim *s) {
  size_t n = (size_t)s->ntail * sizeof *s->tail;
  for (const nms_state_field *f = nms_state_fields; f->name; f++)
    if (hashed(s, f)) n += f->size;
  return n;
}
