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
#include <string.h>

#include "geometry.h"
#include "spring.h"
#include "umberger.h"

#define DEG (3.14159265358979323846 / 180.0)

static const char *const joint_names[] = {"ankle", "knee", "hip", NULL};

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
  int type = lua_getfield(L, t, name); /* [..., v] */
  if (type == LUA_TNIL) {
    lua_pop(L, 1); /* [...] */
    return 0;
  }
  if (type != LUA_TNUMBER) {
    const char *tn = luaL_typename(L, -1);
    return luaL_error(L, "field '%s': expected a number, got %s", name, tn);
  }
  double v = lua_tonumber(L, -1);
  lua_pop(L, 1); /* [...] */
  if (!isfinite(v)) return luaL_error(L, "field '%s': expected a finite number, got %f", name, v);
  *out = v;
  return 1;
}

/* as opt_number, but the field is required */
static double req_number(lua_State *L, int t, const char *name) {
  double v = 0.0;
  if (!opt_number(L, t, name, &v)) luaL_error(L, "field '%s': required number missing", name);
  return v;
}

/* reads option-string field `name` (one of opts) into *out; 0 if absent */
static int opt_option(lua_State *L, int t, const char *name, const char *const opts[], int *out) {
  int type = lua_getfield(L, t, name); /* [..., v] */
  if (type == LUA_TNIL) {
    lua_pop(L, 1);
    return 0;
  }
  const char *s = type == LUA_TSTRING ? lua_tostring(L, -1) : NULL;
  for (int i = 0; s && opts[i]; i++) {
    if (strcmp(s, opts[i]) == 0) {
      lua_pop(L, 1); /* [...] */
      *out = i;
      return 1;
    }
  }
  return luaL_error(L, "field '%s': expected \"%s\" or \"%s\"", name, opts[0], opts[1]);
}

static void check_positive(lua_State *L, const char *name, double v) {
  if (!(v > 0.0)) luaL_error(L, "field '%s': must be > 0, got %f", name, v);
}

void nms_lua_read_mtu_params(lua_State *L, int table_idx, nmm_mtu_params *p) {
  static const char *const fv_opts[] = {"geyer", "song", NULL};
  static const char *const pe_opts[] = {"scaled", "subtracted", NULL};
  static const char *const solver_opts[] = {"bracket", "newton", NULL};
  int t = lua_absindex(L, table_idx);
  luaL_checktype(L, t, LUA_TTABLE);

  /* positive reals */
  struct {
    const char *name;
    double *field;
  } pos[] = {
      {"F_max", &p->F_max},   {"l_opt", &p->l_opt},  {"v_max", &p->v_max}, {"l_slack", &p->l_slack},
      {"tau", &p->tau},       {"w", &p->w},          {"K", &p->K},         {"eps_ref", &p->eps_ref},
      {"eps_pe", &p->eps_pe}, {"eps_be", &p->eps_be}};
  for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
    if (opt_number(L, t, pos[i].name, pos[i].field)) check_positive(L, pos[i].name, *pos[i].field);

  /* bounded reals */
  if (opt_number(L, t, "c", &p->c) && !(p->c > 0.0 && p->c < 1.0))
    luaL_error(L, "field 'c': must be in (0, 1), got %f", p->c);
  if (opt_number(L, t, "N", &p->N) && !(p->N > 1.0))
    luaL_error(L, "field 'N': must be > 1, got %f", p->N);
  if (opt_number(L, t, "v_clamp", &p->v_clamp) && !(p->v_clamp >= 1.0))
    luaL_error(L, "field 'v_clamp': must be >= 1 (v_max*l_opt units), got %f", p->v_clamp);

  /* integer and options */
  double sub;
  if (opt_number(L, t, "substeps", &sub)) {
    if (!(sub >= 1.0 && sub <= 1000.0 && sub == floor(sub)))
      luaL_error(L, "field 'substeps': must be an integer in 1..1000, got %f", sub);
    p->substeps = (int)sub;
  }
  opt_option(L, t, "fv_inverse", fv_opts, &p->fv_inverse);
  opt_option(L, t, "pe_mode", pe_opts, &p->pe_mode);
  opt_option(L, t, "solver", solver_opts, &p->solver);
  nmm_mtu_prepare(p); /* c may have changed */
}

/* reads joint angles in degrees from the table at t; absent ones become NaN */
static void read_angles(lua_State *L, int t, double phi[3]) {
  luaL_checktype(L, t, LUA_TTABLE);
  for (int j = 0; j < 3; j++) {
    double deg;
    phi[j] = opt_number(L, t, joint_names[j], &deg) ? deg * DEG : NAN;
  }
}

static void set_num(lua_State *L, const char *k, double v) {
  lua_pushnumber(L, v);   /* [..., t, v] */
  lua_setfield(L, -2, k); /* [..., t] */
}

static void set_str(lua_State *L, const char *k, const char *v) {
  lua_pushstring(L, v);
  lua_setfield(L, -2, k);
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
  set_num(L, "F_max", p.F_max);
  set_num(L, "l_opt", p.l_opt);
  set_num(L, "v_max", p.v_max);
  set_num(L, "l_slack", p.l_slack);
  set_num(L, "tau", p.tau);
  set_num(L, "w", p.w);
  set_num(L, "c", p.c);
  set_num(L, "N", p.N);
  set_num(L, "K", p.K);
  set_num(L, "eps_ref", p.eps_ref);
  set_num(L, "eps_pe", p.eps_pe);
  set_num(L, "eps_be", p.eps_be);
  set_num(L, "v_clamp", p.v_clamp);
  lua_pushinteger(L, p.substeps);
  lua_setfield(L, -2, "substeps");
  set_str(L, "solver", p.solver == NMM_SOLVE_NEWTON ? "newton" : "bracket");
  set_str(L, "fv_inverse", p.fv_inverse == NMM_FV_SONG ? "song" : "geyer");
  set_str(L, "pe_mode", p.pe_mode == NMM_PE_SUBTRACTED ? "subtracted" : "scaled");
  set_num(L, "l0", p.l_opt + p.l_slack);

  lua_createtable(L, g.n, 0); /* [name, t, geo] */
  for (int i = 0; i < g.n; i++) {
    const nmm_attach *a = &g.a[i];
    lua_createtable(L, 0, 7); /* [name, t, geo, att] */
    set_str(L, "joint", joint_names[a->joint]);
    set_str(L, "law", a->law == NMM_LEVER_CONST ? "const" : "cos");
    set_num(L, "r0", a->r0);
    if (a->law == NMM_LEVER_COS) set_num(L, "phi_max_deg", a->phi_max / DEG);
    set_num(L, "phi_ref_deg", a->phi_ref / DEG);
    set_num(L, "rho", a->rho);
    set_num(L, "sign", a->sign);
    lua_rawseti(L, -2, i + 1); /* [name, t, geo] */
  }
  lua_setfield(L, -2, "geometry"); /* [name, t] */

  set_num(L, "pct_ft", up.pct_ft);
  set_num(L, "mass", nmm_muscle_mass(p.F_max, p.l_opt, &up));
  return 1;
}

/* eval(name, {act=, lce=, lmtu=, overrides}) */
static int l_eval(lua_State *L) {
  nmm_muscle m = (nmm_muscle)nms_lua_check_muscle(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  nmm_mtu_params p;
  nmm_mtu_default_params(m, &p);
  nms_lua_read_mtu_params(L, 2, &p);
  double act = req_number(L, 2, "act");
  double lce = req_number(L, 2, "lce");
  double lmtu = req_number(L, 2, "lmtu");
  nmm_mtu_eval e = nmm_mtu_evaluate(&p, act, lce, lmtu);

  lua_createtable(L, 0, 8); /* [name, args, t] */
  set_num(L, "F", e.F);
  set_num(L, "vce", e.vce);
  set_num(L, "fl", e.fl);
  set_num(L, "fv", e.fv);
  set_num(L, "fse", e.fse);
  set_num(L, "fpe", e.fpe);
  set_num(L, "fbe", e.fbe);
  set_num(L, "Fce", e.Fce);
  return 1;
}

/* length(name, {ankle=, knee=, hip=}) in degrees */
static int l_length(lua_State *L) {
  nmm_muscle m = (nmm_muscle)nms_lua_check_muscle(L, 1);
  nmm_mtu_params p;
  nmm_geometry g;
  double phi[3];
  nmm_mtu_default_params(m, &p);
  nmm_geometry_default(m, &g);
  read_angles(L, 2, phi);
  for (int i = 0; i < g.n; i++)
    if (isnan(phi[g.a[i].joint]))
      return luaL_error(L, "field '%s' (deg): required for %s", joint_names[g.a[i].joint],
                        nmm_muscle_name(m));
  lua_pushnumber(L, nmm_geometry_length(&g, p.l_opt + p.l_slack, phi)); /* [name, ang, l] */
  return 1;
}

/* lever(name, joint, deg) -> r, sign */
static int l_lever(lua_State *L) {
  nmm_muscle m = (nmm_muscle)nms_lua_check_muscle(L, 1);
  int joint = luaL_checkoption(L, 2, NULL, joint_names);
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

/* energy(name, {u=, a=, lce=, vce=, Fce=, fl=, overrides}) */
static int l_energy(lua_State *L) {
  nmm_muscle m = (nmm_muscle)nms_lua_check_muscle(L, 1);
  luaL_checktype(L, 2, LUA_TTABLE);
  nmm_mtu_params p;
  nmm_umberger_params up;
  nmm_mtu_default_params(m, &p);
  nmm_umberger_default_params(m, &up);
  nms_lua_read_mtu_params(L, 2, &p);

  /* energy-model overrides */
  if (opt_number(L, 2, "pct_ft", &up.pct_ft) && !(up.pct_ft >= 0.0 && up.pct_ft <= 100.0))
    return luaL_error(L, "field 'pct_ft': must be in 0..100, got %f", up.pct_ft);
  if (opt_number(L, 2, "sigma", &up.sigma)) check_positive(L, "sigma", up.sigma);
  if (opt_number(L, 2, "rho", &up.rho)) check_positive(L, "rho", up.rho);
  if (opt_number(L, 2, "s_aerobic", &up.s_aerobic)) check_positive(L, "s_aerobic", up.s_aerobic);
  if (opt_number(L, 2, "vmax_ft", &up.vmax_ft)) check_positive(L, "vmax_ft", up.vmax_ft);
  if (opt_number(L, 2, "vmax_st_ratio", &up.vmax_st_ratio))
    check_positive(L, "vmax_st_ratio", up.vmax_st_ratio);
  if (opt_number(L, 2, "basal_floor", &up.basal_floor) && !(up.basal_floor >= 0.0))
    return luaL_error(L, "field 'basal_floor': must be >= 0, got %f", up.basal_floor);
  int type = lua_getfield(L, 2, "negative_work"); /* [name, args, nw] */
  if (type == LUA_TBOOLEAN)
    up.negative_work = lua_toboolean(L, -1);
  else if (type != LUA_TNIL)
    return luaL_error(L, "field 'negative_work': expected a boolean, got %s", luaL_typename(L, -1));
  lua_pop(L, 1); /* [name, args] */

  double u = req_number(L, 2, "u"), a = req_number(L, 2, "a");
  double lce = req_number(L, 2, "lce"), vce = req_number(L, 2, "vce");
  double Fce = req_number(L, 2, "Fce"), fl = req_number(L, 2, "fl");
  nmm_energy_rates r = nmm_umberger_rate(&up, &p, u, a, lce, vce, Fce, fl);

  lua_createtable(L, 0, 4); /* [name, args, t] */
  set_num(L, "am", r.am);
  set_num(L, "sl", r.sl);
  set_num(L, "work", r.work);
  set_num(L, "total", r.total);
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
  nmm_cable c;
  double theta[3], tau[3] = {0.0, 0.0, 0.0};
  memset(&c, 0, sizeof c);
  luaL_checktype(L, 1, LUA_TTABLE);
  c.k = req_number(L, 1, "k");
  if (!(c.k >= 0.0)) return luaL_error(L, "field 'k': must be >= 0 (N/m), got %f", c.k);
  if (lua_getfield(L, 1, "joints") != LUA_TTABLE) /* [cable, ang, joints] */
    return luaL_error(L, "field 'joints': expected a table of 1 or 2 {joint=, r=, theta0_deg=}");
  c.n = (int)luaL_len(L, -1);
  if (c.n < 1 || c.n > 2)
    return luaL_error(L, "field 'joints': expected 1 or 2 entries, got %d", c.n);
  for (int j = 0; j < c.n; j++) {
    if (lua_rawgeti(L, -1, j + 1) != LUA_TTABLE) /* [cable, ang, joints, jt] */
      return luaL_error(L, "field 'joints[%d]': expected a table", j + 1);
    int jt = lua_gettop(L);
    lua_getfield(L, jt, "joint"); /* [.., jt, name] */
    const char *jn = lua_tostring(L, -1);
    c.joint[j] = -1;
    for (int i = 0; jn && joint_names[i]; i++)
      if (strcmp(jn, joint_names[i]) == 0) c.joint[j] = i;
    if (c.joint[j] < 0)
      return luaL_error(L, "field 'joints[%d].joint': expected \"ankle\", \"knee\" or \"hip\"",
                        j + 1);
    lua_pop(L, 1); /* [.., jt] */
    c.r[j] = req_number(L, jt, "r");
    c.theta0[j] = req_number(L, jt, "theta0_deg") * DEG;
    lua_pop(L, 1); /* [cable, ang, joints] */
  }
  lua_pop(L, 1); /* [cable, ang] */
  read_angles(L, 2, theta);
  for (int j = 0; j < c.n; j++)
    if (isnan(theta[c.joint[j]]))
      return luaL_error(L, "field '%s' (deg): required by the cable", joint_names[c.joint[j]]);
  for (int j = 0; j < 3; j++)
    if (isnan(theta[j])) theta[j] = 0.0; /* unused by this cable */

  double F = nmm_cable_force(&c, theta);
  nmm_cable_torques(&c, theta, F, tau);
  lua_pushnumber(L, F);     /* [cable, ang, F] */
  lua_createtable(L, 0, 3); /* [cable, ang, F, tau] */
  for (int j = 0; j < 3; j++) set_num(L, joint_names[j], tau[j]);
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
  return 1;
}
