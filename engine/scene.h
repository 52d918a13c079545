/* Scene tables (Lua) -> nms_model. Every field is checked for type, range
 * and unit; an error names the scene file and the field, e.g.
 * "scenes/human.lua: segments[2].mass: must be a number > 0 (got -1)". */
#ifndef NMS_SCENE_H
#define NMS_SCENE_H

#include <lua.h>

#include "model.h"

/* Reads the scene table at stack index idx into m. `source` names the file
 * for messages. Raises a Lua error on bad input (call under lua_pcall). */
void nms_scene_read(lua_State *L, int idx, const char *source, nms_model *m);

/* Checked field readers shared by the other table parsers (actuation,
 * gains). `path` is the field's full name for messages. */
double nms_field_number(lua_State *L, int tidx, const char *key, const char *path, double def,
                        double lo, double hi, int required);
int nms_field_bool(lua_State *L, int tidx, const char *key, const char *path, int def);
const char *nms_field_string(lua_State *L, int tidx, const char *key, const char *path,
                             const char *def);
/* Every string key of table t must be in `allowed` (NULL-terminated): a typo
 * is an error naming the field and the valid ones. */
void nms_check_keys(lua_State *L, int t, const char *path, const char *const allowed[]);
/* Raises "<source>: <path>: <message>". */
int nms_scene_error(lua_State *L, const char *path, const char *fmt, ...);
/* The scene file being read, for messages (set by nms_scene_read). */
void nms_scene_set_source(lua_State *L, const char *source);

#endif
