/* bubblecast serve: the studio, a local web page to turn a recipe's knobs and watch the
 * section, kappa(P) and the actuator in 3D. The page and its scripts are built into the tool
 * (studio_files.h); its JSON endpoints run the library's experiments on the server's worker
 * threads (one per connection, libmicrohttpd) and answer what the commands print with
 * --format json. A newer request from the same page for the same endpoint stops the one it
 * replaces (the experiment's observer returns "stop"). */
#include "cli.h"

#include "commands.h"
#include "studio_files.h"

#include "bubblecast/exp_bend.h"
#include "bubblecast/exp_chain.h"
#include "bubblecast/exp_rod.h"
#include "bubblecast/io.h"
#include "bubblecast/options.h"

#include <arpa/inet.h>
#include <cjson/cJSON.h>
#include <dlfcn.h>
#include <errno.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/socket.h>
#include <time.h>

enum { BODY_MAX = 4 << 20, CLIENTS = 64, PORT_DEFAULT = 8531 };
/* What one request may ask: the rod's nodes times its points and shapes (a larger run is the
 * command line's), and its time. */
#define ROD_BUDGET 4e6
#define DEADLINE_S 60.0

static void usage(FILE *out)
{
    fprintf(out,
            "usage: bubblecast serve [design.json] [--port N] [--host H] [--web DIR]\n\n"
            "The studio: a page in your browser with the recipe's controls (material, R, Ca,\n"
            "tau_w, a segment's wait) and the pressure, the section, kappa(P), the actuator in\n"
            "3D (drag to rotate, scroll to zoom) and its motion. Open the address it prints.\n\n"
            "  --port N    the port (default %d; 0: any free one)\n"
            "  --host H    the address to listen on (default 127.0.0.1: this machine only;\n"
            "              0.0.0.0 lets anyone on the network run computations on it)\n"
            "  --web DIR   serve the page from DIR (the source tree's web/) instead of the\n"
            "              copy built into the tool: edit and reload\n\n"
            "JSON endpoints (the body is a design file's JSON, the options those of the\n"
            "command without their dashes; the answer is what the command prints with\n"
            "--format json):\n"
            "  POST /api/cast               bubblecast cast\n"
            "  POST /api/bend?pressure=0:40kPa:21&model=scaling   bubblecast bend\n"
            "  POST /api/rod?scenario=hang&pressure=0:30kPa:31    bubblecast rod\n"
            "  POST /api/run                bubblecast run --format json\n"
            "  GET  /api/design             the design the studio started with\n"
            "  GET  /api/materials          bubblecast materials --format json\n"
            "A bad body or option is 400 with the command's message; a request replaced by a\n"
            "newer one from the same page (header X-Bubblecast-Client) is 409. Stop with\n"
            "Ctrl-C.\n",
            PORT_DEFAULT);
}

/* ---- libmicrohttpd, loaded when the studio starts ---------------------------------------
 * The HTTP library (and the TLS stack it links) is loaded by `serve` alone, so that every
 * other command starts without it: faster, and within a small memory limit. */

static struct {
    struct MHD_Daemon *(*start_daemon)(unsigned int, uint16_t, MHD_AcceptPolicyCallback, void *,
                                       MHD_AccessHandlerCallback, void *, ...);
    void (*stop_daemon)(struct MHD_Daemon *);
    const union MHD_DaemonInfo *(*get_daemon_info)(struct MHD_Daemon *, enum MHD_DaemonInfoType,
                                                   ...);
    struct MHD_Response *(*create_response_from_buffer)(size_t, void *,
                                                        enum MHD_ResponseMemoryMode);
    enum MHD_Result (*add_response_header)(struct MHD_Response *, const char *, const char *);
    enum MHD_Result (*queue_response)(struct MHD_Connection *, unsigned int,
                                      struct MHD_Response *);
    void (*destroy_response)(struct MHD_Response *);
    const char *(*lookup_connection_value)(struct MHD_Connection *, enum MHD_ValueKind,
                                           const char *);
    int (*get_connection_values)(struct MHD_Connection *, enum MHD_ValueKind,
                                 MHD_KeyValueIterator, void *);
    const union MHD_ConnectionInfo *(*get_connection_info)(struct MHD_Connection *,
                                                           enum MHD_ConnectionInfoType, ...);
} mhd;

static int mhd_load(void)
{
    static const char *const names[] = {"libmicrohttpd.so.12", "libmicrohttpd.so"};
    void *lib = NULL;
    for (size_t k = 0; !lib && k < sizeof names / sizeof names[0]; k++)
        lib = dlopen(names[k], RTLD_NOW | RTLD_LOCAL);
    if (!lib)
        return cli_error(CLI_FAILED, "serve: the studio needs libmicrohttpd (Debian: apt install "
                                     "libmicrohttpd12): %s", dlerror());
    static const char *const symbols[] = {
        "MHD_start_daemon",        "MHD_stop_daemon",      "MHD_get_daemon_info",
        "MHD_create_response_from_buffer", "MHD_add_response_header", "MHD_queue_response",
        "MHD_destroy_response",    "MHD_lookup_connection_value", "MHD_get_connection_values",
        "MHD_get_connection_info"};
    void (**slots[])(void) = {
        (void (**)(void))&mhd.start_daemon,        (void (**)(void))&mhd.stop_daemon,
        (void (**)(void))&mhd.get_daemon_info,     (void (**)(void))&mhd.create_response_from_buffer,
        (void (**)(void))&mhd.add_response_header, (void (**)(void))&mhd.queue_response,
        (void (**)(void))&mhd.destroy_response,    (void (**)(void))&mhd.lookup_connection_value,
        (void (**)(void))&mhd.get_connection_values, (void (**)(void))&mhd.get_connection_info};
    for (size_t k = 0; k < sizeof symbols / sizeof symbols[0]; k++) {
        void *sym = dlsym(lib, symbols[k]);
        if (!sym)
            return cli_error(CLI_FAILED, "serve: libmicrohttpd has no %s: %s", symbols[k],
                             dlerror());
        memcpy(slots[k], &sym, sizeof sym);
    }
    return CLI_OK;
}

/* ---- the requests in flight, by page and endpoint ------------------------------------- */

typedef struct flight {
    char client[64];
    char endpoint[16];
    atomic_int *stop;
} flight;

static pthread_mutex_t g_flights_lock = PTHREAD_MUTEX_INITIALIZER;
static flight g_flights[CLIENTS];

/* Stop the request this one replaces, and register this one. */
static void flight_begin(const char *client, const char *endpoint, atomic_int *stop)
{
    if (!client || !client[0])
        return;
    pthread_mutex_lock(&g_flights_lock);
    int free_slot = -1, k;
    for (k = 0; k < CLIENTS; k++) {
        flight *f = &g_flights[k];
        if (f->stop && strcmp(f->client, client) == 0 && strcmp(f->endpoint, endpoint) == 0) {
            atomic_store(f->stop, 1);
            break;
        }
        if (!f->stop && free_slot < 0)
            free_slot = k;
    }
    if (k == CLIENTS)
        k = free_slot;
    if (k >= 0) {
        snprintf(g_flights[k].client, sizeof g_flights[k].client, "%s", client);
        snprintf(g_flights[k].endpoint, sizeof g_flights[k].endpoint, "%s", endpoint);
        g_flights[k].stop = stop;
    }
    pthread_mutex_unlock(&g_flights_lock);
}

static void flight_end(atomic_int *stop)
{
    pthread_mutex_lock(&g_flights_lock);
    for (int k = 0; k < CLIENTS; k++)
        if (g_flights[k].stop == stop)
            g_flights[k].stop = NULL;
    pthread_mutex_unlock(&g_flights_lock);
}

/* Why a computation stopped early. */
enum { GO_ON = 0, REPLACED, GONE, TOO_LONG, QUITTING };

static atomic_int g_quit; /* the studio is stopping: every computation stops */

/* A request in flight: its stop flag (set by the newer request that replaces it), its
 * client's socket, its start. */
typedef struct flight_ctx {
    atomic_int stop;
    int fd;   /* -1: unknown */
    double t0;
    int why;  /* set by the observer */
} flight_ctx;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The page hung up (the connection closed or reset): nobody waits for the answer. */
static bool client_gone(int fd)
{
    if (fd < 0)
        return false;
    struct pollfd p = {fd, POLLIN, 0};
    if (poll(&p, 1, 0) <= 0)
        return false;
    if (p.revents & (POLLERR | POLLHUP | POLLNVAL))
        return true;
    char b; /* readable with nothing to read: the other side closed */
    return (p.revents & POLLIN) && recv(fd, &b, 1, MSG_PEEK | MSG_DONTWAIT) == 0;
}

static int observe_stop(const bc_event *e, void *user)
{
    (void)e;
    flight_ctx *f = user;
    f->why = atomic_load(&g_quit)             ? QUITTING
             : atomic_load(&f->stop)          ? REPLACED
             : now_s() - f->t0 > DEADLINE_S   ? TOO_LONG
             : client_gone(f->fd)             ? GONE
                                              : GO_ON;
    return f->why != GO_ON;
}

/* ---- answers ---------------------------------------------------------------------------- */

typedef struct server {
    const char *web_dir; ///< NULL: the copies built in
    char *design_json;   ///< the design the studio started with (resolved)
} server;

typedef struct answer {
    unsigned status;
    char *body; ///< malloc'd
    size_t size;
    const char *type;
} answer;

static void answer_text(answer *a, unsigned status, const char *type, char *body)
{
    a->status = status;
    a->type = type;
    a->body = body;
    a->size = body ? strlen(body) : 0;
}

/* {"error": message} (and "cancelled": true for 409), or the partial result's JSON. */
static void answer_error(answer *a, unsigned status, const char *message, const char *partial)
{
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "error", message);
    if (status == MHD_HTTP_CONFLICT)
        cJSON_AddBoolToObject(j, "cancelled", 1);
    if (partial) {
        cJSON *p = cJSON_Parse(partial);
        if (p)
            cJSON_AddItemToObject(j, "result", p);
    }
    char *text = cJSON_PrintUnformatted(j);
    cJSON_Delete(j);
    size_t n = text ? strlen(text) : 0;
    char *body = malloc(n + 2);
    if (body) {
        memcpy(body, text ? text : "", n);
        body[n] = '\n';
        body[n + 1] = '\0';
    }
    cJSON_free(text);
    answer_text(a, status, "application/json; charset=utf-8", body);
}

/* What the command prints: the JSON and a newline. */
static void answer_json(answer *a, char *json)
{
    if (!json) {
        answer_error(a, MHD_HTTP_INTERNAL_SERVER_ERROR, "out of memory: the result's JSON", NULL);
        return;
    }
    size_t n = strlen(json);
    char *body = malloc(n + 2);
    if (body) {
        memcpy(body, json, n);
        body[n] = '\n';
        body[n + 1] = '\0';
    }
    bc_io_free(json);
    if (!body) {
        answer_error(a, MHD_HTTP_INTERNAL_SERVER_ERROR, "out of memory: the answer", NULL);
        return;
    }
    answer_text(a, MHD_HTTP_OK, "application/json; charset=utf-8", body);
}

/* The status of a failed run: bad input 400, replaced 409, a computation that failed 422. */
static unsigned http_status(int s)
{
    return s == BC_ERR_INVALID || s == BC_ERR_PARSE ? MHD_HTTP_BAD_REQUEST
           : s == BC_CANCELLED                                          ? MHD_HTTP_CONFLICT
           : s == BC_ERR_NOMEM ? MHD_HTTP_INTERNAL_SERVER_ERROR
                               : MHD_HTTP_UNPROCESSABLE_CONTENT;
}

static const char k_cancelled[] = "cancelled: a newer request from this page replaced it";

/* The answer of a computation the observer stopped (false: it was not stopped). */
static bool answer_stopped(answer *a, const flight_ctx *f)
{
    char msg[200];
    switch (f->why) {
    case REPLACED:
        answer_error(a, MHD_HTTP_CONFLICT, k_cancelled, NULL);
        return true;
    case TOO_LONG:
        snprintf(msg, sizeof msg, "stopped: the computation took longer than the studio's "
                 "%g s (run it with the command line)", DEADLINE_S);
        answer_error(a, MHD_HTTP_UNPROCESSABLE_CONTENT, msg, NULL);
        return true;
    case GONE:
        answer_error(a, MHD_HTTP_CONFLICT, "stopped: the page hung up", NULL);
        return true;
    case QUITTING:
        answer_error(a, MHD_HTTP_SERVICE_UNAVAILABLE, "stopped: the studio is stopping", NULL);
        return true;
    default:
        return false;
    }
}

/* ---- the experiments -------------------------------------------------------------------- */

typedef struct request {
    char *body;
    size_t size;
    bool too_large;
    cJSON *options; ///< the query's options, dashes as underscores
    char client[64];
    char query_error[200]; ///< what is wrong with the query itself ("" if nothing)
} request;

/* Well-formed UTF-8 (no overlong forms, no surrogates, at most U+10FFFF). */
static bool utf8(const char *t)
{
    const unsigned char *u = (const unsigned char *)t;
    while (*u) {
        int n = *u < 0x80 ? 0 : (*u >> 5) == 6 ? 1 : (*u >> 4) == 14 ? 2 : (*u >> 3) == 30 ? 3 : -1;
        if (n < 0 || (n == 1 && *u < 0xC2))
            return false;
        unsigned cp = n == 0 ? *u : *u & (0x3F >> n);
        for (int k = 1; k <= n; k++) {
            if ((u[k] & 0xC0) != 0x80)
                return false;
            cp = cp << 6 | (u[k] & 0x3F);
        }
        if ((n == 2 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) ||
            (n == 3 && (cp < 0x10000 || cp > 0x10FFFF)))
            return false;
        u += n + 1;
    }
    return true;
}

static enum MHD_Result collect_option(void *cls, enum MHD_ValueKind kind, const char *key,
                                      const char *value)
{
    (void)kind;
    request *rq = cls;
    cJSON *o = rq->options;
    if (rq->query_error[0])
        return MHD_YES;
    if (!utf8(key) || (value && !utf8(value))) {
        snprintf(rq->query_error, sizeof rq->query_error, "the query is not UTF-8 text (an "
                 "option's name or value)");
        return MHD_YES;
    }
    char k[64];
    if (strlen(key) >= sizeof k) {
        snprintf(rq->query_error, sizeof rq->query_error, "an option's name of %zu characters: "
                 "not an option", strlen(key));
        return MHD_YES;
    }
    bc_option_key(key, k, sizeof k);
    cJSON *v;
    /* a flag: ?planar or ?planar=true */
    if ((strcmp(k, "planar") == 0 || strcmp(k, "gravity") == 0) &&
        (!value || !value[0] || strcmp(value, "true") == 0 || strcmp(value, "false") == 0))
        v = cJSON_CreateBool(!value || strcmp(value, "false") != 0);
    else
        v = cJSON_CreateString(value ? value : "");
    if (cJSON_GetObjectItemCaseSensitive(o, k)) {
        /* as the command line: an option given twice is refused */
        cJSON_Delete(v);
        char opt[80];
        bc_option_spelled(k, opt, sizeof opt);
        snprintf(rq->query_error, sizeof rq->query_error, "option %s given twice (give it once)",
                 opt);
        return MHD_YES;
    }
    cJSON_AddItemToObject(o, k, v);
    return MHD_YES;
}

/* The query's options read into an experiment's definition by the library, or the 400 of
 * its message (false). */
static bool options_into(const request *rq, answer *a, int (*read)(const char *, void *),
                         void *def)
{
    char *opt = cJSON_PrintUnformatted(rq->options);
    if (!opt) {
        answer_error(a, MHD_HTTP_INTERNAL_SERVER_ERROR, "out of memory: the options", NULL);
        return false;
    }
    int s = read(opt, def);
    cJSON_free(opt);
    if (s)
        answer_error(a, http_status(s), bc_last_error(), NULL);
    return s == BC_OK;
}

static int read_bend(const char *json, void *def) { return bc_exp_bend_def_from_json(json, def); }
static int read_rod(const char *json, void *def) { return bc_exp_rod_def_from_json(json, def); }

/* The experiments whose recipe is the design alone refuse options. */
static bool no_options(const request *rq, answer *a, const char *what)
{
    if (cJSON_GetArraySize(rq->options) == 0)
        return true;
    char msg[256];
    snprintf(msg, sizeof msg, "--%s: not an option of the %s (its recipe is the design, the "
             "request's body)", rq->options->child->string, what);
    answer_error(a, MHD_HTTP_BAD_REQUEST, msg, NULL);
    return false;
}

static void run_cast(const bc_design *d, const request *rq, answer *a, flight_ctx *f)
{
    (void)f;
    if (!no_options(rq, a, "cast experiment"))
        return;
    bc_exp_cast_def def;
    bc_exp_cast_def_init(&def);
    def.design = d;
    bc_exp_cast_result *r = NULL;
    int s = bc_exp_cast_run(&def, NULL, &r);
    if (s || !r) {
        answer_error(a, http_status(s), bc_last_error(), NULL);
        bc_exp_cast_destroy(r);
        return;
    }
    answer_json(a, bc_exp_cast_json(r));
    bc_exp_cast_destroy(r);
}

static void run_bend(const bc_design *d, const request *rq, answer *a, flight_ctx *f)
{
    bc_exp_bend_def def;
    bc_exp_bend_def_init(&def);
    def.design = d;
    if (!options_into(rq, a, read_bend, &def))
        return;
    bc_observer obs = {observe_stop, f};
    bc_exp_bend_result *r = NULL;
    int s = bc_exp_bend_run(&def, &obs, &r);
    if (s == BC_OK && r)
        answer_json(a, bc_exp_bend_json(r));
    else if (!answer_stopped(a, f))
        answer_error(a, http_status(s), bc_last_error(), NULL);
    bc_exp_bend_destroy(r);
}

static void run_rod(const bc_design *d, const request *rq, answer *a, flight_ctx *f)
{
    bc_exp_rod_def def;
    bc_exp_rod_def_init(&def);
    def.design = d;
    if (!options_into(rq, a, read_rod, &def))
        return;
    double points = (def.pressure_points > 0 ? def.pressure_points : 41) +
                    (def.curvature_points > 0 ? def.curvature_points : 0) +
                    (def.elongation_points > 0 ? def.elongation_points : 0) + def.shapes;
    if ((def.segments + 1.0) * points > ROD_BUDGET) {
        char msg[300];
        snprintf(msg, sizeof msg, "--nodes %d with %g points and shapes: the studio runs at most "
                 "%g node-points a request (run it with bubblecast rod)", def.segments,
                 points, ROD_BUDGET);
        answer_error(a, MHD_HTTP_BAD_REQUEST, msg, NULL);
        return;
    }
    bc_observer obs = {observe_stop, f};
    bc_exp_rod_result *r = NULL;
    int s = bc_exp_rod_run(&def, &obs, &r);
    if (s == BC_OK && r) {
        answer_json(a, bc_exp_rod_json(r));
    } else if (answer_stopped(a, f)) {
    } else {
        /* the message the command prints; the branch up to where it stopped beside it */
        char *partial = r ? bc_exp_rod_json(r) : NULL;
        answer_error(a, http_status(s), r && r->run.message[0] ? r->run.message : bc_last_error(),
                     partial);
        bc_io_free(partial);
    }
    bc_exp_rod_destroy(r);
}

static void run_chain(const bc_design *d, const request *rq, answer *a, flight_ctx *f)
{
    if (!no_options(rq, a, "run"))
        return;
    bc_exp_chain_def def;
    bc_exp_chain_def_init(&def);
    def.design = d;
    def.program_curves = true; /* as bubblecast run (its shapes are for its pictures) */
    bc_observer obs = {observe_stop, f};
    bc_exp_chain_result *r = NULL;
    int s = bc_exp_chain_run(&def, &obs, &r);
    if (r && f->why == GO_ON)
        answer_json(a, bc_exp_chain_json(r));
    else if (!answer_stopped(a, f))
        answer_error(a, http_status(s), bc_last_error(), NULL);
    bc_exp_chain_destroy(r);
}

typedef void (*experiment_fn)(const bc_design *d, const request *rq, answer *a,
                              flight_ctx *f);

static const struct {
    const char *name;
    experiment_fn run;
} k_experiments[] = {
    {"cast", run_cast}, {"bend", run_bend}, {"rod", run_rod}, {"run", run_chain}};

static void run_experiment(experiment_fn fn, const char *name, const request *rq, int fd,
                           answer *a)
{
    bc_design *d = malloc(sizeof *d);
    if (!d) {
        answer_error(a, MHD_HTTP_INTERNAL_SERVER_ERROR, "out of memory: the design", NULL);
        return;
    }
    bc_design_init(d);
    /* a body names no files: the studio reads nothing but what it is sent */
    int s = rq->size && memchr(rq->body, '\0', rq->size)
                ? (answer_error(a, MHD_HTTP_BAD_REQUEST, "design: a NUL byte in the body: not a "
                                                         "JSON text", NULL),
                   -100)
            : rq->size ? bc_design_parse_at(rq->body, "design", BC_DESIGN_NO_FILES, d)
                       : BC_OK;
    if (s == -100) {
        free(d);
        return;
    }
    if (s) {
        answer_error(a, http_status(s), bc_last_error(), NULL);
        free(d);
        return;
    }
    flight_ctx f = {0, fd, now_s(), GO_ON};
    flight_begin(rq->client, name, &f.stop);
    fn(d, rq, a, &f);
    flight_end(&f.stop);
    free(d);
}

/* ---- static files ----------------------------------------------------------------------- */

static const char *mime_of(const char *path)
{
    const char *dot = strrchr(path, '.');
    static const char *const map[][2] = {
        {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
        {".css", "text/css; charset=utf-8"},   {".svg", "image/svg+xml"},
        {".png", "image/png"},                 {".json", "application/json; charset=utf-8"},
        {".webm", "video/webm"},               {".mp4", "video/mp4"}};
    for (size_t k = 0; dot && k < sizeof map / sizeof map[0]; k++)
        if (strcmp(dot, map[k][0]) == 0)
            return map[k][1];
    return "application/octet-stream";
}

/* A served name: letters, digits, '.', '-' and '_', not starting with '.'. */
static bool plain_name(const char *name)
{
    if (!name[0] || name[0] == '.' || strlen(name) > 128)
        return false;
    for (const char *c = name; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') ||
              *c == '.' || *c == '-' || *c == '_'))
            return false;
    return true;
}

static char *read_file(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *buf = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (n + 65536 > cap) {
            char *b = realloc(buf, cap = 2 * cap + 65536);
            if (!b) {
                free(buf);
                fclose(f);
                return NULL;
            }
            buf = b;
        }
        size_t got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0)
            break;
    }
    fclose(f);
    *size = n;
    return buf;
}

static void serve_file(const server *srv, const char *url, answer *a)
{
    const char *name = NULL, *dir = NULL;
    if (strcmp(url, "/") == 0 || strcmp(url, "/index.html") == 0)
        name = "index.html", dir = "studio";
    else if (strncmp(url, "/studio/", 8) == 0)
        name = url + 8, dir = "studio";
    else if (strncmp(url, "/vendor/", 8) == 0)
        name = url + 8, dir = "vendor";
    if (!name || !plain_name(name)) {
        answer_error(a, MHD_HTTP_NOT_FOUND, "no such page", NULL);
        return;
    }
    const studio_file *f = studio_file_find(dir, name);
    if (srv->web_dir && f) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", srv->web_dir, f->source);
        size_t n = 0;
        char *body = read_file(path, &n);
        if (!body) {
            char msg[4200];
            snprintf(msg, sizeof msg, "%s: cannot read it: %s", path, strerror(errno));
            answer_error(a, MHD_HTTP_NOT_FOUND, msg, NULL);
            return;
        }
        a->status = MHD_HTTP_OK, a->body = body, a->size = n, a->type = mime_of(name);
        return;
    }
    if (!f) {
        answer_error(a, MHD_HTTP_NOT_FOUND, "no such page", NULL);
        return;
    }
    char *body = malloc(f->size ? f->size : 1);
    if (!body) {
        answer_error(a, MHD_HTTP_INTERNAL_SERVER_ERROR, "out of memory", NULL);
        return;
    }
    memcpy(body, f->data, f->size);
    a->status = MHD_HTTP_OK, a->body = body, a->size = f->size, a->type = mime_of(name);
}

/* ---- the HTTP side ---------------------------------------------------------------------- */

static bool loopback_only;
static char listen_host[80]; /* as the address printed names it: "127.0.0.2", "[::1]" */

/* The Host header names this machine (a page elsewhere cannot reach the studio through a
 * name of its own that resolves here: DNS rebinding). */
static bool host_allowed(const char *host)
{
    if (!loopback_only)
        return true;
    if (!host)
        return false;
    char h[256];
    snprintf(h, sizeof h, "%s", host);
    char *colon = h[0] == '[' ? strstr(h, "]:") : strrchr(h, ':');
    if (colon)
        colon[h[0] == '[' ? 1 : 0] = '\0';
    return strcmp(h, "127.0.0.1") == 0 || strcmp(h, "localhost") == 0 ||
           strcmp(h, "[::1]") == 0 || strcmp(h, listen_host) == 0;
}

static enum MHD_Result send_answer(struct MHD_Connection *c, answer *a)
{
    struct MHD_Response *r =
        mhd.create_response_from_buffer(a->size, a->body ? a->body : (void *)"",
                                        a->body ? MHD_RESPMEM_MUST_FREE : MHD_RESPMEM_PERSISTENT);
    if (!r) {
        free(a->body);
        return MHD_NO;
    }
    mhd.add_response_header(r, "Content-Type", a->type ? a->type : "text/plain");
    mhd.add_response_header(r, "Cache-Control", "no-store");
    mhd.add_response_header(r, "X-Content-Type-Options", "nosniff");
    enum MHD_Result ok = mhd.queue_response(c, a->status, r);
    mhd.destroy_response(r);
    return ok;
}

static enum MHD_Result handle(void *cls, struct MHD_Connection *c, const char *url,
                              const char *method, const char *version, const char *data,
                              size_t *data_size, void **con_cls)
{
    (void)version;
    server *srv = cls;
    request *rq = *con_cls;
    if (!rq) {
        rq = calloc(1, sizeof *rq);
        if (!rq)
            return MHD_NO;
        *con_cls = rq;
        /* refused before the body is read: a foreign page's name, a body too large */
        answer early = {0};
        const char *length = mhd.lookup_connection_value(c, MHD_HEADER_KIND, "Content-Length");
        if (!host_allowed(mhd.lookup_connection_value(c, MHD_HEADER_KIND, "Host")))
            answer_error(&early, MHD_HTTP_FORBIDDEN, "the studio answers pages of this machine "
                                                     "only (Host: localhost or 127.0.0.1)", NULL);
        else if (length && strtod(length, NULL) > BODY_MAX)
            answer_error(&early, MHD_HTTP_CONTENT_TOO_LARGE, "the design is larger than 4 MiB",
                         NULL);
        if (early.status)
            return send_answer(c, &early);
        return MHD_YES;
    }
    if (*data_size) {
        if (!rq->too_large && rq->size + *data_size <= BODY_MAX) {
            char *b = realloc(rq->body, rq->size + *data_size + 1);
            if (b) {
                memcpy(b + rq->size, data, *data_size);
                rq->size += *data_size;
                b[rq->size] = '\0';
                rq->body = b;
            } else {
                rq->too_large = true;
            }
        } else {
            rq->too_large = true;
        }
        *data_size = 0;
        return MHD_YES;
    }
    answer a = {0};
    if (!host_allowed(mhd.lookup_connection_value(c, MHD_HEADER_KIND, "Host"))) {
        answer_error(&a, MHD_HTTP_FORBIDDEN, "the studio answers pages of this machine only "
                                             "(Host: localhost or 127.0.0.1)", NULL);
        return send_answer(c, &a);
    }
    bool get = strcmp(method, "GET") == 0 || strcmp(method, "HEAD") == 0;
    bool post = strcmp(method, "POST") == 0;
    if (strncmp(url, "/api/", 5) != 0) {
        if (get)
            serve_file(srv, url, &a);
        else
            answer_error(&a, MHD_HTTP_METHOD_NOT_ALLOWED, "the page's files are read with GET",
                         NULL);
        return send_answer(c, &a);
    }
    const char *api = url + 5;
    if (get && strcmp(api, "design") == 0) {
        answer_text(&a, MHD_HTTP_OK, "application/json; charset=utf-8", strdup(srv->design_json));
        return send_answer(c, &a);
    }
    if (get && strcmp(api, "materials") == 0) {
        answer_json(&a, bc_materials_json());
        return send_answer(c, &a);
    }
    for (size_t k = 0; k < sizeof k_experiments / sizeof k_experiments[0]; k++) {
        if (strcmp(api, k_experiments[k].name) != 0)
            continue;
        const char *type = mhd.lookup_connection_value(c, MHD_HEADER_KIND, "Content-Type");
        if (!post)
            answer_error(&a, MHD_HTTP_METHOD_NOT_ALLOWED,
                         "POST the design's JSON to run the experiment", NULL);
        else if (!type || strncasecmp(type, "application/json", 16) != 0 ||
                 (type[16] && type[16] != ';' && type[16] != ' '))
            /* a form of another site cannot send it without asking first (CORS) */
            answer_error(&a, MHD_HTTP_UNSUPPORTED_MEDIA_TYPE,
                         "the body is a design's JSON: Content-Type: application/json", NULL);
        else if (rq->too_large)
            answer_error(&a, MHD_HTTP_CONTENT_TOO_LARGE, "the design is larger than 4 MiB",
                         NULL);
        else {
            rq->options = cJSON_CreateObject();
            const char *client =
                mhd.lookup_connection_value(c, MHD_HEADER_KIND, "X-Bubblecast-Client");
            if (client && strlen(client) >= sizeof rq->client) {
                answer_error(&a, MHD_HTTP_BAD_REQUEST, "X-Bubblecast-Client: at most 63 "
                                                       "characters", NULL);
                return send_answer(c, &a);
            }
            snprintf(rq->client, sizeof rq->client, "%s", client ? client : "");
            if (!rq->options)
                answer_error(&a, MHD_HTTP_INTERNAL_SERVER_ERROR, "out of memory", NULL);
            else {
                mhd.get_connection_values(c, MHD_GET_ARGUMENT_KIND, collect_option, rq);
                const union MHD_ConnectionInfo *ci =
                    mhd.get_connection_info(c, MHD_CONNECTION_INFO_CONNECTION_FD);
                if (rq->query_error[0])
                    answer_error(&a, MHD_HTTP_BAD_REQUEST, rq->query_error, NULL);
                else
                    run_experiment(k_experiments[k].run, k_experiments[k].name, rq,
                                   ci ? (int)ci->connect_fd : -1, &a);
            }
        }
        return send_answer(c, &a);
    }
    answer_error(&a, MHD_HTTP_NOT_FOUND, "no such endpoint: /api/cast, /api/bend, /api/rod, "
                                         "/api/run, /api/design, /api/materials", NULL);
    return send_answer(c, &a);
}

static void completed(void *cls, struct MHD_Connection *c, void **con_cls,
                      enum MHD_RequestTerminationCode why)
{
    (void)cls, (void)c, (void)why;
    request *rq = *con_cls;
    if (!rq)
        return;
    free(rq->body);
    cJSON_Delete(rq->options);
    free(rq);
    *con_cls = NULL;
}

/* ---- the command ------------------------------------------------------------------------ */

int bc_cmd_serve(int argc, char **argv)
{
    if (cli_help_asked(argc, argv)) {
        usage(stdout);
        return CLI_OK;
    }
    const char *path = NULL, *host = "127.0.0.1", *web = NULL;
    long port = PORT_DEFAULT;
    int s = cli_find_design(argc, argv, "serve", NULL, &path);
    if (s)
        return s;
    for (int i = 1; i < argc; i++) {
        const char *v;
        bool missing;
        if (argv[i] == path)
            continue;
        if (cli_option(argc, argv, &i, "--port", &v, &missing)) {
            char *end = NULL;
            port = missing ? -1 : strtol(v, &end, 10);
            if (missing || end == v || *end || port < 0 || port > 65535)
                return cli_error(CLI_BAD_INPUT, "--port '%s': must be a whole number in [0, "
                                                "65535] (0: any free port)",
                                 missing ? "" : v);
        } else if (cli_option(argc, argv, &i, "--host", &v, &missing)) {
            if (missing || !v[0])
                return cli_error(CLI_BAD_INPUT, "--host needs an address, e.g. 127.0.0.1");
            host = v;
        } else if (cli_option(argc, argv, &i, "--web", &v, &missing)) {
            if (missing || !v[0])
                return cli_error(CLI_BAD_INPUT, "--web needs a directory (the source's web/)");
            web = v;
        } else {
            return cli_error(CLI_BAD_INPUT,
                             "serve: unknown option '%s' (see bubblecast serve --help)", argv[i]);
        }
    }
    struct sockaddr_in a4;
    struct sockaddr_in6 a6;
    memset(&a4, 0, sizeof a4);
    memset(&a6, 0, sizeof a6);
    bool v6 = strchr(host, ':') != NULL;
    if (v6 ? inet_pton(AF_INET6, host, &a6.sin6_addr) != 1
           : inet_pton(AF_INET, host, &a4.sin_addr) != 1)
        return cli_error(CLI_BAD_INPUT, "--host '%s': not a numeric IPv4 or IPv6 address (e.g. "
                                        "127.0.0.1, ::1 or 0.0.0.0)", host);
    a4.sin_family = AF_INET, a4.sin_port = htons((uint16_t)port);
    a6.sin6_family = AF_INET6, a6.sin6_port = htons((uint16_t)port);
    loopback_only = v6 ? IN6_IS_ADDR_LOOPBACK(&a6.sin6_addr)
                       : (ntohl(a4.sin_addr.s_addr) >> 24) == 127;
    snprintf(listen_host, sizeof listen_host, v6 ? "[%s]" : "%s", host);
    if (web) {
        char probe[4096];
        snprintf(probe, sizeof probe, "%s/studio/index.html", web);
        FILE *f = fopen(probe, "rb");
        if (!f)
            return cli_error(CLI_BAD_INPUT, "--web %s: no studio/index.html in it (%s)", web,
                             strerror(errno));
        fclose(f);
    }
    static bc_design d;
    if ((s = cli_load_design(path, &d)) || (s = mhd_load()))
        return s;
    server srv = {web, bc_design_to_json(&d)};
    if (!srv.design_json)
        return cli_error(CLI_FAILED, "out of memory: the design");

    /* SIGINT and SIGTERM end the studio: blocked in every thread, waited for here */
    sigset_t stop_signals;
    sigemptyset(&stop_signals);
    sigaddset(&stop_signals, SIGINT);
    sigaddset(&stop_signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &stop_signals, NULL);
    signal(SIGPIPE, SIG_IGN);

    struct MHD_Daemon *daemon = mhd.start_daemon(
        MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_THREAD_PER_CONNECTION | (v6 ? MHD_USE_IPv6 : 0),
        (uint16_t)port, NULL, NULL, handle, &srv, MHD_OPTION_SOCK_ADDR,
        v6 ? (struct sockaddr *)&a6 : (struct sockaddr *)&a4, MHD_OPTION_NOTIFY_COMPLETED,
        completed, NULL, MHD_OPTION_CONNECTION_LIMIT, (unsigned)CLIENTS,
        MHD_OPTION_CONNECTION_TIMEOUT, 30u, MHD_OPTION_END);
    if (!daemon) {
        pthread_sigmask(SIG_UNBLOCK, &stop_signals, NULL);
        bc_io_free(srv.design_json);
        return cli_error(CLI_FAILED, "serve: cannot listen on %s port %ld: %s", host, port,
                         errno ? strerror(errno) : "the address is taken or not this machine's");
    }
    const union MHD_DaemonInfo *info = mhd.get_daemon_info(daemon, MHD_DAEMON_INFO_BIND_PORT);
    unsigned bound = info ? info->port : (unsigned)port;
    if (!loopback_only)
        cli_warn("serve: listening on %s: anyone who reaches this address can run "
                 "computations here", host);
    printf("bubblecast studio: http://%s%s%s:%u/\n", v6 ? "[" : "", host, v6 ? "]" : "", bound);
    fflush(stdout);
    int sig = 0;
    sigwait(&stop_signals, &sig);
    /* every computation stops at its next step; a second Ctrl-C ends the process at once */
    atomic_store(&g_quit, 1);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    pthread_sigmask(SIG_UNBLOCK, &stop_signals, NULL);
    mhd.stop_daemon(daemon);
    bc_io_free(srv.design_json);
    return CLI_OK;
}
