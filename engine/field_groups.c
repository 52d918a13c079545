/* Every field table, named as the docs name them: nms.fields and the field
 * lists of docs/SCENES.md come from here (tests/lua/test_fields_doc.lua keeps
 * the docs equal to the tables). */
#include "fields.h"
#include "scene.h"

const nms_field_group nms_field_groups[] = {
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
    {NULL, NULL},
};
