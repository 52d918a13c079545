/* The field tables of an actuation config (nms.actuation.new, the scene's
 * `actuation`), for the docs and nms.fields; read in lua_actuation.c. */
#ifndef NMS_LUA_ACTUATION_H
#define NMS_LUA_ACTUATION_H

#include "fields.h"

const nms_field *nms_actuation_fields(void);     /* the config's top level */
const nms_field *nms_muscle_cfg_fields(void);    /* muscles.<NAME> (plus nms_mtu_fields) */
const nms_field *nms_muscle_scale_fields(void);  /* muscles.<NAME>.scale */
const nms_field *nms_servo_fields(void);         /* servos[i] */
const nms_field *nms_cpg_fields(void);           /* cpg */
const nms_field *nms_cpg_output_fields(void);    /* cpg.outputs[i] */

#endif
