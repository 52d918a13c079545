/* Every field table, named as the docs name them: nms.fields and the field
 * lists of docs/SCENES.md come from here (tests/lua/api/test_fields_doc.lua keeps
 * the docs equal to the tables). */
#include "fields.h"
#include "lua_host.h"
#include "lua_actuation.h"
#include "lua_mtu.h"
#include "lua_reflex.h"
#include "lua_render.h"
#include "scene.h"

static const nms_field_group groups[] = {
    {"scene", nms_scene_fields},
    {"segments[i]", nms_segment_fields},
    {"joints[i]", nms_joint_fields},
    {"joints[i].sheet", nms_sheet_fields},
    {"contacts[i]", nms_contact_fields},
    {"ground", nms_ground_fields},
    {"limits", nms_limits_fields},
    {"fall", nms_fall_fields},
    {"initial", nms_initial_fields},
    {"numerics", nms_numerics_fields},
    {"numerics.adaptive", nms_adaptive_fields},
    {"actuation", nms_actuation_fields},
    {"actuation.muscles.NAME", nms_muscle_cfg_fields},
    {"actuation.muscles.NAME.scale", nms_muscle_scale_fields},
    {"actuation.gains", nms_gain_fields},
    {"mtu", nms_mtu_fields},
    {"energy", nms_umberger_fields},
    {"actuation.servos[i]", nms_servo_fields},
    {"actuation.cables[i]", nms_cable_fields},
    {"actuation.cables[i].joints[j]", nms_cable_joint_fields},
    {"actuation.cpg", nms_cpg_fields},
    {"actuation.cpg.outputs[i]", nms_cpg_output_fields},
    {"render.opts", nms_render_opts_fields},
    {NULL, NULL},
};

int nms_open_fields(lua_State *L) { return nms_fields_open(L, groups); }
