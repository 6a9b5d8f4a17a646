/* The chain's serialisation (exp_chain.h): the stages as run.json records them. */
#include "bubblecast/exp_chain.h"

#include "core/core.h"
#include "io/result_json.h"
#include "io/result_rod.h"

#include <cjson/cJSON.h>

static cJSON *stage_tree(const bc_exp_chain_result *r, int k)
{
    switch (k) {
    case BC_CHAIN_CAST:
        return r->cast ? bc_exp_cast_tree(r->cast) : NULL;
    case BC_CHAIN_BEND:
        return r->bend ? bc_exp_bend_tree(r->bend) : NULL;
    case BC_CHAIN_ROD:
        return r->rod ? bc_exp_rod_tree(r->rod) : NULL;
    default:
        return r->program ? bc_exp_program_tree(r->program) : NULL;
    }
}

cJSON *bc_exp_chain_tree(const bc_exp_chain_result *r)
{
    cJSON *j = cJSON_CreateObject();
    cJSON *sa = cJSON_AddArrayToObject(j, "stages");
    for (int k = 0; k < BC_CHAIN_STAGES; k++) {
        if (!r->ran[k])
            continue;
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "stage", bc_chain_stage_name(k));
        cJSON_AddStringToObject(o, "status", bc_status_name(r->status[k]));
        if (r->message[k][0])
            cJSON_AddStringToObject(o, "message", r->message[k]);
        cJSON *t = r->status[k] == BC_OK ? stage_tree(r, k) : NULL;
        if (t)
            bc_json_add(o, "result", t);
        bc_json_push(sa, o);
    }
    return j;
}

char *bc_exp_chain_json(const bc_exp_chain_result *r)
{
    if (!r) {
        bc_error(BC_ERR_INVALID, "chain: the result is NULL");
        return NULL;
    }
    void *locale = bc_c_locale_enter();
    unsigned long mark = bc_alloc_refused();
    char *text = bc_json_finish(bc_exp_chain_tree(r), mark);
    bc_c_locale_leave(locale);
    return text;
}
