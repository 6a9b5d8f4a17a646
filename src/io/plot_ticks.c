/* Tick positions and labels of plot axes.
 *
 * Linear axes: the step s = m 10^k, m in {1, 2, 5}, is the smallest that leaves at most
 * N ticks k s in [lo, hi] (Heckbert, "Nice numbers for graph labels", Graphics Gems,
 * 1990, with the count bound of matplotlib's MaxNLocator). Tick values are built as the
 * integer k m divided (or multiplied) by an exact power of ten, so each is the double
 * nearest its decimal value, and labels print the step's number of decimals: never
 * "0.30000000000000004".
 *
 * Past 1e5 or below 1e-3 the labels are mantissas and the power of ten is written once
 * for the axis ("x10^-5"), as matplotlib's offset text does.
 *
 * Log axes: major ticks at the decades 10^d inside the range (every 2nd, 3rd, 5th...
 * decade if there are more than N), minor ticks at m 10^d, m = 2..9; a range narrower than
 * two decades labels the m 10^d ticks themselves (matplotlib's LogLocator does the same),
 * and a range containing fewer than two of those uses linear ticks. */
#include "plot_internal.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define TIMES "\xc3\x97"     /* U+00D7 */
#define MINUS "\xe2\x88\x92" /* U+2212 */

/* m 10^e as the double nearest the decimal value (10^n is exact for n <= 22). */
static double decimal(double m, int e)
{
    if (e >= 0)
        return m * pow(10.0, e);
    if (e >= -300)
        return m / pow(10.0, -e);
    return m * pow(10.0, e);
}

double bc_plot_nice_floor(double x)
{
    if (!(isfinite(x) && x > 0))
        return NAN;
    int e = (int)floor(log10(x));
    double r = x / decimal(1.0, e);
    /* log10 may round across a power of ten: renormalise. */
    if (r >= 10.0 * (1 - 1e-12)) {
        e++;
        r /= 10.0;
    } else if (r < 1.0 * (1 - 1e-12)) {
        e--;
        r *= 10.0;
    }
    double m = r >= 5.0 * (1 - 1e-12) ? 5.0 : r >= 2.0 * (1 - 1e-12) ? 2.0 : 1.0;
    return decimal(m, e);
}

int bc_plot_nice_ticks(double lo, double hi, int max_ticks, double *ticks, int capacity,
                       double *step)
{
    if (!(isfinite(lo) && isfinite(hi) && lo < hi) || max_ticks < 2 || !ticks)
        return 0;
    double span = hi - lo;
    if (!isfinite(span))
        return 0;
    /* The bound is met by a step of span / (max_ticks - 1) at the least. */
    int e = (int)floor(log10(span / (max_ticks - 1)));
    static const double mult[] = {1, 2, 5, 10, 20, 50, 100};
    double s = 0, k0 = 0, k1 = -1, m = 1;
    int me = e;
    for (size_t i = 0; i < sizeof mult / sizeof mult[0]; i++) {
        m = mult[i];
        me = e;
        while (m >= 10) {
            m /= 10;
            me++;
        }
        s = decimal(m, me);
        k0 = ceil((lo - 1e-9 * span) / s);
        k1 = floor((hi + 1e-9 * span) / s);
        if (k1 - k0 + 1 <= max_ticks)
            break;
    }
    if (step)
        *step = s;
    int n = 0;
    for (double k = k0; k <= k1 && n < capacity; k++) {
        double v = decimal(k * m, me);
        ticks[n++] = (fabs(v) < 1e-9 * s) ? 0.0 : v;
    }
    return n;
}

/* Copy src to dst replacing '-' by the typographic minus sign U+2212. */
static void copy_minus(char *dst, size_t size, const char *src)
{
    size_t j = 0;
    for (size_t i = 0; src[i] && j + 1 < size; i++) {
        if (src[i] == '-') {
            if (j + 4 > size)
                break;
            memcpy(dst + j, MINUS, 3);
            j += 3;
        } else {
            dst[j++] = src[i];
        }
    }
    dst[j] = '\0';
}

void bc_plot_tick_label(double v, double step, double magnitude, char *buf, size_t size)
{
    char tmp[96];
    if (size == 0)
        return;
    if (!(isfinite(step) && step > 0))
        step = fabs(v) > 0 ? fabs(v) : 1;
    if (!(isfinite(magnitude) && magnitude > 0))
        magnitude = fabs(v) > 0 ? fabs(v) : 1;
    int step_exp = (int)floor(log10(step) + 1e-9);
    int zero = fabs(v) < 1e-9 * step;
    if (zero)
        v = 0.0; /* never "-0" */
    int sci = magnitude >= 1e5 || magnitude < 1e-3;
    if (!isfinite(v)) {
        snprintf(tmp, sizeof tmp, "?");
    } else if (sci && zero) {
        snprintf(tmp, sizeof tmp, "0");
    } else if (sci) {
        int e = (int)floor(log10(magnitude) + 1e-9);
        int decimals = e - step_exp;
        decimals = decimals < 0 ? 0 : decimals > 15 ? 15 : decimals;
        snprintf(tmp, sizeof tmp, "%.*f" TIMES "10^{%d}", decimals, v / decimal(1.0, e), e);
    } else {
        int decimals = -step_exp;
        decimals = decimals < 0 ? 0 : decimals > 15 ? 15 : decimals;
        snprintf(tmp, sizeof tmp, "%.*f", decimals, v);
    }
    copy_minus(buf, size, tmp);
}

static void add_minor(bc_plot_ticks *t, double v)
{
    if (t->n_minor < BC_PLOT_MAX_MINOR)
        t->minor[t->n_minor++] = v;
}

static void add_major(bc_plot_ticks *t, double v, double step, double magnitude)
{
    if (t->n_major >= BC_PLOT_MAX_TICKS)
        return;
    t->major[t->n_major] = v;
    bc_plot_tick_label(v, step, magnitude, t->label[t->n_major], BC_PLOT_LABEL_SIZE);
    t->n_major++;
}

static void linear_ticks(double lo, double hi, int max_ticks, bc_plot_ticks *t)
{
    double v[BC_PLOT_MAX_TICKS], step = 1;
    int n = bc_plot_nice_ticks(lo, hi, max_ticks, v, BC_PLOT_MAX_TICKS, &step);
    double magnitude = 0;
    for (int i = 0; i < n; i++)
        magnitude = fmax(magnitude, fabs(v[i]));
    double scale = 1;
    if (magnitude >= 1e5 || (magnitude > 0 && magnitude < 1e-3)) {
        char tmp[32];
        int e = (int)floor(log10(magnitude) + 1e-9);
        scale = decimal(1.0, e);
        snprintf(tmp, sizeof tmp, TIMES "10^{%d}", e);
        copy_minus(t->multiplier, BC_PLOT_LABEL_SIZE, tmp);
    }
    for (int i = 0; i < n; i++) {
        t->major[i] = v[i];
        bc_plot_tick_label(v[i] / scale, step / scale, magnitude / scale, t->label[i],
                           BC_PLOT_LABEL_SIZE);
    }
    t->n_major = n;
}

static void decade_ticks(int d0, int d1, int max_ticks, double lo, double hi, bc_plot_ticks *t)
{
    static const int strides[] = {1, 2, 3, 5, 10, 20, 30, 50, 100};
    int stride = strides[0];
    for (size_t i = 0; i < sizeof strides / sizeof strides[0]; i++) {
        stride = strides[i];
        int first = (int)ceil((double)d0 / stride), last = (int)floor((double)d1 / stride);
        if (last - first + 1 <= max_ticks)
            break;
    }
    for (int d = d0; d <= d1; d++) {
        double v = decimal(1.0, d);
        if (((d % stride) + stride) % stride == 0) {
            if (t->n_major < BC_PLOT_MAX_TICKS) {
                char tmp[32];
                t->major[t->n_major] = v;
                snprintf(tmp, sizeof tmp, "10^{%d}", d);
                copy_minus(t->label[t->n_major], BC_PLOT_LABEL_SIZE, tmp);
                t->n_major++;
            }
        } else {
            add_minor(t, v);
        }
    }
    /* 2..9 x 10^d only where every decade is labelled and they stay apart. */
    if (stride != 1 || d1 - d0 > 16)
        return;
    double tol = 1e-9 * (log10(hi) - log10(lo));
    for (int d = d0 - 1; d <= d1; d++)
        for (int m = 2; m <= 9; m++) {
            double v = decimal(m, d), l = log10(v);
            if (l >= log10(lo) - tol && l <= log10(hi) + tol)
                add_minor(t, v);
        }
}

void bc_plot_axis_ticks(double lo, double hi, int log, int max_ticks, bc_plot_ticks *out)
{
    memset(out, 0, sizeof *out);
    if (!(isfinite(lo) && isfinite(hi) && lo < hi))
        return;
    if (max_ticks < 2)
        max_ticks = 2;
    if (!log || !(lo > 0)) {
        linear_ticks(lo, hi, max_ticks, out);
        return;
    }
    double l0 = log10(lo), l1 = log10(hi), tol = 1e-9 * (l1 - l0);
    int d0 = (int)ceil(l0 - tol), d1 = (int)floor(l1 + tol);
    if (d1 - d0 + 1 >= 2) {
        decade_ticks(d0, d1, max_ticks, lo, hi, out);
        return;
    }
    /* Narrow range: the m 10^d ticks, labelled. */
    double v[2 * 9 + 9];
    int dv[2 * 9 + 9], mv[2 * 9 + 9], n = 0;
    for (int d = (int)floor(l0); d <= (int)floor(l1) && n < 27; d++)
        for (int m = 1; m <= 9 && n < 27; m++) {
            double x = decimal(m, d), l = log10(x);
            if (l >= l0 - tol && l <= l1 + tol) {
                v[n] = x;
                dv[n] = d;
                mv[n] = m;
                n++;
            }
        }
    if (n < 2) {
        linear_ticks(lo, hi, max_ticks, out);
        return;
    }
    /* Too many for the axis: label 1, 2, 5 x 10^d, then 1 and 5, then 1 only. */
    static const unsigned sets[] = {0x3FE, 0x026, 0x022, 0x002}; /* bit m set: label m */
    size_t pick = 0;
    int count = n;
    for (pick = 0; pick < sizeof sets / sizeof sets[0]; pick++) {
        count = 0;
        for (int i = 0; i < n; i++)
            count += (sets[pick] >> mv[i]) & 1u;
        if (count <= max_ticks)
            break;
    }
    if (pick == sizeof sets / sizeof sets[0])
        pick--;
    if (count < 2 && pick > 0)
        pick--;
    unsigned set = sets[pick];
    for (int i = 0; i < n; i++) {
        if ((set >> mv[i]) & 1u)
            add_major(out, v[i], decimal(1.0, dv[i]), v[i]);
        else
            add_minor(out, v[i]);
    }
}
