/* Plain-data state of the actuation layer (muscles, springs, reflexes,
 * servos, CPG), embedded in nms_state so that save, restore and hash see
 * it: everything a step or a script changes (set_stim too), no constant.
 * The constants live in nms_actuation (engine/actuation.h). */
#ifndef NMS_ACT_STATE_H
#define NMS_ACT_STATE_H

#include "cpg.h"
#include "mtu.h"
#include "reflex.h"

typedef struct nms_act_state {
  nmm_mtu_state mtu[2][NMM_MUSCLE_COUNT];   /* activation, l_ce (Hill MTUs) */
  nmm_mtu_eval ev[2][NMM_MUSCLE_COUNT];     /* last evaluation (forces, v_ce) */
  double stim[2][NMM_MUSCLE_COUNT];         /* stimulation used at the last step */
  double lmtu[2][NMM_MUSCLE_COUNT];         /* m */
  double force[2][NMM_MUSCLE_COUNT];        /* N: MTU tendon force or spring force */
  double metab[2][NMM_MUSCLE_COUNT];        /* W */
  int spring_on[2][NMM_MUSCLE_COUNT];       /* a replacing spring is engaged */
  int replaced[2][NMM_MUSCLE_COUNT];        /* the spring has taken over from the MTU */
  double metab_W, metab_J;                  /* whole body, W and J since the start */
  double cable_force[8];                    /* robot cable springs, N */
  double servo_target[8];                   /* rad */
  int touchdowns;                           /* heel strikes of either leg since the start */
  int was_contact[2];
  /* stimulations a script (sim:set_stim) or the scene (muscles.<NAME>.stim)
   * fixed: 1 at stim_value, 0 from the reflexes */
  int stim_fixed[2][NMM_MUSCLE_COUNT];
  double stim_value[2][NMM_MUSCLE_COUNT];
  nmn_reflex reflex;
  nmn_cpg cpg;
} nms_act_state;

#endif
