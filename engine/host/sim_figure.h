/* The glue above the sim and render (neither knows the other): the sim's
 * current pose as a GL-free figure, and its Lua faces, sim:figure() and
 * nms.render.snapshot. */
#ifndef NMS_HOST_SIM_FIGURE_H
#define NMS_HOST_SIM_FIGURE_H

#include <lua.h>

#include "figure.h"
#include "sim.h"

/* The current pose as a figure (render/figure.h): segments, joints,
 * schematic muscle lines, contact forces, pushes, the ground, the belt and a
 * camera on the trunk. Returns 0. */
int nms_sim_fill_figure(const nms_sim *s, nmv_figure *fig);

/* Adds snapshot(sim, path [, opts]) to the nms.render table on top (the host
 * calls it after nms_open_render). */
void nms_lua_render_sim_functions(lua_State *L);

#endif
