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
/* Pushes fig as a figure table (what sim:figure() returns); the one writer of
 * the format, as nmv_figure_from_lua is its one reader. */
void nmv_figure_to_lua(lua_State *L, const nmv_figure *fig);

/* Renders fig (after the options table at stack index opts_idx, none or nil:
 * 640 x 480) as nms.render.figure_png does, writes path and pushes path and
 * the pixels' hash; returns 2. fig is the caller's and may be changed (its
 * title, by opts.title). For bindings whose figure comes from elsewhere
 * (nms.render.snapshot: the sim's). */
int nms_render_figure_png(lua_State *L, nmv_figure *fig, const char *path, int opts_idx);

#endif
