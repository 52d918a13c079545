/* Lua binding of the reflex layer: the host puts the table pushed by
 * nms_open_reflex() at nms.reflex. The helpers are exported so the engine
 * reads reflex gains from scene and script tables with the same checks and
 * messages.
 *
 * Lua API:
 *   defaults()  -> {G_SOL = 1.2, ..., hip_wiring = "paper",
 *                   load_norm = "bodyweight", delay_prefill = false}
 *                  (Table I, the nmn_gains_default set)
 *   seed_ref()  -> the same with the seed's NMS-ref gains (nmn_gains_seed_ref)
 *   info()      -> array, in table order, of {name =, default =, lo =, hi =,
 *                  unit =, doc =} (lo/hi: Table I range with our finite caps;
 *                  advisory, e.g. GA bounds, not enforced)
 *   resolve(t [, base]) -> the full gain table: t read over base
 *                  ("default" or "seed_ref", default "default"), with the
 *                  checks of nms_lua_read_gains */
#ifndef NMS_LUA_REFLEX_H
#define NMS_LUA_REFLEX_H

#include <lua.h>

#include "fields.h"
#include "reflex.h"

/* Pushes a new table of functions (like a luaopen_ function); returns 1. */
int nms_open_reflex(lua_State *L);

/* Reads the gain table at idx over *g, which the caller has filled (with
 * nmn_gains_default or nmn_gains_seed_ref): every key present replaces
 * that field; absent keys keep *g. nil/none at idx leaves *g alone.
 * Keys: the rows of nms_gain_fields() (nmn_gain_table's names, numbers;
 * hip_wiring = "paper" | "simulink", load_norm = "bodyweight" | "hat",
 * delay_prefill = boolean), read by the field reader (engine/sys/fields.h).
 * Raises "<where>: gains...: <problem>" (where: a file or context name) on a
 * non-table, a non-string key, unknown keys (all named, sorted), a
 * non-number or non-finite value, a bad option string, or a negative delay.
 * Leaves the stack as it found it. */
void nms_lua_read_gains(lua_State *L, int idx, nmn_gains *g, const char *where);

/* The gains' field table (from nmn_gain_table; docs, nms.fields). */
const nms_field *nms_gain_fields(void);

/* Pushes *g as a Lua table in the form defaults() returns. */
void nms_lua_push_gains(lua_State *L, const nmn_gains *g);

#endif
