/* The cast experiment's serialisation: cast.json (and --format json), profile.csv. */
#include "bubblecast/exp_bend.h"
#include "core/core.h"
#include "io/result_json.h"

#include <math.h>
#include <stdio.h>

cJSON *bc_exp_cast_tree(const bc_exp_cast_result *o)
{
    const bc_cast_def *def = &o->recipe;
    const bc_cast_result *r = &o->cast;
    const bc_section *s = &o->section;
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "material", def->material.name);
    cJSON_AddNumberToObject(j, "radius", r->radius);
    cJSON_AddNumberToObject(j, "ca", r->ca);
    cJSON_AddNumberToObject(j, "speed", r->speed);
    cJSON_AddNumberToObject(j, "flow_rate", r->flow_rate);
    cJSON_AddNumberToObject(j, "viscosity_at_injection", r->viscosity);
    cJSON_AddNumberToObject(j, "h_i", r->h_i);
    cJSON_AddNumberToObject(j, "h_f", r->h_f);
    cJSON_AddNumberToObject(j, "h_f_eq2", r->h_f_eq2);
    cJSON_AddNumberToObject(j, "bond", r->bond);
    cJSON_AddNumberToObject(j, "capillary_length", r->capillary_length);
    cJSON_AddNumberToObject(j, "contact_psi", r->bath.contact_psi);
    cJSON_AddNumberToObject(j, "solid_area", s->solid_area);
    cJSON_AddNumberToObject(j, "void_area", s->void_area);
    cJSON_AddNumberToObject(j, "deposited_area", r->deposited_area);
    cJSON_AddNumberToObject(j, "solid_centroid_y", s->solid_centroid_y);
    cJSON_AddNumberToObject(j, "void_centroid_y", s->void_centroid_y);
    cJSON_AddNumberToObject(j, "centroid_offset", s->offset);
    cJSON_AddNumberToObject(j, "second_moment", s->second_moment);
    cJSON_AddNumberToObject(j, "second_moment_y", s->second_moment_y);
    cJSON_AddNumberToObject(j, "membrane_thickness", s->membrane_thickness);
    cJSON_AddNumberToObject(j, "max_thickness", s->max_thickness);
    cJSON_AddNumberToObject(j, "bending_stiffness", o->bending_stiffness);
    bc_json_add(j, "flags", bc_json_flags(r->flags));
    cJSON *bath = cJSON_AddObjectToObject(j, "bath");
    cJSON_AddNumberToObject(bath, "curvature_bottom", r->bath.curvature_bottom);
    cJSON_AddNumberToObject(bath, "y_bottom", r->bath.y_bottom);
    cJSON_AddNumberToObject(bath, "iterations", r->bath.iterations);
    cJSON_AddNumberToObject(bath, "residual", r->bath.residual);
    cJSON *prof = cJSON_AddObjectToObject(j, "profile");
    bc_json_add(prof, "psi", cJSON_CreateDoubleArray(r->psi, r->n));
    bc_json_add(prof, "h", cJSON_CreateDoubleArray(r->h, r->n));
    return j;
}

static char *bc_exp_cast_json_c_locale(const bc_exp_cast_result *r)
{
    if (!r) {
        bc_error(BC_ERR_INVALID, "cast: the result is NULL");
        return NULL;
    }
    unsigned long mark = bc_alloc_refused();
    return bc_json_finish(bc_exp_cast_tree(r), mark);
}

char *bc_exp_cast_json(const bc_exp_cast_result *r)
{
    void *locale = bc_c_locale_enter();
    char *result_ = bc_exp_cast_json_c_locale(r);
    bc_c_locale_leave(locale);
    return result_;
}

static int bc_exp_cast_csv_c_locale(const bc_exp_cast_result *o, FILE *f)
{
    if (!o || !f)
        return bc_error(BC_ERR_INVALID, "cast: the result or the file is NULL");
    const bc_cast_result *r = &o->cast;
    fprintf(f, "psi_rad,psi_deg,h_m\n");
    for (int i = 0; i < r->n; i++)
        fprintf(f, "%.10g,%.8g,%.10g\n", r->psi[i], r->psi[i] * 180 / 3.141592653589793, r->h[i]);
    return ferror(f) ? bc_error(BC_ERR_IO, "cast: write error") : BC_OK;
}

int bc_exp_cast_csv(const bc_exp_cast_result *o, FILE *f)
{
    void *locale = bc_c_locale_enter();
    int result_ = bc_exp_cast_csv_c_locale(o, f);
    bc_c_locale_leave(locale);
    return result_;
}
