/* Shared plumbing of the subcommands. */
#include "cli.h"

#include "bubblecast/experiment.h"
#include "io/result_json.h"

#include "bubblecast/base.h"
#include "bubblecast/io.h"
#include "bubblecast/options.h"
#include "bubblecast/plot.h"
#include "core/core.h"
#include "io/json_print.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The length of the UTF-8 sequence at s (1 to 4), or 0 if it is not one (overlong forms,
 * surrogates and code points past U+10FFFF included). */
static int utf8_length(const unsigned char *s)
{
    unsigned c = s[0];
    int n = c < 0x80 ? 1 : (c & 0xE0) == 0xC0 ? 2 : (c & 0xF0) == 0xE0 ? 3 : (c & 0xF8) == 0xF0 ? 4 : 0;
    if (n <= 1)
        return n;
    unsigned cp = c & (0x7F >> n);
    for (int k = 1; k < n; k++) {
        if ((s[k] & 0xC0) != 0x80)
            return 0;
        cp = (cp << 6) | (s[k] & 0x3F);
    }
    static const unsigned least[5] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < least[n] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
        return 0;
    return n;
}

/* A message on stderr as text: what the user typed may hold control characters or bytes
 * that are not UTF-8 (a binary file's first bytes), which would garble the terminal;
 * those are written \xNN. */
static void print_message(const char *prefix, const char *fmt, va_list ap)
{
    char buf[4096];
    vsnprintf(buf, sizeof buf, fmt, ap);
    fputs(prefix, stderr);
    for (const unsigned char *p = (const unsigned char *)buf; *p;) {
        int n = utf8_length(p);
        if (n == 1 && (*p >= 0x20 || *p == '\n' || *p == '\t') && *p != 0x7F) {
            fputc(*p, stderr);
            p++;
        } else if (n > 1) {
            fwrite(p, 1, (size_t)n, stderr);
            p += n;
        } else {
            fprintf(stderr, "\\x%02X", *p);
            p++;
        }
    }
    fputc('\n', stderr);
}

int cli_error(int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    print_message("bubblecast: error: ", fmt, ap);
    va_end(ap);
    return code;
}

/* The allocations refused on this thread that are not the running command's: those before
 * it began, and those of the commands it ran. */
static _Thread_local unsigned long g_refused_before;

unsigned long cli_command_begin(void)
{
    unsigned long outer = g_refused_before;
    g_refused_before = bc_alloc_refused();
    return outer;
}

int cli_command_end(unsigned long outer, int code)
{
    unsigned long mine = bc_alloc_refused() - g_refused_before;
    g_refused_before = outer + mine;
    if (code == CLI_OK && mine)
        return cli_error(CLI_FAILED, "out of memory: a part of the output could not be made");
    return code;
}

bool cli_out_of_memory(void) { return bc_alloc_refused() != g_refused_before; }

void cli_warn(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    print_message("bubblecast: warning: ", fmt, ap);
    va_end(ap);
}

int cli_exit_code(int status)
{
    switch (status) {
    case BC_OK:
    case BC_LIMIT_POINT:
        return CLI_OK;
    case BC_ERR_INVALID:
    case BC_ERR_PARSE:
    case BC_ERR_INFEASIBLE:
    case BC_ERR_IO:
        return CLI_BAD_INPUT;
    default:
        return CLI_FAILED;
    }
}

int cli_parse_format(const char *text, cli_format *out)
{
    if (text && strcmp(text, "table") == 0)
        *out = CLI_TABLE;
    else if (text && strcmp(text, "json") == 0)
        *out = CLI_JSON;
    else if (text && strcmp(text, "csv") == 0)
        *out = CLI_CSV;
    else
        return cli_error(CLI_BAD_INPUT, "--format '%s': must be table, json or csv",
                         text ? text : "");
    return CLI_OK;
}

int cli_parse_quantity(const char *option, const char *text, const char *dimension, double *out)
{
    if (bc_option_quantity(option, text, dimension, out) != BC_OK)
        return cli_error(CLI_BAD_INPUT, "%s", bc_last_error());
    return CLI_OK;
}

bool cli_option(int argc, char **argv, int *i, const char *name, const char **value, bool *missing)
{
    const char *arg = argv[*i];
    size_t len = strlen(name);
    if (strncmp(arg, name, len) != 0)
        return false;
    if (arg[len] == '=') {
        *value = arg + len + 1;
        *missing = false;
        return true;
    }
    if (arg[len] != '\0')
        return false;
    if (*i + 1 >= argc) {
        *missing = true;
        *value = NULL;
        return true;
    }
    *missing = false;
    *value = argv[++*i];
    return true;
}

/* The directories cli_out_dir_ready made, so that a command that then fails leaves none of
 * them behind empty. */
#define CLI_MADE_DIRS 32
static char g_made[CLI_MADE_DIRS][4096];
static int g_made_count;

static void made(const char *path, bool record)
{
    if (record && g_made_count < CLI_MADE_DIRS)
        snprintf(g_made[g_made_count++], sizeof g_made[0], "%s", path);
}

int cli_out_dir_mark(void) { return g_made_count; }

void cli_out_dir_release(int mark, bool failed)
{
    for (int k = g_made_count - 1; k >= mark && k >= 0; k--)
        if (failed)
            rmdir(g_made[k]); /* only if empty */
    if (mark < g_made_count)
        g_made_count = mark < 0 ? 0 : mark;
}

/* mkdir -p: 0, or errno with the part that failed in failed; record: remember what it made. */
static int make_dirs_recorded(const char *dir, char *failed, size_t size, bool record)
{
    char path[4096];
    snprintf(path, sizeof path, "%s", dir);
    snprintf(failed, size, "%s", dir);
    for (char *p = path + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(path, 0777) == 0) {
            made(path, record);
        } else if (errno != EEXIST) {
            int e = errno;
            snprintf(failed, size, "%s", path);
            return e;
        }
        *p = '/';
    }
    if (mkdir(path, 0777) == 0)
        made(path, record);
    else if (errno != EEXIST)
        return errno;
    return 0;
}

static int make_dirs(const char *dir, char *failed, size_t size)
{
    return make_dirs_recorded(dir, failed, size, false);
}

int cli_make_dir(const char *dir)
{
    if (!dir || !dir[0])
        return cli_error(CLI_BAD_INPUT, "--out '': empty directory name");
    char failed[4096];
    int e = make_dirs(dir, failed, sizeof failed);
    if (e)
        return cli_error(CLI_FAILED, "cannot create directory %s: %s", failed, strerror(e));
    return CLI_OK;
}

/* Is path a run.json the tool wrote (its opening names the tool and the command line)? */
static bool is_run_record(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0 || !S_ISREG(st.st_mode))
        return false;
    FILE *f = fopen(path, "rb");
    if (!f)
        return false;
    char head[512];
    size_t n = fread(head, 1, sizeof head - 1, f);
    fclose(f);
    head[n] = '\0';
    return strstr(head, "\"tool\"") && strstr(head, "\"bubblecast\"") &&
           strstr(head, "\"command_line\"");
}

int cli_out_dir_ready(const char *dir)
{
    if (!dir || !dir[0])
        return cli_error(CLI_BAD_INPUT, "--out '': empty directory name");
    size_t len = strlen(dir);
    if (len > CLI_OUT_DIR_MAX)
        return cli_error(CLI_BAD_INPUT, "--out: a directory name of %zu characters, at most %d",
                         len, CLI_OUT_DIR_MAX);
    char failed[4096];
    int e = make_dirs_recorded(dir, failed, sizeof failed, true);
    if (e)
        return cli_error(CLI_BAD_INPUT, "--out %s: cannot create directory %s: %s", dir, failed,
                         strerror(e));
    struct stat st;
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode))
        return cli_error(CLI_BAD_INPUT, "--out %s: not a directory", dir);
    /* can a file be made there? (permissions, a read-only file system) */
    char probe[4200];
    snprintf(probe, sizeof probe, "%s/.bubblecast-probe-XXXXXX", dir);
    int fd = mkstemp(probe);
    if (fd < 0) {
        e = errno;
        return cli_error(CLI_BAD_INPUT, "--out %s: cannot write there: %s", dir, strerror(e));
    }
    close(fd);
    unlink(probe);
    /* run.json is the record of a complete run: an earlier one goes before anything is
     * replaced, so that a run that fails or is killed does not look complete (a file of
     * that name that is not the tool's record is left alone) */
    char record[4200];
    snprintf(record, sizeof record, "%s/run.json", dir);
    if (is_run_record(record) && unlink(record) != 0 && errno != ENOENT)
        return cli_error(CLI_BAD_INPUT, "--out %s: cannot replace its run.json: %s", dir,
                         strerror(errno));
    return CLI_OK;
}

int cli_check_repeats(int argc, char **argv)
{
    if (argc > CLI_MAX_ARGS)
        return cli_error(CLI_BAD_INPUT, "%s: %d arguments, at most %d", argv[0], argc - 1,
                         CLI_MAX_ARGS);
    for (int i = 1; i < argc; i++) {
        if (strncmp(argv[i], "--", 2) != 0 || !argv[i][2])
            continue;
        size_t n = strcspn(argv[i], "=");
        for (int j = 1; j < i; j++)
            if (strncmp(argv[j], "--", 2) == 0 && strcspn(argv[j], "=") == n &&
                strncmp(argv[i], argv[j], n) == 0)
                return cli_error(CLI_BAD_INPUT, "%s: option %.*s given twice (give it once)",
                                 argv[0], (int)n, argv[i]);
    }
    return CLI_OK;
}

/* ---- temporaries, removed on SIGINT and SIGTERM ----
 * Each file is written under a hidden temporary name and renamed once whole. The names in
 * flight are kept here so that the signal handler can unlink them (unlink is
 * async-signal-safe) before the signal takes its course; a slot is filled before it is
 * marked used, and marked free before it is reused. */
#define CLI_TEMP_SLOTS 16
#define CLI_TEMP_PATH  4352
static char g_temp[CLI_TEMP_SLOTS][CLI_TEMP_PATH];
static volatile sig_atomic_t g_temp_used[CLI_TEMP_SLOTS];

void cli_temp_track(const char *tmp)
{
    size_t n = strlen(tmp);
    if (n >= CLI_TEMP_PATH)
        return;
    for (int k = 0; k < CLI_TEMP_SLOTS; k++)
        if (!g_temp_used[k]) {
            memcpy(g_temp[k], tmp, n + 1);
            g_temp_used[k] = 1;
            return;
        }
}

void cli_temp_untrack(const char *tmp)
{
    for (int k = 0; k < CLI_TEMP_SLOTS; k++)
        if (g_temp_used[k] && strcmp(g_temp[k], tmp) == 0) {
            g_temp_used[k] = 0;
            return;
        }
}

static void on_signal(int sig)
{
    for (int k = 0; k < CLI_TEMP_SLOTS; k++)
        if (g_temp_used[k])
            unlink(g_temp[k]);
    /* the default action, so that the exit status says which signal ended the run */
    signal(sig, SIG_DFL);
    raise(sig);
}

void cli_signals_install(void)
{
    /* a signal the caller ignores (nohup, a shell's background job) stays ignored */
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
    for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++)
        if (signal(sigs[k], on_signal) == SIG_IGN)
            signal(sigs[k], SIG_IGN);
}

int cli_temp_finish(const char *tmp, const char *path, int write_status)
{
    if (write_status != BC_OK) {
        int nomem = write_status == BC_ERR_NOMEM;
        remove(tmp);
        cli_temp_untrack(tmp);
        if (nomem)
            return cli_error(CLI_FAILED, "%s: out of memory", path);
        /* the library's message names the file it was given: the user's name instead */
        const char *msg = bc_last_error(), *at = strstr(msg, tmp);
        size_t n = strlen(tmp);
        if (!at)
            return cli_error(CLI_FAILED, "%s: %s", path, msg);
        return cli_error(CLI_FAILED, "%s: %.*s%s%s", path, (int)(at - msg), msg, path, at + n);
    }
    if (rename(tmp, path) != 0) {
        int e = errno;
        remove(tmp);
        cli_temp_untrack(tmp);
        return cli_error(CLI_FAILED, "cannot write %s: %s", path, strerror(e));
    }
    cli_temp_untrack(tmp);
    return CLI_OK;
}

FILE *cli_file_open(const char *dir, const char *name, char *tmp_path, size_t tmp_size)
{
    snprintf(tmp_path, tmp_size, "%s/.%s.tmp", dir, name);
    cli_temp_track(tmp_path);
    FILE *f = fopen(tmp_path, "w");
    if (!f) {
        int e = errno;
        cli_temp_untrack(tmp_path);
        cli_error(CLI_FAILED, "cannot write %s/%s: %s", dir, name, strerror(e));
    }
    return f;
}

int cli_file_commit(FILE *f, const char *dir, const char *name, const char *tmp_path)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    int bad = ferror(f);
    errno = 0;
    if (fclose(f) != 0 || bad) {
        int e = errno;
        remove(tmp_path);
        cli_temp_untrack(tmp_path);
        if (e)
            return cli_error(CLI_FAILED, "writing %s failed: %s", path, strerror(e));
        return cli_error(CLI_FAILED, "writing %s failed", path);
    }
    if (cli_out_of_memory()) {
        remove(tmp_path);
        cli_temp_untrack(tmp_path);
        return cli_error(CLI_FAILED, "%s: out of memory while making it: not written", path);
    }
    return cli_temp_finish(tmp_path, path, BC_OK);
}

int cli_write_run_json(const char *dir, int argc, char **argv, cJSON *input, cJSON *summary)
{
    return cli_write_run_record(dir, argc, argv, input, summary, NULL);
}

int cli_write_run_record(const char *dir, int argc, char **argv, cJSON *input, cJSON *summary,
                         const char *failed)
{
    cJSON *root = cJSON_CreateObject();
    if (!root) {
        cJSON_Delete(input);
        cJSON_Delete(summary);
        return cli_error(CLI_FAILED, "out of memory");
    }
    cJSON_AddStringToObject(root, "tool", "bubblecast");
    cJSON_AddStringToObject(root, "version", BC_VERSION_STRING);
    cJSON *cmd = cJSON_AddArrayToObject(root, "command_line");
    for (int i = -1; i < argc; i++) {
        cJSON *word = cJSON_CreateString(i < 0 ? "bubblecast" : argv[i]);
        if (!cJSON_AddItemToArray(cmd, word))
            cJSON_Delete(word);
    }
    if (input && !cJSON_AddItemToObject(root, "input", input))
        cJSON_Delete(input);
    if (summary && !cJSON_AddItemToObject(root, "results", summary))
        cJSON_Delete(summary);
    /* the last file written: true only when every other file of the run is whole */
    cJSON_AddBoolToObject(root, "complete", failed == NULL);
    if (failed)
        cJSON_AddStringToObject(root, "failed", failed);
    int s = cli_write_json(dir, "run.json", root);
    cJSON_Delete(root);
    return s;
}

int cli_output_option(int argc, char **argv, int *i, cli_format *format, const char **out_dir,
                      bool *taken)
{
    const char *v;
    bool missing;
    *taken = true;
    if (cli_option(argc, argv, i, "--format", &v, &missing)) {
        if (missing)
            return cli_error(CLI_BAD_INPUT, "--format needs a value (table, json, csv)");
        return cli_parse_format(v, format);
    }
    if (cli_option(argc, argv, i, "--out", &v, &missing)) {
        if (missing || !v[0])
            return cli_error(CLI_BAD_INPUT, "--out needs a directory name");
        *out_dir = v;
        return CLI_OK;
    }
    *taken = false;
    return CLI_OK;
}

static cli_progress_mode g_progress = CLI_PROGRESS_AUTO;

void cli_progress_set_mode(cli_progress_mode mode) { g_progress = mode; }

cli_progress_mode cli_progress_get_mode(void) { return g_progress; }

int cli_progress_parse(const char *text)
{
    if (text && strcmp(text, "auto") == 0)
        g_progress = CLI_PROGRESS_AUTO;
    else if (text && strcmp(text, "json") == 0)
        g_progress = CLI_PROGRESS_JSON;
    else if (text && strcmp(text, "none") == 0)
        g_progress = CLI_PROGRESS_NONE;
    else
        return cli_error(CLI_BAD_INPUT, "--progress '%s': must be auto, json or none",
                         text ? text : "");
    return CLI_OK;
}

void cli_progress(const char *label, int done, int total)
{
    if (g_progress == CLI_PROGRESS_NONE || total <= 0)
        return;
    if (g_progress == CLI_PROGRESS_JSON) {
        fprintf(stderr, "{\"progress\": \"%s\", \"done\": %d, \"total\": %d}\n", label, done,
                total);
        return;
    }
    if (isatty(STDERR_FILENO)) {
        int w = 40, fill = (int)((long)w * done / total);
        fprintf(stderr, "\r%s [%.*s%*s] %d/%d", label, fill,
                "########################################", w - fill, "", done, total);
        if (done >= total)
            fputc('\n', stderr);
        return;
    }
    /* sparse lines: one as each tenth of the way is passed, whatever the steps */
    static char last_label[64];
    static int last_tenth = -1, last_total = -1, last_done = -1;
    if (strncmp(label, last_label, sizeof last_label - 1) != 0 || total != last_total ||
        done < last_done) {
        snprintf(last_label, sizeof last_label, "%s", label);
        last_total = total;
        last_tenth = 0;
    }
    last_done = done;
    int tenth = (int)((long)done * 10 / total);
    if (tenth > last_tenth || (done == total && last_tenth < 10)) {
        fprintf(stderr, "%s: %d/%d\n", label, done, total);
        last_tenth = done == total ? 10 : tenth;
    }
}

int cli_write_text(const char *dir, const char *name, cli_text_writer fn, const void *ctx)
{
    char tmp[4096];
    FILE *f = cli_file_open(dir, name, tmp, sizeof tmp);
    if (!f)
        return CLI_FAILED;
    fn(f, ctx);
    return cli_file_commit(f, dir, name, tmp);
}

int cli_write_json(const char *dir, const char *name, const cJSON *obj)
{
    char tmp[4096];
    char *text = bc_json_print(obj);
    if (!text)
        return cli_error(CLI_FAILED, "%s/%s: out of memory for its JSON", dir, name);
    FILE *f = cli_file_open(dir, name, tmp, sizeof tmp);
    if (!f) {
        cJSON_free(text);
        return CLI_FAILED;
    }
    fprintf(f, "%s\n", text);
    cJSON_free(text);
    return cli_file_commit(f, dir, name, tmp);
}

int cli_write_frames(const char *dir, int frames, const double *xyz, int lines, const int *counts,
                     int ay, cli_frame_label label, const void *ctx, double span)
{
    if (frames == 0)
        return CLI_OK;
    char sub[4096];
    snprintf(sub, sizeof sub, "%s/frames", dir);
    if (cli_make_dir(sub))
        return CLI_FAILED;
    int n = 0, most = 0;
    for (int k = 0; k < lines; k++) {
        n += counts[k];
        most = counts[k] > most ? counts[k] : most;
    }
    size_t all = (size_t)frames * (size_t)n;
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (size_t i = 0; i < all; i++) {
        double v[2] = {xyz[3 * i] * 1e3, xyz[3 * i + ay] * 1e3};
        for (int c = 0; c < 2; c++)
            lo[c] = fmin(lo[c], v[c]), hi[c] = fmax(hi[c], v[c]);
    }
    double pad = 0.05 * fmax(hi[0] - lo[0], hi[1] - lo[1]) + 1e-3;
    double *x = malloc(sizeof(double) * (size_t)most), *y = malloc(sizeof(double) * (size_t)most);
    int s = x && y ? CLI_OK : cli_error(CLI_FAILED, "out of memory for the frames");
    struct bc_video *video = NULL;
    for (int k = 0; k < frames && s == CLI_OK; k++) {
        char title[160], lab[96];
        label(ctx, k, lab, sizeof lab);
        snprintf(title, sizeof title, "Frame %d: %s", k, lab);
        bc_plot_def d = cli_shape_plot_def(title);
        d.ylabel = ay == 2 ? "z [mm]" : "y [mm]";
        d.xmin = lo[0] - pad, d.xmax = hi[0] + pad, d.ymin = lo[1] - pad, d.ymax = hi[1] + pad;
        bc_plot *p = NULL;
        if (bc_plot_create(&d, &p) != BC_OK) {
            s = cli_error(CLI_FAILED, "%s", bc_last_error());
            break;
        }
        const double *f = xyz + (size_t)k * (size_t)n * 3;
        for (int l = 0; l < lines; l++) {
            for (int i = 0; i < counts[l]; i++) {
                x[i] = f[3 * i] * 1e3;
                y[i] = f[3 * i + ay] * 1e3;
            }
            bc_plot_add_colored(p, x, y, counts[l], NULL, BC_PLOT_LINE, 0);
            f += 3 * (size_t)counts[l];
        }
        char tmp[4200], path[4200];
        snprintf(tmp, sizeof tmp, "%s/.frame_%04d.png", sub, k);
        snprintf(path, sizeof path, "%s/frame_%04d.png", sub, k);
        if (cli_out_of_memory()) {
            s = cli_error(CLI_FAILED, "%s: out of memory while drawing it: not written", path);
        } else {
            cli_temp_track(tmp);
            s = cli_temp_finish(tmp, path, bc_plot_save(p, tmp));
        }
        bc_plot_destroy(p);
        if (s == CLI_OK)
            s = cli_video_add(&video, dir, path, frames, span);
    }
    free(x);
    free(y);
    return cli_video_end(video, s);
}

/* The motion's video, drawn from the frames' pictures (video.h: FFmpeg's encoders). */
#include "bubblecast/video.h"

#include <cairo.h>

/* --video: the format, or -1 for none; --video-fps: frames a second, NaN for real time. */
static int g_video_format = BC_VIDEO_WEBM;
static double g_video_fps = NAN;

void cli_video_reset(void)
{
    g_video_format = BC_VIDEO_WEBM;
    g_video_fps = NAN;
}

int cli_video_parse(const char *text)
{
    if (text && strcmp(text, "none") == 0) {
        g_video_format = -1;
        return CLI_OK;
    }
    int f = bc_video_format_find(text);
    if (f < 0)
        return cli_error(CLI_BAD_INPUT, "--video '%s': must be webm, mp4, gif, apng or none",
                         text ? text : "");
    g_video_format = f;
    return CLI_OK;
}

int cli_video_fps_parse(const char *text)
{
    char *end = NULL;
    double v = text ? strtod(text, &end) : NAN;
    if (!text || end == text || *end != '\0' || !(v >= 1 && v <= 120))
        return cli_error(CLI_BAD_INPUT,
                         "--video-fps '%s': must be a number of frames a second in [1, 120] 1/s",
                         text ? text : "");
    g_video_fps = v;
    return CLI_OK;
}

double cli_video_rate(int frames, double span)
{
    if (!isnan(g_video_fps))
        return g_video_fps;
    if (frames < 2 || !(span > 0))
        return CLI_VIDEO_FPS_MIN;
    return fmin(fmax((frames - 1) / span, CLI_VIDEO_FPS_MIN), CLI_VIDEO_FPS_MAX);
}

/* The picture of a frame just written (png), read back as the pixels it holds, added to
 * the video DIR/motion.EXT, which the first frame opens at its size; nothing with --video
 * none. */
int cli_video_add(bc_video **video, const char *dir, const char *png, int frames, double span)
{
    if (g_video_format < 0)
        return CLI_OK;
    char path[4200];
    snprintf(path, sizeof path, "%s/motion.%s", dir,
             bc_video_format_name((bc_video_format)g_video_format));
    cairo_surface_t *img = cairo_image_surface_create_from_png(png);
    cairo_status_t cs = cairo_surface_status(img);
    cairo_format_t cf = cairo_image_surface_get_format(img);
    if (cs != CAIRO_STATUS_SUCCESS || (cf != CAIRO_FORMAT_ARGB32 && cf != CAIRO_FORMAT_RGB24)) {
        cairo_surface_destroy(img);
        return cli_error(CLI_FAILED, "%s: the frame %s could not be read back: %s", path, png,
                         cs != CAIRO_STATUS_SUCCESS ? cairo_status_to_string(cs)
                                                    : "not a colour picture");
    }
    cairo_surface_flush(img);
    int w = cairo_image_surface_get_width(img), h = cairo_image_surface_get_height(img);
    int st = BC_OK;
    if (!*video) {
        bc_video_def d = bc_video_def_default();
        d.format = (bc_video_format)g_video_format;
        d.width = w;
        d.height = h;
        d.fps = cli_video_rate(frames, span);
        d.pixels = BC_VIDEO_ARGB32;
        st = bc_video_open(path, &d, video);
        if (st == BC_OK)
            cli_temp_track(bc_video_temp_path(*video));
    }
    if (st == BC_OK)
        st = bc_video_frame(*video, cairo_image_surface_get_data(img),
                            cairo_image_surface_get_stride(img));
    cairo_surface_destroy(img);
    if (st == BC_OK)
        return CLI_OK;
    /* a format this FFmpeg build cannot encode is the user's choice: exit 2 */
    return cli_error(st == BC_ERR_INVALID && !*video ? CLI_BAD_INPUT : CLI_FAILED, "%s",
                     st == BC_ERR_NOMEM ? "out of memory for the video" : bc_last_error());
}

/* Finish the video (status CLI_OK) or remove what was begun of it. */
int cli_video_end(bc_video *video, int status)
{
    if (!video)
        return status;
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%s", bc_video_temp_path(video));
    if (status != CLI_OK) {
        bc_video_abort(video);
        cli_temp_untrack(tmp);
        return status;
    }
    int st = bc_video_close(video);
    cli_temp_untrack(tmp);
    if (st == BC_OK)
        return CLI_OK;
    return cli_error(CLI_FAILED, "%s",
                     st == BC_ERR_NOMEM ? "out of memory for the video" : bc_last_error());
}

int cli_write_surface(const char *dir, const double *xyz, int lines, const int *counts,
                      const double *radii, double radius)
{
    bc_tube_mesh all = {0, 0, NULL, NULL}, m;
    int s = CLI_OK;
    for (int k = 0; k < lines && s == CLI_OK; k++) {
        int st = radii ? bc_tube_mesh_build_radii(xyz, counts[k], radii, 24, &m)
                       : bc_tube_mesh_build(xyz, counts[k], radius, 24, &m);
        if (radii)
            radii += counts[k];
        if (st != BC_OK) {
            s = cli_error(CLI_FAILED, "the surface mesh: %s", bc_last_error());
            break;
        }
        double *nx = realloc(all.xyz, sizeof(double) * 3 * (size_t)(all.vertices + m.vertices));
        int *nt = realloc(all.tri, sizeof(int) * 3 * (size_t)(all.triangles + m.triangles));
        if (nx)
            all.xyz = nx;
        if (nt)
            all.tri = nt;
        if (!nx || !nt) {
            bc_tube_mesh_free(&m);
            s = cli_error(CLI_FAILED, "out of memory for the surface mesh");
            break;
        }
        memcpy(all.xyz + 3 * (size_t)all.vertices, m.xyz, sizeof(double) * 3 * (size_t)m.vertices);
        for (int q = 0; q < 3 * m.triangles; q++)
            all.tri[3 * (size_t)all.triangles + (size_t)q] = m.tri[q] + all.vertices;
        all.vertices += m.vertices;
        all.triangles += m.triangles;
        bc_tube_mesh_free(&m);
        xyz += 3 * (size_t)counts[k];
    }
    const char *names[2] = {"surface.stl", "surface.obj"};
    for (int k = 0; k < 2 && s == CLI_OK; k++) {
        char tmp[4200], path[4200];
        snprintf(tmp, sizeof tmp, "%s/.%s", dir, names[k]);
        snprintf(path, sizeof path, "%s/%s", dir, names[k]);
        cli_temp_track(tmp);
        int w = k == 0 ? bc_io_write_stl(tmp, &all, 1e3) : bc_io_write_obj(tmp, &all, 1e3);
        s = cli_temp_finish(tmp, path, w);
    }
    free(all.xyz);
    free(all.tri);
    return s;
}

/* Write with the library's writer to DIR/.NAME, renamed to DIR/NAME once whole. */
static int write_renamed(const char *dir, const char *name,
                         int (*writer)(const char *, const void *), const void *arg)
{
    char tmp[4200], path[4200];
    snprintf(tmp, sizeof tmp, "%s/.%s", dir, name);
    snprintf(path, sizeof path, "%s/%s", dir, name);
    cli_temp_track(tmp);
    return cli_temp_finish(tmp, path, writer(tmp, arg));
}

static int write_vtk(const char *path, const void *pl)
{
    return bc_io_write_vtk_polylines(path, pl);
}

static int write_vtu(const char *path, const void *pl)
{
    return bc_io_write_vtu_polylines(path, pl);
}

typedef struct pvd_list {
    int n;
    const char *const *files;
    const double *times;
} pvd_list;

static int write_pvd(const char *path, const void *arg)
{
    const pvd_list *l = arg;
    return bc_io_write_pvd(path, l->n, l->files, l->times);
}

int cli_write_centerlines(const char *dir, const char *stem, int frames, cli_centerline_frame fn,
                          const void *ctx)
{
    if (frames < 1)
        return CLI_OK;
    char sub[4096];
    snprintf(sub, sizeof sub, "%s/centerlines", dir);
    if (cli_make_dir(sub))
        return CLI_FAILED;
    char(*names)[96] = malloc(sizeof *names * (size_t)frames);
    const char **list = malloc(sizeof *list * (size_t)frames);
    double *times = malloc(sizeof *times * (size_t)frames);
    cJSON *series = cJSON_CreateObject();
    cJSON_AddStringToObject(series, "file-series-version", "1.0");
    cJSON *files = cJSON_AddArrayToObject(series, "files");
    int s = names && list && times ? CLI_OK
                                   : cli_error(CLI_FAILED, "out of memory for the centerlines");
    for (int k = 0; k < frames && s == CLI_OK; k++) {
        bc_vtk_polylines pl;
        char title[256], name[64];
        memset(&pl, 0, sizeof pl);
        title[0] = 0;
        fn(ctx, k, &pl, title, sizeof title, &times[k]);
        snprintf(name, sizeof name, "%s_%04d.vtk", stem, k);
        s = write_renamed(sub, name, write_vtk, &pl);
        snprintf(name, sizeof name, "%s_%04d.vtu", stem, k);
        if (s == CLI_OK)
            s = write_renamed(sub, name, write_vtu, &pl);
        snprintf(names[k], sizeof names[k], "centerlines/%s_%04d.vtk", stem, k);
        cJSON *f = cJSON_CreateObject();
        cJSON_AddStringToObject(f, "name", names[k]);
        cJSON_AddNumberToObject(f, "time", times[k]);
        bc_json_push(files, f);
        snprintf(names[k], sizeof names[k], "centerlines/%s_%04d.vtu", stem, k);
        list[k] = names[k];
    }
    if (s == CLI_OK)
        s = cli_write_json(dir, "centerlines.vtk.series", series);
    pvd_list l = {frames, list, times};
    if (s == CLI_OK)
        s = write_renamed(dir, "centerlines.pvd", write_pvd, &l);
    cJSON_Delete(series);
    free(names);
    free(list);
    free(times);
    return s;
}

int cli_finish_run(const char *dir, int argc, char **argv, int status, cJSON *input, cJSON *options,
                   cJSON *result)
{
    if (status != CLI_OK) {
        cJSON_Delete(result);
        cJSON_Delete(input);
        cJSON_Delete(options);
        return status;
    }
    bc_json_add(result, "options", options);
    return cli_write_run_json(dir, argc, argv, input, result);
}

void cli_print_json(const cJSON *obj)
{
    char *text = bc_json_print(obj);
    if (!text) {
        cli_error(CLI_FAILED, "out of memory for the JSON output");
        return;
    }
    printf("%s\n", text);
    cJSON_free(text);
}

bool cli_help_asked(int argc, char **argv)
{
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0)
            return true;
    return false;
}

static bool is_flag(const char *arg, const char *const *flags)
{
    for (int k = 0; flags && flags[k]; k++)
        if (strcmp(arg, flags[k]) == 0)
            return true;
    return false;
}

int cli_find_design(int argc, char **argv, const char *command, const char *const *flags,
                    const char **path)
{
    *path = NULL;
    for (int i = 1; i < argc; i++) {
        if (argv[i][0] == '-')
            continue;
        const char *prev = i > 1 ? argv[i - 1] : "";
        bool after_option = prev[0] == '-' && !strchr(prev, '=') && !is_flag(prev, flags);
        if (after_option)
            continue;
        if (*path)
            return cli_error(CLI_BAD_INPUT, "%s: two design files ('%s', '%s')", command, *path,
                             argv[i]);
        *path = argv[i];
    }
    return CLI_OK;
}

int cli_parse_range(const char *option, const char *text, const char *dimension, const char *symbol,
                    double *v0, double *v1, int *n)
{
    return bc_option_range(option, text, dimension, symbol, v0, v1, n)
               ? cli_error(CLI_BAD_INPUT, "%s", bc_last_error())
               : CLI_OK;
}

int cli_parse_ordered_range(const char *option, const char *text, const char *dimension,
                            const char *symbol, const char *unit, double max, double *v0,
                            double *v1, int *n)
{
    return bc_option_ordered_range(option, text, dimension, symbol, unit, max, v0, v1, n)
               ? cli_error(CLI_BAD_INPUT, "%s", bc_last_error())
               : CLI_OK;
}

int cli_save_plot(const bc_plot *p, const char *dir, const char *name)
{
    static const char *const ext[] = {"svg", "png"};
    if (cli_out_of_memory())
        return cli_error(CLI_FAILED, "%s/%s: out of memory while drawing it: not written", dir,
                         name);
    for (int k = 0; k < 2; k++) {
        char tmp[4096], path[4096];
        snprintf(tmp, sizeof tmp, "%s/.%s.%s", dir, name, ext[k]);
        snprintf(path, sizeof path, "%s/%s.%s", dir, name, ext[k]);
        cli_temp_track(tmp);
        int s = cli_temp_finish(tmp, path, bc_plot_save(p, tmp));
        if (s)
            return s;
    }
    return CLI_OK;
}

bc_plot_def cli_shape_plot_def(const char *title)
{
    bc_plot_def d = bc_plot_def_default();
    d.title = title;
    d.xlabel = "x [mm]";
    d.ylabel = "y [mm]";
    d.equal_aspect = 1;
    d.height = 560;
    return d;
}

char *cli_read_stream(FILE *f)
{
    if (fseek(f, 0, SEEK_END) != 0)
        return NULL;
    long n = ftell(f);
    if (n < 0 || fseek(f, 0, SEEK_SET) != 0)
        return NULL;
    char *text = malloc((size_t)n + 1);
    if (!text)
        return NULL;
    if (fread(text, 1, (size_t)n, f) != (size_t)n) {
        free(text);
        return NULL;
    }
    text[n] = '\0';
    return text;
}

char *cli_read_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    char *text = cli_read_stream(f);
    fclose(f);
    return text;
}

double cli_json_number(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static int progress_event(const bc_event *e, void *user)
{
    (void)user;
    cli_progress(e->stage, e->done, e->total);
    return 0;
}

bc_observer cli_progress_observer(void)
{
    bc_observer o = {progress_event, NULL};
    return o;
}
