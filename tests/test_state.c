/* Tests of the state's field list (engine/state.c, state.h): it names every
 * top-level field of nms_snapshot in memory order, so the bytes it leaves
 * out are alignment padding only (under 8 bytes between two fields): a field
 * added to the state without a row leaves a gap, and the checker below sees
 * it (the last test removes a row and expects the failure). */
#include <string.h>

#include "state.h"
#include "test.h"

/* 0 when the rows tile [0, total) in order with gaps below 8 bytes; else
 * the index of the first row after a bad gap or overlap (n: the end) */
static int tiles(const nms_state_field *f, int n, size_t total) {
  size_t end = 0;
  for (int i = 0; i < n; i++) {
    if (f[i].offset < end || f[i].offset - end >= 8 || f[i].size == 0) return i + 1;
    end = f[i].offset + f[i].size;
  }
  return end <= total && total - end < 8 ? 0 : n + 1;
}

static int count(void) {
  int n = 0;
  while (nms_state_fields[n].name) n++;
  return n;
}

NMT_TEST(state_fields_cover_the_snapshot) {
  int n = count();
  /* 12 of nms_state, 18 of its act, the bodies, the perturbation block, the
   * variable step's controller */
  CHECK(n == 33);
  CHECK(tiles(nms_state_fields, n, sizeof(nms_snapshot)) == 0);
  CHECK(nms_state_fields[0].offset == 0 && !strcmp(nms_state_fields[0].name, "state.step"));
  CHECK(!strcmp(nms_state_fields[n - 2].name, "perturb") && !strcmp(nms_state_fields[n - 1].name, "adapt"));
  /* the hash reads the snapshot up to the perturbation block while it is
   * unused, and the controller only under numerics.adaptive */
  CHECK(nms_state_fields[n - 2].offset == offsetof(nms_snapshot, perturb));
  CHECK(nms_state_fields[n - 1].offset == offsetof(nms_snapshot, adapt));
  for (int i = 0; i < n; i++) CHECK(nms_state_fields[i].part >= 0 && nms_state_fields[i].part < NMS_PART_COUNT);
}

NMT_TEST(state_fields_parts_and_sizes) {
  size_t part[NMS_PART_COUNT] = {0}, all = 0;
  for (int i = 0; nms_state_fields[i].name; i++) {
    part[nms_state_fields[i].part] += nms_state_fields[i].size;
    all += nms_state_fields[i].size;
  }
  CHECK(part[NMS_PART_TIME] == sizeof(int64_t));
  /* the padding is what the rows leave out: under 8 bytes a row */
  CHECK(all <= sizeof(nms_snapshot) && sizeof(nms_snapshot) - all < 8 * 32);
  /* the reflexes' 24 delay lines are their heads here (the samples are the
   * snapshot's tail, sized by the model): 24 x 8 bytes and the filters and
   * flags */
  CHECK(sizeof(nmn_delay) == 8);
  /* 192 of heads, load_filt 16, stance and dsup 16, prev_ds 4 (+ 4 of
   * padding), theta_to 16, steps 8 */
  CHECK(sizeof(nmn_reflex) == 24 * sizeof(nmn_delay) + 16 + 16 + 8 + 16 + 8);
  CHECK(part[NMS_PART_PHYSICS] > sizeof(nmn_reflex));
  CHECK(part[NMS_PART_WARM] == sizeof(nmm_mtu_eval) * 2 * NMM_MUSCLE_COUNT);
  CHECK(!strcmp(nms_state_part_names[NMS_PART_CACHE], "cache") && nms_state_part_names[NMS_PART_COUNT] == NULL);
}

NMT_TEST(state_fields_checker_sees_a_missing_row) {
  int n = count();
  static nms_state_field f[64];
  /* without act.force (2 x 7 doubles, 112 bytes) a gap opens before act.metab */
  int k = 0, removed = -1;
  for (int i = 0; i < n; i++) {
    if (!strcmp(nms_state_fields[i].name, "act.force")) {
      removed = k;
      continue;
    }
    f[k++] = nms_state_fields[i];
  }
  CHECK(removed > 0 && k == n - 1);
  CHECK(tiles(f, k, sizeof(nms_snapshot)) == removed + 1);
  /* and without the last row the end is short */
  CHECK(tiles(nms_state_fields, n - 1, sizeof(nms_snapshot)) == n);
}
