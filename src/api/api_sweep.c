/* The sweep behind the flat interface (api.h's bc_api_sweep_run): the spec read, the
 * options taken from JSON, bc_sweep_run_dir, and its summary as JSON. */
#include "bubblecast/api.h"

#include "api/api_internal.h"

#include "bubblecast/io.h"
#include "bubblecast/sweep.h"
#include "core/core.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <string.h>


/* {"out": "DIR", "threads": n, "resume": bool}: nothing else. */
static int read_options(const char *text, bc_sweep_dir_def *def, cJSON **owner)
{
    *owner = NULL;
    if (!text || !text[0])
        return bc_error(BC_ERR_INVALID, "sweep: options: \"out\" (the results' directory) is "
                                        "required");
    cJSON *o = cJSON_Parse(text);
    if (!cJSON_IsObject(o)) {
        cJSON_Delete(o);
        return bc_error(BC_ERR_PARSE, "sweep: options: not a JSON object");
    }
    *owner = o;
    for (const cJSON *it = o->child; it; it = it->next) {
        if (strcmp(it->string, "out") == 0) {
            if (!cJSON_IsString(it) || !it->valuestring[0])
                return bc_error(BC_ERR_INVALID, "sweep: options.out: must be a directory name");
            def->dir = it->valuestring;
        } else if (strcmp(it->string, "threads") == 0) {
            double v = it->valuedouble;
            if (!cJSON_IsNumber(it) || !(v >= 1 && v <= 1024) || v != floor(v))
                return bc_error(BC_ERR_INVALID, "sweep: options.threads = %g: need a whole "
                                                "number from 1 to 1024",
                                cJSON_IsNumber(it) ? v : NAN);
            def->threads = (int)v;
        } else if (strcmp(it->string, "resume") == 0) {
            if (!cJSON_IsBool(it))
                return bc_error(BC_ERR_INVALID, "sweep: options.resume: must be true or false");
            def->resume = cJSON_IsTrue(it);
        } else {
            return bc_error(BC_ERR_INVALID, "sweep: options.%s: unknown (out, threads, resume)",
                            it->string);
        }
    }
    if (!def->dir)
        return bc_error(BC_ERR_INVALID, "sweep: options: \"out\" (the results' directory) is "
                                        "required");
    return BC_OK;
}

int bc_api_sweep_run(const char *spec_text, const char *options_json, bc_api_observer observer,
                     void *user, char **summary_json)
{
    if (!summary_json)
        return bc_error(BC_ERR_INVALID, "sweep: the summary's pointer is NULL");
    *summary_json = NULL;
    if (!spec_text || !spec_text[0])
        return bc_error(BC_ERR_INVALID, "sweep: no spec given");
    bc_sweep_dir_def def;
    bc_sweep_dir_def_init(&def);
    cJSON *opts = NULL;
    int s = read_options(options_json, &def, &opts);
    bc_sweep_spec *spec = NULL;
    if (s == BC_OK)
        s = spec_text[0] == '@' ? bc_sweep_spec_load(spec_text + 1, &spec)
                                : bc_sweep_spec_parse(spec_text, "spec", NULL, &spec);
    if (s) {
        cJSON_Delete(opts);
        return s;
    }
    def.spec = spec;
    bc_api_relay_ctx rl = {observer, user};
    bc_observer obs = {observer ? bc_api_relay : NULL, &rl};
    bc_sweep_dir_result r;
    s = bc_sweep_run_dir(&def, &obs, &r);
    /* the summary whenever rows were computed or held: a stop keeps them */
    if (s == BC_OK || r.stats.rows > 0 || r.held > 0) {
        char msg[1024];
        snprintf(msg, sizeof msg, "%s", s ? bc_last_error() : "");
        char *text = bc_sweep_summary_json(spec, &r);
        cJSON *sum = text ? cJSON_Parse(text) : NULL;
        bc_io_free(text);
        if (!sum) {
            bc_sweep_dir_result_free(&r);
            bc_sweep_spec_destroy(spec);
            cJSON_Delete(opts);
            return bc_error(BC_ERR_NOMEM, "sweep: out of memory for the summary");
        }
        cJSON_AddNumberToObject(sum, "seconds", r.stats.seconds);
        char path[4200];
        snprintf(path, sizeof path, "%s/results.sqlite", def.dir);
        cJSON_AddStringToObject(sum, "store", path);
        snprintf(path, sizeof path, "%s/results.csv", def.dir);
        cJSON_AddStringToObject(sum, "table", path);
        cJSON_AddStringToObject(sum, "message", msg);
        *summary_json = cJSON_PrintUnformatted(sum); /* bc_api_free: cJSON_free */
        cJSON_Delete(sum);
        if (!*summary_json && s == BC_OK)
            s = bc_error(BC_ERR_NOMEM, "sweep: out of memory for the summary");
        else if (s)
            bc_error(s, "%s", msg); /* the run's own message, kept as the last error */
    }
    bc_sweep_dir_result_free(&r);
    bc_sweep_spec_destroy(spec);
    cJSON_Delete(opts);
    return s;
}
