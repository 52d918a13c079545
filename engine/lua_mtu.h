/* Lua binding of the muscle layer (mtu, geometry, spring, umberger): the host
 * puts the table pushed by nms_open_mtu() at nms.mtu. The two helpers are
 * exported so the engine can read muscle names and parameter overrides from
 * scene tables with the same checks and messages. */
#ifndef NMS_LUA_MTU_H
#define NMS_LUA_MTU_H

#include <lua.h>

#include "fields.h"
#include "mtu.h"
#include "spring.h"

/* Pushes a new table of functions (like a luaopen_ function); returns 1.
 *   params(name)            -> {F_max, l_opt, v_max, l_slack, tau, w, c, N, K,
 *                               eps_ref, eps_pe, eps_be, v_clamp, substeps,
 *                               fv_inverse = "geyer"|"song",
 *                               pe_mode = "scaled"|"subtracted", l0,
 *                               geometry = {{joint, law, r0, phi_max_deg
 *                               (cos law only), phi_ref_deg, rho, sign}, ...},
 *                               pct_ft, mass}
 *   eval(name, {act=, lce=, lmtu=, [MTU overrides]})
 *                           -> {F, vce, fl, fv, fse, fpe, fbe, Fce} (N, m/s)
 *   length(name, {ankle=deg, knee=deg, hip=deg}) -> l_mtu [m] (only the
 *                               joints the muscle spans are required)
 *   lever(name, joint, deg) -> r [m], sign (0, 0 if the joint is not spanned);
 *                               joint = "ankle"|"knee"|"hip"
 *   energy(name, {u=, a=, lce=, vce=, Fce=, fl=, [pct_ft=, negative_work=
 *                 (boolean), basal_floor=, sigma=, rho=, s_aerobic=, vmax_ft=,
 *                 vmax_st_ratio=, MTU overrides]}) -> {am, sl, work, total} [W]
 *   spring_force(k, l0, lmtu) -> N (k in N/m, lengths in m)
 *   cable_force({k=, joints={{joint=, r=, theta0_deg=}, ...}},
 *               {ankle=deg, knee=deg, hip=deg}) -> F [N], {ankle=, knee=, hip=}
 *                               joint torques [N m]
 * Unknown muscle names raise an error listing the valid names. */
int nms_open_mtu(lua_State *L);

/* Checks that argument idx is a muscle group name ("SOL", ..., "HFL") and
 * returns its nmm_muscle index; raises an argument error naming the bad name
 * and listing the valid ones otherwise. */
int nms_lua_check_muscle(lua_State *L, int idx);

/* Reads optional MTU parameter overrides from the table at table_idx into *p
 * (which the caller has filled with defaults): the numeric fields of
 * nmm_mtu_params by name, fv_inverse ("geyer"|"song"), pe_mode
 * ("scaled"|"subtracted") and substeps (integer 1..1000). Absent fields are left
 * alone; other keys are ignored. Raises a Lua error naming the field on a wrong
 * type, a NaN/Inf, or a value out of range: F_max, l_opt, l_slack, v_max, tau,
 * w, K, eps_ref, eps_pe, eps_be > 0; 0 < c < 1; N > 1; v_clamp >= 1. Leaves
 * the stack as it found it. */
void nms_lua_read_mtu_params(lua_State *L, int table_idx, nmm_mtu_params *p);
/* the same, errors naming the fields under `path` ("muscles.SOL"): the rows of
 * nms_mtu_fields(), read by the field reader (engine/sys/fields.h); no key check */
void nms_lua_read_mtu_params_at(lua_State *L, int table_idx, const char *path, nmm_mtu_params *p);

/* A cable spring table {name, leg = "l"|"r", k = N/m, joints = {{joint =
 * "ankle"|"knee"|"hip", r = m, theta0_deg = deg}, ...}}: the one reader for
 * nms.mtu.cable_force and actuation.cables (name defaults to "cable", leg to
 * -1 when absent; name points into the Lua table). */
typedef struct nms_lua_cable {
  const char *name;
  int leg;
  nmm_cable c;
} nms_lua_cable;
void nms_lua_read_cable(lua_State *L, int idx, const char *path, nms_lua_cable *out);

/* the field tables (docs, nms.fields) */
const nms_field *nms_mtu_fields(void);
const nms_field *nms_umberger_fields(void);
const nms_field *nms_cable_fields(void);
const nms_field *nms_cable_joint_fields(void);

#endif
