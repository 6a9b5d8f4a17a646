/* The measurements from photographs, serialised: what `bubblecast measure section|centerline
 * --format json|csv` prints (SI units in the JSON; the CSV's columns name theirs). */
#include "bubblecast/exp_measure.h"
#include "bubblecast/io.h"
#include "core/core.h"
#include "io/result_json.h"

#include <math.h>

static cJSON *pair(double a, double b)
{
    cJSON *j = cJSON_CreateArray();
    bc_json_push(j, bc_json_number(a));
    bc_json_push(j, bc_json_number(b));
    return j;
}

static cJSON *picture(int w, int h, double scale, bool dark, double contrast)
{
    cJSON *j = cJSON_CreateObject();
    cJSON_AddNumberToObject(j, "width_px", w);
    cJSON_AddNumberToObject(j, "height_px", h);
    bc_json_add(j, "scale_px_per_m", bc_json_number(scale));
    cJSON_AddStringToObject(j, "elastomer", dark ? "darker" : "lighter");
    bc_json_add(j, "contrast", bc_json_number(contrast));
    return j;
}

static cJSON *section_tree(const bc_exp_measure_section_result *r)
{
    cJSON *j = cJSON_CreateObject();
    bc_json_add(j, "h_f", bc_json_number(r->h_f));
    bc_json_add(j, "radius", bc_json_number(r->radius));
    cJSON *prof = cJSON_AddObjectToObject(j, "profile");
    bc_json_add(prof, "psi", bc_json_values(r->psi, r->profile_points));
    bc_json_add(prof, "h", bc_json_values(r->h, r->profile_points));
    bc_json_add(j, "h_min", bc_json_number(r->h_min));
    bc_json_add(j, "h_max", bc_json_number(r->h_max));
    bc_json_add(j, "centre", pair(r->centre_x / r->scale, r->centre_y / r->scale));
    bc_json_add(j, "centre_px", pair(r->centre_x, r->centre_y));
    bc_json_add(j, "radius_px", bc_json_number(r->radius_px));
    bc_json_add(j, "top_angle", bc_json_number(r->top_angle));
    cJSON *v = cJSON_AddObjectToObject(j, "void");
    cJSON_AddBoolToObject(v, "found", r->void_found);
    bc_json_add(v, "area", bc_json_number(r->void_area));
    bc_json_add(v, "offset", bc_json_number(r->void_offset));
    cJSON *ox = cJSON_CreateArray(), *oy = cJSON_CreateArray();
    for (int i = 0; i < r->outline_points; i++) {
        bc_json_push(ox, bc_json_number(r->outline_x[i] / r->scale));
        bc_json_push(oy, bc_json_number(r->outline_y[i] / r->scale));
    }
    cJSON *ol = cJSON_AddObjectToObject(v, "outline");
    bc_json_add(ol, "x", ox);
    bc_json_add(ol, "y", oy);
    cJSON *q = cJSON_AddObjectToObject(j, "quality");
    bc_json_add(q, "circle_rms", bc_json_number(r->circle_rms));
    cJSON_AddNumberToObject(q, "boundary_points", r->boundary_points);
    cJSON_AddBoolToObject(q, "void_found", r->void_found);
    bc_json_add(q, "asymmetry", bc_json_number(r->asymmetry));
    bc_json_add(j, "picture", picture(r->width, r->height, r->scale, r->dark, r->contrast));
    cJSON_AddStringToObject(j, "message", r->message);
    return j;
}

static cJSON *centerline_tree(const bc_exp_measure_centerline_result *r)
{
    cJSON *j = cJSON_CreateObject();
    bc_json_add(j, "length", bc_json_number(r->length));
    bc_json_add(j, "length_to_tip", bc_json_number(r->length_to_tip));
    bc_json_add(j, "tube_radius", bc_json_number(r->tube_radius));
    bc_json_add(j, "mean_curvature", bc_json_number(r->mean_curvature));
    bc_json_add(j, "tip_angle", bc_json_number(r->tip_angle));
    cJSON_AddStringToObject(j, "clamp", bc_measure_side_name(r->clamp));
    cJSON_AddBoolToObject(j, "hanging", r->hanging);
    if (r->hanging) {
        bc_json_add(j, "hang_depth", bc_json_number(r->hang_depth));
        bc_json_add(j, "end_to_end", bc_json_number(r->end_to_end));
    }
    bc_json_add(j, "window", bc_json_number(r->window));
    cJSON *c = cJSON_AddObjectToObject(j, "centerline");
    bc_json_add(c, "s", bc_json_values(r->s, r->points));
    bc_json_add(c, "x", bc_json_values(r->x, r->points));
    bc_json_add(c, "y", bc_json_values(r->y, r->points));
    bc_json_add(c, "theta", bc_json_values(r->theta, r->points));
    bc_json_add(c, "kappa", bc_json_values(r->kappa, r->points));
    bc_json_add(j, "clamp_px", pair(r->px[0], r->py[0]));
    bc_json_add(j, "end_px", pair(r->px[r->points - 1], r->py[r->points - 1]));
    bc_json_add(j, "tip_px", pair(r->tip_x, r->tip_y));
    cJSON *q = cJSON_AddObjectToObject(j, "quality");
    cJSON_AddNumberToObject(q, "points", r->points);
    cJSON_AddNumberToObject(q, "branches_pruned", r->branches_pruned);
    bc_json_add(j, "picture", picture(r->width, r->height, r->scale, r->dark, r->contrast));
    cJSON_AddStringToObject(j, "message", r->message);
    return j;
}

char *bc_exp_measure_section_json(const bc_exp_measure_section_result *r)
{
    if (!r) {
        bc_error(BC_ERR_INVALID, "measure section: the result is NULL");
        return NULL;
    }
    void *locale = bc_c_locale_enter();
    unsigned long mark = bc_alloc_refused();
    char *text = bc_json_finish(section_tree(r), mark);
    bc_c_locale_leave(locale);
    return text;
}

char *bc_exp_measure_centerline_json(const bc_exp_measure_centerline_result *r)
{
    if (!r) {
        bc_error(BC_ERR_INVALID, "measure centerline: the result is NULL");
        return NULL;
    }
    void *locale = bc_c_locale_enter();
    unsigned long mark = bc_alloc_refused();
    char *text = bc_json_finish(centerline_tree(r), mark);
    bc_c_locale_leave(locale);
    return text;
}

int bc_exp_measure_section_csv(const bc_exp_measure_section_result *r, FILE *f)
{
    if (!r || !f)
        return bc_error(BC_ERR_INVALID, "measure section: no result or no stream");
    void *locale = bc_c_locale_enter();
    fprintf(f, "# the wall of a section measured from a photograph: R = %.6g mm, h_f = %.6g um\n",
            r->radius * 1e3, r->h_f * 1e6);
    fprintf(f, "psi_deg,h_um\n");
    for (int i = 0; i < r->profile_points; i++)
        fprintf(f, "%.10g,%.10g\n", r->psi[i] * 180 / BC_PI, r->h[i] * 1e6);
    bc_c_locale_leave(locale);
    return ferror(f) ? bc_error(BC_ERR_IO, "measure section: cannot write the profile") : BC_OK;
}

int bc_exp_measure_centerline_csv(const bc_exp_measure_centerline_result *r, FILE *f)
{
    if (!r || !f)
        return bc_error(BC_ERR_INVALID, "measure centerline: no result or no stream");
    void *locale = bc_c_locale_enter();
    fprintf(f, "s_mm,x_mm,y_mm,theta_deg,kappa_1_per_m\n");
    for (int i = 0; i < r->points; i++)
        fprintf(f, "%.10g,%.10g,%.10g,%.10g,%.10g\n", r->s[i] * 1e3, r->x[i] * 1e3, r->y[i] * 1e3,
                r->theta[i] * 180 / BC_PI, r->kappa[i]);
    bc_c_locale_leave(locale);
    return ferror(f) ? bc_error(BC_ERR_IO, "measure centerline: cannot write the centerline")
                     : BC_OK;
}
