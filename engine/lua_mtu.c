/* Lua binding of the muscle layer: nms.mtu (see lua_mtu.h for the functions).
 *
 * Design notes
 * - Stateless: every function builds default parameters from the muscle name,
 *   applies the overrides found in its argument table and calls the pure C law,
 *   so scripts can explore the laws without an engine or a scene.
 * - Degrees only at this surface (fields named *_deg or joint-angle tables);
 *   converted to radians here, once.
 * - Field errors name the field and the allowed range (CONVENTIONS.md); a field
 *   must be a Lua number (no string coercion), finite, and in range.
 * - Stack comments show the stack after pushes and pops. */
#include "lua_mtu.h"

#include <lauxlib.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fields.h"

#include "geometry.h"
#include "spring.h"
#include "umberger.h"

#define DEG (3.14159265358979323846 / 180.0)

int nms_lua_check_muscle(lua_State *L, int idx) {
  const char *name = luaL_checkstring(L, idx);
  int m = nmm_muscle_from_name(name);
  if (m < 0) {
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    luaL_addstring(&b, "unknown muscle '");
    luaL_addstring(&b, name);
    luaL_addstring(&b, "' (valid: ");
    for (int i = 0; i < NMM_MUSCLE_COUNT; i++) {
      if (i) luaL_addstring(&b, ", ");
      luaL_addstring(&b, nmm_muscle_name((nmm_muscle)i));
    }
    luaL_addstring(&b, ")");
    luaL_pushresult(&b);
    return luaL_argerror(L, idx, lua_tostring(L, -1));
  }
  return m;
}

/* reads number field `name` of the table at absolute index t into *out;
 * returns 0 if absent (nil), 1 if read; errors on a non-number or NaN/Inf */
static int opt_number(lua_State *L, int t, const char *name, double *out) {
  if (lua_getfield(L, t, name) == LUA_TNIL) {
    lua_pop(L, 1);
    return 0;
  }
  lua_pop(L, 1);
  *out = nms_field_number(L, t, name, name, 0.0, -INFINITY, INFINITY, 0);
  return 1;
}

/* as opt_number, but the field is required */
static double req_number(lua_State *L, int t, const char *name) {
  return nms_field_number(L, t, name, name, 0.0, -INFINITY, INFINITY, 1);
}

/* ---- the MTU parameter table (nmm_mtu_params), read by nms.mtu and by the
 * engine's muscles.<NAME> entries ---- */

static const char *const FV_NAMES[] = {"geyer", "song", NULL};
static const char *const PE_NAMES[] = {"scaled", "subtracted", NULL};
static const char *const SOLVER_NAMES[] = {"bracket", "newton", NULL};

#define POS(k, u, dc) \
  {.key = #k, .type = NMS_FT_NUMBER, .offset = offsetof(nmm_mtu_params, k), .lo = 0, .hi = INFINITY, \
   .unit = u, .doc = dc, .flags = NMS_FF_LO_OPEN | NMS_FF_NO_DEFAULT, .def_doc = "per muscle"}
static const nms_field MTU_FIELDS[] = {
    POS(F_max, "N", "maximum isometric force"),
    POS(l_opt, "m", "optimal CE length"),
    POS(v_max, "l_opt/s", "maximum shortening velocity"),
    POS(l_slack, "m", "tendon slack length"),
    POS(tau, "s", "excitation-contraction time constant"),
    POS(w, "l_opt", "width of f_l"),
    {.key = "c", .type = NMS_FT_NUMBER, .offset = offsetof(nmm_mtu_params, c), .lo = 0, .hi = 1, .unit = "",
     .flags = NMS_FF_LO_OPEN | NMS_FF_HI_OPEN | NMS_FF_NO_DEFAULT, .def_doc = "0.05", .doc = "f_l at lambda = 1 +- w"},
    {.key = "N", .type = NMS_FT_NUMBER, .offset = offsetof(nmm_mtu_params, N), .lo = 1, .hi = INFINITY, .unit = "F_max",
     .flags = NMS_FF_LO_OPEN | NMS_FF_NO_DEFAULT, .def_doc = "1.5", .doc = "eccentric force enhancement"},
    POS(K, "", "curvature of f_v"),
    POS(eps_ref, "", "tendon strain at which F_se = F_max"),
    POS(eps_pe, "l_opt", "PE reference strain"),
    POS(eps_be, "l_opt", "BE reference strain"),
    {.key = "v_clamp", .type = NMS_FT_NUMBER, .offset = offsetof(nmm_mtu_params, v_clamp), .lo = 1, .hi = INFINITY,
     .unit = "v_max l_opt", .flags = NMS_FF_NO_DEFAULT, .def_doc = "1.5", .doc = "the limit of abs(v_ce) of the inverse f_v"},
    {.key = "substeps", .type = NMS_FT_INT, .offset = offsetof(nmm_mtu_params, substeps), .lo = 1, .hi = 1000,
     .flags = NMS_FF_WHOLE | NMS_FF_NO_DEFAULT, .def_doc = "1", .doc = "implicit CE sub-steps per step"},
    NMS_F_ENUM("fv_inverse", nmm_mtu_params, fv_inverse, 0, FV_NAMES, NULL, "the inverse force-velocity law"),
    NMS_F_ENUM("pe_mode", nmm_mtu_params, pe_mode, 0, PE_NAMES, NULL, "how the parallel element enters"),
    NMS_F_ENUM("solver", nmm_mtu_params, solver, 0, SOLVER_NAMES, NULL, "the backward-Euler solver of l_ce"),
    NMS_F_END};
#undef POS

const nms_field *nms_mtu_fields(void) { return MTU_FIELDS; }

void nms_lua_read_mtu_params_at(lua_State *L, int table_idx, const char *path, nmm_mtu_params *p) {
  int t = lua_absindex(L, table_idx);
  luaL_checktype(L, t, LUA_TTABLE);
  for (const nms_field *f = MTU_FIELDS; f->key; f++) nms_field_read_one(L, t, path, f, p);
  nmm_mtu_prepare(p); /* c may have changed */
}

/* nms.mtu's messages name the calling script's line */
static void source_here(lua_State *L) { nms_field_set_source_here(L, "nms.mtu"); }

void nms_lua_read_mtu_params(lua_State *L, int table_idx, nmm_mtu_params *p) {
  nms_lua_read_mtu_params_at(L, table_idx, "", p);
}

/* ---- the cable table: one reader for nms.mtu.cable_force and the engine's
 * actuation.cables ---- */

typedef struct cable_joint {
  int joint;
  double r, theta0;
} cable_joint;

static const nms_field CABLE_FIELDS[] = {
    {.key = "name", .type = NMS_FT_STRING, .offset = offsetof(nms_lua_cable, name), .def_doc = "`\"cable\"`", .doc = "its name (recorded columns)"},
    {.key = "leg", .type = NMS_FT_ENUM, .offset = offsetof(nms_lua_cable, leg), .names = nms_side_names, .flags = NMS_FF_NO_DEFAULT,
     .def_doc = "required (actuation)", .doc = "whose joints the angles are"},
    {.key = "k", .type = NMS_FT_NUMBER, .offset = offsetof(nms_lua_cable, c.k), .lo = 0, .hi = 1e9, .unit = "N/m", .flags = NMS_FF_REQUIRED, .doc = "stiffness"},
    {.key = "joints", .type = NMS_FT_TABLE, .offset = NMS_NO_OFFSET, .flags = NMS_FF_REQUIRED, .doc = "the 1 or 2 joints it spans, `{ {joint, r, theta0_deg}, ... }` (below)"},
    NMS_F_END};
static const nms_field CABLE_JOINT_FIELDS[] = {
    {.key = "joint", .type = NMS_FT_ENUM, .offset = offsetof(cable_joint, joint), .names = nms_joint_kind_names, .flags = NMS_FF_REQUIRED, .doc = "the leg joint"},
    {.key = "r", .type = NMS_FT_NUMBER, .offset = offsetof(cable_joint, r), .lo = -1, .hi = 1, .unit = "m", .flags = NMS_FF_REQUIRED, .doc = "the signed lever arm"},
    {.key = "theta0_deg", .type = NMS_FT_NUMBER, .offset = offsetof(cable_joint, theta0), .lo = -360, .hi = 360, .scale = DEG, .unit = "deg",
     .flags = NMS_FF_REQUIRED, .doc = "the joint angle at which the cable is slack"},
    NMS_F_END};

const nms_field *nms_cable_fields(void) { return CABLE_FIELDS; }
const nms_field *nms_cable_joint_fields(void) { return CABLE_JOINT_FIELDS; }

void nms_lua_read_cable(lua_State *L, int idx, const char *path, nms_lua_cable *out) {
  int t = lua_absindex(L, idx);
  memset(out, 0, sizeof *out);
  out->name = "cable";
  out->leg = -1;
  nms_fields_read(L, t, path, CABLE_FIELDS, out);
  char f[192];
  nms_field_path(f, sizeof f, path, "joints");
  lua_getfield(L, t, "joints");
  if (!lua_istable(L, -1)) nms_field_error(L, f, "must be a list of {joint=, r=, theta0_deg=}");
  int jt = lua_gettop(L);
  int nj = (int)lua_rawlen(L, jt);
  if (nj < 1 || nj > 2) nms_field_error(L, f, "a cable spans 1 or 2 joints (got %d)", nj);
  out->c.n = nj;
  for (int j = 0; j < nj; j++) {
    char g[224];
    snprintf(g, sizeof g, "%s[%d]", f, j + 1);
    lua_rawgeti(L, jt, j + 1);
    cable_joint cj = {0, 0, 0};
    nms_fields_read(L, -1, g, CABLE_JOINT_FIELDS, &cj);
    out->c.joint[j] = cj.joint;
    out->c.r[j] = cj.r;
    out->c.theta0[j] = cj.theta0;
    lua_pop(L, 1);
  }
  lua_pop(L, 1);
}

/* reads joint angles in degrees from the table at t; absent ones become NaN */
static void read_angles(lua_State *L, int t, double phi[3]) {
  luaL_checktype(L, t, LUA_TTABLE);
  for (int j = 0; j < 3; j++) {
    double deg;
    phi[j] = opt_number(L, t, nms_joint_kind_names[j], &deg) ? deg * DEG : NAN;
  }
}

/* params(name) */
static int l_params(lua_State *L) {
  nmm_muscle m = (nmm_muscle)nms_lua_check_muscle(L, 1);
  nmm_mtu_params p;
  nmm_geometry g;
  nmm_umberger_params up;
  nmm_mtu_default_params(m, &p);
  nmm_geometry_default(m, &g);
  nmm_umberger_default_params(m, &up);

  lua_createtable(L, 0, 24); /* [name, t] */
  nms_lua_setnum(L, "F_max", p.F_max);
  nms_lua_setnum(L, "l_opt", p.l_opt);
  nms_lua_setnum(L, "v_max", p.v_max);
  nms_lua_setnum(L, "l_slack", p.l_slack);
  nms_lua_setnum(L, "tau", p.tau);
  nms_lua_setnum(L, "w", p.w);
  nms_lua_setnum(L, "c", p.c);
  nms_lua_setnum(L, "N", p.N);
  nms_lua_setnum(L, "K", p.K);
  nms_lua_setnum(L, "eps_ref", p.eps_ref);
  nms_lua_setnum(L, "eps_pe", p.eps_pe);
  nms_lua_setnum(L, "eps_be", p.eps_be);
  nms_lua_setnum(L, "v_clamp", p.v_clamp);
  lua_pushinteger(L, p.substeps);
  lua_setfield(L, -2, "substeps");
  nms_lua_setstr(L, "solver", p.solver == NMM_SOLVE_NEWTON ? "newton" : "bracket");
  nms_lua_setstr(L, "fv_inverse", p.fv_inverse == NMM_FV_SONG ? "song" : "geyer");
  nms_lua_setstr(L, "pe_mode", p.pe_mode == NMM_PE_SUBTRACTED ? "subtracted" : "scaled");
  nms_lua_setnum(L, "l0", p.l_opt + p.l_slack);

  lua_createtable(L, g.n, 0); /* [name, t, geo] */
  for (int i = 0; i < g.n; i++) {
    const nmm_attach *a = &g.a[i];
    lua_createtable(L, 0, 7); /* [name, t, geo, att] */
    nms_lua_setstr(L, "joint", nms_joint_kind_names[a->joint]);
    nms_lua_setstr(L, "law", a->law == NMM_LEVER_CONST ? "const" : "cos");
    nms_lua_setnum(L, "r0", a->r0);
    if (a->law == NMM_LEVER_COS) nms_lua_setnum(L, "phi_max_deg", a->phi_max / DEG);
    nms_lua_setnum(L, "phi_ref_deg", a->phi_ref / DEG);
    nms_lua_setnum(L, "rho", a->rho);
    nms_lua_setnum(L, "sign", a->sign);
    lua_rawseti(L, -2, i + 1); /* [name, t, geo] */
  }
  lua_setfield(L, -2, "geometry"); /* [name, t] */

  nms_lua_setnum(L, "pct_ft", up.pct_ft);
  nms_lua_setnum(L, "mass", nmm_muscle_mass(p.F_max, p.l_opt, &up));
  return 1;
}

/* The arguments of eval and energy: the muscle named by argument 1 and its
 * default parameters with the overrides of the table at argument 2. */
static nmm_muscle muscle_args(lua_State *L, nmm_mtu_params *p) {
  source_here(L);
  nmm_muscle m = (nmm_muscle)nms_lua_check_muscle(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  nmm_mtu_default_params(m, p);
  nms_lua_read_mtu_params(L, 2, p);
  return m;
}

/* eval(name, {act=, lce=, lmtu=, overrides}) */
static int l_eval(lua_State *L) {
  nmm_mtu_params p;
  muscle_args(L, &p);
  double act = req_number(L, 2, "act");
  double lce = req_number(L, 2, "lce");
  double lmtu = req_number(L, 2, "lmtu");
  nmm_mtu_eval e = nmm_mtu_evaluate(&p, act, lce, lmtu);

  lua_createtable(L, 0, 8); /* [name, args, t] */
  nms_lua_setnum(L, "F", e.F);
  nms_lua_setnum(L, "vce", e.vce);
  nms_lua_setnum(L, "fl", e.fl);
  nms_lua_setnum(L, "fv", e.fv);
  nms_lua_setnum(L, "fse", e.fse);
  nms_lua_setnum(L, "fpe", e.fpe);
  nms_lua_setnum(L, "fbe", e.fbe);
  nms_lua_setnum(L, "Fce", e.Fce);
  return 1;
}

/* length(name, {ankle=, knee=, hip=}) in degrees */
static int l_length(lua_State *L) {
  source_here(L);
  nmm_muscle m = (nmm_muscle)nms_lua_check_muscle(L, 1);
  nmm_mtu_params p;
  nmm_geometry g;
  double phi[3];
  nmm_mtu_default_params(m, &p);
  nmm_geometry_default(m, &g);
  read_angles(L, 2, phi);
  for (int i = 0; i < g.n; i++)
    if (isnan(phi[g.a[i].joint]))
      return nms_field_error(L, nms_joint_kind_names[g.a[i].joint], "missing (deg): required for %s",
                             nmm_muscle_name(m));
  lua_pushnumber(L, nmm_geometry_length(&g, p.l_opt + p.l_slack, phi)); /* [name, ang, l] */
  return 1;
}

/* lever(name, joint, deg) -> r, sign */
static int l_lever(lua_State *L) {
  nmm_muscle m = (nmm_muscle)nms_lua_check_muscle(L, 1);
  int joint = luaL_checkoption(L, 2, NULL, nms_joint_kind_names);
  double phi = luaL_checknumber(L, 3) * DEG;
  nmm_geometry g;
  nmm_geometry_default(m, &g);
  for (int i = 0; i < g.n; i++) {
    if (g.a[i].joint == joint) {
      lua_pushnumber(L, nmm_geometry_lever(&g.a[i], phi)); /* [.., r] */
      lua_pushnumber(L, g.a[i].sign);                      /* [.., r, sign] */
      return 2;
    }
  }
  lua_pushnumber(L, 0.0);
  lua_pushnumber(L, 0.0);
  return 2;
}

/* the energy model's parameters (nmm_umberger_params) */
#define UPOS(k, u, dc) \
  {.key = #k, .type = NMS_FT_NUMBER, .offset = offsetof(nmm_umberger_params, k), .lo = 0, .hi = INFINITY, \
   .unit = u, .doc = dc, .flags = NMS_FF_LO_OPEN | NMS_FF_NO_DEFAULT, .def_doc = "per muscle"}
static const nms_field UMBERGER_FIELDS[] = {
    {.key = "pct_ft", .type = NMS_FT_NUMBER, .offset = offsetof(nmm_umberger_params, pct_ft), .lo = 0, .hi = 100, .unit = "%",
     .flags = NMS_FF_NO_DEFAULT, .def_doc = "per muscle", .doc = "fast-twitch fibre percentage"},
    UPOS(sigma, "Pa", "specific tension"),
    UPOS(rho, "kg/m^3", "muscle density"),
    UPOS(s_aerobic, "", "aerobic scale S (1.5; 1 anaerobic)"),
    UPOS(vmax_ft, "l_opt/s", "fast-twitch maximum shortening velocity"),
    UPOS(vmax_st_ratio, "", "v_max,ST = vmax_ft / vmax_st_ratio"),
    {.key = "basal_floor", .type = NMS_FT_NUMBER, .offset = offsetof(nmm_umberger_params, basal_floor), .lo = 0, .hi = INFINITY,
     .unit = "W/kg", .flags = NMS_FF_NO_DEFAULT, .def_doc = "1", .doc = "lower bound on the heat rate (0: none)"},
    {.key = "negative_work", .type = NMS_FT_BOOL, .offset = offsetof(nmm_umberger_params, negative_work), .flags = NMS_FF_NO_DEFAULT,
     .def_doc = "per model", .doc = "Umberger 2003 (negative CE work counted) or 2010"},
    NMS_F_END};
#undef UPOS

const nms_field *nms_umberger_fields(void) { return UMBERGER_FIELDS; }

/* energy(name, {u=, a=, lce=, vce=, Fce=, fl=, overrides}) */
static int l_energy(lua_State *L) {
  nmm_mtu_params p;
  nmm_umberger_params up;
  nmm_muscle m = muscle_args(L, &p);
  nmm_umberger_default_params(m, &up);

  /* energy-model overrides */
  for (const nms_field *f = UMBERGER_FIELDS; f->key; f++) nms_field_read_one(L, 2, "", f, &up);

  double u = req_number(L, 2, "u"), a = req_number(L, 2, "a");
  double lce = req_number(L, 2, "lce"), vce = req_number(L, 2, "vce");
  double Fce = req_number(L, 2, "Fce"), fl = req_number(L, 2, "fl");
  nmm_energy_rates r = nmm_umberger_rate(&up, &p, u, a, lce, vce, Fce, fl);

  lua_createtable(L, 0, 4); /* [name, args, t] */
  nms_lua_setnum(L, "am", r.am);
  nms_lua_setnum(L, "sl", r.sl);
  nms_lua_setnum(L, "work", r.work);
  nms_lua_setnum(L, "total", r.total);
  return 1;
}

/* spring_force(k, l0, lmtu) */
static int l_spring_force(lua_State *L) {
  double k = luaL_checknumber(L, 1), l0 = luaL_checknumber(L, 2), l = luaL_checknumber(L, 3);
  lua_pushnumber(L, nmm_linear_spring_force(k, l0, l));
  return 1;
}

/* cable_force({k=, joints={{joint=, r=, theta0_deg=}, ...}}, angles) -> F, tau */
static int l_cable_force(lua_State *L) {
  source_here(L);
  nms_lua_cable cab;
  double theta[3], tau[3] = {0.0, 0.0, 0.0};
  luaL_checktype(L, 1, LUA_TTABLE);
  nms_lua_read_cable(L, 1, "cable", &cab);
  nmm_cable c = cab.c;
  read_angles(L, 2, theta);
  for (int j = 0; j < c.n; j++)
    if (isnan(theta[c.joint[j]]))
      return nms_field_error(L, nms_joint_kind_names[c.joint[j]], "missing (deg): required by the cable");
  for (int j = 0; j < 3; j++)
    if (isnan(theta[j])) theta[j] = 0.0; /* unused by this cable */

  double F = nmm_cable_force(&c, theta);
  nmm_cable_torques(&c, theta, F, tau);
  lua_pushnumber(L, F);     /* [cable, ang, F] */
  lua_createtable(L, 0, 3); /* [cable, ang, F, tau] */
  for (int j = 0; j < 3; j++) nms_lua_setnum(L, nms_joint_kind_names[j], tau[j]);
  return 2;
}

int nms_open_mtu(lua_State *L) {
  static const luaL_Reg funcs[] = {
      {"params", l_params},           {"eval", l_eval},
      {"length", l_length},           {"lever", l_lever},
      {"energy", l_energy},           {"spring_force", l_spring_force},
      {"cable_force", l_cable_force}, {NULL, NULL},
  };
  luaL_newlib(L, funcs); /* [mtu] */
  /* the names in index order, from the one table of each (mtu.c, fields.c) */
  lua_createtable(L, NMM_MUSCLE_COUNT, 0);
  for (int m = 0; m < NMM_MUSCLE_COUNT; m++) {
    lua_pushstring(L, nmm_muscle_name((nmm_muscle)m));
    lua_rawseti(L, -2, m + 1);
  }
  lua_setfield(L, -2, "MUSCLES");
  lua_createtable(L, 2, 0);
  for (int l = 0; nms_side_names[l]; l++) {
    lua_pushstring(L, nms_side_names[l]);
    lua_rawseti(L, -2, l + 1);
  }
  lua_setfield(L, -2, "SIDES");
  return 1;
}
