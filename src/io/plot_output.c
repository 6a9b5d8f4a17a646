/* Output surfaces and text for plots and pictures, on cairo 1.16.
 *
 * The format follows the file's extension: PNG through an RGB image surface of
 * round(width) x round(height) pixels (1 pt = 1 px, antialiased), SVG and PDF through
 * cairo's vector surfaces of width x height pt. Every surface starts white, as printed
 * figures do. The file is opened first, so an unwritable path fails before any drawing,
 * and is removed again if writing fails. PNG and SVG output are byte-for-byte
 * deterministic: cairo numbers SVG glyphs per document but names groups after a
 * process-wide surface counter, which is renumbered here. PDF carries a creation date.
 *
 * Text uses cairo's toy API with DejaVu Sans (fonts-dejavu-core), so no layout engine is
 * needed; the only markup is "^{...}" (superscript) and "_{...}" (subscript), set at 70%
 * size, raised 0.45 em or lowered 0.2 em. Vertical anchors use the font's cap height
 * (0.73 em for DejaVu Sans) rather than the glyphs' ink, so a row of labels shares one
 * baseline whatever its letters. */
#include "plot_internal.h"

#include "core/core.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define CAP_HEIGHT   0.73
#define DESCENT      0.24
#define SCRIPT_SCALE 0.7
#define SUPER_RAISE  0.45
#define SUB_LOWER    0.2
#define RUN_MAX      512

void bc_plot_font(cairo_t *cr, double size, int bold)
{
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
}

static double font_size(cairo_t *cr)
{
    cairo_matrix_t m;
    cairo_get_font_matrix(cr, &m);
    return m.yy;
}

/* One run of the markup: [begin, end) at a level of 0 (normal), +1 (super), -1 (sub). */
typedef struct run {
    const char *begin, *end;
    int level;
} run;

/* The next run starting at s; returns 0 at the end of the string. */
static int next_run(const char **s, run *r)
{
    const char *p = *s;
    if (!*p)
        return 0;
    if ((p[0] == '^' || p[0] == '_') && p[1] == '{') {
        const char *close = strchr(p + 2, '}');
        if (close) {
            r->begin = p + 2;
            r->end = close;
            r->level = p[0] == '^' ? 1 : -1;
            *s = close + 1;
            return 1;
        }
    }
    const char *q = p + 1;
    while (*q && !((q[0] == '^' || q[0] == '_') && q[1] == '{' && strchr(q + 2, '}')))
        q++;
    r->begin = p;
    r->end = q;
    r->level = 0;
    *s = q;
    return 1;
}

static void run_text(const run *r, char *buf)
{
    size_t n = (size_t)(r->end - r->begin);
    if (n >= RUN_MAX)
        n = RUN_MAX - 1;
    memcpy(buf, r->begin, n);
    buf[n] = '\0';
}

bc_plot_text_box bc_plot_text_measure(cairo_t *cr, const char *markup)
{
    double size = font_size(cr);
    bc_plot_text_box b = {0, CAP_HEIGHT * size, DESCENT * size};
    const char *s = markup ? markup : "";
    run r;
    char buf[RUN_MAX];
    while (next_run(&s, &r)) {
        double rs = r.level ? SCRIPT_SCALE * size : size;
        cairo_text_extents_t e;
        run_text(&r, buf);
        cairo_set_font_size(cr, rs);
        cairo_text_extents(cr, buf, &e);
        b.width += e.x_advance;
        if (r.level > 0)
            b.ascent = fmax(b.ascent, SUPER_RAISE * size + CAP_HEIGHT * rs);
        if (r.level < 0)
            b.descent = fmax(b.descent, SUB_LOWER * size + DESCENT * rs);
    }
    cairo_set_font_size(cr, size);
    return b;
}

void bc_plot_text_draw(cairo_t *cr, const char *markup, double x, double y, double halign,
                       int valign)
{
    double size = font_size(cr);
    bc_plot_text_box b = bc_plot_text_measure(cr, markup);
    double base = y;
    switch (valign) {
    case BC_PLOT_TOP:
        base = y + b.ascent;
        break;
    case BC_PLOT_MIDDLE:
        base = y + 0.5 * CAP_HEIGHT * size;
        break;
    case BC_PLOT_BOTTOM:
        base = y - b.descent;
        break;
    default:
        break;
    }
    double pen = x - halign * b.width;
    const char *s = markup ? markup : "";
    run r;
    char buf[RUN_MAX];
    while (next_run(&s, &r)) {
        double rs = r.level ? SCRIPT_SCALE * size : size;
        double shift = r.level > 0 ? -SUPER_RAISE * size : r.level < 0 ? SUB_LOWER * size : 0;
        cairo_text_extents_t e;
        run_text(&r, buf);
        cairo_set_font_size(cr, rs);
        cairo_move_to(cr, pen, base + shift);
        cairo_show_text(cr, buf);
        cairo_text_extents(cr, buf, &e);
        pen += e.x_advance;
    }
    cairo_new_path(cr);
    cairo_set_font_size(cr, size);
}

enum { FORMAT_NONE, FORMAT_PNG, FORMAT_SVG, FORMAT_PDF };

static int format_of(const char *path, const char **ext)
{
    const char *slash = strrchr(path, '/');
    const char *dot = strrchr(path, '.');
    *ext = "";
    if (!dot || (slash && dot < slash))
        return FORMAT_NONE;
    *ext = dot;
    char low[8] = {0};
    size_t n = strlen(dot + 1);
    if (n == 0 || n >= sizeof low)
        return FORMAT_NONE;
    for (size_t i = 0; i < n; i++)
        low[i] = (char)tolower((unsigned char)dot[1 + i]);
    if (!strcmp(low, "png"))
        return FORMAT_PNG;
    if (!strcmp(low, "svg"))
        return FORMAT_SVG;
    if (!strcmp(low, "pdf"))
        return FORMAT_PDF;
    return FORMAT_NONE;
}

int bc_plot_check_path(const char *path)
{
    if (!path || !path[0])
        return bc_error(BC_ERR_INVALID, "plot path: must be a non-empty file name");
    const char *ext;
    if (format_of(path, &ext) == FORMAT_NONE)
        return bc_error(BC_ERR_INVALID,
                        "plot path '%s': unknown extension '%s', expected .png, .svg or .pdf", path,
                        ext[0] ? ext : "(none)");
    return BC_OK;
}

static cairo_status_t write_file(void *closure, const unsigned char *data, unsigned int length)
{
    return fwrite(data, 1, length, (FILE *)closure) == length ? CAIRO_STATUS_SUCCESS
                                                              : CAIRO_STATUS_WRITE_ERROR;
}

static cairo_status_t write_memory(void *closure, const unsigned char *data, unsigned int length)
{
    bc_plot_output *o = closure;
    if (o->size + length > o->capacity) {
        size_t cap = o->capacity ? 2 * o->capacity : 1 << 16;
        while (cap < o->size + length)
            cap *= 2;
        unsigned char *d = bc_malloc(cap);
        if (!d) {
            o->nomem = 1;
            return CAIRO_STATUS_NO_MEMORY;
        }
        if (o->size)
            memcpy(d, o->data, o->size);
        bc_free(o->data);
        o->data = d;
        o->capacity = cap;
    }
    memcpy(o->data + o->size, data, length);
    o->size += length;
    return CAIRO_STATUS_SUCCESS;
}

/* cairo names the SVG's groups after its process-wide surface counter ("surface305"):
 * renumber them 1, 2, ... in order of appearance so that equal plots give equal files. */
static void write_svg(FILE *f, const unsigned char *d, size_t n)
{
    enum { MAX_IDS = 64 };
    unsigned long ids[MAX_IDS];
    int count = 0;
    size_t i = 0, start = 0;
    while (i + 8 < n) {
        if ((d[i] == '"' || d[i] == '#') && !memcmp(d + i + 1, "surface", 7) && isdigit(d[i + 8])) {
            size_t j = i + 8;
            unsigned long v = 0;
            while (j < n && isdigit(d[j]) && v < 100000000ul)
                v = 10 * v + (unsigned long)(d[j++] - '0');
            int k = 0;
            while (k < count && ids[k] != v)
                k++;
            if (k == count && count < MAX_IDS)
                ids[count++] = v;
            if (k < count) {
                fwrite(d + start, 1, i + 8 - start, f);
                fprintf(f, "%d", k + 1);
                start = j;
            }
            i = j;
            continue;
        }
        i++;
    }
    fwrite(d + start, 1, n - start, f);
}

int bc_plot_output_open(bc_plot_output *o, const char *path, double width, double height)
{
    memset(o, 0, sizeof *o);
    int s = bc_plot_check_path(path);
    if (s)
        return s;
    const char *ext;
    o->path = path;
    o->format = format_of(path, &ext);
    FILE *f = fopen(path, "wb");
    if (!f)
        return bc_error(BC_ERR_IO, "plot path '%s': cannot open for writing: %s", path,
                        strerror(errno));
    o->file = f;
    switch (o->format) {
    case FORMAT_PNG: {
        int w = (int)lround(width), h = (int)lround(height);
        o->surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w > 0 ? w : 1, h > 0 ? h : 1);
        break;
    }
    case FORMAT_SVG:
        o->surface = cairo_svg_surface_create_for_stream(write_memory, o, width, height);
        break;
    default:
        o->surface = cairo_pdf_surface_create_for_stream(write_file, f, width, height);
        if (cairo_surface_status(o->surface) == CAIRO_STATUS_SUCCESS)
            cairo_pdf_surface_set_metadata(o->surface, CAIRO_PDF_METADATA_CREATOR,
                                           "bubblecast " BC_VERSION_STRING);
        break;
    }
    cairo_status_t st = cairo_surface_status(o->surface);
    if (st != CAIRO_STATUS_SUCCESS) {
        bc_plot_output_abort(o);
        return bc_error(st == CAIRO_STATUS_NO_MEMORY ? BC_ERR_NOMEM : BC_ERR_IO,
                        "plot path '%s': cannot create the picture: %s", path,
                        cairo_status_to_string(st));
    }
    cairo_t *cr = cairo_create(o->surface);
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    cairo_destroy(cr);
    return BC_OK;
}

void bc_plot_text_options(cairo_t *cr)
{
    cairo_font_options_t *fo = cairo_font_options_create();
    cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
    cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
    cairo_set_font_options(cr, fo);
    cairo_font_options_destroy(fo);
}

void bc_plot_output_abort(bc_plot_output *o)
{
    if (o->surface) {
        if (o->format == FORMAT_PDF)
            cairo_surface_finish(o->surface);
        cairo_surface_destroy(o->surface);
    }
    if (o->file) {
        fclose(o->file);
        remove(o->path);
    }
    bc_free(o->data);
    memset(o, 0, sizeof *o);
}

int bc_plot_output_close(bc_plot_output *o)
{
    FILE *f = o->file;
    cairo_status_t st;
    if (o->format == FORMAT_PNG) {
        cairo_surface_flush(o->surface);
        st = cairo_surface_status(o->surface);
        if (st == CAIRO_STATUS_SUCCESS)
            st = cairo_surface_write_to_png_stream(o->surface, write_file, f);
    } else {
        cairo_surface_finish(o->surface);
        st = cairo_surface_status(o->surface);
        if (st == CAIRO_STATUS_SUCCESS && o->format == FORMAT_SVG)
            write_svg(f, o->data, o->size);
    }
    cairo_surface_destroy(o->surface);
    o->surface = NULL;
    int s = BC_OK;
    if (st != CAIRO_STATUS_SUCCESS)
        s = bc_error(o->nomem || st == CAIRO_STATUS_NO_MEMORY ? BC_ERR_NOMEM : BC_ERR_IO,
                     "plot path '%s': cannot write: %s", o->path, cairo_status_to_string(st));
    else if (ferror(f))
        s = bc_error(BC_ERR_IO, "plot path '%s': cannot write: %s", o->path, strerror(errno));
    o->file = NULL;
    if (fclose(f) != 0 && s == BC_OK)
        s = bc_error(BC_ERR_IO, "plot path '%s': cannot write: %s", o->path, strerror(errno));
    if (s)
        remove(o->path);
    bc_free(o->data);
    o->data = NULL;
    return s;
}
