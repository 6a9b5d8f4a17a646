/* Status codes, flags and the thread-local error message. */
#include "core.h"

#include <gsl/gsl_errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#define BC_MESSAGE_SIZE 512

static _Thread_local char g_message[BC_MESSAGE_SIZE];

const char *bc_status_string(int status)
{
    switch (status) {
#define BC_X_CASE(name, value, text)                                                               \
    case value:                                                                                    \
        return text;
        BC_STATUS_LIST(BC_X_CASE)
#undef BC_X_CASE
    default:
        return "unknown status";
    }
}

const char *bc_status_name(int status)
{
    switch (status) {
#define BC_X_CASE(name, value, text)                                                               \
    case value:                                                                                    \
        return #name;
        BC_STATUS_LIST(BC_X_CASE)
#undef BC_X_CASE
    default:
        return "BC_UNKNOWN";
    }
}

const char *bc_last_error(void) { return g_message; }

void bc_clear_error(void) { g_message[0] = '\0'; }

int bc_error(int status, const char *fmt, ...)
{
    /* into a buffer of its own first: an argument may be bc_last_error() itself */
    char text[BC_MESSAGE_SIZE];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    memcpy(g_message, text, sizeof g_message);
    return status;
}

int bc_error_context(int status, const char *prefix)
{
    char old[BC_MESSAGE_SIZE];
    memcpy(old, g_message, sizeof old);
    snprintf(g_message, sizeof g_message, "%s%s", prefix, old);
    return status;
}

static const char *const g_flag_keys[] = {
#define BC_X_KEY(name, bit, key, text) [bit] = key,
    BC_FLAG_LIST(BC_X_KEY)
#undef BC_X_KEY
};

static const char *const g_flag_texts[] = {
#define BC_X_TEXT(name, bit, key, text) [bit] = text,
    BC_FLAG_LIST(BC_X_TEXT)
#undef BC_X_TEXT
};

int bc_flag_count(void) { return (int)(sizeof g_flag_keys / sizeof g_flag_keys[0]); }

const char *bc_flag_key(int bit)
{
    return (bit >= 0 && bit < bc_flag_count()) ? g_flag_keys[bit] : "unknown_flag";
}

const char *bc_flag_text(int bit)
{
    return (bit >= 0 && bit < bc_flag_count()) ? g_flag_texts[bit] : "unknown flag";
}

/* GSL's default error handler prints and aborts; the library reads every GSL status itself
 * and reports it through bc_error. The handler is turned off once, when the library is
 * loaded (a constructor in this file, which every module links through bc_error), so that
 * every entry point is covered, whichever is called first and on whichever thread, before
 * any GSL call. The handler is process-wide state of GSL: a program that links the library
 * and wants GSL's aborts for its own calls may set its handler again after loading it, and
 * the library's calls still check their statuses. */
BC_CONSTRUCTOR static void gsl_handler_off(void) { gsl_set_error_handler_off(); }
