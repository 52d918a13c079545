/* The constant model of a planar multibody walker, built once from a scene
 * table (engine/scene.c) and never changed by a step. Lengths in m, angles
 * in rad, masses in kg. Per-run data lives in nms_state (engine/state.h). */
#ifndef NMS_MODEL_H
#define NMS_MODEL_H

#define NMS_MAX_SEGMENTS 16
#define NMS_MAX_JOINTS 15
#define NMS_MAX_POINTS 8   /* named points per segment */
#define NMS_MAX_CONTACTS 16
#define NMS_MAX_GROUND 64  /* ground polyline vertices */
#define NMS_NAME 24

typedef struct nms_point_def {
  char name[NMS_NAME];
  double p[2]; /* segment frame: origin at the segment origin, x along its axis */
} nms_point_def;

typedef struct nms_segment_def {
  char name[NMS_NAME];
  double length, mass, inertia; /* inertia about the CoM, kg m^2 */
  double com[2];                /* segment frame */
  int side;                     /* 0 left, 1 right, 2 centre (drawing, legs) */
  int npoints;
  nms_point_def points[NMS_MAX_POINTS];
} nms_segment_def;

/* Joint types. A pin is a hinge about z. A sheet is Geyer's thigh load
 * sheet ([MI]/[SL], geyer2010.md 2.1): a prismatic joint along segment a's
 * x axis (rotation locked) whose axial spring-damper is
 *   F = k x (1 + sgn(x) x'/v_p),  x = compression (> 0: b pushed towards a),
 * F > 0 pushing the two apart; x = 0 in the initial pose. */
enum { NMS_JOINT_PIN = 0, NMS_JOINT_SHEET = 1 };

/* A joint between segments a and b. A pin's angle is offset + alpha_a -
 * alpha_b (Geyer's inner angles for ankle, knee and hip); a torque M > 0
 * increases it: +M on a, -M on b. A sheet's angle is the same expression
 * (constant: the joint locks it); its coordinate is the compression. */
typedef struct nms_joint_def {
  char name[NMS_NAME];
  int type;           /* NMS_JOINT_PIN or NMS_JOINT_SHEET */
  double sheet_k;     /* sheet: axial stiffness, N/m */
  double sheet_v;     /* sheet: v_p of the damping factor, m/s */
  int a, b;           /* segment indices */
  int pa, pb;         /* point index on a and on b: the pivot (sheet: the cut) */
  double offset;      /* rad */
  int kind;           /* 0 ankle, 1 knee, 2 hip, -1 other */
  int leg;            /* 0 left, 1 right, -1 none */
  /* soft limits (Geyer 2010, geyer2010.md 2.3); NAN where absent */
  double lim_lo, lim_hi;
  /* fall when the angle leaves [range_lo, range_hi]; NAN where absent */
  double range_lo, range_hi;
} nms_joint_def;

typedef struct nms_contact_def {
  int segment, point;
  int leg;            /* which leg's ground sensor this point belongs to */
  int heel;           /* 1 heel, 0 ball/toe (for spring engagement rules) */
} nms_contact_def;

enum { NMS_GROUND_GEYER = 0, NMS_GROUND_ODE = 1 };
enum { NMS_JOINTS_HINGE = 0, NMS_JOINTS_POINT = 1 };
enum { NMS_INTEGRATE_IMPLICIT = 0, NMS_INTEGRATE_EXPLICIT = 1 };
enum { NMS_FRICTION_DRAGGED = 0, NMS_FRICTION_LATCH = 1, NMS_FRICTION_GEYER = 2 };

typedef struct nms_ground_def {
  int model;          /* NMS_GROUND_GEYER or NMS_GROUND_ODE */
  int integration;    /* geyer only: realised through ODE rows, or as forces */
  int friction;       /* geyer only: Geyer's law with located switches, dragged-anchor stiction, or the per-step latch */
  int nvert;
  double vert[NMS_MAX_GROUND][2]; /* polyline, x increasing (equal x = a step) */
  double belt_speed;  /* m/s, surface moves towards -x (a treadmill belt) */
  /* Geyer model (geyer2010.md 4) */
  double k_y, v_y_max, k_x, v_x_max, mu_slide, mu_stick, v_lim;
  /* ODE model */
  double stiffness, damping, mu, radius;
} nms_ground_def;

typedef struct nms_limits_def {
  double k;           /* Nm/rad */
  double w_max;       /* rad/s */
  int implicit_clamp; /* limit damping so it cannot reverse the joint rate in a step */
  int motor;          /* damping realised by an ODE angular-motor row (implicit) */
} nms_limits_def;

typedef struct nms_fall_def {
  int joint_ranges;   /* stop when a joint leaves its range */
  double com_min_y;   /* stop when the CoM falls below, m (NAN: off) */
  double com_min_height; /* stop when the CoM is less than this above the ground under it, m (NAN: off) */
  double trunk_pitch_max; /* stop when the trunk leans more than this from upright, rad (NAN: off) */
  double hat_vx_min;  /* stop when the trunk's forward speed falls below (NAN: off) */
  int hat_segment;    /* which segment is the trunk (-1: none) */
} nms_fall_def;

/* How a step is integrated beyond its size (scene field `numerics`).
 * Everything here is off by default, so a scene without it steps as before. */
typedef struct nms_numerics_def {
  /* MTU lengths and moment arms at phi + muscle_lead h omega: 0 the angles at
   * the start of the step, 1 a prediction of those at its end */
  double muscle_lead;
  int muscle_substeps; /* 0: each muscle's own `substeps`; else CE sub-steps per step */
  int muscle_solver;   /* -1: each muscle's own `solver`; else NMM_SOLVE_* (muscles/mtu.h) */
  /* touch-down refinement: a step in which a contact point may arrive, and the
   * steps within refine_window s after a point arrived, are made of `refine`
   * physics sub-steps (1: off) under the step's muscle torques */
  int refine;
  double refine_window;
  int refine_muscles; /* 1: the MTUs (not the reflexes) are sub-stepped with the physics */
  int delays;         /* reflex delay lines: 0 "step", 1 "mid", 2 "mid_all" (nmn_gains.delay_mid) */
  int contact_frac;   /* contact_timing: 0 "step" (a flag), 1 "fraction" (nmn_gains.contact_frac) */
  /* numerics.adaptive: a variable, error-controlled step h = h_min 2^k,
   * h_min = the scene's dt (engine/sim_adaptive.c, docs/NUMERICS.md) */
  struct {
    int on;            /* the table was given */
    double rtol, atol; /* error per component <= rtol |y| + atol */
    double h_max;      /* s, dt 2^levels */
    int levels;        /* log2(h_max / dt) */
  } adaptive;
} nms_numerics_def;

typedef struct nms_initial_def {
  int root_segment, root_point;
  double root_pos[2], root_angle;   /* world position of the point, segment angle */
  double joint_angle[NMS_MAX_JOINTS]; /* rad */
  double vx, vy;                    /* whole-body initial velocity */
} nms_initial_def;

typedef struct nms_model {
  char name[64];
  char source[256];   /* scene file, for messages */
  double dt, gravity;
  int planar_joints;  /* 1: a Plane2D joint on every body */
  int joint_rows;     /* NMS_JOINTS_HINGE (5 rows) or NMS_JOINTS_POINT (3 rows + projection) */
  int nseg, njoint, ncontact;
  nms_segment_def seg[NMS_MAX_SEGMENTS];
  nms_joint_def joint[NMS_MAX_JOINTS];
  nms_contact_def contact[NMS_MAX_CONTACTS];
  nms_ground_def ground;
  nms_limits_def limits;
  nms_fall_def fall;
  nms_initial_def init;
  nms_numerics_def numerics;
  double total_mass;
  int leg_joint[2][3]; /* joint index per leg and kind (ankle, knee, hip), -1 if none */
  int leg_sheet[2];    /* the sheet joint of each leg (its leg-load sensor), -1 if none */
  double joint_child_inertia[NMS_MAX_JOINTS]; /* reduced inertia of a and b about the pivot */
  double joint_center[NMS_MAX_JOINTS]; /* angles are read in [c - pi, c + pi) */
} nms_model;

int nms_model_find_segment(const nms_model *m, const char *name);
int nms_model_find_joint(const nms_model *m, const char *name);
int nms_model_find_point(const nms_model *m, int seg, const char *name);
/* Fills derived fields (total mass, leg_joint, inertias). */
void nms_model_finish(nms_model *m);

#endif
