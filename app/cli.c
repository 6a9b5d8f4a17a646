/* Shared plumbing of the subcommands. */
#include "cli.h"

#include "bubblecast/base.h"
#include "bubblecast/io.h"

#include <errno.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int cli_error(int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "bubblecast: error: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
    return code;
}

void cli_warn(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "bubblecast: warning: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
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
    if (bc_io_parse_quantity(text, dimension, out) != BC_OK)
        return cli_error(CLI_BAD_INPUT, "%s %s", option, bc_last_error());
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

int cli_make_dir(const char *dir)
{
    if (!dir || !dir[0])
        return cli_error(CLI_BAD_INPUT, "--out: empty directory name");
    char path[4096];
    snprintf(path, sizeof path, "%s", dir);
    for (char *p = path + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(path, 0777) != 0 && errno != EEXIST)
            return cli_error(CLI_FAILED, "cannot create directory %s: %s", path, strerror(errno));
        *p = '/';
    }
    if (mkdir(path, 0777) != 0 && errno != EEXIST)
        return cli_error(CLI_FAILED, "cannot create directory %s: %s", path, strerror(errno));
    return CLI_OK;
}

FILE *cli_file_open(const char *dir, const char *name, char *tmp_path, size_t tmp_size)
{
    snprintf(tmp_path, tmp_size, "%s/.%s.tmp", dir, name);
    FILE *f = fopen(tmp_path, "w");
    if (!f)
        cli_error(CLI_FAILED, "cannot write %s: %s", tmp_path, strerror(errno));
    return f;
}

int cli_file_commit(FILE *f, const char *dir, const char *name, const char *tmp_path)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        remove(tmp_path);
        return cli_error(CLI_FAILED, "writing %s failed", path);
    }
    if (rename(tmp_path, path) != 0) {
        remove(tmp_path);
        return cli_error(CLI_FAILED, "cannot rename %s to %s: %s", tmp_path, path, strerror(errno));
    }
    return CLI_OK;
}

int cli_write_run_json(const char *dir, int argc, char **argv, cJSON *input, cJSON *summary)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "tool", "bubblecast");
    cJSON_AddStringToObject(root, "version", BC_VERSION_STRING);
    cJSON *cmd = cJSON_AddArrayToObject(root, "command_line");
    cJSON_AddItemToArray(cmd, cJSON_CreateString("bubblecast"));
    for (int i = 0; i < argc; i++)
        cJSON_AddItemToArray(cmd, cJSON_CreateString(argv[i]));
    if (input)
        cJSON_AddItemToObject(root, "input", input);
    if (summary)
        cJSON_AddItemToObject(root, "results", summary);
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    char tmp[4096];
    FILE *f = cli_file_open(dir, "run.json", tmp, sizeof tmp);
    if (!f) {
        cJSON_free(text);
        return CLI_FAILED;
    }
    fprintf(f, "%s\n", text);
    cJSON_free(text);
    return cli_file_commit(f, dir, "run.json", tmp);
}

void cli_print_json(const cJSON *obj)
{
    char *text = cJSON_Print(obj);
    printf("%s\n", text);
    cJSON_free(text);
}
