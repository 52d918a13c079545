/* Scene tables (Lua) -> nms_model. Every field is checked for type, range
 * and unit by the field reader (fields.h); an error names the scene file and
 * the field, e.g.
 * "scenes/human.lua: segments[2].mass: must be a number in [1e-06, 1e+06] kg (got -1)". */
#ifndef NMS_SCENE_H
#define NMS_SCENE_H

#include <lua.h>

#include "fields.h"
#include "model.h"

/* Reads the scene table at stack index idx into m. `source` names the file
 * for messages. Raises a Lua error on bad input (call under lua_pcall). */
void nms_scene_read(lua_State *L, int idx, const char *source, nms_model *m);

/* A joint of m by name, the one resolver for every table that names a joint
 * (initial.joints_deg, actuation servos): the index, or an error at `path`
 * listing the joints. _ref reads the name from field key of the table at tidx. */
int nms_scene_joint_index(lua_State *L, const nms_model *m, const char *name, const char *path);
int nms_scene_joint_ref(lua_State *L, const nms_model *m, int tidx, const char *key, const char *path);

/* The scene's field tables (docs and nms.fields). */
const nms_field *nms_scene_fields(void);
const nms_field *nms_segment_fields(void);
const nms_field *nms_joint_fields(void);
const nms_field *nms_sheet_fields(void);
const nms_field *nms_contact_fields(void);
const nms_field *nms_ground_fields(void);
const nms_field *nms_limits_fields(void);
const nms_field *nms_fall_fields(void);
const nms_field *nms_initial_fields(void);
const nms_field *nms_numerics_fields(void);
const nms_field *nms_adaptive_fields(void);

/* The file being read, for messages (set by nms_scene_read; the same as
 * nms_field_set_source). */
void nms_scene_set_source(lua_State *L, const char *source);

#endif
