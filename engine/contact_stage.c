/* The contact stage of a step: the ground's forces or ODE contact rows on
 * every contact point before the physics (Geyer's law, contact.h, or ODE's
 * own contact), the contact states after it, and each point's switching
 * functions, which sim_step.c's located step reads. */
#include <math.h>
#include <ode/ode.h>
#include <string.h>

#include "ground.h"
#include "sim_world.h"

/* Geyer contact. Implicit: the normal and tangential spring-dampers become
 * ODE contact rows whose ERP/CFM (normal) and motion/slip (tangential) make
 * the constraint solver evaluate F = k d + c d' at the end of the step;
 * ODE's friction bound mu F_n is the stick limit. Explicit: the same laws
 * as forces from the start-of-step state. */
static void geyer_contacts(nms_sim *s, double h) {
  const nms_model *m = &s->m;
  const nms_geyer_ground *g = &s->geyer;
  double vb = s->ground.belt_speed;
  for (int c = 0; c < m->ncontact; c++) {
    nms_contact_state *cs = &s->st.contact[c];
    s->contact_joint[c] = 0;
    const double *p = s->kin.contact_pos[c], *v = s->kin.contact_vel[c];
    double depth, n[2], t[2], sc;
    nms_ground_probe(&s->ground, p, &depth, n, t, &sc);
    double vn = v[0] * n[0] + v[1] * n[1];           /* + = leaving the ground */
    int implicit = s->ground.integration != NMS_INTEGRATE_EXPLICIT;
    int dragged = s->ground.friction == NMS_FRICTION_DRAGGED;
    int located = s->ground.friction == NMS_FRICTION_GEYER;
    /* dragged friction: a point arriving this step is anchored where it is now */
    if (dragged && !cs->in_contact) cs->anchor = sc;
    /* explicit forces act only in contact, and so does every force of
     * Geyer's law, whose touch-down is located inside the step; the other
     * implicit laws also put rows on points within reach of the ground this
     * step (speculative contact: the solver gives them zero force unless they
     * arrive), so a point resting at the surface does not chatter in and out
     * of contact from step to step */
    if (!cs->in_contact && (!implicit || located || depth < -(0.001 + fabs(vn) * h))) continue;
    double vt = v[0] * t[0] + v[1] * t[1] + vb;       /* relative to the belt (moving -x) */
    double dx = sc - cs->anchor;
    dBodyID body = s->body[m->contact[c].segment];
    if (s->ground.integration == NMS_INTEGRATE_EXPLICIT) {
      double fn = nms_geyer_normal_force(g, depth, vn);
      double ft;
      if (located) {
        ft = cs->mode == NMS_STICKING  ? nms_geyer_stick_force(g, dx, vt, fn)
             : cs->mode == NMS_SLIDING ? nms_geyer_slide_force(g, vt, fn)
                                       : 0; /* the touch-down step */
      } else if (dragged) {
        double cap = g->mu_slide * fn;
        ft = nms_geyer_stick_force(g, dx, vt, fn);
        ft = ft > cap ? cap : (ft < -cap ? -cap : ft);
      } else {
        ft = cs->mode == NMS_STICKING ? nms_geyer_stick_force(g, dx, vt, fn)
                                      : nms_geyer_slide_force(g, vt, fn);
      }
      double fx = fn * n[0] + ft * t[0], fy = fn * n[1] + ft * t[1];
      dBodyAddForceAtPos(body, fx, fy, 0, p[0], p[1], 0);
      cs->f[0] = fx;
      cs->f[1] = fy;
      continue;
    }
    dContact ct;
    memset(&ct, 0, sizeof ct);
    ct.geom.pos[0] = p[0];
    ct.geom.pos[1] = p[1];
    ct.geom.normal[0] = n[0];
    ct.geom.normal[1] = n[1];
    ct.geom.depth = depth;
    double erp, cfm;
    double cy = g->k_y * (depth > 0 ? depth : 0) / g->v_y_max; /* Geyer's damping at this depth */
    nms_soft_erp_cfm(g->k_y, cy, h, &erp, &cfm);
    ct.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1 | dContactFDir1 |
                      dContactMu2 | dContactMotion1;
    ct.surface.soft_erp = erp;
    ct.surface.soft_cfm = cfm;
    ct.surface.mu2 = 0;
    ct.fdir1[0] = t[0];
    ct.fdir1[1] = t[1];
    if (located && cs->mode == NMS_TOUCHDOWN) {
      ct.surface.mu = 0; /* no friction row in the touch-down step */
    } else if (dragged || (cs->in_contact && cs->mode == NMS_STICKING)) {
      /* F_t = -k_x (dx + h v) - c_x v (implicit spring-damper to the anchor) */
      double cx = g->k_x * fabs(dx) / g->v_x_max;
      double kk = h * g->k_x + cx;
      ct.surface.mode |= dContactSlip1;
      ct.surface.slip1 = 1 / kk;
      ct.surface.motion1 = -vb - g->k_x * dx / kk;
      /* Geyer's stick spring is unbounded until its located switch; the row
       * keeps a bound of 1000 F_n only so that it carries no force once the
       * normal row carries none (his gate F_n > 0) */
      ct.surface.mu = dragged ? g->mu_slide : located ? 1e3 : g->mu_stick;
    } else {
      /* Coulomb sliding, resolved implicitly: it can stop the point. A slip
       * of 1e-9 s/kg (a damper of 1e9 N s/m, far stiffer than anything in
       * the model) keeps the row from being exactly rigid, so redundant
       * contacts (a body resting on several points) stay solvable */
      ct.surface.mode |= dContactSlip1;
      ct.surface.slip1 = 1e-9;
      ct.surface.motion1 = -vb;
      ct.surface.mu = g->mu_slide;
    }
    dJointID jc = dJointCreateContact(s->world, s->contacts, &ct);
    dJointAttach(jc, body, 0);
    dJointSetFeedback(jc, &s->contact_fb[c]);
    s->contact_joint[c] = jc;
  }
}

static void ode_contacts(nms_sim *s, double h) {
  const nms_model *m = &s->m;
  double erp, cfm;
  nms_soft_erp_cfm(s->ground.stiffness, s->ground.damping, h, &erp, &cfm);
  for (int c = 0; c < m->ncontact; c++) {
    s->contact_joint[c] = 0;
    s->st.contact[c].f[0] = s->st.contact[c].f[1] = 0;
    dContactGeom best;
    int found = 0;
    for (int i = 0; i < s->nground_geom; i++) {
      dContactGeom cg[2];
      int n = dCollide(s->point_geom[c], s->ground_geom[i], 2, cg, sizeof cg[0]);
      for (int k = 0; k < n; k++)
        if (!found || cg[k].depth > best.depth) best = cg[k], found = 1;
    }
    s->st.contact[c].in_contact = found;
    if (!found) continue;
    dContact ct;
    memset(&ct, 0, sizeof ct);
    ct.geom = best;
    ct.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1 | dContactFDir1 |
                      dContactMu2 | dContactMotion1;
    ct.surface.soft_erp = erp;
    ct.surface.soft_cfm = cfm;
    ct.surface.mu = s->ground.mu;
    ct.surface.mu2 = 0;
    /* tangent in the plane, along +x of the surface */
    ct.fdir1[0] = best.normal[1];
    ct.fdir1[1] = -best.normal[0];
    if (ct.fdir1[0] < 0) ct.fdir1[0] = -ct.fdir1[0], ct.fdir1[1] = -ct.fdir1[1];
    ct.surface.motion1 = -s->ground.belt_speed;
    dJointID jc = dJointCreateContact(s->world, s->contacts, &ct);
    /* dCollide's normal points from the second geom into the first (the foot) */
    dJointAttach(jc, dGeomGetBody(s->point_geom[c]), 0);
    dJointSetFeedback(jc, &s->contact_fb[c]);
    s->contact_joint[c] = jc;
  }
}

/* returns how many contact points arrived (were not in contact before);
 * forced: the contact whose located switch `which` ends this (sub-)step,
 * or -1 */
int nms_sim_contacts_after_step(nms_sim *s, double h, int forced, int which) {
  const nms_model *m = &s->m;
  int arrived = 0;
  for (int c = 0; c < m->ncontact; c++) {
    nms_contact_state *cs = &s->st.contact[c];
    int was = cs->in_contact;
    double depth, n[2], t[2], sc;
    nms_ground_probe(&s->ground, s->kin.contact_pos[c], &depth, n, t, &sc);
    double fn = 0, ft = 0;
    if (s->contact_joint[c]) {
      const dJointFeedback *fb = &s->contact_fb[c];
      cs->f[0] = fb->f1[0];
      cs->f[1] = fb->f1[1];
    } else if (s->ground.integration != NMS_INTEGRATE_EXPLICIT ||
               s->ground.model == NMS_GROUND_ODE || !cs->in_contact) {
      cs->f[0] = cs->f[1] = 0;
    }
    fn = cs->f[0] * n[0] + cs->f[1] * n[1];
    ft = cs->f[0] * t[0] + cs->f[1] * t[1];
    if (s->ground.model == NMS_GROUND_GEYER) {
      const double *v = s->kin.contact_vel[c];
      double vt = v[0] * t[0] + v[1] * t[1] + s->ground.belt_speed;
      double vn = v[0] * n[0] + v[1] * n[1];
      if (cs->in_contact) cs->anchor -= s->ground.belt_speed * h; /* anchor rides the belt */
      if (s->ground.friction == NMS_FRICTION_GEYER) {
        if (c == forced)
          nms_geyer_switch(&s->geyer, cs, which, sc, vt);
        else
          nms_geyer_after_step(&s->geyer, cs, depth, vn, sc, vt);
      } else if (s->ground.friction == NMS_FRICTION_DRAGGED) {
        /* the law at the end-of-step state, not the force the step applied */
        double fl = nms_geyer_normal_force(&s->geyer, depth, vn);
        double tl = nms_geyer_stick_force(&s->geyer, sc - cs->anchor, vt, fl);
        nms_geyer_drag(&s->geyer, cs, depth >= 0, sc, vt, tl, fl);
      } else {
        nms_geyer_latch(&s->geyer, cs, depth >= 0, sc, vt, ft, fn);
      }
    }
    if (cs->in_contact && !was) arrived++;
  }
  return arrived;
}



/* contact c's switching function `which` (nms_geyer_event) at the state
 * now, its anchor carried back by the belt over t seconds of the step */
double nms_sim_point_event(const nms_sim *s, int c, int which, double t) {
  nms_contact_state cs = s->st.contact[c];
  if (cs.in_contact) cs.anchor -= s->ground.belt_speed * t;
  double depth, n[2], tg[2], sc;
  nms_ground_probe(&s->ground, s->kin.contact_pos[c], &depth, n, tg, &sc);
  const double *v = s->kin.contact_vel[c];
  double vn = v[0] * n[0] + v[1] * n[1];
  double vt = v[0] * tg[0] + v[1] * tg[1] + s->ground.belt_speed;
  return nms_geyer_event(&s->geyer, &cs, which, depth, vn, sc, vt);
}

void nms_sim_contacts(nms_sim *s, double h) {
  if (s->ground.model == NMS_GROUND_GEYER)
    geyer_contacts(s, h);
  else
    ode_contacts(s, h);
}
