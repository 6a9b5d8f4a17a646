/* The figures experiment's serialisation (exp_figures.h): figures.json, and each figure's
 * table fig<name>.csv. */
#include "bubblecast/exp_figures.h"

#include "core/core.h"
#include "io/result_json.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>

static cJSON *value_tree(const bc_figure_value *v)
{
    switch (v->kind) {
    case BC_FIGURE_TEXT:
        return cJSON_CreateString(v->text);
    case BC_FIGURE_FLAGS:
        return bc_json_flags(v->flags);
    default:
        return bc_json_number(v->number);
    }
}

static cJSON *record_tree(const bc_figure_record *e)
{
    cJSON *o = cJSON_CreateObject();
    for (int k = 0; k < e->count; k++)
        bc_json_add(o, e->value[k].key, value_tree(&e->value[k]));
    return o;
}

static cJSON *figure_tree(const bc_figure *g)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "figure", g->name);
    cJSON_AddStringToObject(o, "shows", g->shows ? g->shows : "");
    cJSON *checks = cJSON_AddObjectToObject(o, "checks");
    if (g->entries_key) {
        cJSON *list = cJSON_AddArrayToObject(checks, g->entries_key);
        for (int k = 0; k < g->entry_count; k++)
            bc_json_push(list, record_tree(&g->entry[k]));
    }
    for (int k = 0; k < g->check_count; k++)
        bc_json_add(checks, g->check[k].key, value_tree(&g->check[k]));
    if (g->extra_key)
        bc_json_add(o, g->extra_key, record_tree(&g->extra));
    if (g->status == BC_OK) {
        cJSON *files = cJSON_AddArrayToObject(o, "files");
        const char *ext[] = {"svg", "png", "csv"};
        for (int k = 0; k < 3; k++) {
            char f[48];
            snprintf(f, sizeof f, "fig%s.%s", g->name, ext[k]);
            bc_json_push(files, cJSON_CreateString(f));
        }
    }
    cJSON_AddStringToObject(o, "status", g->status == BC_OK ? "ok" : "failed");
    if (g->status != BC_OK && g->message[0])
        cJSON_AddStringToObject(o, "message", g->message);
    return o;
}

cJSON *bc_exp_figures_tree(const bc_exp_figures_result *r)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "tool", "bubblecast figures");
    cJSON_AddStringToObject(root, "version", BC_VERSION_STRING);
    cJSON_AddStringToObject(root, "paper",
                            "Jones, Jambon-Puillet, Marthelot & Brun, Bubble casting soft "
                            "robotics, Nature 599, 229-233 (2021)");
    cJSON *figs = cJSON_AddArrayToObject(root, "figures");
    for (int f = 0; f < r->count; f++)
        bc_json_push(figs, figure_tree(&r->figure[f]));
    return root;
}

char *bc_exp_figures_json(const bc_exp_figures_result *r)
{
    if (!r) {
        bc_error(BC_ERR_INVALID, "figures: the result is NULL");
        return NULL;
    }
    void *locale = bc_c_locale_enter();
    unsigned long mark = bc_alloc_refused();
    char *text = bc_json_finish(bc_exp_figures_tree(r), mark);
    bc_c_locale_leave(locale);
    return text;
}

static void row(FILE *f, const char *series, int cols, double x, double y, double z)
{
    const double v[3] = {x, y, z};
    fprintf(f, "%s", series);
    for (int c = 0; c < cols; c++) {
        if (isfinite(v[c]))
            fprintf(f, ",%.17g", v[c]);
        else
            fprintf(f, ",");
    }
    fprintf(f, "\n");
}

static int figures_csv(const bc_exp_figures_result *r, int k, FILE *f)
{
    if (!r || !f)
        return bc_error(BC_ERR_INVALID, "figures: the result or the file is NULL");
    if (k < 0 || k >= r->count)
        return bc_error(BC_ERR_INVALID, "figure %d: must be in [0, %d]", k, r->count - 1);
    const bc_figure *g = &r->figure[k];
    int cols = g->columns < 1 ? 1 : g->columns > 3 ? 3 : g->columns;
    fprintf(f, "%s\n", g->table_header ? g->table_header : "series");
    for (int s = 0; s < g->series_count; s++) {
        const bc_figure_series *c = &g->series[s];
        if (!c->table)
            continue;
        for (int i = 0; i < c->n; i++)
            row(f, c->name, cols, c->x[i], c->y[i], c->z ? c->z[i] : NAN);
    }
    for (int b = 0; b < g->band_count; b++) {
        const bc_figure_band *d = &g->band[b];
        for (int i = 0; i < d->n; i++)
            row(f, "band_2.5", cols, d->x[i], d->lo[i], NAN);
        for (int i = 0; i < d->n; i++)
            row(f, "band_97.5", cols, d->x[i], d->hi[i], NAN);
    }
    return ferror(f) ? bc_error(BC_ERR_IO, "figure %s: write error", g->name) : BC_OK;
}

int bc_exp_figures_csv(const bc_exp_figures_result *r, int k, FILE *f)
{
    void *locale = bc_c_locale_enter();
    int s = figures_csv(r, k, f);
    bc_c_locale_leave(locale);
    return s;
}
