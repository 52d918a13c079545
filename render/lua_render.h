/* Lua bindings of render/: nms.render (see lua_render.c for the functions). */
#ifndef NMS_RENDER_LUA_RENDER_H
#define NMS_RENDER_LUA_RENDER_H

#include <lua.h>

#include "fields.h"
#include "figure.h"

/* Pushes the nms.render table. The EGL context is opened lazily on first use,
 * kept in the registry and closed when the Lua state is closed (__gc). */
int nms_open_render(lua_State *L);

/* the render options' field table (docs, nms.fields) */
const nms_field *nms_render_opts_fields(void);

/* Reads the figure table at stack index idx (format documented at the top of
 * figure.h) into *fig, after nmv_figure_clear. Bad data raises a Lua error
 * that names the field (e.g. "figure.segments[2].a: expected {x, y}"); lists
 * longer than the fixed capacity are cut. Returns 0. Leaves the stack as it
 * found it. */
int nmv_figure_from_lua(lua_State *L, int idx, nmv_figure *fig);

#endif
