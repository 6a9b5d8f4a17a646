/* Every allocation failure of the command-line tool ends cleanly: the commands run
 * in-process (tests/in_process.h) under the failing allocator of
 * tests/test_alloc_fail.c, which refuses the k-th allocation of the library (and of cJSON,
 * routed through it) for every k from 1 to the N a command makes, alone and from k on.
 * Each call must exit 0 with the very files of a call without failures, or exit 1 saying
 * "out of memory" (never 2, bad input), leave no temporary file, and no file that differs
 * from the files of the call without failures (the run's own run.json and report.html
 * aside, which must then record a failed stage); the library's bytes in use come back to
 * where they were. The commands: cast, design with its Monte Carlo (50 samples, 1 thread),
 * and run (cast, bend, rod, design) of a coarse design file: N = 1138, 3883 and 12964
 * allocations. Every k up to 100 and about 100 more at a fixed stride by default, every k
 * with BC_ALLOC_FAIL_EVERY=1; BC_ALLOC_FAIL_ONLY=cast (design, run) runs one command.
 *
 * The commands' objects are linked in by cmake/alloc_fail.cmake. */
#include "bubblecast/bubblecast.h"
#include "core/core.h"
#include "test.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <omp.h>
#include <stdatomic.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "in_process.h"

/* ---- the failing allocator: failing_alloc.h ---- */
#include "failing_alloc.h"

/* ---- files ----------------------------------------------------------------------------------- */

static char g_root[512];

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    long size = fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
    char *buf = size >= 0 && fseek(f, 0, SEEK_SET) == 0 ? malloc((size_t)size + 1) : NULL;
    if (buf && fread(buf, 1, (size_t)size, f) != (size_t)size) {
        free(buf);
        buf = NULL;
    }
    fclose(f);
    if (buf)
        buf[size] = '\0', *len = (size_t)size;
    return buf;
}

/* Does the line p[0..n) hold the word w? */
static int line_has(const char *p, size_t n, const char *w)
{
    size_t m = strlen(w);
    for (size_t i = 0; i + m <= n; i++)
        if (memcmp(p + i, w, m) == 0)
            return 1;
    return 0;
}

/* The same text, lines naming a wall-clock time ("seconds") aside. */
static int same_file(const char *a, const char *b)
{
    size_t na, nb;
    char *ta = slurp(a, &na), *tb = slurp(b, &nb);
    int same = ta && tb;
    char *pa = ta, *pb = tb;
    while (same && pa && pb && (*pa || *pb)) {
        char *ea = strchr(pa, '\n'), *eb = strchr(pb, '\n');
        size_t la = ea ? (size_t)(ea - pa) : strlen(pa), lb = eb ? (size_t)(eb - pb) : strlen(pb);
        int timed = line_has(pa, la, "\"seconds\"") && line_has(pb, lb, "\"seconds\"");
        if (!timed && (la != lb || memcmp(pa, pb, la) != 0))
            same = 0;
        pa = ea ? ea + 1 : pa + la;
        pb = eb ? eb + 1 : pb + lb;
    }
    free(ta);
    free(tb);
    return same;
}

/* Walk dir (relative part rel): every file must be in ref and the same there, except the
 * top level's run.json and report.html when allowed; counts the files. Writes the first
 * offence to why. */
static int check_tree(const char *dir, const char *ref, const char *rel, int allow_report,
                      int *files, char *why, size_t why_size)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/%s", dir, rel);
    DIR *d = opendir(path);
    if (!d)
        return 1;
    int ok = 1;
    struct dirent *e;
    while (ok && (e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
            continue;
        char sub[1024], mine[2048], theirs[2048];
        snprintf(sub, sizeof sub, "%s%s%s", rel, rel[0] ? "/" : "", e->d_name);
        snprintf(mine, sizeof mine, "%s/%s", dir, sub);
        snprintf(theirs, sizeof theirs, "%s/%s", ref, sub);
        struct stat st;
        if (stat(mine, &st) != 0)
            continue;
        if (S_ISDIR(st.st_mode)) {
            ok = check_tree(dir, ref, sub, allow_report, files, why, why_size);
            continue;
        }
        ++*files;
        if (strstr(e->d_name, ".tmp")) {
            snprintf(why, why_size, "a temporary file %s was left", sub);
            ok = 0;
        } else if (allow_report && !rel[0] &&
                   (!strcmp(e->d_name, "run.json") || !strcmp(e->d_name, "report.html"))) {
            continue;
        } else if (!same_file(mine, theirs)) {
            snprintf(why, why_size, "%s differs from the run without failures", sub);
            ok = 0;
        }
    }
    closedir(d);
    return ok;
}

/* ---- the loop -------------------------------------------------------------------------------- */

typedef struct cli_flow {
    const char *name;
    int argc;
    char *argv[12]; /* the output directory's slot holds "OUT" */
    int run_report; /* 1: run.json and report.html of a failed run record the failure */
} cli_flow;

static int call(const cli_flow *f, const char *out, char **err)
{
    char *argv[12];
    for (int i = 0; i < f->argc; i++)
        argv[i] = strcmp(f->argv[i], "OUT") == 0 ? (char *)out : f->argv[i];
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", out);
    if (system(cmd) != 0)
        return -1;
    char *o = NULL;
    int code = in_process(f->argc, argv, &o, err);
    free(o);
    return code;
}

/* Every k up to 100, then a fixed stride that makes about 100 more up to N (and N itself),
 * so that the test keeps to about a minute; every k with BC_ALLOC_FAIL_EVERY=1 in the
 * environment (the three commands, both modes: some 36000 calls). */
static long next_k(long k, long n)
{
    const char *every = getenv("BC_ALLOC_FAIL_EVERY");
    if ((every && every[0] == '1') || k < 100)
        return k + 1;
    long stride = (n - 100) / 100 > 1 ? (n - 100) / 100 : 1;
    return k + stride > n && k < n ? n : k + stride;
}

static void loop(const cli_flow *f)
{
    char ref[700], out[700];
    snprintf(ref, sizeof ref, "%s/%s_ref", g_root, f->name);
    snprintf(out, sizeof out, "%s/%s_out", g_root, f->name);
    size_t base = bc_bytes_in_use();
    char *err = NULL;
    arm(0, 0);
    /* made where the others will be, so that the command lines recorded agree */
    int code = call(f, out, &err);
    long n = atomic_load(&g_calls);
    char cmd[2400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mv '%s' '%s'", ref, out, ref);
    if (code == 0 && system(cmd) != 0)
        code = -1;
    if (code != 0) {
        T_FAIL("%s without failures: exit %d: %s", f->name, code, err ? err : "");
        free(err);
        return;
    }
    free(err);
    CHECK(bc_bytes_in_use() == base);
    CHECK(n > 0);
    for (int from_on = 0; from_on <= 1; from_on++) {
        int nomem = 0, spared = 0, bad = 0;
        int tried = 0;
        for (long k = 1; k <= n; k = next_k(k, n)) {
            tried++;
            err = NULL;
            arm(k, from_on);
            code = call(f, out, &err);
            long refused = atomic_load(&g_failed);
            arm(0, 0);
            size_t now = bc_bytes_in_use();
            char why[1400] = "";
            int files = 0;
            if (now != base)
                snprintf(why, sizeof why, "leaked %zu bytes of library memory", now - base);
            else if (refused == 0 && code != 0)
                snprintf(why, sizeof why, "failed with no allocation refused");
            else if (code != 0 && code != 1)
                snprintf(why, sizeof why, "exit code %d, not 1", code);
            else if (code == 1 && !(err && strstr(err, "out of memory")))
                snprintf(why, sizeof why, "exit 1 saying nothing of memory");
            else if (!check_tree(out, ref, "", code != 0 && f->run_report, &files, why, sizeof why))
                ;
            else if (code != 0 && f->run_report) {
                char rj[800];
                size_t len;
                snprintf(rj, sizeof rj, "%s/run.json", out);
                char *t = slurp(rj, &len);
                if (t && !strstr(t, "\"status\":\t1"))
                    snprintf(why, sizeof why, "run.json of a failed run records no failed stage");
                free(t);
            }
            if (why[0]) {
                if (bad++ < 400) {
                    const char *e = err ? strstr(err, "bubblecast: error") : NULL;
                    T_FAIL("%s, allocation %ld of %ld refused%s: %s (exit %d, %.300s)", f->name, k,
                           n, from_on ? " and every later one" : "", why, code,
                           e     ? e
                           : err ? err
                                 : "");
                }
                if (now != base)
                    base = now;
            } else if (code == 0) {
                spared++;
            } else {
                nomem++;
            }
            free(err);
        }
        fprintf(stderr,
                "  %s, %s: N = %ld allocations, %d values of k tried: %d out of memory, %d "
                "spared, %d bad\n",
                f->name, from_on ? "fail from k on" : "fail one", n, tried, nomem, spared, bad);
    }
}

static char g_design[700];

static const char k_design[] =
    "{\"material\": \"VPS-32\",\n"
    " \"cast\": {\"radius\": \"1.6mm\", \"ca\": 3, \"inject_at\": \"60s\", \"profile_points\": 33,"
    " \"bath_steps\": 64},\n"
    " \"goal\": {\"fingers\": [{\"length\": \"12mm\", \"angle\": \"90deg\", \"pressure\": "
    "\"35kPa\"},"
    " {\"length\": \"12mm\", \"angle\": \"90deg\", \"pressure\": \"45kPa\"}],"
    " \"uncertainty\": {\"mu0\": 0.1, \"samples\": 50, \"seed\": 3}}}\n";

static int linked(void) { return 1; }

/* BC_ALLOC_FAIL_ONLY=name: that flow alone. */
static int wanted(const char *name)
{
    const char *only = getenv("BC_ALLOC_FAIL_ONLY");
    return !only || strcmp(only, name) == 0;
}

static void test_cast_cli(void)
{
    if (!wanted("cast") || !linked())
        return;
    cli_flow f = {"cast", 4, {"cast", g_design, "--out", "OUT"}, 0};
    loop(&f);
}

static void test_design_cli(void)
{
    if (!wanted("design") || !linked())
        return;
    cli_flow f = {"design",
                  10,
                  {"design", g_design, "--samples", "50", "--threads", "1", "--progress", "none",
                   "--out", "OUT"},
                  0};
    loop(&f);
}

static void test_run_cli(void)
{
    if (!wanted("run") || !linked())
        return;
    cli_flow f = {"run", 4, {"run", g_design, "--out", "OUT"}, 1};
    loop(&f);
}

int main(void)
{
    const char *vd = getenv("BC_VALIDATION_DIR");
    snprintf(g_root, sizeof g_root, "%s/alloc_fail_cli", vd ? vd : ".");
    mkdir(g_root, 0777);
    snprintf(g_design, sizeof g_design, "%s/coarse.json", g_root);
    FILE *df = fopen(g_design, "w");
    if (!df || fputs(k_design, df) < 0 || fclose(df) != 0) {
        fprintf(stderr, "cannot write %s\n", g_design);
        return 1;
    }
    bc_set_allocator(failing_alloc, failing_free, NULL);
    omp_set_num_threads(1);
    RUN(test_cast_cli);
    RUN(test_design_cli);
    RUN(test_run_cli);
    bc_set_allocator(NULL, NULL, NULL);
    return test_summary();
}
