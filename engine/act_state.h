/* Plain-data state of the actuation layer (muscles, springs, reflexes,
 * CPG), embedded in nms_state. Defined by engine/actuation.c's needs. */
#ifndef NMS_ACT_STATE_H
#define NMS_ACT_STATE_H

typedef struct nms_act_state {
  double placeholder;
} nms_act_state;

#endif
